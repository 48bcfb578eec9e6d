from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.job_kind import JobKind, check_job_kind
from ..models.job_status import JobStatus, check_job_status
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.job_progress import JobProgress
    from ..models.problem import Problem


T = TypeVar("T", bound="JobDocument")


@_attrs_define
class JobDocument:
    """A job.

    Attributes:
        id (str): Unguessable (UUID v4).
        kind (JobKind): What a job computes: the synchronous endpoint whose body `spec` is.
        status (JobStatus): Where a job is in its life.
        progress (JobProgress): Tasks done of the job's total (sweep points, impact-map rows, one simulation).
        created_at (str): RFC 3339, UTC.
        result_url (str): Where its result is (`GET`; streams while the job runs).
        started_at (None | str | Unset): When it first started running (`null` while queued).
        finished_at (None | str | Unset): When it succeeded, failed or was cancelled.
        error (None | Problem | Unset):
    """

    id: str
    kind: JobKind
    status: JobStatus
    progress: JobProgress
    created_at: str
    result_url: str
    started_at: None | str | Unset = UNSET
    finished_at: None | str | Unset = UNSET
    error: None | Problem | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.problem import Problem

        id = self.id

        kind: str = self.kind

        status: str = self.status

        progress = self.progress.to_dict()

        created_at = self.created_at

        result_url = self.result_url

        started_at: None | str | Unset
        if isinstance(self.started_at, Unset):
            started_at = UNSET
        else:
            started_at = self.started_at

        finished_at: None | str | Unset
        if isinstance(self.finished_at, Unset):
            finished_at = UNSET
        else:
            finished_at = self.finished_at

        error: dict[str, Any] | None | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        elif isinstance(self.error, Problem):
            error = self.error.to_dict()
        else:
            error = self.error

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "kind": kind,
                "status": status,
                "progress": progress,
                "created_at": created_at,
                "result_url": result_url,
            }
        )
        if started_at is not UNSET:
            field_dict["started_at"] = started_at
        if finished_at is not UNSET:
            field_dict["finished_at"] = finished_at
        if error is not UNSET:
            field_dict["error"] = error

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.job_progress import JobProgress
        from ..models.problem import Problem

        d = dict(src_dict)
        id = d.pop("id")

        kind = check_job_kind(d.pop("kind"))

        status = check_job_status(d.pop("status"))

        progress = JobProgress.from_dict(d.pop("progress"))

        created_at = d.pop("created_at")

        result_url = d.pop("result_url")

        def _parse_started_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("None | str | Unset", data)

        started_at = _parse_started_at(d.pop("started_at", UNSET))

        def _parse_finished_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("None | str | Unset", data)

        finished_at = _parse_finished_at(d.pop("finished_at", UNSET))

        def _parse_error(data: object) -> None | Problem | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_1 = Problem.from_dict(data)

                return error_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("None | Problem | Unset", data)

        error = _parse_error(d.pop("error", UNSET))

        job_document = cls(
            id=id,
            kind=kind,
            status=status,
            progress=progress,
            created_at=created_at,
            result_url=result_url,
            started_at=started_at,
            finished_at=finished_at,
            error=error,
        )

        job_document.additional_properties = d
        return job_document

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
