from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.curve_kind import CurveKind, check_curve_kind

if TYPE_CHECKING:
    from ..models.complex_ import Complex
    from ..models.curve_point_values import CurvePointValues


T = TypeVar("T", bound="CurvePoint")


@_attrs_define
class CurvePoint:
    """One point of a two-parameter curve (a `curve-point` line).

    Attributes:
        curve (int):
        index (int):
        kind (CurveKind): The kind of a two-parameter curve.
        values (CurvePointValues): Both parameters by name.
        period (int):
        poincare (list[list[float]]):
        floquet_multipliers (list[Complex]):
        x_min (float):
        x_max (float):
    """

    curve: int
    index: int
    kind: CurveKind
    values: CurvePointValues
    period: int
    poincare: list[list[float]]
    floquet_multipliers: list[Complex]
    x_min: float
    x_max: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        curve = self.curve

        index = self.index

        kind: str = self.kind

        values = self.values.to_dict()

        period = self.period

        poincare = []
        for poincare_item_data in self.poincare:
            poincare_item = poincare_item_data

            poincare.append(poincare_item)

        floquet_multipliers = []
        for floquet_multipliers_item_data in self.floquet_multipliers:
            floquet_multipliers_item = floquet_multipliers_item_data.to_dict()
            floquet_multipliers.append(floquet_multipliers_item)

        x_min = self.x_min

        x_max = self.x_max

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "curve": curve,
                "index": index,
                "kind": kind,
                "values": values,
                "period": period,
                "poincare": poincare,
                "floquet_multipliers": floquet_multipliers,
                "x_min": x_min,
                "x_max": x_max,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.complex_ import Complex
        from ..models.curve_point_values import CurvePointValues

        d = dict(src_dict)
        curve = d.pop("curve")

        index = d.pop("index")

        kind = check_curve_kind(d.pop("kind"))

        values = CurvePointValues.from_dict(d.pop("values"))

        period = d.pop("period")

        poincare = []
        _poincare = d.pop("poincare")
        for poincare_item_data in _poincare:
            poincare_item = cast(list[float], poincare_item_data)

            poincare.append(poincare_item)

        floquet_multipliers = []
        _floquet_multipliers = d.pop("floquet_multipliers")
        for floquet_multipliers_item_data in _floquet_multipliers:
            floquet_multipliers_item = Complex.from_dict(floquet_multipliers_item_data)

            floquet_multipliers.append(floquet_multipliers_item)

        x_min = d.pop("x_min")

        x_max = d.pop("x_max")

        curve_point = cls(
            curve=curve,
            index=index,
            kind=kind,
            values=values,
            period=period,
            poincare=poincare,
            floquet_multipliers=floquet_multipliers,
            x_min=x_min,
            x_max=x_max,
        )

        curve_point.additional_properties = d
        return curve_point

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
