from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mesh_stiffness_gear_geometry_kind import (
    MeshStiffnessGearGeometryKind,
    check_mesh_stiffness_gear_geometry_kind,
)
from ..models.stiffness_fit import StiffnessFit, check_stiffness_fit
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gear_geometry import GearGeometry


T = TypeVar("T", bound="MeshStiffnessGearGeometry")


@_attrs_define
class MeshStiffnessGearGeometry:
    """The stiffness of a gear pair given by its geometry (potential-energy method, see
    `POST /v1/mesh-stiffness`), computed once per request and then used as its
    dimensionless rectangular fit (default) or Fourier fit.

        Attributes:
            kind (MeshStiffnessGearGeometryKind):
            geometry (GearGeometry | Unset): A spur gear pair by its geometry and material. Gear 1 drives. Every field is
                optional
                and defaults to a 34/34-tooth steel pair of module 3 mm, the paper's tooth numbers.
            fit (StiffnessFit | Unset): Which fit of a geometry-derived stiffness the dynamics use.
            phase (float | Unset): Stiffness phase θ0 in mesh periods (0 ≤ θ0 < 1), applied to either fit. Default 0.
    """

    kind: MeshStiffnessGearGeometryKind
    geometry: GearGeometry | Unset = UNSET
    fit: StiffnessFit | Unset = UNSET
    phase: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        geometry: dict[str, Any] | Unset = UNSET
        if not isinstance(self.geometry, Unset):
            geometry = self.geometry.to_dict()

        fit: str | Unset = UNSET
        if not isinstance(self.fit, Unset):
            fit = self.fit

        phase = self.phase

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )
        if geometry is not UNSET:
            field_dict["geometry"] = geometry
        if fit is not UNSET:
            field_dict["fit"] = fit
        if phase is not UNSET:
            field_dict["phase"] = phase

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gear_geometry import GearGeometry

        d = dict(src_dict)
        kind = check_mesh_stiffness_gear_geometry_kind(d.pop("kind"))

        _geometry = d.pop("geometry", UNSET)
        geometry: GearGeometry | Unset
        if isinstance(_geometry, Unset):
            geometry = UNSET
        else:
            geometry = GearGeometry.from_dict(_geometry)

        _fit = d.pop("fit", UNSET)
        fit: StiffnessFit | Unset
        if isinstance(_fit, Unset):
            fit = UNSET
        else:
            fit = check_stiffness_fit(_fit)

        phase = d.pop("phase", UNSET)

        mesh_stiffness_gear_geometry = cls(
            kind=kind,
            geometry=geometry,
            fit=fit,
            phase=phase,
        )

        mesh_stiffness_gear_geometry.additional_properties = d
        return mesh_stiffness_gear_geometry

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
