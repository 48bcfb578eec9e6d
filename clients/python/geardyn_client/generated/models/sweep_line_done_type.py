from __future__ import annotations

from typing import Literal

SweepLineDoneType = Literal["done"]

SWEEP_LINE_DONE_TYPE_VALUES: set[SweepLineDoneType] = {
    "done",
}


def check_sweep_line_done_type(value: str) -> SweepLineDoneType:
    if value in SWEEP_LINE_DONE_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_LINE_DONE_TYPE_VALUES!r}"
    )
