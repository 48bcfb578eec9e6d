from __future__ import annotations

from typing import Literal

SweepLineErrorType = Literal["error"]

SWEEP_LINE_ERROR_TYPE_VALUES: set[SweepLineErrorType] = {
    "error",
}


def check_sweep_line_error_type(value: str) -> SweepLineErrorType:
    if value in SWEEP_LINE_ERROR_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_LINE_ERROR_TYPE_VALUES!r}"
    )
