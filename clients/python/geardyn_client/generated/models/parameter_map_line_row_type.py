from __future__ import annotations

from typing import Literal

ParameterMapLineRowType = Literal["row"]

PARAMETER_MAP_LINE_ROW_TYPE_VALUES: set[ParameterMapLineRowType] = {
    "row",
}


def check_parameter_map_line_row_type(value: str) -> ParameterMapLineRowType:
    if value in PARAMETER_MAP_LINE_ROW_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {PARAMETER_MAP_LINE_ROW_TYPE_VALUES!r}"
    )
