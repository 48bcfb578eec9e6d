from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.job_kind import JobKind, check_job_kind

if TYPE_CHECKING:
    from ..models.job_submission_spec import JobSubmissionSpec


T = TypeVar("T", bound="JobSubmission")


@_attrs_define
class JobSubmission:
    """A job submission.

    Attributes:
        kind (JobKind): What a job computes: the synchronous endpoint whose body `spec` is.
        spec (JobSubmissionSpec): The body the synchronous endpoint of `kind` takes (`POST /v1/sweeps` for `sweep`,
            …), validated the same way.
    """

    kind: JobKind
    spec: JobSubmissionSpec

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        spec = self.spec.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "spec": spec,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.job_submission_spec import JobSubmissionSpec

        d = dict(src_dict)
        kind = check_job_kind(d.pop("kind"))

        spec = JobSubmissionSpec.from_dict(d.pop("spec"))

        job_submission = cls(
            kind=kind,
            spec=spec,
        )

        return job_submission
