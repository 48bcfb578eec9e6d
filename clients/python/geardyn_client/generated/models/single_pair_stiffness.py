from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="SinglePairStiffness")


@_attrs_define
class SinglePairStiffness:
    """One tooth pair's stiffness as its contact point travels along the path of contact.

    Attributes:
        position_mm (list[float]): Position of the contact point along the line of action in mm, from the start of
            active contact (0, gear 2's tip on gear 1's flank) to its end (ε p_b, gear 1's tip).
        mesh_phase (list[float]): The same position in base pitches (0 … ε): the mesh phase θ at which the pair that
            entered contact at θ = 0 is there.
        stiffness (list[float]): Stiffness of the pair at that position, N/m.
        hertz_stiffness (float): Hertzian contact stiffness k_h = π E W / (4 (1 − ν²)), N/m (constant).
    """

    position_mm: list[float]
    mesh_phase: list[float]
    stiffness: list[float]
    hertz_stiffness: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        position_mm = self.position_mm

        mesh_phase = self.mesh_phase

        stiffness = self.stiffness

        hertz_stiffness = self.hertz_stiffness

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "position_mm": position_mm,
                "mesh_phase": mesh_phase,
                "stiffness": stiffness,
                "hertz_stiffness": hertz_stiffness,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        position_mm = cast(list[float], d.pop("position_mm"))

        mesh_phase = cast(list[float], d.pop("mesh_phase"))

        stiffness = cast(list[float], d.pop("stiffness"))

        hertz_stiffness = d.pop("hertz_stiffness")

        single_pair_stiffness = cls(
            position_mm=position_mm,
            mesh_phase=mesh_phase,
            stiffness=stiffness,
            hertz_stiffness=hertz_stiffness,
        )

        single_pair_stiffness.additional_properties = d
        return single_pair_stiffness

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
