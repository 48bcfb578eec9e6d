from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.parameter_map_line_done_type import (
    ParameterMapLineDoneType,
    check_parameter_map_line_done_type,
)

if TYPE_CHECKING:
    from ..models.impact_counts import ImpactCounts
    from ..models.motion_counts import MotionCounts
    from ..models.parameter_map_stats import ParameterMapStats


T = TypeVar("T", bound="ParameterMapLineDone")


@_attrs_define
class ParameterMapLineDone:
    """The last line of a map that completed.

    Attributes:
        x_values (list[float]): The x values (columns).
        y_values (list[float]): The y values (rows).
        motions (MotionCounts): Nodes per motion kind.
        impacts (ImpactCounts): Number of grid nodes in each impact state.
        stats (ParameterMapStats): Work counters and wall time of a map.
        type_ (ParameterMapLineDoneType):
    """

    x_values: list[float]
    y_values: list[float]
    motions: MotionCounts
    impacts: ImpactCounts
    stats: ParameterMapStats
    type_: ParameterMapLineDoneType
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        x_values = self.x_values

        y_values = self.y_values

        motions = self.motions.to_dict()

        impacts = self.impacts.to_dict()

        stats = self.stats.to_dict()

        type_: str = self.type_

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "x_values": x_values,
                "y_values": y_values,
                "motions": motions,
                "impacts": impacts,
                "stats": stats,
                "type": type_,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.impact_counts import ImpactCounts
        from ..models.motion_counts import MotionCounts
        from ..models.parameter_map_stats import ParameterMapStats

        d = dict(src_dict)
        x_values = cast(list[float], d.pop("x_values"))

        y_values = cast(list[float], d.pop("y_values"))

        motions = MotionCounts.from_dict(d.pop("motions"))

        impacts = ImpactCounts.from_dict(d.pop("impacts"))

        stats = ParameterMapStats.from_dict(d.pop("stats"))

        type_ = check_parameter_map_line_done_type(d.pop("type"))

        parameter_map_line_done = cls(
            x_values=x_values,
            y_values=y_values,
            motions=motions,
            impacts=impacts,
            stats=stats,
            type_=type_,
        )

        parameter_map_line_done.additional_properties = d
        return parameter_map_line_done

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
