from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mesh_stiffness_fourier_kind import (
    MeshStiffnessFourierKind,
    check_mesh_stiffness_fourier_kind,
)
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.stiffness_harmonic import StiffnessHarmonic


T = TypeVar("T", bound="MeshStiffnessFourier")


@_attrs_define
class MeshStiffnessFourier:
    """A Fourier series `k0 + Σ_j κ_j cos(j Ω τ + ψ_j)` (Kahraman–Singh style).

    Attributes:
        kind (MeshStiffnessFourierKind):
        k0 (float | Unset): Mean stiffness k0. Default 1.
        harmonics (list[StiffnessHarmonic] | Unset): The harmonics κ_j, ψ_j (at most 32). `k0 − Σ|κ_j|` must stay
            positive.
    """

    kind: MeshStiffnessFourierKind
    k0: float | Unset = UNSET
    harmonics: list[StiffnessHarmonic] | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        k0 = self.k0

        harmonics: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.harmonics, Unset):
            harmonics = []
            for harmonics_item_data in self.harmonics:
                harmonics_item = harmonics_item_data.to_dict()
                harmonics.append(harmonics_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )
        if k0 is not UNSET:
            field_dict["k0"] = k0
        if harmonics is not UNSET:
            field_dict["harmonics"] = harmonics

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.stiffness_harmonic import StiffnessHarmonic

        d = dict(src_dict)
        kind = check_mesh_stiffness_fourier_kind(d.pop("kind"))

        k0 = d.pop("k0", UNSET)

        _harmonics = d.pop("harmonics", UNSET)
        harmonics: list[StiffnessHarmonic] | Unset = UNSET
        if _harmonics is not UNSET:
            harmonics = []
            for harmonics_item_data in _harmonics:
                harmonics_item = StiffnessHarmonic.from_dict(harmonics_item_data)

                harmonics.append(harmonics_item)

        mesh_stiffness_fourier = cls(
            kind=kind,
            k0=k0,
            harmonics=harmonics,
        )

        mesh_stiffness_fourier.additional_properties = d
        return mesh_stiffness_fourier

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
