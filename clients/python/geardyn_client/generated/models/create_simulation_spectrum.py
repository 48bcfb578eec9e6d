from __future__ import annotations

from typing import Literal

CreateSimulationSpectrum = Literal["linear", "log"]

CREATE_SIMULATION_SPECTRUM_VALUES: set[CreateSimulationSpectrum] = {
    "linear",
    "log",
}


def check_create_simulation_spectrum(value: str) -> CreateSimulationSpectrum:
    if value in CREATE_SIMULATION_SPECTRUM_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {CREATE_SIMULATION_SPECTRUM_VALUES!r}"
    )
