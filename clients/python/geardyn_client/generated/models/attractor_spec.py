from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.attractor_method import AttractorMethod, check_attractor_method
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gear_pair import GearPair
    from ..models.physical_gear_pair import PhysicalGearPair
    from ..models.solver_settings import SolverSettings


T = TypeVar("T", bound="AttractorSpec")


@_attrs_define
class AttractorSpec:
    """`POST /v1/attractors`: every attractor reached from a set of initial states.

    Attributes:
        model (GearPair | PhysicalGearPair | Unset): The gear pair: the dimensionless model (without `kind`, which the
            service also accepts as `"kind": "dimensionless"`; every field defaults to the paper preset) or a physical pair
            (`"kind": "physical"`: geometry, inertias in kg·m², torque in N·m, speed in rpm, backlash and transmission error
            in µm), resolved once per request to its dimensionless model.
        method (AttractorMethod | Unset): How the initial states are followed to their attractors. Default: 'direct'.
        x_range (list[float] | Unset): Range of x0 `[min, max]` of the initial states. Default `[-2, 2]` (the paper's
            box).
        v_range (list[float] | Unset): Range of v0 `[min, max]` of the initial states. Default `[-2, 1]`.
        grid (list[int] | Unset): Grid `[nx, ny]` of initial states (direct, unless `samples` > 0) or of cells (cell
            mapping), both ends of each range included. Default `[40, 30]`.
        samples (int | Unset): Direct method: this many initial states drawn uniformly at random over the box
            instead of the grid (0 = use the grid); basin fractions then come with their
            binomial standard error. Default 0. Default: 0.
        seed (int | Unset): Seed of the random initial states. Default 1. Default: 1.
        margin (float | Unset): Cell mapping: margin of the cell space beyond the box (fraction of each range),
            0 ≤ margin ≤ 2. Default 0.5. Default: 0.5.
        map_periods (int | Unset): Cell mapping: mesh periods per map step, 1 ≤ map_periods ≤ 16. Default 4. Default: 4.
        map_tolerance (float | Unset): Cell mapping: dopri5 tolerance of the cell images, 1e-12 ≤ map_tolerance ≤ 1e-3.
            Default 1e-6. Default: 1e-06.
        refine_boundaries (bool | Unset): Cell mapping: give every cell on a basin boundary of the cell map (a
            neighbour,
            of the 8, in another basin or the sink) a direct run from its centre, and then
            the neighbours of every cell whose run disagreed, until no run disagrees.
            Default true (false: Hsu's plain cell mapping). Default: True.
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
    method: AttractorMethod | Unset = "direct"
    x_range: list[float] | Unset = UNSET
    v_range: list[float] | Unset = UNSET
    grid: list[int] | Unset = UNSET
    samples: int | Unset = 0
    seed: int | Unset = 1
    margin: float | Unset = 0.5
    map_periods: int | Unset = 4
    map_tolerance: float | Unset = 1e-06
    refine_boundaries: bool | Unset = True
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

        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method

        x_range: list[float] | Unset = UNSET
        if not isinstance(self.x_range, Unset):
            x_range = self.x_range

        v_range: list[float] | Unset = UNSET
        if not isinstance(self.v_range, Unset):
            v_range = self.v_range

        grid: list[int] | Unset = UNSET
        if not isinstance(self.grid, Unset):
            grid = self.grid

        samples = self.samples

        seed = self.seed

        margin = self.margin

        map_periods = self.map_periods

        map_tolerance = self.map_tolerance

        refine_boundaries = self.refine_boundaries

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
        if method is not UNSET:
            field_dict["method"] = method
        if x_range is not UNSET:
            field_dict["x_range"] = x_range
        if v_range is not UNSET:
            field_dict["v_range"] = v_range
        if grid is not UNSET:
            field_dict["grid"] = grid
        if samples is not UNSET:
            field_dict["samples"] = samples
        if seed is not UNSET:
            field_dict["seed"] = seed
        if margin is not UNSET:
            field_dict["margin"] = margin
        if map_periods is not UNSET:
            field_dict["map_periods"] = map_periods
        if map_tolerance is not UNSET:
            field_dict["map_tolerance"] = map_tolerance
        if refine_boundaries is not UNSET:
            field_dict["refine_boundaries"] = refine_boundaries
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

        _method = d.pop("method", UNSET)
        method: AttractorMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = check_attractor_method(_method)

        x_range = cast(list[float], d.pop("x_range", UNSET))

        v_range = cast(list[float], d.pop("v_range", UNSET))

        grid = cast(list[int], d.pop("grid", UNSET))

        samples = d.pop("samples", UNSET)

        seed = d.pop("seed", UNSET)

        margin = d.pop("margin", UNSET)

        map_periods = d.pop("map_periods", UNSET)

        map_tolerance = d.pop("map_tolerance", UNSET)

        refine_boundaries = d.pop("refine_boundaries", UNSET)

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

        attractor_spec = cls(
            model=model,
            method=method,
            x_range=x_range,
            v_range=v_range,
            grid=grid,
            samples=samples,
            seed=seed,
            margin=margin,
            map_periods=map_periods,
            map_tolerance=map_tolerance,
            refine_boundaries=refine_boundaries,
            transient_periods=transient_periods,
            max_transient_periods=max_transient_periods,
            record_periods=record_periods,
            max_period=max_period,
            period_tolerance=period_tolerance,
            solver=solver,
        )

        return attractor_spec
