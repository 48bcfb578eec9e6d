from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="StiffnessHarmonic")


@_attrs_define
class StiffnessHarmonic:
    """One harmonic of a Fourier stiffness: `amplitude · cos(order · Ω τ + phase)`.

    Attributes:
        order (int): Harmonic order j of the mesh frequency (1 ≤ j ≤ 64).
        amplitude (float | Unset): Amplitude κ_j, dimensionless (relative to the mean stiffness). Default 0.
        phase (float | Unset): Phase ψ_j in radians. Default 0.
    """

    order: int
    amplitude: float | Unset = UNSET
    phase: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        order = self.order

        amplitude = self.amplitude

        phase = self.phase

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "order": order,
            }
        )
        if amplitude is not UNSET:
            field_dict["amplitude"] = amplitude
        if phase is not UNSET:
            field_dict["phase"] = phase

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        order = d.pop("order")

        amplitude = d.pop("amplitude", UNSET)

        phase = d.pop("phase", UNSET)

        stiffness_harmonic = cls(
            order=order,
            amplitude=amplitude,
            phase=phase,
        )

        return stiffness_harmonic
