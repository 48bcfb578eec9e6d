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
    Line, Settings, Snapshot, StartError,
};
use crate::model::{DimensionlessModel, GearPair, Problems};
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
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ContinuationSummary {
    /// Branches started (ids 0 … branches − 1).
    pub branches: u32,
    /// Two-parameter curves started.
    pub curves: u32,
    /// Point and curve-point lines.
    pub points: u64,
    /// Bifurcation lines.
    pub bifurcations: u64,
    /// For a physical model: the dimensionless model it was resolved to, with k_m, m_e, ω_n,
    /// the mesh frequency in Hz and every conversion factor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dimensionless_model: Option<DimensionlessModel>,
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
        if let Some((dimensionless, _, _)) = super::physical::dimensionless_continuation(self)? {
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
        self.prepare_physical(limits).map(|(base, _)| base)
    }

    /// `prepare`, with the resolution of a physical model (its conversion) besides.
    pub fn prepare_physical(
        &self,
        limits: &Limits,
    ) -> Result<(GearPair, Option<DimensionlessModel>), JobError> {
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
        let (base, physical) = if problems.is_empty() {
            self.model.resolved_physical()?
        } else {
            (self.model.clone(), None)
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
        Ok((base, physical))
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
    let start = ContinuationStart::Find;
    continuation_from(spec, limits, start, pool, cancel, counters, |l, _| emit(l))
}

/// Where [`continuation_from`] starts.
#[derive(Debug, Clone)]
pub enum ContinuationStart {
    /// The spec's orbit, found by the start simulation unless `initial` and `period` give it.
    Find,
    /// An orbit found before (by [`continuation_start`]): its state and period.
    Orbit([f64; 2], u32),
    /// After the step a [`Continuation::snapshot`] of the same spec was taken at.
    Resume(Box<Snapshot>),
}

/// The first branch's orbit of `spec` (the start simulation, one pool task): a start that
/// is not a periodic orbit is an invalid request naming `initial`, found before any line.
pub fn continuation_start(
    spec: &ContinuationSpec,
    limits: &Limits,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
) -> Result<([f64; 2], u32), JobError> {
    // speed_rpm / torque_nm: the orbit of the continuation in Ω / fm (the same state).
    if let Some((dimensionless, _, _)) = super::physical::dimensionless_continuation(spec)? {
        return continuation_start(&dimensionless, limits, pool, cancel, counters);
    }
    let base = spec.prepare(limits)?;
    start_orbit(spec, &base, pool, cancel, counters)
}

/// [`continuation`] from `start`: from a snapshot (taken after a step of the same spec)
/// the start simulation and the steps before are not done again, and the work counters
/// count only the steps after it. The last line of each step is
/// handed to `emit` with the stepper as that step left it (to take a snapshot).
pub fn continuation_from(
    spec: &ContinuationSpec,
    limits: &Limits,
    start: ContinuationStart,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
    mut emit: impl FnMut(Line, Option<&Continuation>) -> ControlFlow<()> + Send,
) -> Result<ContinuationSummary, JobError> {
    // speed_rpm / torque_nm: the continuation in Ω / fm, its lines converted back (the
    // stepper, and so a snapshot, is the dimensionless one's).
    if let Some((dimensionless, axes, d)) = super::physical::dimensionless_continuation(spec)? {
        let first = axes.iter().copied().find(|a| a.physical == spec.parameter);
        let summary = run(
            &dimensionless,
            limits,
            start,
            pool,
            cancel,
            counters,
            |line, stepper| emit(super::physical::physical_line(line, first, &axes), stepper),
        )?;
        return Ok(ContinuationSummary {
            dimensionless_model: Some(d),
            ..summary
        });
    }
    run(spec, limits, start, pool, cancel, counters, emit)
}

fn run(
    spec: &ContinuationSpec,
    limits: &Limits,
    start: ContinuationStart,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
    mut emit: impl FnMut(Line, Option<&Continuation>) -> ControlFlow<()> + Send,
) -> Result<ContinuationSummary, JobError> {
    let (base, dimensionless_model) = spec.prepare_physical(limits)?;
    let started = Instant::now();
    let mut stepper = match start {
        ContinuationStart::Resume(snapshot) => {
            Continuation::resume(stepper_settings(spec, base, limits), *snapshot)
        }
        found_or_not => {
            let (initial, period) = match found_or_not {
                ContinuationStart::Orbit(y, p) => (y, p),
                _ => start_orbit(spec, &base, pool, cancel, counters)?,
            };
            let mut settings = stepper_settings(spec, base, limits);
            settings.initial = initial;
            settings.period = period;
            Continuation::new(settings)
        }
    };
    let mut counted = stepper.stats();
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
        let last = lines.len().saturating_sub(1);
        for (k, line) in lines.into_iter().enumerate() {
            if emit(line, (k == last).then_some(&stepper)).is_break() {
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
        dimensionless_model,
        stats: totals.stats,
        elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// The first branch's orbit: given, or found by the start simulation (one pool task).
fn start_orbit(
    spec: &ContinuationSpec,
    base: &GearPair,
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    counters: &WorkCounters,
) -> Result<([f64; 2], u32), JobError> {
    if let (Some(y), Some(p)) = (spec.initial, spec.period) {
        return Ok((y, p));
    }
    let from = spec.initial.unwrap_or([0.0, 0.0]);
    let model = spec.parameter.apply(base, spec.start).expect("validated");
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
    let Some(p) = spec.period.or(detected) else {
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
    Ok((t.final_state, p))
}

/// The stepper's settings for `spec` (the initial state and period still to be set).
fn stepper_settings(spec: &ContinuationSpec, base: GearPair, limits: &Limits) -> Settings {
    Settings {
        base,
        parameter: spec.parameter,
        start: spec.start,
        stop: spec.stop,
        initial: [0.0, 0.0],
        period: 1,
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jobs::SweepParameter;

    /// One step's lines (a step that produced none is not seen) and the stepper's snapshot
    /// after it, as stored.
    struct Step {
        lines: Vec<Line>,
        snapshot: String,
    }

    fn uninterrupted(spec: &ContinuationSpec) -> (Vec<Step>, ContinuationSummary) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let mut steps = Vec::new();
        let mut lines = Vec::new();
        let summary = continuation_from(
            spec,
            &Limits::default(),
            ContinuationStart::Find,
            &pool,
            &Cancel::new(),
            &WorkCounters::default(),
            |l, stepper| {
                lines.push(l);
                if let Some(c) = stepper {
                    steps.push(Step {
                        lines: std::mem::take(&mut lines),
                        snapshot: serde_json::to_string(&c.snapshot()).unwrap(),
                    });
                }
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        assert!(
            lines.is_empty(),
            "every step's last line carries the stepper"
        );
        (steps, summary)
    }

    /// From every step's snapshot (through its JSON), a resumed stepper's next steps give
    /// the lines and the snapshot the uninterrupted stepper gave, and from the last one it
    /// ends with the same totals. Returns the snapshots, to check what they covered.
    fn every_snapshot_resumes_exactly(spec: &ContinuationSpec) -> Vec<serde_json::Value> {
        let limits = Limits::default();
        let (steps, summary) = uninterrupted(spec);
        assert!(steps.len() > 10, "{} steps", steps.len());
        let settings = || stepper_settings(spec, spec.prepare(&limits).unwrap(), &limits);
        for (k, step) in steps.iter().enumerate() {
            let snapshot: Snapshot = serde_json::from_str(&step.snapshot).unwrap();
            let mut c = Continuation::resume(settings(), snapshot);
            let mut lines = Vec::new();
            while lines.is_empty() && !c.is_finished() {
                lines = c.step(&|| false).unwrap();
            }
            match steps.get(k + 1) {
                Some(next) => {
                    assert_eq!(lines, next.lines, "the step after step {k}");
                    let again = serde_json::to_string(&c.snapshot()).unwrap();
                    assert_eq!(again, next.snapshot, "the snapshot after step {}", k + 1);
                }
                None => {
                    assert!(lines.is_empty() && c.is_finished());
                    let t = c.totals();
                    assert_eq!(
                        (t.branches, t.curves, t.points, t.bifurcations, t.stats),
                        (
                            summary.branches,
                            summary.curves,
                            summary.points,
                            summary.bifurcations,
                            summary.stats
                        )
                    );
                }
            }
        }
        steps
            .iter()
            .map(|s| serde_json::from_str(&s.snapshot).unwrap())
            .collect()
    }

    fn has(snapshots: &[serde_json::Value], what: impl Fn(&serde_json::Value) -> bool) -> bool {
        snapshots.iter().any(what)
    }

    fn non_empty(v: &serde_json::Value, field: &str) -> bool {
        v[field].as_array().is_some_and(|a| !a.is_empty())
    }

    #[test]
    fn a_branch_switching_tree_resumes_exactly_from_every_step() {
        // The paper preset's period-1 orbit from Ω = 0.7: period doublings (branch switching
        // up to period 4, reconnections), folds and grazings.
        let spec = ContinuationSpec {
            max_period: 4,
            max_points: 300,
            ..ContinuationSpec::default()
        };
        let snapshots = every_snapshot_resumes_exactly(&spec);
        // The snapshots covered the held line, queued branches and reconnections.
        assert!(has(&snapshots, |s| s["track_held"] == true));
        assert!(has(&snapshots, |s| non_empty(s, "queue")));
        assert!(has(&snapshots, |s| non_empty(s, "merges")));
        assert!(has(&snapshots, |s| non_empty(&s["track"], "pending")));
    }

    #[test]
    fn a_two_parameter_curve_resumes_exactly_from_every_step() {
        let spec = ContinuationSpec {
            start: 1.75,
            stop: 1.70,
            max_period: 1,
            step: 0.001,
            max_step: 0.001,
            max_points: 120,
            curve: Some(CurveSpec {
                kind: CurveKind::PeriodDoubling,
                parameter: SweepParameter::Zeta,
                start: 0.015,
                stop: 0.03,
            }),
            ..ContinuationSpec::default()
        };
        let snapshots = every_snapshot_resumes_exactly(&spec);
        assert!(has(&snapshots, |s| non_empty(s, "curve_queue")));
        assert!(has(&snapshots, |s| s["curve_condition"].is_string()));
    }
}
