from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="MeshStiffnessCurve")


@_attrs_define
class MeshStiffnessCurve:
    """The mesh stiffness over one mesh period.

    Attributes:
        theta (list[float]): Mesh phase θ_n = n / samples, n = 0 … samples − 1 (fraction of a mesh period; θ = 0
            at the start of double contact, as the model's θ).
        stiffness (list[float]): Mesh stiffness k(θ_n), N/m.
        pairs_in_contact (list[int]): Tooth pairs in contact at θ_n: 2 while θ < ε − 1, then 1.
        double_zone_end (float): End of the double-tooth zone, ε − 1.
        double_zone_mean (float): Mean stiffness over the double-tooth zone, N/m (k_m (1 + a)).
        single_zone_mean (float): Mean stiffness over the single-tooth zone, N/m (k_m (1 − b)).
    """

    theta: list[float]
    stiffness: list[float]
    pairs_in_contact: list[int]
    double_zone_end: float
    double_zone_mean: float
    single_zone_mean: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        theta = self.theta

        stiffness = self.stiffness

        pairs_in_contact = self.pairs_in_contact

        double_zone_end = self.double_zone_end

        double_zone_mean = self.double_zone_mean

        single_zone_mean = self.single_zone_mean

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "theta": theta,
                "stiffness": stiffness,
                "pairs_in_contact": pairs_in_contact,
                "double_zone_end": double_zone_end,
                "double_zone_mean": double_zone_mean,
                "single_zone_mean": single_zone_mean,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        theta = cast(list[float], d.pop("theta"))

        stiffness = cast(list[float], d.pop("stiffness"))

        pairs_in_contact = cast(list[int], d.pop("pairs_in_contact"))

        double_zone_end = d.pop("double_zone_end")

        double_zone_mean = d.pop("double_zone_mean")

        single_zone_mean = d.pop("single_zone_mean")

        mesh_stiffness_curve = cls(
            theta=theta,
            stiffness=stiffness,
            pairs_in_contact=pairs_in_contact,
            double_zone_end=double_zone_end,
            double_zone_mean=double_zone_mean,
            single_zone_mean=single_zone_mean,
        )

        mesh_stiffness_curve.additional_properties = d
        return mesh_stiffness_curve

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
