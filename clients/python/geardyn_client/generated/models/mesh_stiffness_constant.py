from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mesh_stiffness_constant_kind import (
    MeshStiffnessConstantKind,
    check_mesh_stiffness_constant_kind,
)
from ..types import UNSET, Unset

T = TypeVar("T", bound="MeshStiffnessConstant")


@_attrs_define
class MeshStiffnessConstant:
    """A constant stiffness `k0`.

    Attributes:
        kind (MeshStiffnessConstantKind):
        k0 (float | Unset): Stiffness k0 > 0. Default 1.
    """

    kind: MeshStiffnessConstantKind
    k0: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        k0 = self.k0

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )
        if k0 is not UNSET:
            field_dict["k0"] = k0

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kind = check_mesh_stiffness_constant_kind(d.pop("kind"))

        k0 = d.pop("k0", UNSET)

        mesh_stiffness_constant = cls(
            kind=kind,
            k0=k0,
        )

        mesh_stiffness_constant.additional_properties = d
        return mesh_stiffness_constant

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
