from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="WorkTotals")


@_attrs_define
class WorkTotals:
    """Work done since the service started (all jobs).

    Attributes:
        trajectories (int): Trajectories completed (simulations, sweep points, impact-map nodes).
        periods (int): Mesh periods integrated by completed trajectories.
    """

    trajectories: int
    periods: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        trajectories = self.trajectories

        periods = self.periods

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "trajectories": trajectories,
                "periods": periods,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        trajectories = d.pop("trajectories")

        periods = d.pop("periods")

        work_totals = cls(
            trajectories=trajectories,
            periods=periods,
        )

        work_totals.additional_properties = d
        return work_totals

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
