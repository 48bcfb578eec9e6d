from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="ExcitationHarmonic")


@_attrs_define
class ExcitationHarmonic:
    """A further harmonic of the transmission error, `e_j sin(jΩτ + φ_j)`; it forces the pair
    with `e_j (jΩ)² sin(jΩτ + φ_j)`.

        Attributes:
            order (int): Harmonic order j of the mesh frequency, 2 ≤ j ≤ 64 (order 1 is `fah`).
            amplitude (float | Unset): Amplitude e_j of the transmission error, in half-backlashes. Default 0.
            phase (float | Unset): Phase φ_j in radians. Default 0.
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

        excitation_harmonic = cls(
            order=order,
            amplitude=amplitude,
            phase=phase,
        )

        return excitation_harmonic
