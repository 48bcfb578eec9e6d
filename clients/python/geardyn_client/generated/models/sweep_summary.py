from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.solver_stats import SolverStats


T = TypeVar("T", bound="SweepSummary")


@_attrs_define
class SweepSummary:
    """The end of a sweep (the `"type": "done"` line).

    Attributes:
        points (int): Points computed.
        stats (SolverStats): Work counters of one run.
        elapsed_ms (float): Wall time, milliseconds.
    """

    points: int
    stats: SolverStats
    elapsed_ms: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        points = self.points

        stats = self.stats.to_dict()

        elapsed_ms = self.elapsed_ms

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "points": points,
                "stats": stats,
                "elapsed_ms": elapsed_ms,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.solver_stats import SolverStats

        d = dict(src_dict)
        points = d.pop("points")

        stats = SolverStats.from_dict(d.pop("stats"))

        elapsed_ms = d.pop("elapsed_ms")

        sweep_summary = cls(
            points=points,
            stats=stats,
            elapsed_ms=elapsed_ms,
        )

        sweep_summary.additional_properties = d
        return sweep_summary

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
