from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.attractor_stats import AttractorStats
    from ..models.boundary_refinement import BoundaryRefinement
    from ..models.dimensionless_model import DimensionlessModel
    from ..models.found_attractor import FoundAttractor


T = TypeVar("T", bound="AttractorsResult")


@_attrs_define
class AttractorsResult:
    """The attractors of one model.

    Attributes:
        attractors (list[FoundAttractor]): Every attractor reached, by id.
        initial_states (int): Initial states followed (grid nodes, samples or cells).
        stats (AttractorStats): Work counters of an attractor search.
        sink_fraction (float | None | Unset): Cell mapping: fraction of cells whose images leave the cell space (not
            counted in
            the basin fractions). Absent for the direct method.
        refinement (BoundaryRefinement | None | Unset):
        dimensionless_model (DimensionlessModel | None | Unset):
    """

    attractors: list[FoundAttractor]
    initial_states: int
    stats: AttractorStats
    sink_fraction: float | None | Unset = UNSET
    refinement: BoundaryRefinement | None | Unset = UNSET
    dimensionless_model: DimensionlessModel | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.boundary_refinement import BoundaryRefinement
        from ..models.dimensionless_model import DimensionlessModel

        attractors = []
        for attractors_item_data in self.attractors:
            attractors_item = attractors_item_data.to_dict()
            attractors.append(attractors_item)

        initial_states = self.initial_states

        stats = self.stats.to_dict()

        sink_fraction: float | None | Unset
        if isinstance(self.sink_fraction, Unset):
            sink_fraction = UNSET
        else:
            sink_fraction = self.sink_fraction

        refinement: dict[str, Any] | None | Unset
        if isinstance(self.refinement, Unset):
            refinement = UNSET
        elif isinstance(self.refinement, BoundaryRefinement):
            refinement = self.refinement.to_dict()
        else:
            refinement = self.refinement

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
                "attractors": attractors,
                "initial_states": initial_states,
                "stats": stats,
            }
        )
        if sink_fraction is not UNSET:
            field_dict["sink_fraction"] = sink_fraction
        if refinement is not UNSET:
            field_dict["refinement"] = refinement
        if dimensionless_model is not UNSET:
            field_dict["dimensionless_model"] = dimensionless_model

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.attractor_stats import AttractorStats
        from ..models.boundary_refinement import BoundaryRefinement
        from ..models.dimensionless_model import DimensionlessModel
        from ..models.found_attractor import FoundAttractor

        d = dict(src_dict)
        attractors = []
        _attractors = d.pop("attractors")
        for attractors_item_data in _attractors:
            attractors_item = FoundAttractor.from_dict(attractors_item_data)

            attractors.append(attractors_item)

        initial_states = d.pop("initial_states")

        stats = AttractorStats.from_dict(d.pop("stats"))

        def _parse_sink_fraction(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        sink_fraction = _parse_sink_fraction(d.pop("sink_fraction", UNSET))

        def _parse_refinement(data: object) -> BoundaryRefinement | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                refinement_type_1 = BoundaryRefinement.from_dict(data)

                return refinement_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("BoundaryRefinement | None | Unset", data)

        refinement = _parse_refinement(d.pop("refinement", UNSET))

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

        attractors_result = cls(
            attractors=attractors,
            initial_states=initial_states,
            stats=stats,
            sink_fraction=sink_fraction,
            refinement=refinement,
            dimensionless_model=dimensionless_model,
        )

        attractors_result.additional_properties = d
        return attractors_result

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
