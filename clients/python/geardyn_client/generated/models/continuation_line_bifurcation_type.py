from __future__ import annotations

from typing import Literal

ContinuationLineBifurcationType = Literal["bifurcation"]

CONTINUATION_LINE_BIFURCATION_TYPE_VALUES: set[ContinuationLineBifurcationType] = {
    "bifurcation",
}


def check_continuation_line_bifurcation_type(
    value: str,
) -> ContinuationLineBifurcationType:
    if value in CONTINUATION_LINE_BIFURCATION_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CONTINUATION_LINE_BIFURCATION_TYPE_VALUES!r}"
    )
