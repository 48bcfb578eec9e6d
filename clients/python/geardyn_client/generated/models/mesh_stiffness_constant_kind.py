from __future__ import annotations

from typing import Literal

MeshStiffnessConstantKind = Literal["constant"]

MESH_STIFFNESS_CONSTANT_KIND_VALUES: set[MeshStiffnessConstantKind] = {
    "constant",
}


def check_mesh_stiffness_constant_kind(value: str) -> MeshStiffnessConstantKind:
    if value in MESH_STIFFNESS_CONSTANT_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MESH_STIFFNESS_CONSTANT_KIND_VALUES!r}"
    )
