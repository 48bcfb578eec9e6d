from __future__ import annotations

from typing import Literal

ImpactMapMethod = Literal["cell-mapping", "direct"]

IMPACT_MAP_METHOD_VALUES: set[ImpactMapMethod] = {
    "cell-mapping",
    "direct",
}


def check_impact_map_method(value: str) -> ImpactMapMethod:
    if value in IMPACT_MAP_METHOD_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {IMPACT_MAP_METHOD_VALUES!r}"
    )
