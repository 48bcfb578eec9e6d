from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.sweep_line_summary_type import (
    SweepLineSummaryType,
    check_sweep_line_summary_type,
)

if TYPE_CHECKING:
    from ..models.attractor_stats import AttractorStats


T = TypeVar("T", bound="SweepLineSummary")


@_attrs_define
class SweepLineSummary:
    """With `attractors`: the last line of a sweep that completed.

    Attributes:
        points (int): Parameter values computed.
        attractors (int): Distinct attractor ids over the sweep.
        stats (AttractorStats): Work counters of an attractor search.
        type_ (SweepLineSummaryType):
    """

    points: int
    attractors: int
    stats: AttractorStats
    type_: SweepLineSummaryType
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        points = self.points

        attractors = self.attractors

        stats = self.stats.to_dict()

        type_: str = self.type_

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "points": points,
                "attractors": attractors,
                "stats": stats,
                "type": type_,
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

        type_ = check_sweep_line_summary_type(d.pop("type"))

        sweep_line_summary = cls(
            points=points,
            attractors=attractors,
            stats=stats,
            type_=type_,
        )

        sweep_line_summary.additional_properties = d
        return sweep_line_summary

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
