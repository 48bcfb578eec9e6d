from __future__ import annotations

from typing import Literal

MeshStiffnessFourierKind = Literal["fourier"]

MESH_STIFFNESS_FOURIER_KIND_VALUES: set[MeshStiffnessFourierKind] = {
    "fourier",
}


def check_mesh_stiffness_fourier_kind(value: str) -> MeshStiffnessFourierKind:
    if value in MESH_STIFFNESS_FOURIER_KIND_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {MESH_STIFFNESS_FOURIER_KIND_VALUES!r}"
    )
