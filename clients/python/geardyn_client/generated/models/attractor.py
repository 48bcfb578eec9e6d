from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.impact_state import ImpactState, check_impact_state
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.motion_aperiodic import MotionAperiodic
    from ..models.motion_chaotic import MotionChaotic
    from ..models.motion_periodic import MotionPeriodic
    from ..models.motion_unbounded import MotionUnbounded


T = TypeVar("T", bound="Attractor")


@_attrs_define
class Attractor:
    """An attractor found by cell mapping, integrated from one of its cells.

    Attributes:
        id (int): Its id, as used in the rows.
        motion (MotionAperiodic | MotionChaotic | MotionPeriodic | MotionUnbounded): The kind of steady motion over the
            recorded window.
        poincare (list[list[float]]): Its Poincaré points over the recorded window.
        cells (int): Cells in its basin (domain of attraction).
        basin_fraction (float): Fraction of all cells in its basin.
        periodic_groups (int): Periodic groups of the cell map that turned out to be this attractor.
        group_period (int): Period of the first periodic group (map steps).
        transient_periods_used (int): Mesh periods integrated before its recorded window (above transient_periods when
            the
            run was extended while converging).
        impact (ImpactState | None | Unset):
    """

    id: int
    motion: MotionAperiodic | MotionChaotic | MotionPeriodic | MotionUnbounded
    poincare: list[list[float]]
    cells: int
    basin_fraction: float
    periodic_groups: int
    group_period: int
    transient_periods_used: int
    impact: ImpactState | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.motion_aperiodic import MotionAperiodic
        from ..models.motion_chaotic import MotionChaotic
        from ..models.motion_periodic import MotionPeriodic

        id = self.id

        motion: dict[str, Any]
        if (
            isinstance(self.motion, MotionPeriodic)
            or isinstance(self.motion, MotionChaotic)
            or isinstance(self.motion, MotionAperiodic)
        ):
            motion = self.motion.to_dict()
        else:
            motion = self.motion.to_dict()

        poincare = []
        for poincare_item_data in self.poincare:
            poincare_item = poincare_item_data

            poincare.append(poincare_item)

        cells = self.cells

        basin_fraction = self.basin_fraction

        periodic_groups = self.periodic_groups

        group_period = self.group_period

        transient_periods_used = self.transient_periods_used

        impact: None | str | Unset
        if isinstance(self.impact, Unset):
            impact = UNSET
        elif isinstance(self.impact, str):
            impact = self.impact
        else:
            impact = self.impact

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "motion": motion,
                "poincare": poincare,
                "cells": cells,
                "basin_fraction": basin_fraction,
                "periodic_groups": periodic_groups,
                "group_period": group_period,
                "transient_periods_used": transient_periods_used,
            }
        )
        if impact is not UNSET:
            field_dict["impact"] = impact

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.motion_aperiodic import MotionAperiodic
        from ..models.motion_chaotic import MotionChaotic
        from ..models.motion_periodic import MotionPeriodic
        from ..models.motion_unbounded import MotionUnbounded

        d = dict(src_dict)
        id = d.pop("id")

        def _parse_motion(
            data: object,
        ) -> MotionAperiodic | MotionChaotic | MotionPeriodic | MotionUnbounded:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_motion_type_0 = MotionPeriodic.from_dict(data)

                return componentsschemas_motion_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_motion_type_1 = MotionChaotic.from_dict(data)

                return componentsschemas_motion_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_motion_type_2 = MotionAperiodic.from_dict(data)

                return componentsschemas_motion_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_motion_type_3 = MotionUnbounded.from_dict(data)

            return componentsschemas_motion_type_3

        motion = _parse_motion(d.pop("motion"))

        poincare = []
        _poincare = d.pop("poincare")
        for poincare_item_data in _poincare:
            poincare_item = cast(list[float], poincare_item_data)

            poincare.append(poincare_item)

        cells = d.pop("cells")

        basin_fraction = d.pop("basin_fraction")

        periodic_groups = d.pop("periodic_groups")

        group_period = d.pop("group_period")

        transient_periods_used = d.pop("transient_periods_used")

        def _parse_impact(data: object) -> ImpactState | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                impact_type_1 = check_impact_state(data)

                return impact_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("ImpactState | None | Unset", data)

        impact = _parse_impact(d.pop("impact", UNSET))

        attractor = cls(
            id=id,
            motion=motion,
            poincare=poincare,
            cells=cells,
            basin_fraction=basin_fraction,
            periodic_groups=periodic_groups,
            group_period=group_period,
            transient_periods_used=transient_periods_used,
            impact=impact,
        )

        attractor.additional_properties = d
        return attractor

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
