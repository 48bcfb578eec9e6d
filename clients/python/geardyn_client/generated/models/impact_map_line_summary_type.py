from __future__ import annotations

from typing import Literal

ImpactMapLineSummaryType = Literal["summary"]

IMPACT_MAP_LINE_SUMMARY_TYPE_VALUES: set[ImpactMapLineSummaryType] = {
    "summary",
}


def check_impact_map_line_summary_type(value: str) -> ImpactMapLineSummaryType:
    if value in IMPACT_MAP_LINE_SUMMARY_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_MAP_LINE_SUMMARY_TYPE_VALUES!r}"
    )
