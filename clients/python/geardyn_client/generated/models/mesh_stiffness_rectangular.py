from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.mesh_stiffness_rectangular_kind import (
    MeshStiffnessRectangularKind,
    check_mesh_stiffness_rectangular_kind,
)
from ..types import UNSET, Unset

T = TypeVar("T", bound="MeshStiffnessRectangular")


@_attrs_define
class MeshStiffnessRectangular:
    """The paper's rectangular wave: `1 + a` while θ < ε − 1 (two tooth pairs in contact),
    `1 − b` otherwise (one pair).

        Attributes:
            kind (MeshStiffnessRectangularKind):
            contact_ratio (float | Unset): Contact ratio ε, strictly between 1 and 2. Default 1.68.
            a (float | Unset): Relative stiffness rise in the double-tooth zone. Default 0.116; 0 ≤ a ≤ 10.
            b (float | Unset): Relative stiffness drop in the single-tooth zone. Default 0.414; 0 ≤ b < 1.
            phase (float | Unset): Stiffness phase θ0 in mesh periods (fraction of a period, 0 ≤ θ0 < 1). Default 0.
    """

    kind: MeshStiffnessRectangularKind
    contact_ratio: float | Unset = UNSET
    a: float | Unset = UNSET
    b: float | Unset = UNSET
    phase: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        contact_ratio = self.contact_ratio

        a = self.a

        b = self.b

        phase = self.phase

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )
        if contact_ratio is not UNSET:
            field_dict["contact_ratio"] = contact_ratio
        if a is not UNSET:
            field_dict["a"] = a
        if b is not UNSET:
            field_dict["b"] = b
        if phase is not UNSET:
            field_dict["phase"] = phase

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kind = check_mesh_stiffness_rectangular_kind(d.pop("kind"))

        contact_ratio = d.pop("contact_ratio", UNSET)

        a = d.pop("a", UNSET)

        b = d.pop("b", UNSET)

        phase = d.pop("phase", UNSET)

        mesh_stiffness_rectangular = cls(
            kind=kind,
            contact_ratio=contact_ratio,
            a=a,
            b=b,
            phase=phase,
        )

        mesh_stiffness_rectangular.additional_properties = d
        return mesh_stiffness_rectangular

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
