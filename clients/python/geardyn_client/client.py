"""`GeardynClient`: one method per endpoint, typed results, problems as exceptions."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Union

import httpx

from .errors import ProblemError
from .generated import Client as GeneratedClient
from .generated.models import (
    GearGeometry,
    Health,
    ImpactMapResult,
    ImpactMapSpec,
    MeshStiffnessReport,
    SimulationResult,
    SimulationSpec,
    SweepSpec,
)
from .jobs import Job
from .stream_lines import ImpactMapLine, SweepLine
from .streams import LineStream, line_parser, union_of

#: A request body: a generated spec model, a dict, or None (every field at its default).
Spec = Union[Mapping[str, Any], Any, None]

NDJSON = "application/x-ndjson"


def body_of(spec: Spec, fields: Mapping[str, Any]) -> dict[str, Any]:
    """The JSON body of a request: the spec (a model's `to_dict()`, or a mapping) with the
    keyword fields laid over it."""
    if spec is None:
        body: dict[str, Any] = {}
    elif hasattr(spec, "to_dict"):
        body = spec.to_dict()
    else:
        body = dict(spec)
    body.update(fields)
    return body


class GeardynClient:
    """A client of one geardyn service.

    ```python
    with GeardynClient("http://127.0.0.1:8080") as gd:
        r = gd.simulate(model={"omega": 0.7}, record_periods=16, max_period=8)
        print(r.motion.period)
    ```

    Specs are a generated model (`SimulationSpec(...)`), a dict, or keyword fields (laid
    over the spec); omitted fields take the service's defaults (the paper preset). Results
    are the generated models. Any error answer raises `ProblemError`. `timeout` is the
    read timeout of one request in seconds (a long computation answers late); `transport`
    an httpx transport (tests use `httpx.MockTransport`).
    """

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8080",
        *,
        timeout: float = 600.0,
        headers: Mapping[str, str] | None = None,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        self.base_url = base_url.rstrip("/")
        #: The generated client (for the generated endpoint functions in `generated.api`).
        self.generated = GeneratedClient(
            base_url=self.base_url,
            timeout=httpx.Timeout(timeout, connect=10.0),
            headers=dict(headers or {}),
            httpx_args={"transport": transport} if transport is not None else {},
        )
        self._http = self.generated.get_httpx_client()

    # --- plumbing -------------------------------------------------------------------

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> GeardynClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def request_json(self, method: str, path: str, body: Mapping[str, Any] | None = None) -> Any:
        """One request answered with JSON; an error answer raises `ProblemError`."""
        kwargs: dict[str, Any] = {"headers": {"accept": "application/json"}}
        if body is not None:
            kwargs["json"] = body
        response = self._http.request(method, path, **kwargs)
        if response.status_code >= 400:
            raise ProblemError.from_response(response)
        return response.json()

    def stream(
        self,
        path: str,
        spec: Spec = None,
        *,
        method: str = "POST",
        raise_on_error: bool = True,
        union: str | None = None,
        **fields: Any,
    ) -> LineStream[Any]:
        """The NDJSON lines of any streaming endpoint, each parsed into the generated model
        of its tag as it arrives (the line types come from the OpenAPI document, see
        `stream_lines.STREAMS`, or from `union`, a name in `stream_lines.LINE_UNIONS`; lines
        of an endpoint it does not list stay dicts). Close the stream to cancel the
        computation."""
        request = self._http.build_request(
            method,
            path,
            json=body_of(spec, fields) if method.upper() != "GET" else None,
            headers={"accept": NDJSON},
        )
        response = self._http.send(request, stream=True)
        if response.status_code >= 400:
            try:
                raise ProblemError.from_response(response)
            finally:
                response.close()
        union = union or union_of(method, path.split("?")[0])
        return LineStream(response, line_parser(union), raise_on_error=raise_on_error)

    def figure(self, path: str, spec: Spec = None, **fields: Any) -> str:
        """The SVG figure of a POST endpoint (`/v1/simulations`, `/v1/sweeps`, `/v1/impact-maps`)."""
        response = self._http.post(path, json=body_of(spec, fields), headers={"accept": "image/svg+xml"})
        if response.status_code >= 400:
            raise ProblemError.from_response(response)
        return response.text

    # --- endpoints ------------------------------------------------------------------

    def health(self) -> Health:
        """`GET /healthz`: status, running jobs and work counters."""
        return Health.from_dict(self.request_json("GET", "/healthz"))

    def openapi(self) -> dict[str, Any]:
        """`GET /openapi.json`: the service's OpenAPI document."""
        return self.request_json("GET", "/openapi.json")

    def simulate(
        self, spec: SimulationSpec | Mapping[str, Any] | None = None, **fields: Any
    ) -> SimulationResult:
        """`POST /v1/simulations`: one trajectory and what it means."""
        return SimulationResult.from_dict(self.request_json("POST", "/v1/simulations", body_of(spec, fields)))

    def sweep(
        self,
        spec: SweepSpec | Mapping[str, Any] | None = None,
        *,
        raise_on_error: bool = True,
        **fields: Any,
    ) -> LineStream[SweepLine]:
        """`POST /v1/sweeps`: `point` lines in index order as they are computed, then `done`."""
        return self.stream("/v1/sweeps", spec, raise_on_error=raise_on_error, **fields)

    def impact_map(
        self, spec: ImpactMapSpec | Mapping[str, Any] | None = None, **fields: Any
    ) -> ImpactMapResult:
        """`POST /v1/impact-maps`: the whole map as one document."""
        return ImpactMapResult.from_dict(self.request_json("POST", "/v1/impact-maps", body_of(spec, fields)))

    def impact_map_rows(
        self,
        spec: ImpactMapSpec | Mapping[str, Any] | None = None,
        *,
        raise_on_error: bool = True,
        **fields: Any,
    ) -> LineStream[ImpactMapLine]:
        """`POST /v1/impact-maps` streamed: `row` lines as they are done, then `summary`."""
        return self.stream("/v1/impact-maps", spec, raise_on_error=raise_on_error, **fields)

    def mesh_stiffness(
        self, spec: GearGeometry | Mapping[str, Any] | None = None, **fields: Any
    ) -> MeshStiffnessReport:
        """`POST /v1/mesh-stiffness`: the mesh stiffness of a gear pair from its geometry."""
        return MeshStiffnessReport.from_dict(
            self.request_json("POST", "/v1/mesh-stiffness", body_of(spec, fields))
        )

    # --- asynchronous jobs (`/v1/jobs`) ---------------------------------------------------

    def submit(self, kind: str, spec: Spec = None, **fields: Any) -> Job:
        """`POST /v1/jobs {kind, spec}` → the job (202 + Location). `kind` names the
        computation (`simulation`, `sweep`, `impact_map`, …); `spec` is that endpoint's spec."""
        response = self._http.post("/v1/jobs", json={"kind": kind, "spec": body_of(spec, fields)})
        if response.status_code >= 400:
            raise ProblemError.from_response(response)
        doc = response.json() if response.content else {}
        location = response.headers.get("location") or f"/v1/jobs/{doc['id']}"
        return Job(self, location, kind=kind, status_doc=doc or None)

    def job(self, job_id: str) -> Job:
        """An existing job by its id."""
        return Job(self, f"/v1/jobs/{job_id}")
