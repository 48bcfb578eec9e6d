from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.mesh_stiffness_constant import MeshStiffnessConstant
    from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
    from ..models.mesh_stiffness_gear_geometry import MeshStiffnessGearGeometry
    from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular


T = TypeVar("T", bound="FitResult")


@_attrs_define
class FitResult:
    """A dimensionless stiffness fit and how well it reproduces k(θ)/k_m.

    Attributes:
        stiffness (MeshStiffnessConstant | MeshStiffnessFourier | MeshStiffnessGearGeometry | MeshStiffnessRectangular):
            The dimensionless mesh stiffness k(τ), normalised by the mean stiffness.
        rms_error (float): Root-mean-square of k(θ_n)/k_m − fit(θ_n) over the samples of `mesh`.
        max_error (float): Largest |k(θ_n)/k_m − fit(θ_n)| over the samples of `mesh`.
    """

    stiffness: (
        MeshStiffnessConstant
        | MeshStiffnessFourier
        | MeshStiffnessGearGeometry
        | MeshStiffnessRectangular
    )
    rms_error: float
    max_error: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.mesh_stiffness_constant import MeshStiffnessConstant
        from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
        from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular

        stiffness: dict[str, Any]
        if (
            isinstance(self.stiffness, MeshStiffnessRectangular)
            or isinstance(self.stiffness, MeshStiffnessConstant)
            or isinstance(self.stiffness, MeshStiffnessFourier)
        ):
            stiffness = self.stiffness.to_dict()
        else:
            stiffness = self.stiffness.to_dict()

        rms_error = self.rms_error

        max_error = self.max_error

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "stiffness": stiffness,
                "rms_error": rms_error,
                "max_error": max_error,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.mesh_stiffness_constant import MeshStiffnessConstant
        from ..models.mesh_stiffness_fourier import MeshStiffnessFourier
        from ..models.mesh_stiffness_gear_geometry import MeshStiffnessGearGeometry
        from ..models.mesh_stiffness_rectangular import MeshStiffnessRectangular

        d = dict(src_dict)

        def _parse_stiffness(
            data: object,
        ) -> (
            MeshStiffnessConstant
            | MeshStiffnessFourier
            | MeshStiffnessGearGeometry
            | MeshStiffnessRectangular
        ):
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

        stiffness = _parse_stiffness(d.pop("stiffness"))

        rms_error = d.pop("rms_error")

        max_error = d.pop("max_error")

        fit_result = cls(
            stiffness=stiffness,
            rms_error=rms_error,
            max_error=max_error,
        )

        fit_result.additional_properties = d
        return fit_result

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
