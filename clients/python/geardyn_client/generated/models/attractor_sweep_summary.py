from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.attractor_stats import AttractorStats


T = TypeVar("T", bound="AttractorSweepSummary")


@_attrs_define
class AttractorSweepSummary:
    """The end of a sweep with attractors (the `"type": "done"` line).

    Attributes:
        points (int): Parameter values computed.
        attractors (int): Distinct attractor ids over the sweep.
        stats (AttractorStats): Work counters of an attractor search.
    """

    points: int
    attractors: int
    stats: AttractorStats
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        points = self.points

        attractors = self.attractors

        stats = self.stats.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "points": points,
                "attractors": attractors,
                "stats": stats,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.attractor_stats import AttractorStats

        d = dict(src_dict)
        points = d.pop("points")

        attractors = d.pop("attractors")

        stats = AttractorStats.from_dict(d.pop("stats"))

        attractor_sweep_summary = cls(
            points=points,
            attractors=attractors,
            stats=stats,
        )

        attractor_sweep_summary.additional_properties = d
        return attractor_sweep_summary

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
