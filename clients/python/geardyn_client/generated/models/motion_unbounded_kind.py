from __future__ import annotations

from typing import Literal

MotionUnboundedKind = Literal["unbounded"]

MOTION_UNBOUNDED_KIND_VALUES: set[MotionUnboundedKind] = {
    "unbounded",
}


def check_motion_unbounded_kind(value: str) -> MotionUnboundedKind:
    if value in MOTION_UNBOUNDED_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MOTION_UNBOUNDED_KIND_VALUES!r}"
    )
