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
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.dimensionless_model import DimensionlessModel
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
        dimensionless_model (DimensionlessModel | None | Unset):
    """

    x_values: list[float]
    y_values: list[float]
    motions: MotionCounts
    impacts: ImpactCounts
    stats: ParameterMapStats
    type_: ParameterMapLineDoneType
    dimensionless_model: DimensionlessModel | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.dimensionless_model import DimensionlessModel

        x_values = self.x_values

        y_values = self.y_values

        motions = self.motions.to_dict()

        impacts = self.impacts.to_dict()

        stats = self.stats.to_dict()

        type_: str = self.type_

        dimensionless_model: dict[str, Any] | None | Unset
        if isinstance(self.dimensionless_model, Unset):
            dimensionless_model = UNSET
        elif isinstance(self.dimensionless_model, DimensionlessModel):
            dimensionless_model = self.dimensionless_model.to_dict()
        else:
            dimensionless_model = self.dimensionless_model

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
        if dimensionless_model is not UNSET:
            field_dict["dimensionless_model"] = dimensionless_model

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.dimensionless_model import DimensionlessModel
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

        def _parse_dimensionless_model(
            data: object,
        ) -> DimensionlessModel | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dimensionless_model_type_1 = DimensionlessModel.from_dict(data)

                return dimensionless_model_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("DimensionlessModel | None | Unset", data)

        dimensionless_model = _parse_dimensionless_model(
            d.pop("dimensionless_model", UNSET)
        )

        parameter_map_line_done = cls(
            x_values=x_values,
            y_values=y_values,
            motions=motions,
            impacts=impacts,
            stats=stats,
            type_=type_,
            dimensionless_model=dimensionless_model,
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
