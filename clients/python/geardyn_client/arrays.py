"""Results as NumPy arrays (and pandas DataFrames, with the `pandas` extra).

Missing values (`null` extremes of unbounded motion, the period of a non-periodic point)
become NaN, or −1 in integer arrays.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .generated.types import Unset

#: Impact states in the order of their integer codes (code −1: unbounded / null).
IMPACT_STATES: Sequence[str] = ("no-impact", "single-sided", "double-sided", "no-drive-contact")


def _value(v: Any) -> Any:
    return None if isinstance(v, Unset) else v


def _float(v: Any) -> float:
    v = _value(v)
    return float("nan") if v is None else float(v)


def impact_code(state: Any) -> int:
    """The integer code of an impact state (its index in `IMPACT_STATES`), −1 for null."""
    state = _value(state)
    return -1 if state is None else IMPACT_STATES.index(str(state))


def motion_period(motion: Any) -> int:
    """The period of a motion in mesh periods, −1 when it is not periodic."""
    return int(getattr(motion, "period", -1)) if getattr(motion, "kind", None) == "periodic" else -1


def poincare(result: Any) -> np.ndarray:
    """The Poincaré points `[x, v]` of a simulation or a sweep point, shape (n, 2)."""
    return np.asarray(result.poincare, dtype=float).reshape(-1, 2)


@dataclass
class TimeSeries:
    tau: np.ndarray
    x: np.ndarray
    v: np.ndarray


def time_series(result: Any) -> TimeSeries:
    """The time series of a simulation run with `samples_per_period > 0`."""
    ts = _value(result.time_series)
    if ts is None:
        raise ValueError("the simulation has no time series: ask for samples_per_period > 0")
    return TimeSeries(np.asarray(ts.tau, float), np.asarray(ts.x, float), np.asarray(ts.v, float))


@dataclass
class Spectrum:
    frequency: np.ndarray
    amplitude: np.ndarray


def spectrum(result: Any) -> Spectrum:
    """The amplitude spectrum of a simulation run with `spectrum: true`."""
    sp = _value(result.spectrum)
    if sp is None:
        raise ValueError("the simulation has no spectrum: ask for spectrum: true")
    return Spectrum(np.asarray(sp.frequency, float), np.asarray(sp.amplitude, float))


@dataclass
class SweepArrays:
    """A sweep as arrays: one entry per point (`value`, `period`, `impact`, `x_min`, `x_max`,
    `lyapunov`), and the bifurcation diagram's scatter (`diagram_value` against
    `diagram_x`, `diagram_v`: every Poincaré point of every point, `diagram_impact` the
    impact code of the point it belongs to)."""

    value: np.ndarray
    direction: list[str]
    period: np.ndarray
    impact: np.ndarray
    x_min: np.ndarray
    x_max: np.ndarray
    lyapunov: np.ndarray
    diagram_value: np.ndarray
    diagram_x: np.ndarray
    diagram_v: np.ndarray
    diagram_impact: np.ndarray


def sweep_arrays(lines: Iterable[Any]) -> SweepArrays:
    """The `point` lines of a sweep (other lines are skipped) as arrays, in stream order."""
    points = [p for p in lines if getattr(p, "type_", None) == "point"]
    dv: list[float] = []
    dx: list[float] = []
    dvv: list[float] = []
    for p in points:
        for x, v in p.poincare:
            dv.append(p.value)
            dx.append(x)
            dvv.append(v)
    return SweepArrays(
        value=np.array([p.value for p in points], dtype=float),
        direction=[str(p.direction) for p in points],
        period=np.array([motion_period(p.motion) for p in points], dtype=int),
        impact=np.array([impact_code(p.impact) for p in points], dtype=int),
        x_min=np.array([_float(p.x_min) for p in points]),
        x_max=np.array([_float(p.x_max) for p in points]),
        lyapunov=np.array([_float(p.lyapunov_exponent) for p in points]),
        diagram_value=np.array(dv, dtype=float),
        diagram_x=np.array(dx, dtype=float),
        diagram_v=np.array(dvv, dtype=float),
        diagram_impact=np.repeat(
            np.array([impact_code(p.impact) for p in points], dtype=int), [len(p.poincare) for p in points]
        ),
    )


@dataclass
class ImpactGrid:
    """An impact map on its grid: `impact[j, i]` and `period[j, i]` at `(x0[i], v0[j])`;
    `attractor[j, i]` for cell mapping (−1: the sink), else None."""

    x0: np.ndarray
    v0: np.ndarray
    impact: np.ndarray
    period: np.ndarray
    attractor: np.ndarray | None


def impact_grid(result: Any, rows: Iterable[Any] | None = None) -> ImpactGrid:
    """An impact map (the JSON result, or a stream's `summary` line with its `row` lines
    given as `rows`) as 2-D arrays."""
    rows = list(rows) if rows is not None else list(_value(result.rows) or [])
    rows = [r for r in rows if getattr(r, "type_", "row") == "row"]
    rows.sort(key=lambda r: r.index)
    impact = np.array([[impact_code(s) for s in r.impact] for r in rows], dtype=int)
    period = np.array([[-1 if p is None else int(p) for p in r.period] for r in rows], dtype=int)
    attr_rows = [_value(r.attractor) for r in rows]
    attractor = None
    if rows and all(a is not None for a in attr_rows):
        attractor = np.array([[-1 if a is None else int(a) for a in row] for row in attr_rows], dtype=int)
    return ImpactGrid(np.asarray(result.x0, float), np.asarray(result.v0, float), impact, period, attractor)


def sweep_frame(lines: Iterable[Any]) -> Any:
    """The `point` lines of a sweep as a pandas DataFrame, one row per point (needs the
    `pandas` extra: `pip install 'geardyn-client[pandas]'`)."""
    try:
        import pandas as pd  # type: ignore[import-untyped, unused-ignore]
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("sweep_frame needs pandas: pip install 'geardyn-client[pandas]'") from e
    a = sweep_arrays(lines)
    columns: dict[str, Any] = {
        "value": a.value,
        "direction": a.direction,
        "period": a.period,
        "impact": [IMPACT_STATES[c] if c >= 0 else None for c in a.impact],
        "x_min": a.x_min,
        "x_max": a.x_max,
        "lyapunov_exponent": a.lyapunov,
    }
    return pd.DataFrame(columns)
