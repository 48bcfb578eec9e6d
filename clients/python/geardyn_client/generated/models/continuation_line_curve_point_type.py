from __future__ import annotations

from typing import Literal

ContinuationLineCurvePointType = Literal["curve-point"]

CONTINUATION_LINE_CURVE_POINT_TYPE_VALUES: set[ContinuationLineCurvePointType] = {
    "curve-point",
}


def check_continuation_line_curve_point_type(
    value: str,
) -> ContinuationLineCurvePointType:
    if value in CONTINUATION_LINE_CURVE_POINT_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_CURVE_POINT_TYPE_VALUES!r}"
    )
