from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.service_status import ServiceStatus, check_service_status

if TYPE_CHECKING:
    from ..models.work_totals import WorkTotals


T = TypeVar("T", bound="Health")


@_attrs_define
class Health:
    """The service's state.

    Attributes:
        status (ServiceStatus): Whether the service takes new jobs.
        version (str): The service's version.
        threads (int): Threads of the compute pool.
        running_jobs (int): Jobs being computed now.
        max_concurrent_jobs (int): Jobs computed at once at most (the admission limit).
        work (WorkTotals): Work done since the service started (all jobs).
        uptime_s (float): Seconds since start.
    """

    status: ServiceStatus
    version: str
    threads: int
    running_jobs: int
    max_concurrent_jobs: int
    work: WorkTotals
    uptime_s: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        status: str = self.status

        version = self.version

        threads = self.threads

        running_jobs = self.running_jobs

        max_concurrent_jobs = self.max_concurrent_jobs

        work = self.work.to_dict()

        uptime_s = self.uptime_s

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "status": status,
                "version": version,
                "threads": threads,
                "running_jobs": running_jobs,
                "max_concurrent_jobs": max_concurrent_jobs,
                "work": work,
                "uptime_s": uptime_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.work_totals import WorkTotals

        d = dict(src_dict)
        status = check_service_status(d.pop("status"))

        version = d.pop("version")

        threads = d.pop("threads")

        running_jobs = d.pop("running_jobs")

        max_concurrent_jobs = d.pop("max_concurrent_jobs")

        work = WorkTotals.from_dict(d.pop("work"))

        uptime_s = d.pop("uptime_s")

        health = cls(
            status=status,
            version=version,
            threads=threads,
            running_jobs=running_jobs,
            max_concurrent_jobs=max_concurrent_jobs,
            work=work,
            uptime_s=uptime_s,
        )

        health.additional_properties = d
        return health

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
