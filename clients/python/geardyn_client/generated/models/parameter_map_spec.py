from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.map_figure import MapFigure, check_map_figure
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.attractor_options import AttractorOptions
    from ..models.gear_pair import GearPair
    from ..models.map_axis import MapAxis
    from ..models.physical_gear_pair import PhysicalGearPair
    from ..models.solver_settings import SolverSettings


T = TypeVar("T", bound="ParameterMapSpec")


@_attrs_define
class ParameterMapSpec:
    """`POST /v1/parameter-maps`: motion over a grid of two parameters.

    Attributes:
        model (GearPair | PhysicalGearPair | Unset): The gear pair: the dimensionless model (without `kind`, which the
            service also accepts as `"kind": "dimensionless"`; every field defaults to the paper preset) or a physical pair
            (`"kind": "physical"`: geometry, inertias in kg·m², torque in N·m, speed in rpm, backlash and transmission error
            in µm), resolved once per request to its dimensionless model.
        x_parameter (MapAxis | Unset): One axis of a parameter map.
        y_parameter (MapAxis | Unset): One axis of a parameter map.
        initial (list[float] | Unset): Initial state `[x0, v0]` of every node (with continuation: of each row's first
            node). Default `[0, 0]`.
        continuation (bool | Unset): Each node of a row starts from the final state of its neighbour at the previous x
            value (rows then run one task each, in parallel with each other). Default false. Default: False.
        figure (MapFigure | Unset): What the SVG heat map shows. Default: 'period'.
        attractors (AttractorOptions | None | Unset):
        min_basin_fraction (float | Unset): With `attractors`: attractors whose basin holds less than this fraction of
            the
            initial states are not counted (a basin of a few grid points is not resolved by
            the grid, and leftover transients land there). 0 ≤ min_basin_fraction < 1;
            default 0.01. Default: 0.01.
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
    x_parameter: MapAxis | Unset = UNSET
    y_parameter: MapAxis | Unset = UNSET
    initial: list[float] | Unset = UNSET
    continuation: bool | Unset = False
    figure: MapFigure | Unset = "period"
    attractors: AttractorOptions | None | Unset = UNSET
    min_basin_fraction: float | Unset = 0.01
    transient_periods: int | Unset = 300
    max_transient_periods: int | Unset = 3000
    record_periods: int | Unset = 64
    max_period: int | Unset = 32
    period_tolerance: float | Unset = 1e-06
    solver: SolverSettings | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.attractor_options import AttractorOptions
        from ..models.gear_pair import GearPair

        model: dict[str, Any] | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        elif isinstance(self.model, GearPair):
            model = self.model.to_dict()
        else:
            model = self.model.to_dict()

        x_parameter: dict[str, Any] | Unset = UNSET
        if not isinstance(self.x_parameter, Unset):
            x_parameter = self.x_parameter.to_dict()

        y_parameter: dict[str, Any] | Unset = UNSET
        if not isinstance(self.y_parameter, Unset):
            y_parameter = self.y_parameter.to_dict()

        initial: list[float] | Unset = UNSET
        if not isinstance(self.initial, Unset):
            initial = self.initial

        continuation = self.continuation

        figure: str | Unset = UNSET
        if not isinstance(self.figure, Unset):
            figure = self.figure

        attractors: dict[str, Any] | None | Unset
        if isinstance(self.attractors, Unset):
            attractors = UNSET
        elif isinstance(self.attractors, AttractorOptions):
            attractors = self.attractors.to_dict()
        else:
            attractors = self.attractors

        min_basin_fraction = self.min_basin_fraction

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
        if x_parameter is not UNSET:
            field_dict["x_parameter"] = x_parameter
        if y_parameter is not UNSET:
            field_dict["y_parameter"] = y_parameter
        if initial is not UNSET:
            field_dict["initial"] = initial
        if continuation is not UNSET:
            field_dict["continuation"] = continuation
        if figure is not UNSET:
            field_dict["figure"] = figure
        if attractors is not UNSET:
            field_dict["attractors"] = attractors
        if min_basin_fraction is not UNSET:
            field_dict["min_basin_fraction"] = min_basin_fraction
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
        from ..models.attractor_options import AttractorOptions
        from ..models.gear_pair import GearPair
        from ..models.map_axis import MapAxis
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

        _x_parameter = d.pop("x_parameter", UNSET)
        x_parameter: MapAxis | Unset
        if isinstance(_x_parameter, Unset):
            x_parameter = UNSET
        else:
            x_parameter = MapAxis.from_dict(_x_parameter)

        _y_parameter = d.pop("y_parameter", UNSET)
        y_parameter: MapAxis | Unset
        if isinstance(_y_parameter, Unset):
            y_parameter = UNSET
        else:
            y_parameter = MapAxis.from_dict(_y_parameter)

        initial = cast(list[float], d.pop("initial", UNSET))

        continuation = d.pop("continuation", UNSET)

        _figure = d.pop("figure", UNSET)
        figure: MapFigure | Unset
        if isinstance(_figure, Unset):
            figure = UNSET
        else:
            figure = check_map_figure(_figure)

        def _parse_attractors(data: object) -> AttractorOptions | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                attractors_type_1 = AttractorOptions.from_dict(data)

                return attractors_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("AttractorOptions | None | Unset", data)

        attractors = _parse_attractors(d.pop("attractors", UNSET))

        min_basin_fraction = d.pop("min_basin_fraction", UNSET)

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

        parameter_map_spec = cls(
            model=model,
            x_parameter=x_parameter,
            y_parameter=y_parameter,
            initial=initial,
            continuation=continuation,
            figure=figure,
            attractors=attractors,
            min_basin_fraction=min_basin_fraction,
            transient_periods=transient_periods,
            max_transient_periods=max_transient_periods,
            record_periods=record_periods,
            max_period=max_period,
            period_tolerance=period_tolerance,
            solver=solver,
        )

        return parameter_map_spec
