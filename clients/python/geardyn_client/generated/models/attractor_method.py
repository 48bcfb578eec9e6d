from __future__ import annotations

from typing import Literal

AttractorMethod = Literal["cell-mapping", "direct"]

ATTRACTOR_METHOD_VALUES: set[AttractorMethod] = {
    "cell-mapping",
    "direct",
}


def check_attractor_method(value: str) -> AttractorMethod:
    if value in ATTRACTOR_METHOD_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {ATTRACTOR_METHOD_VALUES!r}"
    )
