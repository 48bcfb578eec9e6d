from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from typing_extensions import Self

from attrs import define as _attrs_define

from ..models.sweep_parameter import SweepParameter, check_sweep_parameter
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.curve_spec import CurveSpec
    from ..models.gear_pair import GearPair
    from ..models.physical_gear_pair import PhysicalGearPair
    from ..models.solver_settings import SolverSettings


T = TypeVar("T", bound="ContinuationSpec")


@_attrs_define
class ContinuationSpec:
    """`POST /v1/continuations`: follow a periodic orbit of the Poincaré map in one parameter
    (and, with `curve`, one of its bifurcations in two).

        Attributes:
            model (GearPair | PhysicalGearPair | Unset): The gear pair: the dimensionless model (without `kind`, which the
                service also accepts as `"kind": "dimensionless"`; every field defaults to the paper preset) or a physical pair
                (`"kind": "physical"`: geometry, inertias in kg·m², torque in N·m, speed in rpm, backlash and transmission error
                in µm), resolved once per request to its dimensionless model.
            parameter (SweepParameter | Unset): The parameter a sweep varies. Default: 'omega'.
            start (float | Unset): Where the branch starts; it heads towards `stop`. Default 0.7. Default: 0.7.
            stop (float | Unset): No branch leaves the range between `start` and `stop`. Default 1.9. Default: 1.9.
            initial (list[float] | None | Unset): A state `[x, v]` on or near the orbit at `start`. Default: the end of a
                converged
                simulation at `start` from `[0, 0]` (1000 transient periods).
            period (int | None | Unset): The orbit's period in mesh periods, 1 ≤ period ≤ max_period. Default: detected by
                that simulation (from `initial` when given).
            step (float | Unset): Initial arclength step (in the units of (x, v, parameter)). Default 0.01. Default: 0.01.
            min_step (float | Unset): Smallest step; a corrector failing at it ends the branch. Default 1e-6. Default:
                1e-06.
            max_step (float | Unset): Largest step. Default 0.05. Default: 0.05.
            max_points (int | Unset): Points over all branches and curves, ≥ 1. Default 2000. Default: 2000.
            tolerance (float | Unset): Newton's tolerance on |P^p(y) − y| (and the critical condition), 1e-14 ≤ tolerance
                ≤ 1e-3. Default 1e-10 (the exact solver is accurate to rounding; with dopri5 keep
                it above its rtol). Default: 1e-10.
            solver (SolverSettings | Unset): The integrator and its tolerances.
            branch_switching (bool | Unset): At a period doubling, also follow the period-2p branch born there, recursively
                up to
                `max_period`. Default true. Default: True.
            max_period (int | Unset): Largest period followed (and looked for by the start simulation), 1 ≤ max_period ≤ 64.
                Default 16. Default: 16.
            curve (CurveSpec | None | Unset):
    """

    model: GearPair | PhysicalGearPair | Unset = UNSET
    parameter: SweepParameter | Unset = "omega"
    start: float | Unset = 0.7
    stop: float | Unset = 1.9
    initial: list[float] | None | Unset = UNSET
    period: int | None | Unset = UNSET
    step: float | Unset = 0.01
    min_step: float | Unset = 1e-06
    max_step: float | Unset = 0.05
    max_points: int | Unset = 2000
    tolerance: float | Unset = 1e-10
    solver: SolverSettings | Unset = UNSET
    branch_switching: bool | Unset = True
    max_period: int | Unset = 16
    curve: CurveSpec | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.curve_spec import CurveSpec
        from ..models.gear_pair import GearPair

        model: dict[str, Any] | Unset
        if isinstance(self.model, Unset):
            model = UNSET
        elif isinstance(self.model, GearPair):
            model = self.model.to_dict()
        else:
            model = self.model.to_dict()

        parameter: str | Unset = UNSET
        if not isinstance(self.parameter, Unset):
            parameter = self.parameter

        start = self.start

        stop = self.stop

        initial: list[float] | None | Unset
        if isinstance(self.initial, Unset):
            initial = UNSET
        elif isinstance(self.initial, list):
            initial = self.initial

        else:
            initial = self.initial

        period: int | None | Unset
        if isinstance(self.period, Unset):
            period = UNSET
        else:
            period = self.period

        step = self.step

        min_step = self.min_step

        max_step = self.max_step

        max_points = self.max_points

        tolerance = self.tolerance

        solver: dict[str, Any] | Unset = UNSET
        if not isinstance(self.solver, Unset):
            solver = self.solver.to_dict()

        branch_switching = self.branch_switching

        max_period = self.max_period

        curve: dict[str, Any] | None | Unset
        if isinstance(self.curve, Unset):
            curve = UNSET
        elif isinstance(self.curve, CurveSpec):
            curve = self.curve.to_dict()
        else:
            curve = self.curve

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if model is not UNSET:
            field_dict["model"] = model
        if parameter is not UNSET:
            field_dict["parameter"] = parameter
        if start is not UNSET:
            field_dict["start"] = start
        if stop is not UNSET:
            field_dict["stop"] = stop
        if initial is not UNSET:
            field_dict["initial"] = initial
        if period is not UNSET:
            field_dict["period"] = period
        if step is not UNSET:
            field_dict["step"] = step
        if min_step is not UNSET:
            field_dict["min_step"] = min_step
        if max_step is not UNSET:
            field_dict["max_step"] = max_step
        if max_points is not UNSET:
            field_dict["max_points"] = max_points
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance
        if solver is not UNSET:
            field_dict["solver"] = solver
        if branch_switching is not UNSET:
            field_dict["branch_switching"] = branch_switching
        if max_period is not UNSET:
            field_dict["max_period"] = max_period
        if curve is not UNSET:
            field_dict["curve"] = curve

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.curve_spec import CurveSpec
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

        _parameter = d.pop("parameter", UNSET)
        parameter: SweepParameter | Unset
        if isinstance(_parameter, Unset):
            parameter = UNSET
        else:
            parameter = check_sweep_parameter(_parameter)

        start = d.pop("start", UNSET)

        stop = d.pop("stop", UNSET)

        def _parse_initial(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                initial_type_0 = cast(list[float], data)

                return initial_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("list[float] | None | Unset", data)

        initial = _parse_initial(d.pop("initial", UNSET))

        def _parse_period(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast("int | None | Unset", data)

        period = _parse_period(d.pop("period", UNSET))

        step = d.pop("step", UNSET)

        min_step = d.pop("min_step", UNSET)

        max_step = d.pop("max_step", UNSET)

        max_points = d.pop("max_points", UNSET)

        tolerance = d.pop("tolerance", UNSET)

        _solver = d.pop("solver", UNSET)
        solver: SolverSettings | Unset
        if isinstance(_solver, Unset):
            solver = UNSET
        else:
            solver = SolverSettings.from_dict(_solver)

        branch_switching = d.pop("branch_switching", UNSET)

        max_period = d.pop("max_period", UNSET)

        def _parse_curve(data: object) -> CurveSpec | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                curve_type_1 = CurveSpec.from_dict(data)

                return curve_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast("CurveSpec | None | Unset", data)

        curve = _parse_curve(d.pop("curve", UNSET))

        continuation_spec = cls(
            model=model,
            parameter=parameter,
            start=start,
            stop=stop,
            initial=initial,
            period=period,
            step=step,
            min_step=min_step,
            max_step=max_step,
            max_points=max_points,
            tolerance=tolerance,
            solver=solver,
            branch_switching=branch_switching,
            max_period=max_period,
            curve=curve,
        )

        return continuation_spec
