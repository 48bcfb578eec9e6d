from __future__ import annotations

from typing import Literal

MeshStiffnessRectangularKind = Literal["rectangular"]

MESH_STIFFNESS_RECTANGULAR_KIND_VALUES: set[MeshStiffnessRectangularKind] = {
    "rectangular",
}


def check_mesh_stiffness_rectangular_kind(value: str) -> MeshStiffnessRectangularKind:
    if value in MESH_STIFFNESS_RECTANGULAR_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MESH_STIFFNESS_RECTANGULAR_KIND_VALUES!r}"
    )
