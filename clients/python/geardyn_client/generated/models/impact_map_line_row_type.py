from __future__ import annotations

from typing import Literal

ImpactMapLineRowType = Literal["row"]

IMPACT_MAP_LINE_ROW_TYPE_VALUES: set[ImpactMapLineRowType] = {
    "row",
}


def check_impact_map_line_row_type(value: str) -> ImpactMapLineRowType:
    if value in IMPACT_MAP_LINE_ROW_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_MAP_LINE_ROW_TYPE_VALUES!r}"
    )
