"""Asynchronous jobs (`/v1/jobs`): submit, wait with progress, fetch the result.

Written against the jobs contract: `POST /v1/jobs {"kind", "spec"}` → 202 with
`Location: /v1/jobs/{id}`; `GET /v1/jobs/{id}` → `{status, progress: {done, total}}` with
status queued | running | succeeded | failed | cancelled; `GET /v1/jobs/{id}/result` (JSON,
or NDJSON by `Accept` for streaming kinds); `DELETE /v1/jobs/{id}` cancels.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

from .errors import JobFailed, ProblemError
from .generated.models import ImpactMapResult, MeshStiffnessReport, SimulationResult
from .streams import LineStream, union_of

if TYPE_CHECKING:
    from .client import GeardynClient

FINAL = ("succeeded", "failed", "cancelled")

#: Job kind → the endpoint that computes it synchronously (its spec and result types).
KIND_PATHS: dict[str, str] = {
    "simulation": "/v1/simulations",
    "sweep": "/v1/sweeps",
    "impact_map": "/v1/impact-maps",
    "mesh_stiffness": "/v1/mesh-stiffness",
}

#: Endpoint → the model of its JSON result (streaming endpoints have line unions instead).
JSON_RESULTS: dict[str, Any] = {
    "/v1/simulations": SimulationResult,
    "/v1/impact-maps": ImpactMapResult,
    "/v1/mesh-stiffness": MeshStiffnessReport,
}


def kind_path(kind: str) -> str | None:
    """`impact-map`, `impact_maps`, `sweep` … → the endpoint path of that kind."""
    k = kind.lower().replace("-", "_")
    return KIND_PATHS.get(k) or KIND_PATHS.get(k[:-1] if k.endswith("s") else k)


@dataclass
class JobStatus:
    """One `GET /v1/jobs/{id}`."""

    id: str
    status: str
    done: int | None = None
    total: int | None = None
    error: str | None = None
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)

    @property
    def finished(self) -> bool:
        return self.status in FINAL

    @property
    def fraction(self) -> float | None:
        """done / total, when the job reports its progress."""
        if self.done is None or not self.total:
            return None
        return self.done / self.total

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any], default_id: str = "") -> JobStatus:
        progress = doc.get("progress") or {}
        err = doc.get("error")
        if isinstance(err, Mapping):
            err = err.get("detail") or err.get("title")
        return cls(
            id=str(doc.get("id", default_id)),
            status=str(doc.get("status", "")),
            done=progress.get("done"),
            total=progress.get("total"),
            error=err if err is None else str(err),
            raw=dict(doc),
        )


class Job:
    """A submitted job. `wait()` polls until it has finished, `result()` fetches its result."""

    def __init__(
        self,
        client: GeardynClient,
        location: str,
        *,
        kind: str | None = None,
        status_doc: Mapping[str, Any] | None = None,
    ) -> None:
        self._client = client
        # Location may be absolute; requests go through the client's base URL.
        self.location = location[len(client.base_url) :] if location.startswith(client.base_url) else location
        self.id = self.location.rstrip("/").rsplit("/", 1)[-1]
        self.kind = kind or (status_doc or {}).get("kind")
        self.last: JobStatus | None = JobStatus.from_dict(status_doc, self.id) if status_doc else None

    def __repr__(self) -> str:
        return f"Job({self.id!r}, kind={self.kind!r}, status={self.last.status if self.last else None!r})"

    def status(self) -> JobStatus:
        """The job's status and progress now."""
        doc = self._client.request_json("GET", self.location)
        self.last = JobStatus.from_dict(doc, self.id)
        self.kind = self.kind or doc.get("kind")
        return self.last

    def wait(
        self,
        *,
        progress: Callable[[JobStatus], None] | None = None,
        poll_s: float = 0.5,
        timeout_s: float | None = None,
    ) -> JobStatus:
        """Polls every `poll_s` seconds until the job has finished, calling `progress` with
        each status; raises `JobFailed` if it failed or was cancelled, `TimeoutError` after
        `timeout_s`."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            st = self.status()
            if progress is not None:
                progress(st)
            if st.finished:
                if st.status != "succeeded":
                    raise JobFailed(st)
                return st
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError(f"job {self.id} still {st.status} after {timeout_s} s")
            time.sleep(poll_s)

    def result(self) -> Any:
        """The result: the kind's result model (`SimulationResult`, `ImpactMapResult`, …),
        or, for a streaming kind (a sweep), the list of its typed lines."""
        path = kind_path(self.kind or "")
        if path is not None and path not in JSON_RESULTS:
            return self.lines().read_all()
        doc = self._client.request_json("GET", f"{self.location}/result")
        model = JSON_RESULTS.get(path or "")
        return model.from_dict(doc) if model is not None else doc

    def lines(self, *, start: int = 0) -> LineStream[Any]:
        """The result as NDJSON lines (following a running job), from line `start`; typed
        like the lines of the kind's own endpoint."""
        path = kind_path(self.kind or "")
        return self._client.stream(
            f"{self.location}/result" + (f"?from={start}" if start else ""),
            method="GET",
            union=union_of("POST", path) if path is not None else None,
        )

    def cancel(self) -> None:
        """`DELETE /v1/jobs/{id}`."""
        response = self._client._http.delete(self.location)
        if response.status_code >= 400 and response.status_code != 404:
            raise ProblemError.from_response(response)
