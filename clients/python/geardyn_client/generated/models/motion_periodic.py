from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.motion_periodic_kind import MotionPeriodicKind, check_motion_periodic_kind

T = TypeVar("T", bound="MotionPeriodic")


@_attrs_define
class MotionPeriodic:
    """Every recorded Poincaré point returns to within the tolerance after `period` mesh periods.

    Attributes:
        period (int): The smallest such number of mesh periods.
        kind (MotionPeriodicKind):
    """

    period: int
    kind: MotionPeriodicKind
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        period = self.period

        kind: str = self.kind

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "period": period,
                "kind": kind,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        period = d.pop("period")

        kind = check_motion_periodic_kind(d.pop("kind"))

        motion_periodic = cls(
            period=period,
            kind=kind,
        )

        motion_periodic.additional_properties = d
        return motion_periodic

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
