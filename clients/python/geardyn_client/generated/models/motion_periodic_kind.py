from __future__ import annotations

from typing import Literal

MotionPeriodicKind = Literal["periodic"]

MOTION_PERIODIC_KIND_VALUES: set[MotionPeriodicKind] = {
    "periodic",
}


def check_motion_periodic_kind(value: str) -> MotionPeriodicKind:
    if value in MOTION_PERIODIC_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MOTION_PERIODIC_KIND_VALUES!r}"
    )
