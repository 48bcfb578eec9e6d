from __future__ import annotations

from typing import Literal

ImpactMapLineErrorType = Literal["error"]

IMPACT_MAP_LINE_ERROR_TYPE_VALUES: set[ImpactMapLineErrorType] = {
    "error",
}


def check_impact_map_line_error_type(value: str) -> ImpactMapLineErrorType:
    if value in IMPACT_MAP_LINE_ERROR_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_MAP_LINE_ERROR_TYPE_VALUES!r}"
    )
