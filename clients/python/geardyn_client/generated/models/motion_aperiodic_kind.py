from __future__ import annotations

from typing import Literal

MotionAperiodicKind = Literal["aperiodic"]

MOTION_APERIODIC_KIND_VALUES: set[MotionAperiodicKind] = {
    "aperiodic",
}


def check_motion_aperiodic_kind(value: str) -> MotionAperiodicKind:
    if value in MOTION_APERIODIC_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MOTION_APERIODIC_KIND_VALUES!r}"
    )
