from __future__ import annotations

from typing import Literal

SweepLineAttractorsType = Literal["attractors"]

SWEEP_LINE_ATTRACTORS_TYPE_VALUES: set[SweepLineAttractorsType] = {
    "attractors",
}


def check_sweep_line_attractors_type(value: str) -> SweepLineAttractorsType:
    if value in SWEEP_LINE_ATTRACTORS_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_LINE_ATTRACTORS_TYPE_VALUES!r}"
    )
