from __future__ import annotations

from typing import Literal

MotionChaoticKind = Literal["chaotic"]

MOTION_CHAOTIC_KIND_VALUES: set[MotionChaoticKind] = {
    "chaotic",
}


def check_motion_chaotic_kind(value: str) -> MotionChaoticKind:
    if value in MOTION_CHAOTIC_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MOTION_CHAOTIC_KIND_VALUES!r}"
    )
