from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.continuation_line_done_type import (
    ContinuationLineDoneType,
    check_continuation_line_done_type,
)

if TYPE_CHECKING:
    from ..models.continuation_stats import ContinuationStats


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
    """

    branches: int
    curves: int
    points: int
    bifurcations: int
    stats: ContinuationStats
    elapsed_ms: float
    type_: ContinuationLineDoneType
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        branches = self.branches

        curves = self.curves

        points = self.points

        bifurcations = self.bifurcations

        stats = self.stats.to_dict()

        elapsed_ms = self.elapsed_ms

        type_: str = self.type_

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

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.continuation_stats import ContinuationStats

        d = dict(src_dict)
        branches = d.pop("branches")

        curves = d.pop("curves")

        points = d.pop("points")

        bifurcations = d.pop("bifurcations")

        stats = ContinuationStats.from_dict(d.pop("stats"))

        elapsed_ms = d.pop("elapsed_ms")

        type_ = check_continuation_line_done_type(d.pop("type"))

        continuation_line_done = cls(
            branches=branches,
            curves=curves,
            points=points,
            bifurcations=bifurcations,
            stats=stats,
            elapsed_ms=elapsed_ms,
            type_=type_,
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
