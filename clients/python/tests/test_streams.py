"""Streamed sweeps and impact maps: typed lines as they arrive, cancellation by closing."""

import time

import numpy as np
import pytest

from geardyn_client import arrays
from geardyn_client.generated.models import (
    ImpactMapLineRow,
    ImpactMapLineSummary,
    SweepLineDone,
    SweepLinePoint,
)

RUN = {"transient_periods": 200, "record_periods": 32, "max_period": 16}


def test_sweep_read_line_by_line(gd):
    stream = gd.sweep(parameter="omega", start=0.7, stop=1.5, points=5, **RUN)
    first = next(stream)
    assert isinstance(first, SweepLinePoint) and first.index == 0
    assert stream.lines_read == 1 and not stream.closed
    rest = list(stream)
    assert stream.closed
    points, done = [first] + rest[:-1], rest[-1]
    assert all(isinstance(p, SweepLinePoint) for p in points)
    assert isinstance(done, SweepLineDone) and done.points == 5
    assert [p.index for p in points] == [0, 1, 2, 3, 4]
    assert np.allclose([p.value for p in points], np.linspace(0.7, 1.5, 5), rtol=0, atol=1e-12)
    # Each point is the simulation at its value: the same numbers, independently requested.
    sim = gd.simulate(model={"omega": 1.1}, **RUN)
    p = points[2]
    assert p.motion.kind == sim.motion.kind
    assert p.x_min == sim.x_min and p.x_max == sim.x_max
    assert p.poincare == sim.poincare
    a = arrays.sweep_arrays(points + [done])
    assert a.value.shape == (5,) and a.period[0] == 2
    assert len(a.diagram_value) == len(a.diagram_impact) == sum(len(q.poincare) for q in points)
    assert a.diagram_x[0] == points[0].poincare[0][0] and a.diagram_value[-1] == points[-1].value
    assert a.diagram_impact[-1] == arrays.impact_code(points[-1].impact)


def test_abandoned_sweep_is_cancelled_by_the_service(gd):
    points = 400
    before = gd.health().work.trajectories
    stream = gd.sweep(points=points, transient_periods=2000, record_periods=64, max_period=32)
    with stream:
        first = next(stream)
        assert isinstance(first, SweepLinePoint)
        assert gd.health().running_jobs >= 1
    # Closed after one line. The service notices the disconnect at its next check and the
    # job leaves: running jobs drop to 0 and the work counters stop growing.
    for _ in range(200):
        h = gd.health()
        if h.running_jobs == 0:
            break
        time.sleep(0.05)
    assert h.running_jobs == 0
    settled = h.work.trajectories
    time.sleep(0.5)
    assert gd.health().work.trajectories == settled
    assert settled - before < points, "the sweep ran to its end instead of being cancelled"


IMPACT = {
    "x_range": [-2, 2],
    "v_range": [-2, 1],
    "grid": [6, 5],
    "transient_periods": 150,
    "record_periods": 32,
    "max_period": 16,
}


def test_impact_map_document_and_stream_agree(gd):
    doc = gd.impact_map(IMPACT)
    grid = arrays.impact_grid(doc)
    assert np.allclose(grid.x0, np.linspace(-2, 2, 6)) and np.allclose(grid.v0, np.linspace(-2, 1, 5))
    assert grid.impact.shape == grid.period.shape == (5, 6)
    # The counts are those of the grid.
    counts = doc.counts.to_dict()
    for code, state in enumerate(arrays.IMPACT_STATES):
        assert counts[state] == int((grid.impact == code).sum()), state
    assert sum(counts.values()) == 30
    # A node is the simulation from its initial state.
    j, i = 3, 1
    sim = gd.simulate(initial=[grid.x0[i], grid.v0[j]], **{k: IMPACT[k] for k in RUN})
    assert arrays.impact_code(sim.impact) == grid.impact[j, i]
    assert arrays.motion_period(sim.motion) == grid.period[j, i]
    # Streamed row by row: the same rows, then the summary without them.
    lines = gd.impact_map_rows(IMPACT).read_all()
    rows, summary = lines[:-1], lines[-1]
    assert all(isinstance(r, ImpactMapLineRow) for r in rows) and len(rows) == 5
    assert isinstance(summary, ImpactMapLineSummary)
    streamed = arrays.impact_grid(summary, rows)
    assert (streamed.impact == grid.impact).all() and (streamed.period == grid.period).all()


def test_any_stream_endpoint_by_path(gd):
    # The generic reader types lines from the OpenAPI document's discriminator mapping.
    lines = gd.stream("/v1/sweeps", {"points": 2, **RUN}).read_all()
    assert [type(x).__name__ for x in lines] == ["SweepLinePoint", "SweepLinePoint", "SweepLineDone"]


def test_frame_with_pandas(gd):
    pd = pytest.importorskip("pandas")
    lines = gd.sweep(start=0.7, stop=0.8, points=3, **RUN).read_all()
    df = arrays.sweep_frame(lines)
    assert isinstance(df, pd.DataFrame) and list(df["value"]) == pytest.approx([0.7, 0.75, 0.8])
    assert list(df["period"]) == [arrays.motion_period(p.motion) for p in lines[:-1]]
    assert list(df["x_max"]) == [p.x_max for p in lines[:-1]]
    assert df["period"][0] == 2
