from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ImpactCounts")


@_attrs_define
class ImpactCounts:
    """Number of grid nodes in each impact state.

    Attributes:
        no_impact (int): Nodes whose motion never separates the teeth (`no-impact`).
        single_sided (int): Nodes with separation and drive-side impacts only (`single-sided`).
        double_sided (int): Nodes with impacts on the drive and the back side (`double-sided`).
        no_drive_contact (int): Nodes without drive-side contact (`no-drive-contact`).
        unbounded (int): Nodes whose motion was unbounded.
    """

    no_impact: int
    single_sided: int
    double_sided: int
    no_drive_contact: int
    unbounded: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        no_impact = self.no_impact

        single_sided = self.single_sided

        double_sided = self.double_sided

        no_drive_contact = self.no_drive_contact

        unbounded = self.unbounded

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "no-impact": no_impact,
                "single-sided": single_sided,
                "double-sided": double_sided,
                "no-drive-contact": no_drive_contact,
                "unbounded": unbounded,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        no_impact = d.pop("no-impact")

        single_sided = d.pop("single-sided")

        double_sided = d.pop("double-sided")

        no_drive_contact = d.pop("no-drive-contact")

        unbounded = d.pop("unbounded")

        impact_counts = cls(
            no_impact=no_impact,
            single_sided=single_sided,
            double_sided=double_sided,
            no_drive_contact=no_drive_contact,
            unbounded=unbounded,
        )

        impact_counts.additional_properties = d
        return impact_counts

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
