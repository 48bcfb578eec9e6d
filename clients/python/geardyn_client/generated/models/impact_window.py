from __future__ import annotations

from typing import Literal

ImpactWindow = Literal["steady-state", "whole"]

IMPACT_WINDOW_VALUES: set[ImpactWindow] = {
    "steady-state",
    "whole",
}


def check_impact_window(value: str) -> ImpactWindow:
    if value in IMPACT_WINDOW_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_WINDOW_VALUES!r}"
    )
