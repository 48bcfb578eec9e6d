from __future__ import annotations

from typing import Literal

ImpactState = Literal["double-sided", "no-drive-contact", "no-impact", "single-sided"]

IMPACT_STATE_VALUES: set[ImpactState] = {
    "double-sided",
    "no-drive-contact",
    "no-impact",
    "single-sided",
}


def check_impact_state(value: str) -> ImpactState:
    if value in IMPACT_STATE_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_STATE_VALUES!r}"
    )
