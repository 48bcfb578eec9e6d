//! Numerical continuation of periodic orbits (`POST /v1/continuations`): the request, its
//! validation, and the job that drives [`crate::continuation::Continuation`] one step per
//! pool task.

use std::ops::ControlFlow;
use std::time::Instant;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::simulation::{check_initial, run_trajectory, TrajectoryOptions};
use super::RunSettings;
use super::{run_task, Cancel, JobError, Limits, SweepParameter, WorkCounters};
use crate::analysis::Motion;
use crate::continuation::{
    parameter_name, parameter_value, Continuation, ContinuationStats, CurveKind, CurveSettings,
    Line, Settings, StartError,
};
use crate::model::{GearPair, Problems};
use crate::solve::{SolverMethod, SolverSettings};

/// Largest `max_period`: every line carries up to that many Poincaré points.
pub const MAX_CONTINUATION_PERIOD: u32 = 64;
/// Transient and recorded periods of the simulation that finds the starting orbit.
const START_TRANSIENT_PERIODS: u64 = 1000;
const START_RECORD_PERIODS: u64 = 128;
/// Work estimate per point for validation, in runs of `P^p`: a corrector of three to five
/// iterations of three runs (the orbit and the parameter difference), with the odd retry and
/// location. The job itself stops at `max_work` periods whatever the estimate.
const EVALUATIONS_PER_POINT: u64 = 30;

/// A two-parameter curve to follow from the first bifurcation of its kind on the branch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    /// `period-doubling`, `fold` or `grazing`.
    pub kind: CurveKind,
    /// The second parameter; its value in `model` must lie in `[start, stop]` (the curve
    /// starts there).
    pub parameter: SweepParameter,
    /// The range of the second parameter the curve may not leave (ends in any order).
    pub start: f64,
    pub stop: f64,
}

/// `POST /v1/continuations`: follow a periodic orbit of the Poincaré map in one parameter
/// (and, with `curve`, one of its bifurcations in two).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ContinuationSpec {
    /// The gear pair at which the other parameters stay: the dimensionless model (defaults to
    /// the paper preset) or a physical pair (`"kind": "physical"`).
    #[schema(value_type = crate::model::physical::AnyModel)]
    pub model: GearPair,
    /// The parameter followed. Default `omega`.
    pub parameter: SweepParameter,
    /// Where the branch starts; it heads towards `stop`. Default 0.7.
    pub start: f64,
    /// No branch leaves the range between `start` and `stop`. Default 1.9.
    pub stop: f64,
    /// A state `[x, v]` on or near the orbit at `start`. Default: the end of a converged
    /// simulation at `start` from `[0, 0]` (1000 transient periods).
    pub initial: Option<[f64; 2]>,
    /// The orbit's period in mesh periods, 1 ≤ period ≤ max_period. Default: detected by
    /// that simulation (from `initial` when given).
    pub period: Option<u32>,
    /// Initial arclength step (in the units of (x, v, parameter)). Default 0.01.
    pub step: f64,
    /// Smallest step; a corrector failing at it ends the branch. Default 1e-6.
    pub min_step: f64,
    /// Largest step. Default 0.05.
    pub max_step: f64,
    /// Points over all branches and curves, ≥ 1. Default 2000.
    pub max_points: u64,
    /// Newton's tolerance on |P^p(y) − y| (and the critical condition), 1e-14 ≤ tolerance
    /// ≤ 1e-3. Default 1e-10 (the exact solver is accurate to rounding; with dopri5 keep
    /// it above its rtol).
    pub tolerance: f64,
    /// The integrator. Default `exact`; `dopri5` where the stiffness has no closed form.
    pub solver: SolverSettings,
    /// At a period doubling, also follow the period-2p branch born there, recursively up to
    /// `max_period`. Default true.
    pub branch_switching: bool,
    /// Largest period followed (and looked for by the start simulation), 1 ≤ max_period ≤ 64.
    /// Default 16.
    pub max_period: u32,
    /// Two-parameter continuation of the first bifurcation of `curve.kind` met on the branch.
    pub curve: Option<CurveSpec>,
}

impl Default for ContinuationSpec {
    fn default() -> Self {
        ContinuationSpec {
            model: GearPair::default(),
            parameter: SweepParameter::Omega,
            start: 0.7,
            stop: 1.9,
            initial: None,
            period: None,
            step: 0.01,
            min_step: 1e-6,
            max_step: 0.05,
            max_points: 2000,
            tolerance: 1e-10,
            solver: SolverSettings {
                method: SolverMethod::Exact,
                ..SolverSettings::default()
            },
            branch_switching: true,
            max_period: 16,
            curve: None,
        }
    }
}

/// The end of a continuation (the `done` line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct ContinuationSummary {
    /// Branches started (ids 0 … branches − 1).
    pub branches: u32,
    /// Two-parameter curves started.
    pub curves: u32,
    /// Point and curve-point lines.
    pub points: u64,
    /// Bifurcation lines.
    pub bifurcations: u64,
    /// Work counters.
    pub stats: ContinuationStats,
    /// Wall time, milliseconds.
    pub elapsed_ms: f64,
}

