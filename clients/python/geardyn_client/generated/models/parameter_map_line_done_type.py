from __future__ import annotations

from typing import Literal

ParameterMapLineDoneType = Literal["done"]

PARAMETER_MAP_LINE_DONE_TYPE_VALUES: set[ParameterMapLineDoneType] = {
    "done",
}


def check_parameter_map_line_done_type(value: str) -> ParameterMapLineDoneType:
    if value in PARAMETER_MAP_LINE_DONE_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {PARAMETER_MAP_LINE_DONE_TYPE_VALUES!r}"
    )
