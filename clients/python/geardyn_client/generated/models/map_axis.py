from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.sweep_parameter import SweepParameter, check_sweep_parameter

T = TypeVar("T", bound="MapAxis")


@_attrs_define
class MapAxis:
    """One axis of a parameter map.

    Attributes:
        parameter (SweepParameter): The parameter a sweep varies.
        start (float): First value.
        stop (float): Last value.
        points (int): Number of values, evenly spaced with both ends included; ≥ 1.
    """

    parameter: SweepParameter
    start: float
    stop: float
    points: int

    def to_dict(self) -> dict[str, Any]:
        parameter: str = self.parameter

        start = self.start

        stop = self.stop

        points = self.points

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "parameter": parameter,
                "start": start,
                "stop": stop,
                "points": points,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        parameter = check_sweep_parameter(d.pop("parameter"))

        start = d.pop("start")

        stop = d.pop("stop")

        points = d.pop("points")

        map_axis = cls(
            parameter=parameter,
            start=start,
            stop=stop,
            points=points,
        )

        return map_axis
