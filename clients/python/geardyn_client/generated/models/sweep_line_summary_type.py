from __future__ import annotations

from typing import Literal

SweepLineSummaryType = Literal["summary"]

SWEEP_LINE_SUMMARY_TYPE_VALUES: set[SweepLineSummaryType] = {
    "summary",
}


def check_sweep_line_summary_type(value: str) -> SweepLineSummaryType:
    if value in SWEEP_LINE_SUMMARY_TYPE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SWEEP_LINE_SUMMARY_TYPE_VALUES!r}"
    )
