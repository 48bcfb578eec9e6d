from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="MotionCounts")


@_attrs_define
class MotionCounts:
    """Nodes per motion kind.

    Attributes:
        periodic (int):
        chaotic (int):
        aperiodic (int):
        unbounded (int):
    """

    periodic: int
    chaotic: int
    aperiodic: int
    unbounded: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        periodic = self.periodic

        chaotic = self.chaotic

        aperiodic = self.aperiodic

        unbounded = self.unbounded

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "periodic": periodic,
                "chaotic": chaotic,
                "aperiodic": aperiodic,
                "unbounded": unbounded,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        periodic = d.pop("periodic")

        chaotic = d.pop("chaotic")

        aperiodic = d.pop("aperiodic")

        unbounded = d.pop("unbounded")

        motion_counts = cls(
            periodic=periodic,
            chaotic=chaotic,
            aperiodic=aperiodic,
            unbounded=unbounded,
        )

        motion_counts.additional_properties = d
        return motion_counts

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