impl ContinuationSpec {
    fn start_settings(&self) -> RunSettings {
        RunSettings {
            transient_periods: START_TRANSIENT_PERIODS,
            record_periods: START_RECORD_PERIODS,
            max_period: self.max_period,
            period_tolerance: 1e-7,
            solver: self.solver,
            // The start run is long already; no extension (converged labels) on top.
            max_transient_periods: START_TRANSIENT_PERIODS,
        }
    }

    /// Periods integrated per continuation point at most (an estimate).
    fn work_per_point(&self) -> u64 {
        EVALUATIONS_PER_POINT
            * if self.curve.is_some() { 3 } else { 1 }
            * u64::from(self.max_period)
    }

    /// The estimated work of the whole continuation, periods.
    pub fn work(&self) -> u64 {
        self.max_points
            .saturating_mul(self.work_per_point())
            .saturating_add(START_TRANSIENT_PERIODS + START_RECORD_PERIODS)
    }

    /// Checks the request (no physics: cheap enough for the async side).
    pub fn validate(&self, limits: &Limits) -> Result<(), JobError> {
        if let Some((dimensionless, _)) = super::physical::dimensionless_continuation(self)? {
            return dimensionless.validate(limits);
        }
        self.prepare(limits).map(|_| ())
    }

    fn check_parameter_range(
        base: &GearPair,
        parameter: SweepParameter,
        fields: [(&str, f64); 2],
        parameter_field: &str,
        problems: &mut Problems,
    ) {
        for (field, value) in fields {
            if !value.is_finite() {
                problems.push(field, format!("must be a finite number, got {value}"));
                continue;
            }
            match parameter.apply(base, value) {
                None => {
                    problems.push(
                        parameter_field,
                        "this parameter belongs to the rectangular stiffness; model.stiffness.kind is not rectangular",
                    );
                    return;
                }
                Some(m) => {
                    let mut p = Problems::default();
                    m.validate("model", &mut p);
                    for e in p.0 {
                        problems.push(
                            field,
                            format!("gives an invalid model: {} {}", e.field, e.message),
                        );
                    }
                }
            }
        }
    }

