from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TimeSeries")


@_attrs_define
class TimeSeries:
    """Time series / phase portrait samples.

    Attributes:
        tau (list[float]): Dimensionless time τ of each sample.
        x (list[float]): Transmission error x at each sample.
        v (list[float]): Velocity v = x' at each sample.
    """

    tau: list[float]
    x: list[float]
    v: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        tau = self.tau

        x = self.x

        v = self.v

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "tau": tau,
                "x": x,
                "v": v,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        tau = cast(list[float], d.pop("tau"))

        x = cast(list[float], d.pop("x"))

        v = cast(list[float], d.pop("v"))

        time_series = cls(
            tau=tau,
            x=x,
            v=v,
        )

        time_series.additional_properties = d
        return time_series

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
