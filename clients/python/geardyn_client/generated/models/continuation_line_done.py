from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.continuation_line_done_type import (
    ContinuationLineDoneType,
    check_continuation_line_done_type,
)
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.continuation_stats import ContinuationStats
    from ..models.dimensionless_model import DimensionlessModel


T = TypeVar("T", bound="ContinuationLineDone")


@_attrs_define
class ContinuationLineDone:
    """The last line of a continuation that completed.

    Attributes:
        branches (int): Branches started (ids 0 … branches − 1).
        curves (int): Two-parameter curves started.
        points (int): Point and curve-point lines.
        bifurcations (int): Bifurcation lines.
        stats (ContinuationStats): Work done so far.
        elapsed_ms (float): Wall time, milliseconds.
        type_ (ContinuationLineDoneType):
        dimensionless_model (DimensionlessModel | None | Unset):
    """

    branches: int
    curves: int
    points: int
    bifurcations: int
    stats: ContinuationStats
    elapsed_ms: float
    type_: ContinuationLineDoneType
    dimensionless_model: DimensionlessModel | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.dimensionless_model import DimensionlessModel

        branches = self.branches

        curves = self.curves

        points = self.points

        bifurcations = self.bifurcations

        stats = self.stats.to_dict()

        elapsed_ms = self.elapsed_ms

        type_: str = self.type_

        dimensionless_model: dict[str, Any] | None | Unset
        if isinstance(self.dimensionless_model, Unset):
            dimensionless_model = UNSET
        elif isinstance(self.dimensionless_model, DimensionlessModel):
            dimensionless_model = self.dimensionless_model.to_dict()
        else:
            dimensionless_model = self.dimensionless_model

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "branches": branches,
                "curves": curves,
                "points": points,
                "bifurcations": bifurcations,
                "stats": stats,
                "elapsed_ms": elapsed_ms,
                "type": type_,
            }
        )
        if dimensionless_model is not UNSET:
            field_dict["dimensionless_model"] = dimensionless_model

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.continuation_stats import ContinuationStats
        from ..models.dimensionless_model import DimensionlessModel

        d = dict(src_dict)
        branches = d.pop("branches")

        curves = d.pop("curves")

        points = d.pop("points")

        bifurcations = d.pop("bifurcations")

        stats = ContinuationStats.from_dict(d.pop("stats"))

        elapsed_ms = d.pop("elapsed_ms")

        type_ = check_continuation_line_done_type(d.pop("type"))

        def _parse_dimensionless_model(
            data: object,
        ) -> DimensionlessModel | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dimensionless_model_type_1 = DimensionlessModel.from_dict(data)

                return dimensionless_model_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("DimensionlessModel | None | Unset", data)

        dimensionless_model = _parse_dimensionless_model(
            d.pop("dimensionless_model", UNSET)
        )

        continuation_line_done = cls(
            branches=branches,
            curves=curves,
            points=points,
            bifurcations=bifurcations,
            stats=stats,
            elapsed_ms=elapsed_ms,
            type_=type_,
            dimensionless_model=dimensionless_model,
        )

        continuation_line_done.additional_properties = d
        return continuation_line_done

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
