from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.gear_summary import GearSummary


T = TypeVar("T", bound="PairGeometry")


@_attrs_define
class PairGeometry:
    """The operating geometry of the pair.

    Attributes:
        center_distance_mm (float): Operating centre distance a_w, mm.
        operating_pressure_angle_deg (float): Operating pressure angle α_w, degrees.
        base_pitch_mm (float): Base pitch p_b = π m cos α, mm.
        path_of_contact_mm (float): Length of the path of contact ε p_b, mm.
        gears (list[GearSummary]): Gear 1, then gear 2.
    """

    center_distance_mm: float
    operating_pressure_angle_deg: float
    base_pitch_mm: float
    path_of_contact_mm: float
    gears: list[GearSummary]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        center_distance_mm = self.center_distance_mm

        operating_pressure_angle_deg = self.operating_pressure_angle_deg

        base_pitch_mm = self.base_pitch_mm

        path_of_contact_mm = self.path_of_contact_mm

        gears = []
        for gears_item_data in self.gears:
            gears_item = gears_item_data.to_dict()
            gears.append(gears_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "center_distance_mm": center_distance_mm,
                "operating_pressure_angle_deg": operating_pressure_angle_deg,
                "base_pitch_mm": base_pitch_mm,
                "path_of_contact_mm": path_of_contact_mm,
                "gears": gears,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gear_summary import GearSummary

        d = dict(src_dict)
        center_distance_mm = d.pop("center_distance_mm")

        operating_pressure_angle_deg = d.pop("operating_pressure_angle_deg")

        base_pitch_mm = d.pop("base_pitch_mm")

        path_of_contact_mm = d.pop("path_of_contact_mm")

        gears = []
        _gears = d.pop("gears")
        for gears_item_data in _gears:
            gears_item = GearSummary.from_dict(gears_item_data)

            gears.append(gears_item)

        pair_geometry = cls(
            center_distance_mm=center_distance_mm,
            operating_pressure_angle_deg=operating_pressure_angle_deg,
            base_pitch_mm=base_pitch_mm,
            path_of_contact_mm=path_of_contact_mm,
            gears=gears,
        )

        pair_geometry.additional_properties = d
        return pair_geometry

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
