from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.impact_state import ImpactState, check_impact_state

if TYPE_CHECKING:
    from ..models.complex_ import Complex


T = TypeVar("T", bound="BranchPoint")


@_attrs_define
class BranchPoint:
    """One point of a branch (a `point` line).

    Attributes:
        branch (int):
        index (int): Position on the branch, from 0.
        value (float): The parameter's value.
        period (int): The orbit's period in mesh periods.
        poincare (list[list[float]]): The orbit's p Poincaré points `[x, v]`, in time order.
        stable (bool): All Floquet multipliers inside the unit circle.
        floquet_multipliers (list[Complex]): Eigenvalues of the monodromy matrix over p periods, largest modulus first.
        x_min (float): Exact extremes of x over the orbit.
        x_max (float):
        impact (ImpactState): How the teeth meet over the analysed window (docs/model.md §1).
    """

    branch: int
    index: int
    value: float
    period: int
    poincare: list[list[float]]
    stable: bool
    floquet_multipliers: list[Complex]
    x_min: float
    x_max: float
    impact: ImpactState
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        branch = self.branch

        index = self.index

        value = self.value

        period = self.period

        poincare = []
        for poincare_item_data in self.poincare:
            poincare_item = poincare_item_data

            poincare.append(poincare_item)

        stable = self.stable

        floquet_multipliers = []
        for floquet_multipliers_item_data in self.floquet_multipliers:
            floquet_multipliers_item = floquet_multipliers_item_data.to_dict()
            floquet_multipliers.append(floquet_multipliers_item)

        x_min = self.x_min

        x_max = self.x_max

        impact: str = self.impact

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "branch": branch,
                "index": index,
                "value": value,
                "period": period,
                "poincare": poincare,
                "stable": stable,
                "floquet_multipliers": floquet_multipliers,
                "x_min": x_min,
                "x_max": x_max,
                "impact": impact,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.complex_ import Complex

        d = dict(src_dict)
        branch = d.pop("branch")

        index = d.pop("index")

        value = d.pop("value")

        period = d.pop("period")

        poincare = []
        _poincare = d.pop("poincare")
        for poincare_item_data in _poincare:
            poincare_item = cast(list[float], poincare_item_data)

            poincare.append(poincare_item)

        stable = d.pop("stable")

        floquet_multipliers = []
        _floquet_multipliers = d.pop("floquet_multipliers")
        for floquet_multipliers_item_data in _floquet_multipliers:
            floquet_multipliers_item = Complex.from_dict(floquet_multipliers_item_data)

            floquet_multipliers.append(floquet_multipliers_item)

        x_min = d.pop("x_min")

        x_max = d.pop("x_max")

        impact = check_impact_state(d.pop("impact"))

        branch_point = cls(
            branch=branch,
            index=index,
            value=value,
            period=period,
            poincare=poincare,
            stable=stable,
            floquet_multipliers=floquet_multipliers,
            x_min=x_min,
            x_max=x_max,
            impact=impact,
        )

        branch_point.additional_properties = d
        return branch_point

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
