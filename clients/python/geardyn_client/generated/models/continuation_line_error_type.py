from __future__ import annotations

from typing import Literal

ContinuationLineErrorType = Literal["error"]

CONTINUATION_LINE_ERROR_TYPE_VALUES: set[ContinuationLineErrorType] = {
    "error",
}


def check_continuation_line_error_type(value: str) -> ContinuationLineErrorType:
    if value in CONTINUATION_LINE_ERROR_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_ERROR_TYPE_VALUES!r}"
    )
