from __future__ import annotations

from typing import Literal

SolverMethod = Literal["dopri5", "exact"]

SOLVER_METHOD_VALUES: set[SolverMethod] = {
    "dopri5",
    "exact",
}


def check_solver_method(value: str) -> SolverMethod:
    if value in SOLVER_METHOD_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SOLVER_METHOD_VALUES!r}"
    )
