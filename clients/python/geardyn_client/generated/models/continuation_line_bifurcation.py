from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.continuation_line_bifurcation_type import (
    ContinuationLineBifurcationType,
    check_continuation_line_bifurcation_type,
)
from ..models.impact_state import ImpactState, check_impact_state
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bifurcation_values_type_0 import BifurcationValuesType0
    from ..models.complex_ import Complex


T = TypeVar("T", bound="ContinuationLineBifurcation")


@_attrs_define
class ContinuationLineBifurcation:
    """A located bifurcation.

    Attributes:
        branch (int): The branch it was found on (for a curve: the curve's id).
        kind (str): `period-doubling`, `fold`, `neimark-sacker`, `grazing`; on a two-parameter curve a
            codimension-two point names both kinds, `period-doubling+grazing`.
        value (float): The first parameter's value.
        period (int):
        poincare (list[list[float]]):
        floquet_multipliers (list[Complex]):
        x_min (float):
        x_max (float):
        detail (str): What happens there, in words.
        accuracy (float): Arclength bracket left when the location stopped (≥ the error in the parameter).
        type_ (ContinuationLineBifurcationType):
        values (BifurcationValuesType0 | None | Unset): On a two-parameter curve: both parameters by name.
        impact_before (ImpactState | None | Unset):
        impact_after (ImpactState | None | Unset):
        new_branch (int | None | Unset): Period doubling with branch switching: the branch that follows the period-2p
            orbit.
    """

    branch: int
    kind: str
    value: float
    period: int
    poincare: list[list[float]]
    floquet_multipliers: list[Complex]
    x_min: float
    x_max: float
    detail: str
    accuracy: float
    type_: ContinuationLineBifurcationType
    values: BifurcationValuesType0 | None | Unset = UNSET
    impact_before: ImpactState | None | Unset = UNSET
    impact_after: ImpactState | None | Unset = UNSET
    new_branch: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.bifurcation_values_type_0 import BifurcationValuesType0

        branch = self.branch

        kind = self.kind

        value = self.value

        period = self.period

        poincare = []
        for poincare_item_data in self.poincare:
            poincare_item = poincare_item_data

            poincare.append(poincare_item)

        floquet_multipliers = []
        for floquet_multipliers_item_data in self.floquet_multipliers:
            floquet_multipliers_item = floquet_multipliers_item_data.to_dict()
            floquet_multipliers.append(floquet_multipliers_item)

        x_min = self.x_min

        x_max = self.x_max

        detail = self.detail

        accuracy = self.accuracy

        type_: str = self.type_

        values: dict[str, Any] | None | Unset
        if isinstance(self.values, Unset):
            values = UNSET
        elif isinstance(self.values, BifurcationValuesType0):
            values = self.values.to_dict()
        else:
            values = self.values

        impact_before: None | str | Unset
        if isinstance(self.impact_before, Unset):
            impact_before = UNSET
        elif isinstance(self.impact_before, str):
            impact_before = self.impact_before
        else:
            impact_before = self.impact_before

        impact_after: None | str | Unset
        if isinstance(self.impact_after, Unset):
            impact_after = UNSET
        elif isinstance(self.impact_after, str):
            impact_after = self.impact_after
        else:
            impact_after = self.impact_after

        new_branch: int | None | Unset
        if isinstance(self.new_branch, Unset):
            new_branch = UNSET
        else:
            new_branch = self.new_branch

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "branch": branch,
                "kind": kind,
                "value": value,
                "period": period,
                "poincare": poincare,
                "floquet_multipliers": floquet_multipliers,
                "x_min": x_min,
                "x_max": x_max,
                "detail": detail,
                "accuracy": accuracy,
                "type": type_,
            }
        )
        if values is not UNSET:
            field_dict["values"] = values
        if impact_before is not UNSET:
            field_dict["impact_before"] = impact_before
        if impact_after is not UNSET:
            field_dict["impact_after"] = impact_after
        if new_branch is not UNSET:
            field_dict["new_branch"] = new_branch

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.bifurcation_values_type_0 import BifurcationValuesType0
        from ..models.complex_ import Complex

        d = dict(src_dict)
        branch = d.pop("branch")

        kind = d.pop("kind")

        value = d.pop("value")

        period = d.pop("period")

        poincare = []
        _poincare = d.pop("poincare")
        for poincare_item_data in _poincare:
            poincare_item = cast(list[float], poincare_item_data)

            poincare.append(poincare_item)

        floquet_multipliers = []
        _floquet_multipliers = d.pop("floquet_multipliers")
        for floquet_multipliers_item_data in _floquet_multipliers:
            floquet_multipliers_item = Complex.from_dict(floquet_multipliers_item_data)

            floquet_multipliers.append(floquet_multipliers_item)

        x_min = d.pop("x_min")

        x_max = d.pop("x_max")

        detail = d.pop("detail")

        accuracy = d.pop("accuracy")

        type_ = check_continuation_line_bifurcation_type(d.pop("type"))

        def _parse_values(data: object) -> BifurcationValuesType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                values_type_0 = BifurcationValuesType0.from_dict(data)

                return values_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("BifurcationValuesType0 | None | Unset", data)

        values = _parse_values(d.pop("values", UNSET))

        def _parse_impact_before(data: object) -> ImpactState | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                impact_before_type_1 = check_impact_state(data)

                return impact_before_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("ImpactState | None | Unset", data)

        impact_before = _parse_impact_before(d.pop("impact_before", UNSET))

        def _parse_impact_after(data: object) -> ImpactState | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                impact_after_type_1 = check_impact_state(data)

                return impact_after_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("ImpactState | None | Unset", data)

        impact_after = _parse_impact_after(d.pop("impact_after", UNSET))

        def _parse_new_branch(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("int | None | Unset", data)

        new_branch = _parse_new_branch(d.pop("new_branch", UNSET))

        continuation_line_bifurcation = cls(
            branch=branch,
            kind=kind,
            value=value,
            period=period,
            poincare=poincare,
            floquet_multipliers=floquet_multipliers,
            x_min=x_min,
            x_max=x_max,
            detail=detail,
            accuracy=accuracy,
            type_=type_,
            values=values,
            impact_before=impact_before,
            impact_after=impact_after,
            new_branch=new_branch,
        )

        continuation_line_bifurcation.additional_properties = d
        return continuation_line_bifurcation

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
