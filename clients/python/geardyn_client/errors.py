"""Exceptions: every problem+json answer of the service, and every `error` line of a stream,
becomes a `ProblemError` carrying the problem's fields."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import httpx


class GeardynError(Exception):
    """Base of every error this client raises on purpose."""


@dataclass
class FieldError:
    """One offending request field: its path (`model.stiffness.contact_ratio`) and why."""

    field: str
    message: str


@dataclass
class ProblemError(GeardynError):
    """An RFC 9457 problem from the service (status ≥ 400).

    `type` is the problem's URI (`urn:geardyn:problem:<kind>`), `errors` names the fields,
    `retry_after` is the `Retry-After` of a busy 503 (seconds), `raw` the whole document.
    """

    type: str
    title: str
    status: int
    detail: str
    errors: list[FieldError] = field(default_factory=list)
    retry_after: float | None = None
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        super().__init__(str(self))

    def __str__(self) -> str:
        fields = "; ".join(f"{e.field}: {e.message}" for e in self.errors)
        return f"{self.status} {self.title}: {self.detail}" + (f" [{fields}]" if fields else "")

    @property
    def fields(self) -> list[str]:
        """The paths of the offending fields, in the service's order."""
        return [e.field for e in self.errors]

    @classmethod
    def from_document(
        cls, doc: Mapping[str, Any], *, status: int | None = None, type_key: str = "type"
    ) -> ProblemError:
        errors = [
            FieldError(str(e.get("field", "")), str(e.get("message", ""))) for e in doc.get("errors") or []
        ]
        return cls(
            type=str(doc.get(type_key, "about:blank")),
            title=str(doc.get("title", "")),
            status=int(doc.get("status", status or 0)),
            detail=str(doc.get("detail", "")),
            errors=errors,
            raw=dict(doc),
        )

    @classmethod
    def from_response(cls, response: httpx.Response) -> ProblemError:
        """The problem of an error response (read first if it is streamed)."""
        try:
            doc = json.loads(response.read())
            if not isinstance(doc, dict):
                raise ValueError("not an object")
        except ValueError:
            doc = {
                "title": response.reason_phrase,
                "status": response.status_code,
                "detail": response.text[:500],
            }
        err = cls.from_document(doc, status=response.status_code)
        retry = response.headers.get("retry-after")
        if retry is not None:
            try:
                err.retry_after = float(retry)
            except ValueError:
                pass
        return err


class StreamFailed(ProblemError):
    """A stream that ended with an `error` line (time limit, shutdown, integration failure):
    the line's problem, with `type` from its `problem_type`."""


class JobFailed(GeardynError):
    """An asynchronous job that ended `failed` or `cancelled`; `job` is its last status."""

    def __init__(self, job: Any) -> None:
        self.job = job
        super().__init__(f"job {job.id} ended {job.status}" + (f": {job.error}" if job.error else ""))
