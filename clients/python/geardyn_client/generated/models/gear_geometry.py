from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearGeometry")


@_attrs_define
class GearGeometry:
    """A spur gear pair by its geometry and material. Gear 1 drives. Every field is optional
    and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.

        Attributes:
            z1 (int | Unset): Tooth number z₁ of gear 1 (the driver); 5 ≤ z₁ ≤ 1000, and no undercut that reaches
                the active flank (undercut-free for z₁ ≥ 2 (ha* − x₁)/sin² α, 17.1 for a standard
                20° gear). Default 34. Default: 34.
            z2 (int | Unset): Tooth number z₂ of gear 2 (the driven gear); same limits as z₁. Default 34. Default: 34.
            module_mm (float | Unset): Module m in mm; 0 < m ≤ 100. Default 3. Default: 3.0.
            pressure_angle_deg (float | Unset): Pressure angle α of the generating rack in degrees; 10 ≤ α ≤ 35. Default 20.
                Default: 20.0.
            addendum_coefficient (float | Unset): Addendum coefficient ha* (tip height over the reference circle, in
                modules);
                0 < ha* ≤ 2. Default 1. Default: 1.0.
            dedendum_coefficient (float | Unset): Dedendum coefficient hf* (root depth under the reference circle, in
                modules); it must
                exceed ha* (bottom clearance c* = hf* − ha* > 0) and hf* ≤ 3. Default 1.25. Default: 1.25.
            profile_shift1 (float | Unset): Profile shift coefficient x₁ of gear 1 (in modules, positive away from the
                centre);
                −1 ≤ x₁ ≤ 1.5. Default 0. Default: 0.0.
            profile_shift2 (float | Unset): Profile shift coefficient x₂ of gear 2; −1 ≤ x₂ ≤ 1.5. Default 0. Default: 0.0.
            face_width_mm (float | Unset): Face width W in mm (both gears); 0 < W ≤ 5000. Default 20. Default: 20.0.
            youngs_modulus_gpa (float | Unset): Young's modulus E in GPa (both gears); 0 < E ≤ 2000. Default 206 (steel).
                Default: 206.0.
            poisson_ratio (float | Unset): Poisson's ratio ν (both gears); 0 ≤ ν ≤ 0.5. Default 0.3 (steel). Default: 0.3.
            bore_radius1_mm (float | None | Unset): Bore (hub) radius r_int of gear 1 in mm, used by the fillet-foundation
                formula through
                h_f = r_f / r_int; 0 < r_int < r_f (root radius). Default: 0.4 r_f (h_f = 2.5).
            bore_radius2_mm (float | None | Unset): Bore (hub) radius of gear 2 in mm; same limits and default as for gear
                1.
            samples (int | Unset): Points per mesh period of the returned curves k(θ) (and points − 1 along the path of
                contact); 16 ≤ samples ≤ 10000. Default 200. Default: 200.
            fourier_harmonics (int | Unset): Harmonics in the Fourier fit (orders 1 … n); 1 ≤ n ≤ 32. Default 5. Default: 5.
    """

    z1: int | Unset = 34
    z2: int | Unset = 34
    module_mm: float | Unset = 3.0
    pressure_angle_deg: float | Unset = 20.0
    addendum_coefficient: float | Unset = 1.0
    dedendum_coefficient: float | Unset = 1.25
    profile_shift1: float | Unset = 0.0
    profile_shift2: float | Unset = 0.0
    face_width_mm: float | Unset = 20.0
    youngs_modulus_gpa: float | Unset = 206.0
    poisson_ratio: float | Unset = 0.3
    bore_radius1_mm: float | None | Unset = UNSET
    bore_radius2_mm: float | None | Unset = UNSET
    samples: int | Unset = 200
    fourier_harmonics: int | Unset = 5

    def to_dict(self) -> dict[str, Any]:
        z1 = self.z1

        z2 = self.z2

        module_mm = self.module_mm

        pressure_angle_deg = self.pressure_angle_deg

        addendum_coefficient = self.addendum_coefficient

        dedendum_coefficient = self.dedendum_coefficient

        profile_shift1 = self.profile_shift1

        profile_shift2 = self.profile_shift2

        face_width_mm = self.face_width_mm

        youngs_modulus_gpa = self.youngs_modulus_gpa

        poisson_ratio = self.poisson_ratio

        bore_radius1_mm: float | None | Unset
        if isinstance(self.bore_radius1_mm, Unset):
            bore_radius1_mm = UNSET
        else:
            bore_radius1_mm = self.bore_radius1_mm

        bore_radius2_mm: float | None | Unset
        if isinstance(self.bore_radius2_mm, Unset):
            bore_radius2_mm = UNSET
        else:
            bore_radius2_mm = self.bore_radius2_mm

        samples = self.samples

        fourier_harmonics = self.fourier_harmonics

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if z1 is not UNSET:
            field_dict["z1"] = z1
        if z2 is not UNSET:
            field_dict["z2"] = z2
        if module_mm is not UNSET:
            field_dict["module_mm"] = module_mm
        if pressure_angle_deg is not UNSET:
            field_dict["pressure_angle_deg"] = pressure_angle_deg
        if addendum_coefficient is not UNSET:
            field_dict["addendum_coefficient"] = addendum_coefficient
        if dedendum_coefficient is not UNSET:
            field_dict["dedendum_coefficient"] = dedendum_coefficient
        if profile_shift1 is not UNSET:
            field_dict["profile_shift1"] = profile_shift1
        if profile_shift2 is not UNSET:
            field_dict["profile_shift2"] = profile_shift2
        if face_width_mm is not UNSET:
            field_dict["face_width_mm"] = face_width_mm
        if youngs_modulus_gpa is not UNSET:
            field_dict["youngs_modulus_gpa"] = youngs_modulus_gpa
        if poisson_ratio is not UNSET:
            field_dict["poisson_ratio"] = poisson_ratio
        if bore_radius1_mm is not UNSET:
            field_dict["bore_radius1_mm"] = bore_radius1_mm
        if bore_radius2_mm is not UNSET:
            field_dict["bore_radius2_mm"] = bore_radius2_mm
        if samples is not UNSET:
            field_dict["samples"] = samples
        if fourier_harmonics is not UNSET:
            field_dict["fourier_harmonics"] = fourier_harmonics

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        z1 = d.pop("z1", UNSET)

        z2 = d.pop("z2", UNSET)

        module_mm = d.pop("module_mm", UNSET)

        pressure_angle_deg = d.pop("pressure_angle_deg", UNSET)

        addendum_coefficient = d.pop("addendum_coefficient", UNSET)

        dedendum_coefficient = d.pop("dedendum_coefficient", UNSET)

        profile_shift1 = d.pop("profile_shift1", UNSET)

        profile_shift2 = d.pop("profile_shift2", UNSET)

        face_width_mm = d.pop("face_width_mm", UNSET)

        youngs_modulus_gpa = d.pop("youngs_modulus_gpa", UNSET)

        poisson_ratio = d.pop("poisson_ratio", UNSET)

        def _parse_bore_radius1_mm(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        bore_radius1_mm = _parse_bore_radius1_mm(d.pop("bore_radius1_mm", UNSET))

        def _parse_bore_radius2_mm(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        bore_radius2_mm = _parse_bore_radius2_mm(d.pop("bore_radius2_mm", UNSET))

        samples = d.pop("samples", UNSET)

        fourier_harmonics = d.pop("fourier_harmonics", UNSET)

        gear_geometry = cls(
            z1=z1,
            z2=z2,
            module_mm=module_mm,
            pressure_angle_deg=pressure_angle_deg,
            addendum_coefficient=addendum_coefficient,
            dedendum_coefficient=dedendum_coefficient,
            profile_shift1=profile_shift1,
            profile_shift2=profile_shift2,
            face_width_mm=face_width_mm,
            youngs_modulus_gpa=youngs_modulus_gpa,
            poisson_ratio=poisson_ratio,
            bore_radius1_mm=bore_radius1_mm,
            bore_radius2_mm=bore_radius2_mm,
            samples=samples,
            fourier_harmonics=fourier_harmonics,
        )

        return gear_geometry
