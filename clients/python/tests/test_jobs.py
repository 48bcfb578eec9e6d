"""Asynchronous jobs against the real service, once it has `/v1/jobs` (skipped before)."""

import pytest

from geardyn_client.generated.models import SimulationResult

RUN = {"model": {"omega": 0.7}, "initial": [0, 0], "transient_periods": 600, "record_periods": 16, "max_period": 8}


def test_simulation_job_gives_the_synchronous_result(gd):
    if "/v1/jobs" not in gd.openapi()["paths"]:
        pytest.skip("this service has no /v1/jobs")
    job = gd.submit("simulation", RUN)
    seen = []
    final = job.wait(progress=seen.append, poll_s=0.1, timeout_s=60)
    assert final.status == "succeeded" and seen[-1] is final
    result = job.result()
    assert isinstance(result, SimulationResult)
    # Deterministic: the same numbers as the synchronous endpoint.
    assert result.poincare == gd.simulate(RUN).poincare
