from __future__ import annotations

from typing import Literal

ParameterMapLineErrorType = Literal["error"]

PARAMETER_MAP_LINE_ERROR_TYPE_VALUES: set[ParameterMapLineErrorType] = {
    "error",
}


def check_parameter_map_line_error_type(value: str) -> ParameterMapLineErrorType:
    if value in PARAMETER_MAP_LINE_ERROR_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {PARAMETER_MAP_LINE_ERROR_TYPE_VALUES!r}"
    )