    /// Validates, then returns the model with a geometry-derived stiffness resolved.
    pub fn prepare(&self, limits: &Limits) -> Result<GearPair, JobError> {
        let mut problems = Problems::default();
        self.model.validate("model", &mut problems);
        if let Some(y) = self.initial {
            check_initial("initial", y, &mut problems);
        }
        if self.max_period == 0 || self.max_period > MAX_CONTINUATION_PERIOD {
            problems.push(
                "max_period",
                format!(
                    "must satisfy 1 ≤ max_period ≤ {MAX_CONTINUATION_PERIOD}, got {}",
                    self.max_period
                ),
            );
        }
        if let Some(p) = self.period {
            if p == 0 || p > self.max_period {
                problems.push(
                    "period",
                    format!(
                        "must satisfy 1 ≤ period ≤ max_period ({}), got {p}",
                        self.max_period
                    ),
                );
            }
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        for (field, v) in [
            ("step", self.step),
            ("min_step", self.min_step),
            ("max_step", self.max_step),
        ] {
            if !positive(v) || v > 10.0 {
                problems.push(field, format!("must satisfy 0 < {field} ≤ 10, got {v}"));
            }
        }
        if positive(self.min_step) && self.min_step < 1e-12 {
            problems.push(
                "min_step",
                format!("must be at least 1e-12, got {}", self.min_step),
            );
        }
        if !(self.min_step <= self.step && self.step <= self.max_step) {
            problems.push(
                "step",
                format!(
                    "must satisfy min_step ≤ step ≤ max_step, got {} ≤ {} ≤ {}",
                    self.min_step, self.step, self.max_step
                ),
            );
        }
        if self.max_points == 0 {
            problems.push("max_points", "must be at least 1");
        }
        if !(self.tolerance.is_finite() && (1e-14..=1e-3).contains(&self.tolerance)) {
            problems.push(
                "tolerance",
                format!(
                    "must satisfy 1e-14 ≤ tolerance ≤ 1e-3, got {}",
                    self.tolerance
                ),
            );
        }
        self.solver.validate("solver", &mut problems);
        if self.solver.method == SolverMethod::Exact
            && !self.model.stiffness.is_piecewise_constant()
        {
            problems.push(
                "solver.method",
                "the exact solver needs a stiffness that is piecewise constant in time \
                 (rectangular or constant); with a Fourier stiffness use dopri5",
            );
        }
        if self.start == self.stop {
            problems.push("stop", "must differ from start");
        }
        let base = if problems.is_empty() {
            self.model.resolved()?
        } else {
            self.model.clone()
        };
        Self::check_parameter_range(
            &base,
            self.parameter,
            [("start", self.start), ("stop", self.stop)],
            "parameter",
            &mut problems,
        );
        if let Some(c) = &self.curve {
            if c.parameter == self.parameter {
                problems.push(
                    "curve.parameter",
                    "must differ from parameter (the curve lies in the plane of both)",
                );
            }
            Self::check_parameter_range(
                &base,
                c.parameter,
                [("curve.start", c.start), ("curve.stop", c.stop)],
                "curve.parameter",
                &mut problems,
            );
            if let Some(v) = parameter_value(&base, c.parameter) {
                let (lo, hi) = (c.start.min(c.stop), c.start.max(c.stop));
                if !(lo <= v && v <= hi) {
                    problems.push(
                        "curve.start",
                        format!(
                            "the range [{lo}, {hi}] must contain the model's {} = {v}, where the curve starts",
                            parameter_name(c.parameter)
                        ),
                    );
                }
            }
        }
        problems.into_result()?;
        limits.check(
            "max_points",
            self.max_points,
            limits.max_sweep_points,
            "max_points",
        )?;
        let per_point = self.work_per_point();
        limits.check(
            "max_points",
            self.work(),
            limits.max_work,
            &format!(
                "the estimated work (max_points × max_period × {} periods)",
                per_point / u64::from(self.max_period.max(1))
            ),
        )?;
        Ok(base)
    }
}

/// Runs a continuation, handing each line to `emit` as it is produced. Every computation is
/// a pool task: the start simulation, then one task per stepper step.
pub fn continuation(
    spec: &ContinuationSpec,
    limits: &Limits,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
    mut emit: impl FnMut(Line) -> ControlFlow<()> + Send,
) -> Result<ContinuationSummary, JobError> {
    // speed_rpm / torque_nm: the continuation in Ω / fm, its lines converted back.
    if let Some((dimensionless, axes)) = super::physical::dimensionless_continuation(spec)? {
        let first = axes.iter().copied().find(|a| a.physical == spec.parameter);
        return run(&dimensionless, limits, pool, cancel, counters, |line| {
            emit(super::physical::physical_line(line, first, &axes))
        });
    }
    run(spec, limits, pool, cancel, counters, emit)
}

fn run(
    spec: &ContinuationSpec,
    limits: &Limits,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
    mut emit: impl FnMut(Line) -> ControlFlow<()> + Send,
) -> Result<ContinuationSummary, JobError> {
    let base = spec.prepare(limits)?;
    let started = Instant::now();
    let (initial, period) = match (spec.initial, spec.period) {
        (Some(y), Some(p)) => (y, p),
        (initial, period) => {
            let from = initial.unwrap_or([0.0, 0.0]);
            let model = spec.parameter.apply(&base, spec.start).expect("validated");
            let rs = spec.start_settings();
            let t = run_task(pool, cancel, || {
                run_trajectory(
                    &model.equation(),
                    &rs,
                    from,
                    TrajectoryOptions::default(),
                    cancel,
                )
            })?;
            counters.add(1, rs.periods());
            let detected = match t.motion {
                Motion::Periodic { period } => Some(period),
                _ => None,
            };
            let Some(p) = period.or(detected) else {
                let mut problems = Problems::default();
                problems.push(
                    "initial",
                    format!(
                        "the motion at {} = {} from [{}, {}] is {:?}, not periodic with a period ≤ \
                         max_period ({}): give the initial state and period of an orbit",
                        parameter_name(spec.parameter),
                        spec.start,
                        from[0],
                        from[1],
                        t.motion,
                        spec.max_period
                    ),
                );
                return Err(JobError::Invalid(problems));
            };
            (t.final_state, p)
        }
    };
    let settings = Settings {
        base,
        parameter: spec.parameter,
        start: spec.start,
        stop: spec.stop,
        initial,
        period,
        step: spec.step,
        min_step: spec.min_step,
        max_step: spec.max_step,
        max_points: spec.max_points,
        tolerance: spec.tolerance,
        solver: spec.solver,
        branch_switching: spec.branch_switching,
        max_period: spec.max_period,
        curve: spec.curve.map(|c| CurveSettings {
            kind: c.kind,
            parameter: c.parameter,
            range: [c.start, c.stop],
        }),
        max_work_periods: limits.max_work,
    };
    let mut stepper = Continuation::new(settings);
    let mut counted = ContinuationStats::default();
    while !stepper.is_finished() {
        let lines = run_task(pool, cancel, || {
            let poll = || cancel.is_cancelled();
            stepper.step(&poll).map_err(|e| match e {
                StartError::Cancelled => cancel.error(),
            })
        })?;
        let now = stepper.stats();
        counters.add(
            now.evaluations - counted.evaluations,
            now.periods - counted.periods,
        );
        counted = now;
        if cancel.is_cancelled() {
            return Err(cancel.error());
        }
        for line in lines {
            if emit(line).is_break() {
                cancel.cancel();
                return Err(JobError::Cancelled);
            }
        }
    }
    let totals = stepper.totals();
    Ok(ContinuationSummary {
        branches: totals.branches,
        curves: totals.curves,
        points: totals.points,
        bifurcations: totals.bifurcations,
        stats: totals.stats,
        elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}
