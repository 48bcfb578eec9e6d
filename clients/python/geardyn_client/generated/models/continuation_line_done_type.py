from __future__ import annotations

from typing import Literal

ContinuationLineDoneType = Literal["done"]

CONTINUATION_LINE_DONE_TYPE_VALUES: set[ContinuationLineDoneType] = {
    "done",
}


def check_continuation_line_done_type(value: str) -> ContinuationLineDoneType:
    if value in CONTINUATION_LINE_DONE_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_DONE_TYPE_VALUES!r}"
    )
