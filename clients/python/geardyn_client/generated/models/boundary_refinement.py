from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="BoundaryRefinement")


@_attrs_define
class BoundaryRefinement:
    """What the boundary refinement of a cell mapping did.

    Attributes:
        cells_run (int): Cells of the grid given a direct run from their centre.
        cells_captured (int): Of those, the runs stopped early: captured near a periodic attractor already known.
        cells_changed (int): Of those, the cells whose run ended on another attractor than the cell map's (or
            on one where the cell map had the sink).
        waves (int): Waves of runs: the boundary cells, then the cells near each wave's changed cells.
    """

    cells_run: int
    cells_captured: int
    cells_changed: int
    waves: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cells_run = self.cells_run

        cells_captured = self.cells_captured

        cells_changed = self.cells_changed

        waves = self.waves

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cells_run": cells_run,
                "cells_captured": cells_captured,
                "cells_changed": cells_changed,
                "waves": waves,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        cells_run = d.pop("cells_run")

        cells_captured = d.pop("cells_captured")

        cells_changed = d.pop("cells_changed")

        waves = d.pop("waves")

        boundary_refinement = cls(
            cells_run=cells_run,
            cells_captured=cells_captured,
            cells_changed=cells_changed,
            waves=waves,
        )

        boundary_refinement.additional_properties = d
        return boundary_refinement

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
