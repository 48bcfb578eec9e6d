from __future__ import annotations

from typing import Literal

ServiceStatus = Literal["ok", "shutting_down"]

SERVICE_STATUS_VALUES: set[ServiceStatus] = {
    "ok",
    "shutting_down",
}


def check_service_status(value: str) -> ServiceStatus:
    if value in SERVICE_STATUS_VALUES:
        return value
    raise TypeError(
        f"Unexpected value {value!r}. Expected one of {SERVICE_STATUS_VALUES!r}"
    )
