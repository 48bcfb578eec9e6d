from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.excitation_harmonic import ExcitationHarmonic
    from ..models.mesh_stiffness_constant import MeshStiffnessConstant
    from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
    from ..models.mesh_stiffness_gear_geometry import MeshStiffnessGearGeometry
    from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular


T = TypeVar("T", bound="GearPair")


@_attrs_define
class GearPair:
    """The dimensionless gear pair. Every field defaults to the paper preset.

    Attributes:
        omega (float | Unset): Mesh (excitation) frequency Ω, relative to the natural frequency; 0 < Ω ≤ 20. Default
            0.7. Default: 0.7.
        zeta (float | Unset): Damping ratio ζ; 0 ≤ ζ ≤ 10. Default 0.02. Default: 0.02.
        fm (float | Unset): Mean load fm (dimensionless); |fm| ≤ 100. Default 0.1. Default: 0.1.
        fah (float | Unset): Transmission-error amplitude fah (half-backlashes); 0 ≤ fah ≤ 100. Default 0.2. Default:
            0.2.
        phi (float | Unset): Transmission-error phase φ in radians; |φ| ≤ 1000. Default 0. Default: 0.0.
        excitation_harmonics (list[ExcitationHarmonic] | Unset): Further harmonics of the transmission error (at most
            32). Default none.
        stiffness (MeshStiffnessConstant | MeshStiffnessFourier | MeshStiffnessGearGeometry | MeshStiffnessRectangular |
            Unset): The dimensionless mesh stiffness k(τ), normalised by the mean stiffness.
    """

    omega: float | Unset = 0.7
    zeta: float | Unset = 0.02
    fm: float | Unset = 0.1
    fah: float | Unset = 0.2
    phi: float | Unset = 0.0
    excitation_harmonics: list[ExcitationHarmonic] | Unset = UNSET
    stiffness: (
        MeshStiffnessConstant
        | MeshStiffnessFourier
        | MeshStiffnessGearGeometry
        | MeshStiffnessRectangular
        | Unset
    ) = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.mesh_stiffness_constant import MeshStiffnessConstant
        from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
        from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular

        omega = self.omega

        zeta = self.zeta

        fm = self.fm

        fah = self.fah

        phi = self.phi

        excitation_harmonics: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.excitation_harmonics, Unset):
            excitation_harmonics = []
            for excitation_harmonics_item_data in self.excitation_harmonics:
                excitation_harmonics_item = excitation_harmonics_item_data.to_dict()
                excitation_harmonics.append(excitation_harmonics_item)

        stiffness: dict[str, Any] | Unset
        if isinstance(self.stiffness, Unset):
            stiffness = UNSET
        elif (
            isinstance(self.stiffness, MeshStiffnessRectangular)
            or isinstance(self.stiffness, MeshStiffnessConstant)
            or isinstance(self.stiffness, MeshStiffnessFourier)
        ):
            stiffness = self.stiffness.to_dict()
        else:
            stiffness = self.stiffness.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if omega is not UNSET:
            field_dict["omega"] = omega
        if zeta is not UNSET:
            field_dict["zeta"] = zeta
        if fm is not UNSET:
            field_dict["fm"] = fm
        if fah is not UNSET:
            field_dict["fah"] = fah
        if phi is not UNSET:
            field_dict["phi"] = phi
        if excitation_harmonics is not UNSET:
            field_dict["excitation_harmonics"] = excitation_harmonics
        if stiffness is not UNSET:
            field_dict["stiffness"] = stiffness

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.excitation_harmonic import ExcitationHarmonic
        from ..models.mesh_stiffness_constant import MeshStiffnessConstant
        from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
        from ..models.mesh_stiffness_gear_geometry import MeshStiffnessGearGeometry
        from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular

        d = dict(src_dict)
        omega = d.pop("omega", UNSET)

        zeta = d.pop("zeta", UNSET)

        fm = d.pop("fm", UNSET)

        fah = d.pop("fah", UNSET)

        phi = d.pop("phi", UNSET)

        _excitation_harmonics = d.pop("excitation_harmonics", UNSET)
        excitation_harmonics: list[ExcitationHarmonic] | Unset = UNSET
        if _excitation_harmonics is not UNSET:
            excitation_harmonics = []
            for excitation_harmonics_item_data in _excitation_harmonics:
                excitation_harmonics_item = ExcitationHarmonic.from_dict(
                    excitation_harmonics_item_data
                )

                excitation_harmonics.append(excitation_harmonics_item)

        def _parse_stiffness(
            data: object,
        ) -> (
            MeshStiffnessConstant
            | MeshStiffnessFourier
            | MeshStiffnessGearGeometry
            | MeshStiffnessRectangular
            | Unset
        ):
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_mesh_stiffness_type_0 = (
                    MeshStiffnessRectangular.from_dict(data)
                )

                return componentsschemas_mesh_stiffness_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_mesh_stiffness_type_1 = (
                    MeshStiffnessConstant.from_dict(data)
                )

                return componentsschemas_mesh_stiffness_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_mesh_stiffness_type_2 = (
                    MeshStiffnessFourier.from_dict(data)
                )

                return componentsschemas_mesh_stiffness_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_mesh_stiffness_type_3 = (
                MeshStiffnessGearGeometry.from_dict(data)
            )

            return componentsschemas_mesh_stiffness_type_3

        stiffness = _parse_stiffness(d.pop("stiffness", UNSET))

        gear_pair = cls(
            omega=omega,
            zeta=zeta,
            fm=fm,
            fah=fah,
            phi=phi,
            excitation_harmonics=excitation_harmonics,
            stiffness=stiffness,
        )

        return gear_pair
