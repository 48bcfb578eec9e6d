from __future__ import annotations

from typing import Literal

CurveKind = Literal["fold", "grazing", "period-doubling"]

CURVE_KIND_VALUES: set[CurveKind] = {
    "fold",
    "grazing",
    "period-doubling",
}


def check_curve_kind(value: str) -> CurveKind:
    if value in CURVE_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CURVE_KIND_VALUES!r}"
    )
