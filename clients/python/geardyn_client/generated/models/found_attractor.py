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


T = TypeVar("T", bound="FoundAttractor")


@_attrs_define
class FoundAttractor:
    """One attractor found.

    Attributes:
        id (int): Its id: in order of first appearance among the initial states (sweeps: kept while
            the attractor exists).
        motion (MotionAperiodic | MotionChaotic | MotionPeriodic | MotionUnbounded): The kind of steady motion over the
            recorded window.
        poincare (list[list[float]]): Poincaré set: one cycle (period points) of a periodic orbit, the recorded cloud of
            a chaotic or aperiodic one.
        basin_fraction (float): Fraction of the initial states (grid nodes or samples; cell mapping: cells that stay
            in the cell space) that end on it. The fractions sum to 1.
        initial_states (int): Initial states (or cells) in its basin.
        transient_periods_used (int): Mesh periods integrated before the recorded window of its representative run.
        final_state (list[float]): A state on the attractor at a Poincaré instant (the end of its representative run).
        period (int | None | Unset): The period in mesh periods; null when not periodic.
        impact (ImpactState | None | Unset):
        lyapunov_exponent (float | None | Unset): Largest Lyapunov exponent, for motion that is not periodic.
        basin_fraction_error (float | None | Unset): Standard error of basin_fraction for random samples, √(f(1−f)/n);
            null for a grid.
    """

    id: int
    motion: MotionAperiodic | MotionChaotic | MotionPeriodic | MotionUnbounded
    poincare: list[list[float]]
    basin_fraction: float
    initial_states: int
    transient_periods_used: int
    final_state: list[float]
    period: int | None | Unset = UNSET
    impact: ImpactState | None | Unset = UNSET
    lyapunov_exponent: float | None | Unset = UNSET
    basin_fraction_error: float | None | Unset = UNSET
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

        basin_fraction = self.basin_fraction

        initial_states = self.initial_states

        transient_periods_used = self.transient_periods_used

        final_state = self.final_state

        period: int | None | Unset
        if isinstance(self.period, Unset):
            period = UNSET
        else:
            period = self.period

        impact: None | str | Unset
        if isinstance(self.impact, Unset):
            impact = UNSET
        elif isinstance(self.impact, str):
            impact = self.impact
        else:
            impact = self.impact

        lyapunov_exponent: float | None | Unset
        if isinstance(self.lyapunov_exponent, Unset):
            lyapunov_exponent = UNSET
        else:
            lyapunov_exponent = self.lyapunov_exponent

        basin_fraction_error: float | None | Unset
        if isinstance(self.basin_fraction_error, Unset):
            basin_fraction_error = UNSET
        else:
            basin_fraction_error = self.basin_fraction_error

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "motion": motion,
                "poincare": poincare,
                "basin_fraction": basin_fraction,
                "initial_states": initial_states,
                "transient_periods_used": transient_periods_used,
                "final_state": final_state,
            }
        )
        if period is not UNSET:
            field_dict["period"] = period
        if impact is not UNSET:
            field_dict["impact"] = impact
        if lyapunov_exponent is not UNSET:
            field_dict["lyapunov_exponent"] = lyapunov_exponent
        if basin_fraction_error is not UNSET:
            field_dict["basin_fraction_error"] = basin_fraction_error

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

        basin_fraction = d.pop("basin_fraction")

        initial_states = d.pop("initial_states")

        transient_periods_used = d.pop("transient_periods_used")

        final_state = cast(list[float], d.pop("final_state"))

        def _parse_period(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("int | None | Unset", data)

        period = _parse_period(d.pop("period", UNSET))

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

        def _parse_lyapunov_exponent(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        lyapunov_exponent = _parse_lyapunov_exponent(d.pop("lyapunov_exponent", UNSET))

        def _parse_basin_fraction_error(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("float | None | Unset", data)

        basin_fraction_error = _parse_basin_fraction_error(
            d.pop("basin_fraction_error", UNSET)
        )

        found_attractor = cls(
            id=id,
            motion=motion,
            poincare=poincare,
            basin_fraction=basin_fraction,
            initial_states=initial_states,
            transient_periods_used=transient_periods_used,
            final_state=final_state,
            period=period,
            impact=impact,
            lyapunov_exponent=lyapunov_exponent,
            basin_fraction_error=basin_fraction_error,
        )

        found_attractor.additional_properties = d
        return found_attractor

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
