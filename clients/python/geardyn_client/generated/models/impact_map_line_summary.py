from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.impact_map_line_summary_type import (
    ImpactMapLineSummaryType,
    check_impact_map_line_summary_type,
)
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.attractor import Attractor
    from ..models.dimensionless_model import DimensionlessModel
    from ..models.impact_counts import ImpactCounts
    from ..models.impact_map_row import ImpactMapRow
    from ..models.impact_map_stats import ImpactMapStats


T = TypeVar("T", bound="ImpactMapLineSummary")


@_attrs_define
class ImpactMapLineSummary:
    """The last line of a map that completed: the map without its rows.

    Attributes:
        x0 (list[float]): Grid nodes along x0.
        v0 (list[float]): Grid nodes along v0.
        counts (ImpactCounts): Number of grid nodes in each impact state.
        stats (ImpactMapStats): Work counters of an impact map.
        type_ (ImpactMapLineSummaryType):
        rows (list[ImpactMapRow] | Unset): The rows, one per v0 (omitted from the NDJSON summary line).
        attractors (list[Attractor] | None | Unset): Cell mapping: the attractors with their basins (absent for the
            direct method).
        sink_fraction (float | None | Unset): Cell mapping: fraction of cells whose images leave the box (the sink
            cell's basin).
        dimensionless_model (DimensionlessModel | None | Unset):
    """

    x0: list[float]
    v0: list[float]
    counts: ImpactCounts
    stats: ImpactMapStats
    type_: ImpactMapLineSummaryType
    rows: list[ImpactMapRow] | Unset = UNSET
    attractors: list[Attractor] | None | Unset = UNSET
    sink_fraction: float | None | Unset = UNSET
    dimensionless_model: DimensionlessModel | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.dimensionless_model import DimensionlessModel

        x0 = self.x0

        v0 = self.v0

        counts = self.counts.to_dict()

        stats = self.stats.to_dict()

        type_: str = self.type_

        rows: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.rows, Unset):
            rows = []
            for rows_item_data in self.rows:
                rows_item = rows_item_data.to_dict()
                rows.append(rows_item)

        attractors: list[dict[str, Any]] | None | Unset
        if isinstance(self.attractors, Unset):
            attractors = UNSET
        elif isinstance(self.attractors, list):
            attractors = []
            for attractors_type_0_item_data in self.attractors:
                attractors_type_0_item = attractors_type_0_item_data.to_dict()
                attractors.append(attractors_type_0_item)

        else:
            attractors = self.attractors

        sink_fraction: float | None | Unset
        if isinstance(self.sink_fraction, Unset):
            sink_fraction = UNSET
        else:
            sink_fraction = self.sink_fraction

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
                "x0": x0,
                "v0": v0,
                "counts": counts,
                "stats": stats,
                "type": type_,
            }
        )
        if rows is not UNSET:
            field_dict["rows"] = rows
        if attractors is not UNSET:
            field_dict["attractors"] = attractors
        if sink_fraction is not UNSET:
            field_dict["sink_fraction"] = sink_fraction
        if dimensionless_model is not UNSET:
            field_dict["dimensionless_model"] = dimensionless_model

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.attractor import Attractor
        from ..models.dimensionless_model import DimensionlessModel
        from ..models.impact_counts import ImpactCounts
        from ..models.impact_map_row import ImpactMapRow
        from ..models.impact_map_stats import ImpactMapStats

        d = dict(src_dict)
        x0 = cast(list[float], d.pop("x0"))

        v0 = cast(list[float], d.pop("v0"))

        counts = ImpactCounts.from_dict(d.pop("counts"))

        stats = ImpactMapStats.from_dict(d.pop("stats"))

        type_ = check_impact_map_line_summary_type(d.pop("type"))

        _rows = d.pop("rows", UNSET)
        rows: list[ImpactMapRow] | Unset = UNSET
        if _rows is not UNSET:
            rows = []
            for rows_item_data in _rows:
                rows_item = ImpactMapRow.from_dict(rows_item_data)

                rows.append(rows_item)

        def _parse_attractors(data: object) -> list[Attractor] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                attractors_type_0 = []
                _attractors_type_0 = data
                for attractors_type_0_item_data in _attractors_type_0:
                    attractors_type_0_item = Attractor.from_dict(
                        attractors_type_0_item_data
                    )

                    attractors_type_0.append(attractors_type_0_item)

                return attractors_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("list[Attractor] | None | Unset", data)

        attractors = _parse_attractors(d.pop("attractors", UNSET))

        def _parse_sink_fraction(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        sink_fraction = _parse_sink_fraction(d.pop("sink_fraction", UNSET))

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

        impact_map_line_summary = cls(
            x0=x0,
            v0=v0,
            counts=counts,
            stats=stats,
            type_=type_,
            rows=rows,
            attractors=attractors,
            sink_fraction=sink_fraction,
            dimensionless_model=dimensionless_model,
        )

        impact_map_line_summary.additional_properties = d
        return impact_map_line_summary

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
