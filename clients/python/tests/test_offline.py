"""Client behaviour the real service cannot be made to show on demand, against
`httpx.MockTransport` serving lines and results the real service wrote: a stream's `error`
line, and the `/v1/jobs` contract (POST → 202 + Location, GET status with progress, GET
result) for as long as the service has no jobs endpoint."""

import json

import httpx
import pytest

from geardyn_client import GeardynClient, JobFailed, StreamFailed
from geardyn_client.generated.models import SimulationResult, SweepLineDone, SweepLinePoint

RUN = {"transient_periods": 100, "record_periods": 16, "max_period": 8}


@pytest.fixture(scope="module")
def real(base_url):
    """A real point line, done line and simulation result, as the service writes them."""
    with httpx.Client(base_url=base_url, timeout=60) as http:
        text = http.post("/v1/sweeps", json={"points": 1, **RUN}).text
        point, done = [json.loads(x) for x in text.splitlines()]
        sim = http.post("/v1/simulations", json=RUN).json()
    return point, done, sim


def ndjson(*lines):
    return "".join(json.dumps(x) + "\n" for x in lines).encode()


def test_error_line_raises_stream_failed_with_the_problem(real):
    POINT = real[0]
    error = {
        "type": "error",
        "problem_type": "urn:geardyn:problem:time-limit",
        "title": "Time limit",
        "status": 503,
        "detail": "the job ran past its time limit of 10 ms",
    }

    def handler(request):
        return httpx.Response(
            200, content=ndjson(POINT, error), headers={"content-type": "application/x-ndjson"}
        )

    with GeardynClient("http://geardyn.test", transport=httpx.MockTransport(handler)) as gd:
        stream = gd.sweep(points=1)
        assert isinstance(next(stream), SweepLinePoint)
        with pytest.raises(StreamFailed) as e:
            next(stream)
        assert e.value.status == 503 and e.value.type == "urn:geardyn:problem:time-limit"
        assert stream.closed
        # Or as a line, when asked to.
        lines = gd.sweep(points=1, raise_on_error=False).read_all()
        assert lines[-1].type_ == "error" and lines[-1].problem_type == error["problem_type"]


def test_job_submit_wait_with_progress_and_result(real):
    SIMULATION = real[2]
    polls = {"n": 0}
    seen = []

    def handler(request):
        if request.method == "POST" and request.url.path == "/v1/jobs":
            body = json.loads(request.content)
            assert body["kind"] == "simulation" and body["spec"] == RUN
            return httpx.Response(
                202, json={"id": "j1", "status": "queued"}, headers={"location": "/v1/jobs/j1"}
            )
        if request.url.path == "/v1/jobs/j1":
            polls["n"] += 1
            done = min(polls["n"], 3)
            status = "succeeded" if done == 3 else "running"
            return httpx.Response(
                200,
                json={
                    "id": "j1",
                    "kind": "simulation",
                    "status": status,
                    "progress": {"done": done, "total": 3},
                },
            )
        if request.url.path == "/v1/jobs/j1/result":
            return httpx.Response(200, json=SIMULATION)
        return httpx.Response(
            404,
            json={"type": "urn:geardyn:problem:not-found", "title": "Not found", "status": 404, "detail": ""},
        )

    with GeardynClient("http://geardyn.test", transport=httpx.MockTransport(handler)) as gd:
        job = gd.submit("simulation", RUN)
        assert job.id == "j1"
        final = job.wait(progress=lambda s: seen.append((s.done, s.total)), poll_s=0)
        assert final.status == "succeeded" and final.fraction == 1.0
        assert seen == [(1, 3), (2, 3), (3, 3)]
        result = job.result()
        assert isinstance(result, SimulationResult) and result.poincare == SIMULATION["poincare"]


def test_job_sweep_result_is_typed_lines_and_failure_raises(real):
    POINT, DONE = real[0], real[1]

    def handler(request):
        if request.method == "POST":
            return httpx.Response(202, headers={"location": "http://geardyn.test/v1/jobs/s1"})
        if request.url.path == "/v1/jobs/s1/result":
            assert request.headers["accept"] == "application/x-ndjson"
            return httpx.Response(200, content=ndjson(POINT, DONE))
        if request.url.path == "/v1/jobs/f1":
            return httpx.Response(
                200, json={"id": "f1", "status": "failed", "error": {"detail": "integration failed"}}
            )
        return httpx.Response(200, json={"id": "s1", "status": "succeeded"})

    with GeardynClient("http://geardyn.test", transport=httpx.MockTransport(handler)) as gd:
        job = gd.submit("sweep", points=1)
        assert job.location == "/v1/jobs/s1"
        lines = job.result()
        assert isinstance(lines[0], SweepLinePoint) and isinstance(lines[1], SweepLineDone)
        with pytest.raises(JobFailed, match="integration failed"):
            gd.job("f1").wait(poll_s=0)
