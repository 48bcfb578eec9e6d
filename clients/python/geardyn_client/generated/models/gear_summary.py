from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GearSummary")


@_attrs_define
class GearSummary:
    """One gear's derived geometry and fillet-foundation parameters.

    Attributes:
        pitch_radius_mm (float): Pitch (reference) radius r = m z / 2, mm.
        base_radius_mm (float): Base radius r_b = r cos α, mm.
        tip_radius_mm (float): Tip radius r_a = r + (ha* + x) m, mm.
        root_radius_mm (float): Root radius r_f = r − (hf* − x) m, mm.
        bore_radius_mm (float): Bore radius r_int used, mm.
        tip_thickness_mm (float): Tooth thickness at the tip (arc), mm.
        active_profile_start_roll_mm (float): Roll distance on the involute (mm from the base circle tangent point)
            where the
            active profile begins.
        undercut_roll_mm (float): Roll distance up to which the involute is undercut, mm (0: no undercut).
        root_half_angle_rad (float): Sainsot's θ_f: half angle of the tooth at the root circle, rad.
        h_f (float): Sainsot's h_f = r_f / r_int.
        fillet_coefficients (list[float]): Sainsot's coefficients L*, M*, P*, Q* for this gear.
    """

    pitch_radius_mm: float
    base_radius_mm: float
    tip_radius_mm: float
    root_radius_mm: float
    bore_radius_mm: float
    tip_thickness_mm: float
    active_profile_start_roll_mm: float
    undercut_roll_mm: float
    root_half_angle_rad: float
    h_f: float
    fillet_coefficients: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        pitch_radius_mm = self.pitch_radius_mm

        base_radius_mm = self.base_radius_mm

        tip_radius_mm = self.tip_radius_mm

        root_radius_mm = self.root_radius_mm

        bore_radius_mm = self.bore_radius_mm

        tip_thickness_mm = self.tip_thickness_mm

        active_profile_start_roll_mm = self.active_profile_start_roll_mm

        undercut_roll_mm = self.undercut_roll_mm

        root_half_angle_rad = self.root_half_angle_rad

        h_f = self.h_f

        fillet_coefficients = self.fillet_coefficients

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "pitch_radius_mm": pitch_radius_mm,
                "base_radius_mm": base_radius_mm,
                "tip_radius_mm": tip_radius_mm,
                "root_radius_mm": root_radius_mm,
                "bore_radius_mm": bore_radius_mm,
                "tip_thickness_mm": tip_thickness_mm,
                "active_profile_start_roll_mm": active_profile_start_roll_mm,
                "undercut_roll_mm": undercut_roll_mm,
                "root_half_angle_rad": root_half_angle_rad,
                "h_f": h_f,
                "fillet_coefficients": fillet_coefficients,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        pitch_radius_mm = d.pop("pitch_radius_mm")

        base_radius_mm = d.pop("base_radius_mm")

        tip_radius_mm = d.pop("tip_radius_mm")

        root_radius_mm = d.pop("root_radius_mm")

        bore_radius_mm = d.pop("bore_radius_mm")

        tip_thickness_mm = d.pop("tip_thickness_mm")

        active_profile_start_roll_mm = d.pop("active_profile_start_roll_mm")

        undercut_roll_mm = d.pop("undercut_roll_mm")

        root_half_angle_rad = d.pop("root_half_angle_rad")

        h_f = d.pop("h_f")

        fillet_coefficients = cast(list[float], d.pop("fillet_coefficients"))

        gear_summary = cls(
            pitch_radius_mm=pitch_radius_mm,
            base_radius_mm=base_radius_mm,
            tip_radius_mm=tip_radius_mm,
            root_radius_mm=root_radius_mm,
            bore_radius_mm=bore_radius_mm,
            tip_thickness_mm=tip_thickness_mm,
            active_profile_start_roll_mm=active_profile_start_roll_mm,
            undercut_roll_mm=undercut_roll_mm,
            root_half_angle_rad=root_half_angle_rad,
            h_f=h_f,
            fillet_coefficients=fillet_coefficients,
        )

        gear_summary.additional_properties = d
        return gear_summary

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
