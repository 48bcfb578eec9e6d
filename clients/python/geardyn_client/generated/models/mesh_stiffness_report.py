from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.fit_result import FitResult
    from ..models.mesh_stiffness_curve import MeshStiffnessCurve
    from ..models.pair_geometry import PairGeometry
    from ..models.single_pair_stiffness import SinglePairStiffness


T = TypeVar("T", bound="MeshStiffnessReport")


@_attrs_define
class MeshStiffnessReport:
    """The mesh stiffness of a gear pair and its dimensionless fits.

    Attributes:
        contact_ratio (float): Contact ratio ε = (path of contact) / (base pitch); 1 < ε < 2.
        single_pair (SinglePairStiffness): One tooth pair's stiffness as its contact point travels along the path of
            contact.
        mesh (MeshStiffnessCurve): The mesh stiffness over one mesh period.
        mean_stiffness (float): Mean mesh stiffness k_m over a mesh period, N/m (exact quadrature, not the mean of
            the samples). The fits are normalised by it.
        rectangular_fit (FitResult): A dimensionless stiffness fit and how well it reproduces k(θ)/k_m.
        fourier_fit (FitResult): A dimensionless stiffness fit and how well it reproduces k(θ)/k_m.
        geometry (PairGeometry): The operating geometry of the pair.
        warnings (list[str]): Things to know about the result, e.g. outside the validity range of the
            fillet-foundation formula, a slight undercut, a Fourier fit that is not positive.
    """

    contact_ratio: float
    single_pair: SinglePairStiffness
    mesh: MeshStiffnessCurve
    mean_stiffness: float
    rectangular_fit: FitResult
    fourier_fit: FitResult
    geometry: PairGeometry
    warnings: list[str]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        contact_ratio = self.contact_ratio

        single_pair = self.single_pair.to_dict()

        mesh = self.mesh.to_dict()

        mean_stiffness = self.mean_stiffness

        rectangular_fit = self.rectangular_fit.to_dict()

        fourier_fit = self.fourier_fit.to_dict()

        geometry = self.geometry.to_dict()

        warnings = self.warnings

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "contact_ratio": contact_ratio,
                "single_pair": single_pair,
                "mesh": mesh,
                "mean_stiffness": mean_stiffness,
                "rectangular_fit": rectangular_fit,
                "fourier_fit": fourier_fit,
                "geometry": geometry,
                "warnings": warnings,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.fit_result import FitResult
        from ..models.mesh_stiffness_curve import MeshStiffnessCurve
        from ..models.pair_geometry import PairGeometry
        from ..models.single_pair_stiffness import SinglePairStiffness

        d = dict(src_dict)
        contact_ratio = d.pop("contact_ratio")

        single_pair = SinglePairStiffness.from_dict(d.pop("single_pair"))

        mesh = MeshStiffnessCurve.from_dict(d.pop("mesh"))

        mean_stiffness = d.pop("mean_stiffness")

        rectangular_fit = FitResult.from_dict(d.pop("rectangular_fit"))

        fourier_fit = FitResult.from_dict(d.pop("fourier_fit"))

        geometry = PairGeometry.from_dict(d.pop("geometry"))

        warnings = cast(list[str], d.pop("warnings"))

        mesh_stiffness_report = cls(
            contact_ratio=contact_ratio,
            single_pair=single_pair,
            mesh=mesh,
            mean_stiffness=mean_stiffness,
            rectangular_fit=rectangular_fit,
            fourier_fit=fourier_fit,
            geometry=geometry,
            warnings=warnings,
        )

        mesh_stiffness_report.additional_properties = d
        return mesh_stiffness_report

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
