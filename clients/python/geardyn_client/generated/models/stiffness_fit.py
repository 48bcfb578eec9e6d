from __future__ import annotations

from typing import Literal

StiffnessFit = Literal["fourier", "rectangular"]

STIFFNESS_FIT_VALUES: set[StiffnessFit] = {
    "fourier",
    "rectangular",
}


def check_stiffness_fit(value: str) -> StiffnessFit:
    if value in STIFFNESS_FIT_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {STIFFNESS_FIT_VALUES!r}"
    )
