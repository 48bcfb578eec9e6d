from __future__ import annotations

from typing import Literal

SweepDirection = Literal["both", "down", "up"]

SWEEP_DIRECTION_VALUES: set[SweepDirection] = {
    "both",
    "down",
    "up",
}


def check_sweep_direction(value: str) -> SweepDirection:
    if value in SWEEP_DIRECTION_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_DIRECTION_VALUES!r}"
    )
