from __future__ import annotations

from typing import Literal

MeshStiffnessGearGeometryKind = Literal["gear_geometry"]

MESH_STIFFNESS_GEAR_GEOMETRY_KIND_VALUES: set[MeshStiffnessGearGeometryKind] = {
    "gear_geometry",
}


def check_mesh_stiffness_gear_geometry_kind(
    value: str,
) -> MeshStiffnessGearGeometryKind:
    if value in MESH_STIFFNESS_GEAR_GEOMETRY_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MESH_STIFFNESS_GEAR_GEOMETRY_KIND_VALUES!r}"
    )
