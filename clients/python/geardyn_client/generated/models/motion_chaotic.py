from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.motion_chaotic_kind import MotionChaoticKind, check_motion_chaotic_kind

T = TypeVar("T", bound="MotionChaotic")


@_attrs_define
class MotionChaotic:
    """Not periodic, and the largest Lyapunov exponent is clearly positive.

    Attributes:
        kind (MotionChaoticKind):
    """

    kind: MotionChaoticKind
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kind = check_motion_chaotic_kind(d.pop("kind"))

        motion_chaotic = cls(
            kind=kind,
        )

        motion_chaotic.additional_properties = d
        return motion_chaotic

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
