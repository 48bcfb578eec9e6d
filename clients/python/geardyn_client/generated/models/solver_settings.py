from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.solver_method import SolverMethod, check_solver_method
from ..types import UNSET, Unset

T = TypeVar("T", bound="SolverSettings")


@_attrs_define
class SolverSettings:
    """The integrator and its tolerances.

    Attributes:
        method (SolverMethod | Unset): Which integrator to use. Default: 'dopri5'.
        rtol (float | Unset): Relative tolerance of dopri5, 1e-14 ≤ rtol ≤ 1e-2. Default 1e-9. Default: 1e-09.
        atol (float | Unset): Absolute tolerance of dopri5, 1e-14 ≤ atol ≤ 1e-2. Default 1e-9. Default: 1e-09.
    """

    method: SolverMethod | Unset = "dopri5"
    rtol: float | Unset = 1e-09
    atol: float | Unset = 1e-09

    def to_dict(self) -> dict[str, Any]:
        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method

        rtol = self.rtol

        atol = self.atol

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if method is not UNSET:
            field_dict["method"] = method
        if rtol is not UNSET:
            field_dict["rtol"] = rtol
        if atol is not UNSET:
            field_dict["atol"] = atol

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        _method = d.pop("method", UNSET)
        method: SolverMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = check_solver_method(_method)

        rtol = d.pop("rtol", UNSET)

        atol = d.pop("atol", UNSET)

        solver_settings = cls(
            method=method,
            rtol=rtol,
            atol=atol,
        )

        return solver_settings
