from __future__ import annotations

from typing import Literal

ContinuationLinePointType = Literal["point"]

CONTINUATION_LINE_POINT_TYPE_VALUES: set[ContinuationLinePointType] = {
    "point",
}


def check_continuation_line_point_type(value: str) -> ContinuationLinePointType:
    if value in CONTINUATION_LINE_POINT_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_POINT_TYPE_VALUES!r}"
    )
