from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Spectrum")


@_attrs_define
class Spectrum:
    """One-sided amplitude spectrum.

    Attributes:
        frequency (list[float]): Frequencies in multiples of the mesh frequency Ω (bin k of R recorded periods is k/R).
        amplitude (list[float]): Amplitudes in units of x: a component `A sin(nΩτ)` shows as `A` at frequency n; the
            zero-frequency line is the mean of x.
    """

    frequency: list[float]
    amplitude: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        frequency = self.frequency

        amplitude = self.amplitude

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "frequency": frequency,
                "amplitude": amplitude,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        frequency = cast(list[float], d.pop("frequency"))

        amplitude = cast(list[float], d.pop("amplitude"))

        spectrum = cls(
            frequency=frequency,
            amplitude=amplitude,
        )

        spectrum.additional_properties = d
        return spectrum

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
