from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.curve_kind import CurveKind, check_curve_kind
from ..models.sweep_parameter import SweepParameter, check_sweep_parameter

T = TypeVar("T", bound="CurveSpec")


@_attrs_define
class CurveSpec:
    """A two-parameter curve to follow from the first bifurcation of its kind on the branch.

    Attributes:
        kind (CurveKind): The kind of a two-parameter curve.
        parameter (SweepParameter): The parameter a sweep varies.
        start (float): The range of the second parameter the curve may not leave (ends in any order).
        stop (float):
    """

    kind: CurveKind
    parameter: SweepParameter
    start: float
    stop: float

    def to_dict(self) -> dict[str, Any]:
        kind: str = self.kind

        parameter: str = self.parameter

        start = self.start

        stop = self.stop

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "parameter": parameter,
                "start": start,
                "stop": stop,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kind = check_curve_kind(d.pop("kind"))

        parameter = check_sweep_parameter(d.pop("parameter"))

        start = d.pop("start")

        stop = d.pop("stop")

        curve_spec = cls(
            kind=kind,
            parameter=parameter,
            start=start,
            stop=stop,
        )

        return curve_spec
