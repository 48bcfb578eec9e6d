from __future__ import annotations

from typing import Literal

SweepLinePointType = Literal["point"]

SWEEP_LINE_POINT_TYPE_VALUES: set[SweepLinePointType] = {
    "point",
}


def check_sweep_line_point_type(value: str) -> SweepLinePointType:
    if value in SWEEP_LINE_POINT_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_LINE_POINT_TYPE_VALUES!r}"
    )
