from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.impact_map_method import ImpactMapMethod, check_impact_map_method
from ..models.impact_window import ImpactWindow, check_impact_window
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gear_pair import GearPair
    from ..models.physical_gear_pair import PhysicalGearPair
    from ..models.solver_settings import SolverSettings


T = TypeVar("T", bound="ImpactMapSpec")


@_attrs_define
class ImpactMapSpec:
    """`POST /v1/impact-maps`: impact states over a grid of initial states `(x0, v0)`.

    Attributes:
        model (GearPair | PhysicalGearPair | Unset): The gear pair: the dimensionless model (without `kind`, which the
            service also accepts as `"kind": "dimensionless"`; every field defaults to the paper preset) or a physical pair
            (`"kind": "physical"`: geometry, inertias in kg·m², torque in N·m, speed in rpm, backlash and transmission error
            in µm), resolved once per request to its dimensionless model.
        x_range (list[float] | Unset): Range of x0 `[min, max]`, both ends are grid nodes. Default `[-2, 2]`.
        v_range (list[float] | Unset): Range of v0 `[min, max]`, both ends are grid nodes. Default `[-2, 1]`.
        grid (list[int] | Unset): Grid nodes `[nx, ny]` along x0 and v0, each ≥ 1. Default `[100, 100]`.
        method (ImpactMapMethod | Unset): How the grid is classified. Default: 'direct'.
        window (ImpactWindow | Unset): Over which part of each run the impact state is taken. Default: 'steady-state'.
        margin (float | Unset): Cell mapping: how far the cell space extends beyond the grid, as a fraction of each
            range on each side (0 = Hsu's plain box). Attractors outside the grid — the paper's
            double-sided period-1 orbit crosses the section at v ≈ 1.54, above v_range — are then
            still found instead of being lost to the sink. 0 ≤ margin ≤ 2; default 0.5. Default: 0.5.
        map_periods (int | Unset): Cell mapping: mesh periods per map step (the cell map is this iterate of the
            one-period map). More periods per step mean fewer roundings to cell centres on the
            way to an attractor, so sharper basins, at proportional cost. 1 ≤ map_periods ≤ 16;
            default 4 (on the paper's case, 1 agrees with the direct map on 94% of the cells, 4 on 95%). Default: 4.
        map_tolerance (float | Unset): Cell mapping: dopri5 tolerance (rtol = atol) of the cell images. An image only
            has to
            land in the right cell, so it needs far less accuracy than an attractor; the
            attractors themselves are integrated with `solver`. 1e-12 ≤ map_tolerance ≤ 1e-3;
            default 1e-6. (With `solver.method = "exact"` the images are exact.) Default: 1e-06.
        transient_periods (int | Unset): Mesh periods integrated and discarded before the recorded window (of every
            trajectory of the request). Default 300. Default: 300.
        max_transient_periods (int | Unset): Longest transient (mesh periods) a run is extended to when its Poincaré
            points
            are converging geometrically to a cycle that is not yet verified to
            period_tolerance: the run continues until the cycle is verified instead of
            being labelled aperiodic. Values at or below transient_periods mean no
            extension. Default 3000; max_transient_periods + record_periods is bounded by
            the service's limit on periods per trajectory (`--max-periods`). Default: 3000.
        record_periods (int | Unset): Mesh periods recorded and analysed after the transient (one Poincaré point
            each). Default 64; ≥ 1. Default: 64.
        max_period (int | Unset): Largest period (in mesh periods) that period detection looks for; below
            record_periods. Default 32. Default: 32.
        period_tolerance (float | Unset): Distance in (x, v) within which a Poincaré point must return for a period to
            count. Default 1e-6. Default: 1e-06.
        solver (SolverSettings | Unset): The integrator and its tolerances.
    """

    model: GearPair | PhysicalGearPair | Unset = UNSET
    x_range: list[float] | Unset = UNSET
    v_range: list[float] | Unset = UNSET
    grid: list[int] | Unset = UNSET
    method: ImpactMapMethod | Unset = "direct"
    window: ImpactWindow | Unset = "steady-state"
    margin: float | Unset = 0.5
    map_periods: int | Unset = 4
    map_tolerance: float | Unset = 1e-06
    transient_periods: int | Unset = 300
    max_transient_periods: int | Unset = 3000
    record_periods: int | Unset = 64
    max_period: int | Unset = 32
    period_tolerance: float | Unset = 1e-06
    solver: SolverSettings | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.gear_pair import GearPair

        model: dict[str, Any] | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        elif isinstance(self.model, GearPair):
            model = self.model.to_dict()
        else:
            model = self.model.to_dict()

        x_range: list[float] | Unset = UNSET
        if not isinstance(self.x_range, Unset):
            x_range = self.x_range

        v_range: list[float] | Unset = UNSET
        if not isinstance(self.v_range, Unset):
            v_range = self.v_range

        grid: list[int] | Unset = UNSET
        if not isinstance(self.grid, Unset):
            grid = self.grid

        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method

        window: str | Unset = UNSET
        if not isinstance(self.window, Unset):
            window = self.window

        margin = self.margin

        map_periods = self.map_periods

        map_tolerance = self.map_tolerance

        transient_periods = self.transient_periods

        max_transient_periods = self.max_transient_periods

        record_periods = self.record_periods

        max_period = self.max_period

        period_tolerance = self.period_tolerance

        solver: dict[str, Any] | Unset = UNSET
        if not isinstance(self.solver, Unset):
            solver = self.solver.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if model is not UNSET:
            field_dict["model"] = model
        if x_range is not UNSET:
            field_dict["x_range"] = x_range
        if v_range is not UNSET:
            field_dict["v_range"] = v_range
        if grid is not UNSET:
            field_dict["grid"] = grid
        if method is not UNSET:
            field_dict["method"] = method
        if window is not UNSET:
            field_dict["window"] = window
        if margin is not UNSET:
            field_dict["margin"] = margin
        if map_periods is not UNSET:
            field_dict["map_periods"] = map_periods
        if map_tolerance is not UNSET:
            field_dict["map_tolerance"] = map_tolerance
        if transient_periods is not UNSET:
            field_dict["transient_periods"] = transient_periods
        if max_transient_periods is not UNSET:
            field_dict["max_transient_periods"] = max_transient_periods
        if record_periods is not UNSET:
            field_dict["record_periods"] = record_periods
        if max_period is not UNSET:
            field_dict["max_period"] = max_period
        if period_tolerance is not UNSET:
            field_dict["period_tolerance"] = period_tolerance
        if solver is not UNSET:
            field_dict["solver"] = solver

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gear_pair import GearPair
        from ..models.physical_gear_pair import PhysicalGearPair
        from ..models.solver_settings import SolverSettings

        d = dict(src_dict)

        def _parse_model(data: object) -> GearPair | PhysicalGearPair | Unset:
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_model_type_0 = GearPair.from_dict(data)

                return componentsschemas_model_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_model_type_1 = PhysicalGearPair.from_dict(data)

            return componentsschemas_model_type_1

        model = _parse_model(d.pop("model", UNSET))

        x_range = cast(list[float], d.pop("x_range", UNSET))

        v_range = cast(list[float], d.pop("v_range", UNSET))

        grid = cast(list[int], d.pop("grid", UNSET))

        _method = d.pop("method", UNSET)
        method: ImpactMapMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = check_impact_map_method(_method)

        _window = d.pop("window", UNSET)
        window: ImpactWindow | Unset
        if isinstance(_window, Unset):
            window = UNSET
        else:
            window = check_impact_window(_window)

        margin = d.pop("margin", UNSET)

        map_periods = d.pop("map_periods", UNSET)

        map_tolerance = d.pop("map_tolerance", UNSET)

        transient_periods = d.pop("transient_periods", UNSET)

        max_transient_periods = d.pop("max_transient_periods", UNSET)

        record_periods = d.pop("record_periods", UNSET)

        max_period = d.pop("max_period", UNSET)

        period_tolerance = d.pop("period_tolerance", UNSET)

        _solver = d.pop("solver", UNSET)
        solver: SolverSettings | Unset
        if isinstance(_solver, Unset):
            solver = UNSET
        else:
            solver = SolverSettings.from_dict(_solver)

        impact_map_spec = cls(
            model=model,
            x_range=x_range,
            v_range=v_range,
            grid=grid,
            method=method,
            window=window,
            margin=margin,
            map_periods=map_periods,
            map_tolerance=map_tolerance,
            transient_periods=transient_periods,
            max_transient_periods=max_transient_periods,
            record_periods=record_periods,
            max_period=max_period,
            period_tolerance=period_tolerance,
            solver=solver,
        )

        return impact_map_spec
