//! Numerical continuation of periodic orbits of the Poincaré map `P` (state at τ = nT) and of
//! their bifurcations, in one and two parameters. Pure numerics: no HTTP, no threads.
//!
//! - **Branches**: pseudo-arclength continuation of the fixed points of `P^p` in
//!   `u = (x, v, λ)`: Newton on `P^p(y; λ) − y = 0` plus the arclength condition, with the
//!   exact Jacobian of `P^p` in the state (the monodromy matrix from the solver's variational
//!   equation) and a central difference in the parameter. Stable and unstable orbits alike.
//! - **Step control** from the corrector: few iterations grow the step, many (or a failure,
//!   or a sharp turn of the tangent) shrink it, down to `min_step`, below which the branch
//!   ends (a non-smooth event the corrector cannot pass).
//! - **Bifurcations** are detected as sign changes of test functions between two points and
//!   located by the Illinois method on the arclength of that step (every trial point is
//!   corrected back onto the branch): `det(M + I)` (period doubling, μ = −1), `det(M − I)`
//!   with the parameter component of the tangent changing sign (fold, μ = +1 and the branch
//!   turns), `det M − 1` of a complex pair (Neimark–Sacker; impossible with ζ > 0, since
//!   `det M = e^{−2ζpT}`), and `x_min ∓ 1`, `x_max − 1` (grazing: the impact state changes).
//! - **Branch switching** at a period doubling: the period-2p branch leaves the bifurcation
//!   point along the critical eigenvector (a pitchfork of `P^{2p}`); it is followed until it
//!   leaves the range or reconnects with the period-p branch (another period doubling).
//! - **Two-parameter curves**: `(x, v, λ₁, λ₂)` with `P^p(y) − y = 0` and the critical
//!   condition (`det(M ± I) = 0` or the grazing condition) solved together, followed both ways
//!   from the first bifurcation of the kind met on the branch; the other test functions along
//!   the curve locate codimension-two points.
//!
//! [`Continuation`] is a resumable stepper: each [`Continuation::step`] does one
//! predictor–corrector step, one bifurcation location or one branch start, and returns the
//! lines it produced, so that a scheduler can interleave it with other work.

mod linalg;
mod orbit;
mod snapshot;

pub use orbit::{evaluate, EvalError, OrbitEval};
use snapshot::bits;
pub use snapshot::Snapshot;

use std::collections::{BTreeMap, VecDeque};

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::analysis::{eigenvalues_2x2, Complex, ImpactState};
use crate::jobs::SweepParameter;
use crate::model::{GearEquation, GearPair};
use crate::solve::{RunLimits, SolverMethod, SolverSettings, SolverStats};
use linalg::{dot, norm, solve};

/// Newton iterations of one correction.
const MAX_ITERATIONS: u32 = 8;
/// Iterations of the Illinois method locating one bifurcation.
const MAX_LOCATION_ITERATIONS: u32 = 80;
/// Smallest cosine between consecutive tangents (a sharper turn shrinks the step).
const MIN_TANGENT_COSINE: f64 = 0.95;
/// |x| or |v| of an orbit point above this ends the branch as unbounded.
const STATE_BOUND: f64 = 1e3;

/// The kind of a two-parameter curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CurveKind {
    PeriodDoubling,
    Fold,
    Grazing,
}

/// What to follow in two parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSettings {
    pub kind: CurveKind,
    pub parameter: SweepParameter,
    /// The range of the second parameter, ends in any order.
    pub range: [f64; 2],
}

/// Everything the stepper needs; the jobs layer fills it from a request (the initial state
/// and period already found).
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The model at which the other parameters stay (geometry stiffness resolved).
    pub base: GearPair,
    pub parameter: SweepParameter,
    /// Where the first branch starts (its first point is at `start`) and the direction it
    /// takes (towards `stop`); no branch leaves `[min, max]` of the two.
    pub start: f64,
    pub stop: f64,
    /// A state on or near the orbit at `start`, and the orbit's period in mesh periods.
    pub initial: [f64; 2],
    pub period: u32,
    pub step: f64,
    pub min_step: f64,
    pub max_step: f64,
    /// Points over all branches and curves.
    pub max_points: u64,
    /// Newton stops when every residual component is at most this.
    pub tolerance: f64,
    pub solver: SolverSettings,
    pub branch_switching: bool,
    pub max_period: u32,
    pub curve: Option<CurveSettings>,
    /// Mesh periods the whole continuation may integrate; past it every branch ends.
    pub max_work_periods: u64,
}

/// The JSON name of a parameter (`omega`, `zeta`, …).
pub fn parameter_name(p: SweepParameter) -> String {
    serde_json::to_value(p)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

/// One point of a branch (a `point` line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BranchPoint {
    pub branch: u32,
    /// Position on the branch, from 0.
    pub index: u64,
    /// The parameter's value.
    pub value: f64,
    /// The orbit's period in mesh periods.
    pub period: u32,
    /// The orbit's p Poincaré points `[x, v]`, in time order.
    pub poincare: Vec<[f64; 2]>,
    /// All Floquet multipliers inside the unit circle.
    pub stable: bool,
    /// Eigenvalues of the monodromy matrix over p periods, largest modulus first.
    pub floquet_multipliers: Vec<Complex>,
    /// Exact extremes of x over the orbit.
    pub x_min: f64,
    pub x_max: f64,
    pub impact: ImpactState,
}

/// A located bifurcation (a `bifurcation` line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Bifurcation {
    /// The branch it was found on (for a curve: the curve's id).
    pub branch: u32,
    /// `period-doubling`, `fold`, `neimark-sacker`, `grazing`; on a two-parameter curve a
    /// codimension-two point names both kinds, `period-doubling+grazing`.
    pub kind: String,
    /// The first parameter's value.
    pub value: f64,
    /// On a two-parameter curve: both parameters by name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<BTreeMap<String, f64>>,
    pub period: u32,
    pub poincare: Vec<[f64; 2]>,
    pub floquet_multipliers: Vec<Complex>,
    pub x_min: f64,
    pub x_max: f64,
    /// What happens there, in words.
    pub detail: String,
    /// Grazing: the impact state on the side the branch came from, and on the other side.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_before: Option<ImpactState>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impact_after: Option<ImpactState>,
    /// Period doubling with branch switching: the branch that follows the period-2p orbit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub new_branch: Option<u32>,
    /// Arclength bracket left when the location stopped (≥ the error in the parameter).
    pub accuracy: f64,
}

/// Why a branch or a curve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum EndReason {
    /// A parameter left its range.
    LeftRange,
    /// The orbit became unbounded.
    Unbounded,
    /// The corrector failed at `min_step` (a non-smooth event it cannot pass, or a
    /// singular point).
    StepTooSmall,
    /// A period-2p branch met its period-p branch again (at another period doubling).
    Reconnected,
    /// The branch came back to its first orbit: it is a closed curve, followed once.
    ClosedLoop,
    /// The same period-2p branch was already followed from its other end.
    AlreadyFollowed,
    /// `max_points` was reached.
    MaxPoints,
    /// The work bound of the request was reached.
    WorkLimit,
    /// The branch's bifurcation starts the two-parameter curve instead.
    CurveStarted,
    /// No bifurcation of the curve's kind was met: there is no curve to follow.
    NoCurveStart,
    /// Newton's method found no period-p orbit from the initial state at `start` (or the
    /// orbit there has a multiplier at +1): there is no branch to follow.
    NoOrbit,
}

/// The end of a branch (a `branch-end` line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BranchEnd {
    pub branch: u32,
    /// For a curve's end: the curve's id (`branch` is then its branch of origin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub curve: Option<u32>,
    pub reason: EndReason,
    /// The first parameter's value at the last point.
    pub value: f64,
    pub detail: String,
}

/// One point of a two-parameter curve (a `curve-point` line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CurvePoint {
    pub curve: u32,
    pub index: u64,
    pub kind: CurveKind,
    /// Both parameters by name.
    pub values: BTreeMap<String, f64>,
    pub period: u32,
    pub poincare: Vec<[f64; 2]>,
    pub floquet_multipliers: Vec<Complex>,
    pub x_min: f64,
    pub x_max: f64,
}

/// One output line.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    Point(BranchPoint),
    Bifurcation(Bifurcation),
    BranchEnd(BranchEnd),
    CurvePoint(CurvePoint),
}

impl Line {
    /// The NDJSON `type` of the line.
    pub fn kind(&self) -> &'static str {
        match self {
            Line::Point(_) => "point",
            Line::Bifurcation(_) => "bifurcation",
            Line::BranchEnd(_) => "branch-end",
            Line::CurvePoint(_) => "curve-point",
        }
    }
}

/// Work done so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ContinuationStats {
    /// Runs of `P^p` (each one trajectory of p periods with its variational equation).
    pub evaluations: u64,
    /// Mesh periods integrated.
    pub periods: u64,
    /// Newton corrections that converged, and that failed (a smaller step followed).
    pub corrections: u64,
    pub failed_corrections: u64,
    #[serde(flatten)]
    pub solver: SolverStats,
}

/// Why the stepper stopped with an error (a start that finds no orbit is not one: it ends
/// branch 0 with [`EndReason::NoOrbit`]).
#[derive(Debug, Clone, PartialEq)]
pub enum StartError {
    Cancelled,
}

/// A test function whose zero marks a bifurcation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Test {
    PeriodDoubling,
    Fold,
    NeimarkSacker,
    /// 0: x_min = 1, 1: x_min = −1, 2: x_max = 1.
    Grazing(usize),
}

impl Test {
    const ALL: [Test; 6] = [
        Test::PeriodDoubling,
        Test::Fold,
        Test::NeimarkSacker,
        Test::Grazing(0),
        Test::Grazing(1),
        Test::Grazing(2),
    ];

    fn value(self, o: &OrbitEval) -> f64 {
        match self {
            Test::PeriodDoubling => o.period_doubling_test(),
            Test::Fold => o.fold_test(),
            Test::NeimarkSacker => o.neimark_sacker_test().unwrap_or(f64::NAN),
            Test::Grazing(k) => o.grazing_tests()[k],
        }
    }

    fn name(self) -> &'static str {
        match self {
            Test::PeriodDoubling => "period-doubling",
            Test::Fold => "fold",
            Test::NeimarkSacker => "neimark-sacker",
            Test::Grazing(_) => "grazing",
        }
    }

    fn same_kind(self, k: CurveKind) -> bool {
        matches!(
            (self, k),
            (Test::PeriodDoubling, CurveKind::PeriodDoubling)
                | (Test::Fold, CurveKind::Fold)
                | (Test::Grazing(_), CurveKind::Grazing)
        )
    }
}

fn grazing_words(k: usize) -> &'static str {
    match k {
        0 => "x_min reaches 1: the teeth start (or stop) separating",
        1 => "x_min reaches −1: back-side impacts start (or stop)",
        _ => "x_max reaches 1: drive-side contact starts (or stops)",
    }
}

/// What the corrector solves: the fixed points of `P^p` in one parameter, or a
/// bifurcation curve in two.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum System {
    Branch { period: u64 },
    Curve { period: u64, condition: Test },
}

impl System {
    fn period(self) -> u64 {
        match self {
            System::Branch { period } | System::Curve { period, .. } => period,
        }
    }
}

/// `F(u)`, its Jacobian (`dim − 1` rows) and the orbit at `u`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Eval {
    #[serde(with = "bits")]
    f: Vec<f64>,
    #[serde(with = "bits")]
    j: Vec<Vec<f64>>,
    orbit: OrbitEval,
}

#[derive(Debug)]
enum CorrectError {
    Eval(EvalError),
    Singular,
    NoConvergence,
}

/// A point on a branch or curve with its tangent.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Node {
    #[serde(with = "bits")]
    u: Vec<f64>,
    #[serde(with = "bits")]
    t: Vec<f64>,
    eval: Eval,
}

/// A sign change waiting to be located: between `from` and the point `h` further along
/// `from.t`.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Pending {
    test: Test,
    from: Node,
    #[serde(with = "bits")]
    h: f64,
    #[serde(with = "bits")]
    f_from: f64,
    #[serde(with = "bits")]
    f_to: f64,
    impact_from: ImpactState,
    impact_to: ImpactState,
}

/// A branch or a curve being followed.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Track {
    /// Branch id; for a curve its branch of origin.
    branch: u32,
    curve: Option<u32>,
    system: System,
    node: Node,
    #[serde(with = "bits")]
    h: f64,
    index: u64,
    /// A branch born at a period doubling of a period-q branch: `y − P^q(y)` at the last
    /// point, whose flip marks the reconnection with the period-q orbit.
    #[serde(with = "bits")]
    partner: Option<(u64, [f64; 2])>,
    pending: VecDeque<Pending>,
    /// The line of the last point, held back while the bifurcations before it are located.
    /// (A snapshot keeps only whether there is one: it is the track's point line.)
    #[serde(skip)]
    held: Option<Line>,
    /// The first point's orbit (every Poincaré point with the parameters) and the largest
    /// distance reached from it: coming back to any of its points closes the loop.
    #[serde(with = "bits")]
    origin: Vec<Vec<f64>>,
    #[serde(with = "bits")]
    farthest: f64,
}

/// A period-2p branch to start from a located period doubling.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Queued {
    branch: u32,
    period: u64,
    /// The period-doubling point `(x, v, λ)` and the critical eigenvector.
    #[serde(with = "bits")]
    at: Vec<f64>,
    #[serde(with = "bits")]
    eigenvector: [f64; 2],
    #[serde(with = "bits")]
    cycle: Vec<[f64; 2]>,
}

/// A reconnection seen: the period-q orbit's points where a 2q branch came back.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Merge {
    period: u64,
    #[serde(with = "bits")]
    value: f64,
    #[serde(with = "bits")]
    cycle: Vec<[f64; 2]>,
}

/// The continuation, one [`step`](Continuation::step) at a time. `Send`, owns all its state.
#[derive(Debug)]
pub struct Continuation {
    settings: Settings,
    lo: f64,
    hi: f64,
    fd_step: f64,
    stats: ContinuationStats,
    started: bool,
    track: Option<Track>,
    queue: VecDeque<Queued>,
    merges: Vec<Merge>,
    /// Curves still to start: (id, start node, branch of origin).
    curve_queue: VecDeque<(u32, Node, u32)>,
    curve_started: bool,
    /// The critical condition of the curve, once its start was found.
    curve_condition: Option<Test>,
    next_branch: u32,
    next_curve: u32,
    points: u64,
    bifurcations: u64,
    finished: bool,
}

/// Counts of what was produced (the `done` line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct Totals {
    pub branches: u32,
    pub curves: u32,
    pub points: u64,
    pub bifurcations: u64,
    pub stats: ContinuationStats,
}

impl Continuation {
    pub fn new(settings: Settings) -> Continuation {
        let (lo, hi) = if settings.start <= settings.stop {
            (settings.start, settings.stop)
        } else {
            (settings.stop, settings.start)
        };
        // The parameter derivative is a central difference: the exact solver is accurate to
        // rounding, so a small step; dopri5 carries its tolerance, so a larger one.
        let fd_step = match settings.solver.method {
            SolverMethod::Exact => 1e-7,
            SolverMethod::Dopri5 => settings
                .solver
                .rtol
                .max(settings.solver.atol)
                .sqrt()
                .max(1e-7),
        };
        Continuation {
            settings,
            lo,
            hi,
            fd_step,
            stats: ContinuationStats::default(),
            started: false,
            track: None,
            queue: VecDeque::new(),
            merges: Vec::new(),
            curve_queue: VecDeque::new(),
            curve_started: false,
            curve_condition: None,
            next_branch: 0,
            next_curve: 0,
            points: 0,
            bifurcations: 0,
            finished: false,
        }
    }

    pub fn is_finished(&self) -> bool {
        self.finished
    }

    pub fn stats(&self) -> ContinuationStats {
        self.stats
    }

    pub fn totals(&self) -> Totals {
        Totals {
            branches: self.next_branch,
            curves: self.next_curve,
            points: self.points,
            bifurcations: self.bifurcations,
            stats: self.stats,
        }
    }

    /// The state after the last step, for [`resume`](Self::resume).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            initial: self.settings.initial,
            period: self.settings.period,
            stats: self.stats,
            started: self.started,
            track: self.track.clone(),
            queue: self.queue.clone(),
            merges: self.merges.clone(),
            curve_queue: self.curve_queue.clone(),
            track_held: self.track.as_ref().is_some_and(|t| t.held.is_some()),
            curve_started: self.curve_started,
            curve_condition: self.curve_condition,
            next_branch: self.next_branch,
            next_curve: self.next_curve,
            points: self.points,
            bifurcations: self.bifurcations,
            finished: self.finished,
        }
    }

    /// The stepper as it was at `snapshot`, taken with the same settings (apart from the
    /// initial state and period, which the snapshot carries): its next step computes what
    /// the uninterrupted stepper's next step did.
    pub fn resume(mut settings: Settings, snapshot: Snapshot) -> Continuation {
        settings.initial = snapshot.initial;
        settings.period = snapshot.period;
        let mut c = Continuation::new(settings);
        c.stats = snapshot.stats;
        c.started = snapshot.started;
        c.track = snapshot.track;
        c.queue = snapshot.queue;
        c.merges = snapshot.merges;
        c.curve_queue = snapshot.curve_queue;
        c.curve_started = snapshot.curve_started;
        c.curve_condition = snapshot.curve_condition;
        c.next_branch = snapshot.next_branch;
        c.next_curve = snapshot.next_curve;
        c.points = snapshot.points;
        c.bifurcations = snapshot.bifurcations;
        c.finished = snapshot.finished;
        if snapshot.track_held {
            // The held line is the track's last point line (nothing moves the track's node
            // while its bifurcations are located).
            if let Some(mut t) = c.track.take() {
                t.held = Some(c.point_line(&t));
                c.track = Some(t);
            }
        }
        c
    }

    /// The initial state and period of the first branch (found by the start simulation,
    /// or given).
    pub fn start_orbit(&self) -> ([f64; 2], u32) {
        (self.settings.initial, self.settings.period)
    }

    /// One unit of work: the first point, one predictor–corrector step, one bifurcation
    /// location, or the start of a queued branch or curve. Returns the lines it produced;
    /// after the last step [`is_finished`](Self::is_finished) is true.
    pub fn step(&mut self, cancelled: &dyn Fn() -> bool) -> Result<Vec<Line>, StartError> {
        let mut lines = Vec::new();
        if self.finished {
            return Ok(lines);
        }
        if !self.started {
            self.started = true;
            self.start_first(cancelled, &mut lines)?;
            return Ok(lines);
        }
        if self.stats.periods > self.settings.max_work_periods {
            self.end_everything(EndReason::WorkLimit, &mut lines);
            return Ok(lines);
        }
        if let Some(mut track) = self.track.take() {
            if let Some(p) = track.pending.pop_front() {
                self.locate(&mut track, p, cancelled, &mut lines);
                if track.pending.is_empty() {
                    lines.extend(track.held.take());
                }
                // A curve start ends the branch once its pending bifurcations are reported.
                if self.curve_wanted_and_found() && track.curve.is_none() {
                    if track.pending.is_empty() {
                        self.end_track(&track, EndReason::CurveStarted, "", &mut lines);
                    } else {
                        self.track = Some(track);
                    }
                    return Ok(lines);
                }
                self.track = Some(track);
                return Ok(lines);
            }
            if self.points >= self.settings.max_points {
                self.end_track(&track, EndReason::MaxPoints, "", &mut lines);
                self.end_everything(EndReason::MaxPoints, &mut lines);
                return Ok(lines);
            }
            match self.advance(&mut track, cancelled) {
                Ok(line) => {
                    self.points += 1;
                    if track.pending.is_empty() {
                        lines.push(line);
                    } else {
                        track.held = Some(line);
                    }
                    self.track = Some(track);
                }
                Err((reason, detail)) => {
                    if cancelled() {
                        return Err(StartError::Cancelled);
                    }
                    self.end_track(&track, reason, &detail, &mut lines);
                }
            }
            return Ok(lines);
        }
        if let Some((id, node, branch)) = self.curve_queue.pop_front() {
            self.start_curve(id, node, branch, &mut lines);
            return Ok(lines);
        }
        if let Some(q) = self.queue.pop_front() {
            self.start_queued(q, cancelled, &mut lines);
            return Ok(lines);
        }
        if self.settings.curve.is_some() && !self.curve_started {
            self.curve_started = true;
            lines.push(Line::BranchEnd(BranchEnd {
                branch: 0,
                curve: None,
                reason: EndReason::NoCurveStart,
                value: self.settings.stop,
                detail: "no bifurcation of the curve's kind was met on the branch".into(),
            }));
        }
        self.finished = true;
        Ok(lines)
    }

    fn curve_wanted_and_found(&self) -> bool {
        self.settings.curve.is_some() && self.curve_started
    }

    // ---- evaluation -------------------------------------------------------------------

    fn equation(&self, params: &[f64]) -> Option<GearEquation> {
        let mut m = self
            .settings
            .parameter
            .apply(&self.settings.base, params[0])?;
        if let (Some(c), Some(&l2)) = (self.settings.curve, params.get(1)) {
            m = c.parameter.apply(&m, l2)?;
        }
        Some(m.equation())
    }

    fn orbit(
        &mut self,
        y: [f64; 2],
        params: &[f64],
        p: u64,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<OrbitEval, EvalError> {
        let eq = self.equation(params).ok_or(EvalError::Failed)?;
        let limits = RunLimits {
            x_bound: STATE_BOUND * 10.0,
            ..RunLimits::default()
        };
        self.stats.evaluations += 1;
        self.stats.periods += p;
        let o = evaluate(&eq, &self.settings.solver, y, p, &limits, cancelled)?;
        self.stats.solver += o.stats;
        Ok(o)
    }

    fn eval(
        &mut self,
        sys: System,
        u: &[f64],
        cancelled: &dyn Fn() -> bool,
    ) -> Result<Eval, EvalError> {
        let p = sys.period();
        let y = [u[0], u[1]];
        let params = &u[2..];
        let orbit = self.orbit(y, params, p, cancelled)?;
        let [[a, b], [c, d]] = orbit.matrix;
        let mut f = vec![orbit.end[0] - y[0], orbit.end[1] - y[1]];
        let mut j = vec![vec![a - 1.0, b], vec![c, d - 1.0]];
        let condition = match sys {
            System::Curve { condition, .. } => Some(condition),
            System::Branch { .. } => None,
        };
        let mut cond_row = vec![0.0; u.len()];
        for (k, &lam) in params.iter().enumerate() {
            let h = self.fd_step * lam.abs().max(1.0);
            let mut up = params.to_vec();
            up[k] = lam + h;
            let mut dn = params.to_vec();
            dn[k] = lam - h;
            let op = self.orbit(y, &up, p, cancelled)?;
            let om = self.orbit(y, &dn, p, cancelled)?;
            j[0].push((op.end[0] - om.end[0]) / (2.0 * h));
            j[1].push((op.end[1] - om.end[1]) / (2.0 * h));
            if let Some(cnd) = condition {
                cond_row[2 + k] = (cnd.value(&op) - cnd.value(&om)) / (2.0 * h);
            }
        }
        if let Some(cnd) = condition {
            // The critical condition's derivative in the state, by central differences
            // (the monodromy matrix is exact, so its differences are smooth).
            for k in 0..2 {
                let h = self.fd_step * y[k].abs().max(1.0);
                let mut yp = y;
                yp[k] += h;
                let mut ym = y;
                ym[k] -= h;
                let op = self.orbit(yp, params, p, cancelled)?;
                let om = self.orbit(ym, params, p, cancelled)?;
                cond_row[k] = (cnd.value(&op) - cnd.value(&om)) / (2.0 * h);
            }
            f.push(cnd.value(&orbit));
            j.push(cond_row);
        }
        Ok(Eval { f, j, orbit })
    }

    /// Newton on `F(u) = 0`, `t·(u − u_pred) = 0` from `u_pred`.
    fn correct(
        &mut self,
        sys: System,
        u_pred: &[f64],
        t: &[f64],
        cancelled: &dyn Fn() -> bool,
    ) -> Result<(Vec<f64>, Eval, u32), CorrectError> {
        let n = u_pred.len();
        let mut u = u_pred.to_vec();
        for it in 0..=MAX_ITERATIONS {
            let e = self.eval(sys, &u, cancelled).map_err(CorrectError::Eval)?;
            let residual = e.f.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if !residual.is_finite() {
                return Err(CorrectError::Eval(EvalError::Unbounded));
            }
            if residual <= self.settings.tolerance {
                self.stats.corrections += 1;
                return Ok((u, e, it));
            }
            if it == MAX_ITERATIONS {
                break;
            }
            let mut a = e.j.clone();
            a.push(t.to_vec());
            let diff: Vec<f64> = u.iter().zip(u_pred).map(|(x, y)| x - y).collect();
            let mut rhs: Vec<f64> = e.f.iter().map(|v| -v).collect();
            rhs.push(-dot(t, &diff));
            let delta = solve(a, rhs).ok_or(CorrectError::Singular)?;
            for k in 0..n {
                u[k] += delta[k];
            }
            if u[0].abs() > STATE_BOUND || u[1].abs() > STATE_BOUND {
                return Err(CorrectError::Eval(EvalError::Unbounded));
            }
            // An iterate far outside the range is lost (and a tiny Ω would make one period
            // very long): a smaller step follows.
            if !self.near_range(&u) {
                self.stats.failed_corrections += 1;
                return Err(CorrectError::NoConvergence);
            }
        }
        self.stats.failed_corrections += 1;
        Err(CorrectError::NoConvergence)
    }

    /// The unit tangent at a point: the null vector of the Jacobian, oriented along `prev`.
    fn tangent(j: &[Vec<f64>], prev: &[f64]) -> Option<Vec<f64>> {
        let n = prev.len();
        let mut a = j.to_vec();
        a.push(prev.to_vec());
        let mut rhs = vec![0.0; n];
        rhs[n - 1] = 1.0;
        let z = solve(a, rhs)?;
        let s = norm(&z);
        (s > 0.0).then(|| z.iter().map(|v| v / s).collect())
    }

    // ---- lines ------------------------------------------------------------------------

    fn multipliers(o: &OrbitEval) -> Vec<Complex> {
        eigenvalues_2x2(o.matrix).to_vec()
    }

    fn point_line(&self, track: &Track) -> Line {
        let o = &track.node.eval.orbit;
        let mu = Self::multipliers(o);
        let u = &track.node.u;
        match track.curve {
            None => Line::Point(BranchPoint {
                branch: track.branch,
                index: track.index,
                value: u[2],
                period: track.system.period() as u32,
                poincare: o.points.clone(),
                stable: mu.iter().all(|m| m.norm() < 1.0),
                floquet_multipliers: mu,
                x_min: o.x_min,
                x_max: o.x_max,
                impact: ImpactState::classify(o.x_min, o.x_max),
            }),
            Some(c) => Line::CurvePoint(CurvePoint {
                curve: c,
                index: track.index,
                kind: self
                    .settings
                    .curve
                    .map_or(CurveKind::PeriodDoubling, |c| c.kind),
                values: self.values(u),
                period: track.system.period() as u32,
                poincare: o.points.clone(),
                floquet_multipliers: mu,
                x_min: o.x_min,
                x_max: o.x_max,
            }),
        }
    }

    fn values(&self, u: &[f64]) -> BTreeMap<String, f64> {
        let mut v = BTreeMap::new();
        v.insert(parameter_name(self.settings.parameter), u[2]);
        if let (Some(c), Some(&l2)) = (self.settings.curve, u.get(3)) {
            v.insert(parameter_name(c.parameter), l2);
        }
        v
    }

    fn end_track(&mut self, track: &Track, reason: EndReason, detail: &str, lines: &mut Vec<Line>) {
        lines.extend(track.held.clone());
        lines.push(Line::BranchEnd(BranchEnd {
            branch: track.branch,
            curve: track.curve,
            reason,
            value: track.node.u[2],
            detail: detail.to_string(),
        }));
    }

    fn end_everything(&mut self, reason: EndReason, lines: &mut Vec<Line>) {
        if let Some(t) = self.track.take() {
            self.end_track(&t, reason, "", lines);
        }
        for q in std::mem::take(&mut self.queue) {
            lines.push(Line::BranchEnd(BranchEnd {
                branch: q.branch,
                curve: None,
                reason,
                value: q.at[2],
                detail: "not followed".into(),
            }));
        }
        for (id, node, branch) in std::mem::take(&mut self.curve_queue) {
            lines.push(Line::BranchEnd(BranchEnd {
                branch,
                curve: Some(id),
                reason,
                value: node.u[2],
                detail: "not followed".into(),
            }));
        }
        self.finished = true;
    }

    // ---- starting branches ------------------------------------------------------------

    fn start_first(
        &mut self,
        cancelled: &dyn Fn() -> bool,
        lines: &mut Vec<Line>,
    ) -> Result<(), StartError> {
        let s = &self.settings;
        let sys = System::Branch {
            period: u64::from(s.period),
        };
        let u0 = vec![s.initial[0], s.initial[1], s.start];
        let fixed = vec![0.0, 0.0, 1.0];
        let direction = if s.stop >= s.start { 1.0 } else { -1.0 };
        let no_orbit = |this: &mut Self, detail: String, lines: &mut Vec<Line>| {
            // A request that finds no orbit ends cleanly: branch 0 ends where it would have
            // started, and no curve is looked for.
            let id = this.new_branch();
            this.curve_started = true;
            lines.push(Line::BranchEnd(BranchEnd {
                branch: id,
                curve: None,
                reason: EndReason::NoOrbit,
                value: this.settings.start,
                detail,
            }));
        };
        let (u, eval) = match self.correct(sys, &u0, &fixed, cancelled) {
            Ok((u, eval, _)) => (u, eval),
            Err(_) if cancelled() => return Err(StartError::Cancelled),
            Err(e) => {
                let detail = format!(
                    "Newton's method on P^{} did not converge from [{}, {}] at {} = {} ({e:?}); \
                     give a state closer to the orbit, or its period",
                    self.settings.period,
                    self.settings.initial[0],
                    self.settings.initial[1],
                    parameter_name(self.settings.parameter),
                    self.settings.start
                );
                no_orbit(self, detail, lines);
                return Ok(());
            }
        };
        let Some(t) = Self::tangent(&eval.j, &[0.0, 0.0, direction]) else {
            no_orbit(
                self,
                "the orbit at start is singular (a multiplier at +1)".into(),
                lines,
            );
            return Ok(());
        };
        let id = self.new_branch();
        let p = sys.period() as usize;
        let partner = (p % 2 == 0).then(|| {
            let q = eval.orbit.points[p / 2];
            ((p / 2) as u64, [u[0] - q[0], u[1] - q[1]])
        });
        let track = Track {
            branch: id,
            curve: None,
            system: sys,
            node: Node { u, t, eval },
            h: self.settings.step,
            index: 0,
            partner,
            pending: VecDeque::new(),
            held: None,
            origin: Vec::new(),
            farthest: 0.0,
        };
        self.points += 1;
        lines.push(self.point_line(&track));
        self.track = Some(track);
        Ok(())
    }

    fn new_branch(&mut self) -> u32 {
        let id = self.next_branch;
        self.next_branch += 1;
        id
    }

    fn start_queued(&mut self, q: Queued, cancelled: &dyn Fn() -> bool, lines: &mut Vec<Line>) {
        let half = q.period / 2;
        let end = |reason, detail: &str, lines: &mut Vec<Line>| {
            lines.push(Line::BranchEnd(BranchEnd {
                branch: q.branch,
                curve: None,
                reason,
                value: q.at[2],
                detail: detail.to_string(),
            }))
        };
        let seen = self.merges.iter().any(|m| {
            m.period == half
                && (m.value - q.at[2]).abs() < 1e-3
                && q.cycle.iter().any(|a| {
                    m.cycle
                        .iter()
                        .any(|b| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-2)
                })
        });
        if seen {
            end(
                EndReason::AlreadyFollowed,
                "the period-2p orbit born here was followed from its other end",
                lines,
            );
            return;
        }
        if self.points >= self.settings.max_points {
            end(EndReason::MaxPoints, "not followed", lines);
            return;
        }
        let sys = System::Branch { period: q.period };
        let e = q.eigenvector;
        let t0 = vec![e[0], e[1], 0.0];
        let mut h = (0.1 * self.settings.step).max(self.settings.min_step);
        while h >= self.settings.min_step {
            let pred: Vec<f64> = q.at.iter().zip(&t0).map(|(a, t)| a + h * t).collect();
            if let Ok((u, eval, _)) = self.correct(sys, &pred, &t0, cancelled) {
                let o = &eval.orbit;
                let d = [
                    u[0] - o.points[half as usize][0],
                    u[1] - o.points[half as usize][1],
                ];
                let away: Vec<f64> = u.iter().zip(&q.at).map(|(a, b)| a - b).collect();
                if d[0].hypot(d[1]) > 1e3 * self.settings.tolerance {
                    if let Some(mut t) = Self::tangent(&eval.j, &t0) {
                        // Leave the period doubling, whichever way the new branch turns.
                        let proj = dot(&t, &away);
                        let dir = if proj.abs() > 1e-12 {
                            proj.signum()
                        } else {
                            dot(&t, &[0.0, 0.0, 1.0]).signum()
                        };
                        for v in &mut t {
                            *v *= dir;
                        }
                        let track = Track {
                            branch: q.branch,
                            curve: None,
                            system: sys,
                            node: Node { u, t, eval },
                            h: self.settings.step,
                            index: 0,
                            partner: Some((half, d)),
                            pending: VecDeque::new(),
                            held: None,
                            origin: Vec::new(),
                            farthest: 0.0,
                        };
                        self.points += 1;
                        lines.push(self.point_line(&track));
                        self.track = Some(track);
                        return;
                    }
                }
            }
            if cancelled() {
                return;
            }
            h *= 0.5;
        }
        end(
            EndReason::StepTooSmall,
            "the corrector did not find the period-2p orbit next to the period doubling",
            lines,
        );
    }

    fn start_curve(&mut self, id: u32, node: Node, branch: u32, lines: &mut Vec<Line>) {
        let track = Track {
            branch,
            curve: Some(id),
            system: System::Curve {
                period: node.eval.orbit.points.len() as u64,
                condition: self.curve_condition.unwrap_or(Test::PeriodDoubling),
            },
            node,
            h: self.settings.step,
            index: 0,
            partner: None,
            pending: VecDeque::new(),
            held: None,
            origin: Vec::new(),
            farthest: 0.0,
        };
        self.points += 1;
        lines.push(self.point_line(&track));
        self.track = Some(track);
    }
}

/// The current value of a parameter in a model (`None` when the stiffness has no such
/// parameter).
pub fn parameter_value(model: &GearPair, p: SweepParameter) -> Option<f64> {
    use crate::model::MeshStiffness;
    Some(match p {
        SweepParameter::Omega => model.omega,
        SweepParameter::Zeta => model.zeta,
        SweepParameter::Fm => model.fm,
        SweepParameter::Fah => model.fah,
        SweepParameter::Phi => model.phi,
        _ => {
            let MeshStiffness::Rectangular {
                contact_ratio,
                a,
                b,
                phase,
            } = &model.stiffness
            else {
                return None;
            };
            match p {
                SweepParameter::A => *a,
                SweepParameter::B => *b,
                SweepParameter::ContactRatio => *contact_ratio,
                _ => *phase,
            }
        }
    })
}

fn sign_change(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && ((a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0))
}

impl Continuation {
    fn in_range(&self, u: &[f64]) -> bool {
        let first = u[2] >= self.lo && u[2] <= self.hi;
        let second = match (self.settings.curve, u.get(3)) {
            (Some(c), Some(&l2)) => {
                l2 >= c.range[0].min(c.range[1]) && l2 <= c.range[0].max(c.range[1])
            }
            _ => true,
        };
        first && second
    }

    fn near_range(&self, u: &[f64]) -> bool {
        let inside = |v: f64, lo: f64, hi: f64| {
            let m = 0.25 * (hi - lo) + self.settings.max_step;
            v >= lo - m && v <= hi + m
        };
        let first = inside(u[2], self.lo, self.hi);
        match (self.settings.curve, u.get(3)) {
            (Some(c), Some(&l2)) => {
                first && inside(l2, c.range[0].min(c.range[1]), c.range[0].max(c.range[1]))
            }
            _ => first,
        }
    }

    /// One predictor–corrector step of `track`, with step control; the new point's line.
    fn advance(
        &mut self,
        track: &mut Track,
        cancelled: &dyn Fn() -> bool,
    ) -> Result<Line, (EndReason, String)> {
        let sys = track.system;
        let (min_step, max_step) = (self.settings.min_step, self.settings.max_step);
        let mut h = track.h.clamp(min_step, max_step);
        let mut failure;
        loop {
            if cancelled() {
                return Err((EndReason::StepTooSmall, "cancelled".into()));
            }
            let from = &track.node;
            let pred: Vec<f64> = from.u.iter().zip(&from.t).map(|(a, t)| a + h * t).collect();
            let t_from = from.t.clone();
            match self.correct(sys, &pred, &t_from, cancelled) {
                Ok((u, eval, iterations)) => {
                    let jump = norm(&u.iter().zip(&pred).map(|(a, b)| a - b).collect::<Vec<_>>());
                    let t = Self::tangent(&eval.j, &t_from);
                    match t {
                        Some(t)
                            if jump <= h.max(10.0 * self.settings.tolerance)
                                && (dot(&t, &t_from) >= MIN_TANGENT_COSINE || h <= min_step) =>
                        {
                            let next_h = match iterations {
                                0..=2 => h * 1.5,
                                3..=4 => h,
                                _ => h * 0.6,
                            };
                            return self.accept(track, Node { u, t, eval }, h, next_h);
                        }
                        _ => {
                            failure = (
                                EndReason::StepTooSmall,
                                format!(
                                    "the branch turns too sharply or the corrector jumps at step {min_step}"
                                ),
                            )
                        }
                    }
                }
                Err(CorrectError::Eval(EvalError::Unbounded)) => {
                    failure = (EndReason::Unbounded, "the orbit became unbounded".into())
                }
                Err(CorrectError::Eval(EvalError::Cancelled)) => {
                    return Err((EndReason::StepTooSmall, "cancelled".into()))
                }
                Err(e) => {
                    failure = (
                        EndReason::StepTooSmall,
                        format!(
                            "the corrector failed ({e:?}) at the smallest step {min_step}: a non-smooth \
                             event it cannot pass or a singular point"
                        ),
                    )
                }
            }
            if h <= min_step {
                return Err(failure);
            }
            h = (h * 0.5).max(min_step);
        }
    }

    /// Takes the new point: sign changes become pending locations, the range and the
    /// reconnection of a period-2p branch are checked.
    fn accept(
        &mut self,
        track: &mut Track,
        node: Node,
        h: f64,
        next_h: f64,
    ) -> Result<Line, (EndReason, String)> {
        let o = &node.eval.orbit;
        if o.points
            .iter()
            .any(|q| q[0].abs() > STATE_BOUND || q[1].abs() > STATE_BOUND)
        {
            return Err((EndReason::Unbounded, "the orbit became unbounded".into()));
        }
        if !self.in_range(&node.u) {
            return Err((EndReason::LeftRange, String::new()));
        }
        if track.origin.is_empty() {
            let first = &track.node;
            track.origin = first
                .eval
                .orbit
                .points
                .iter()
                .map(|q| [&q[..], &first.u[2..]].concat())
                .collect();
        }
        let dist = |a: &[f64]| {
            norm(
                &a.iter()
                    .zip(&node.u)
                    .map(|(x, y)| x - y)
                    .collect::<Vec<_>>(),
            )
        };
        let to_origin = dist(&track.origin[0]);
        track.farthest = track.farthest.max(to_origin);
        // Back at the first orbit, or at one of its shifted copies (the same orbit seen
        // from another of its Poincaré points): the rest would repeat.
        let back = track.origin.iter().enumerate().any(|(k, o)| {
            let d = dist(o);
            d <= 1.5 * h && (k > 0 || track.farthest > 3.0 * h) && track.index >= 2
        });
        if back {
            return Err((
                EndReason::ClosedLoop,
                "the branch came back to its first orbit".into(),
            ));
        }
        if let Some((half, d_prev)) = track.partner {
            let q = o.points[half as usize];
            let d = [node.u[0] - q[0], node.u[1] - q[1]];
            if d[0] * d_prev[0] + d[1] * d_prev[1] < 0.0 {
                let cycle = (0..half as usize)
                    .map(|k| {
                        let (a, b) = (o.points[k], o.points[k + half as usize]);
                        [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
                    })
                    .collect();
                self.merges.push(Merge {
                    period: half,
                    value: node.u[2],
                    cycle,
                });
                return Err((
                    EndReason::Reconnected,
                    format!(
                        "the period-{} orbit collapsed onto the period-{half} orbit (a period doubling near {} = {})",
                        2 * half,
                        parameter_name(self.settings.parameter),
                        node.u[2]
                    ),
                ));
            }
            track.partner = Some((half, d));
        }
        let from = &track.node;
        let (oa, ob) = (&from.eval.orbit, &node.eval.orbit);
        let (ia, ib) = (
            ImpactState::classify(oa.x_min, oa.x_max),
            ImpactState::classify(ob.x_min, ob.x_max),
        );
        let mut found = Vec::new();
        for test in Test::ALL {
            let skip = match track.system {
                System::Curve { condition, .. } => condition == test,
                System::Branch { .. } => false,
            };
            if skip {
                continue;
            }
            let (fa, fb) = (test.value(oa), test.value(ob));
            if !sign_change(fa, fb) {
                continue;
            }
            // On a branch a fold is where the parameter turns back; a sign change of
            // det(M − I) without it is a branch point, not reported.
            if test == Test::Fold && track.curve.is_none() && !sign_change(from.t[2], node.t[2]) {
                continue;
            }
            found.push(Pending {
                test,
                from: from.clone(),
                h,
                f_from: fa,
                f_to: fb,
                impact_from: ia,
                impact_to: ib,
            });
        }
        found.sort_by(|a, b| {
            let pos = |p: &Pending| p.f_from / (p.f_from - p.f_to);
            pos(a).total_cmp(&pos(b))
        });
        track.pending.extend(found);
        track.node = node;
        track.index += 1;
        track.h = next_h.clamp(self.settings.min_step, self.settings.max_step);
        Ok(self.point_line(track))
    }

    /// Locates one pending bifurcation and emits its line (and queues what it starts).
    fn locate(
        &mut self,
        track: &mut Track,
        p: Pending,
        cancelled: &dyn Fn() -> bool,
        lines: &mut Vec<Line>,
    ) {
        let sys = track.system;
        let (mut s_lo, mut f_lo, mut s_hi, mut f_hi) = (0.0, p.f_from, p.h, p.f_to);
        let mut best: Option<(Vec<f64>, Eval, f64)> = None;
        let mut side = 0;
        for _ in 0..MAX_LOCATION_ITERATIONS {
            if cancelled() {
                return;
            }
            let mut s = (s_lo * f_hi - s_hi * f_lo) / (f_hi - f_lo);
            if !(s > s_lo && s < s_hi) {
                s = 0.5 * (s_lo + s_hi);
            }
            let pred: Vec<f64> = p
                .from
                .u
                .iter()
                .zip(&p.from.t)
                .map(|(a, t)| a + s * t)
                .collect();
            let Ok((u, e, _)) = self.correct(sys, &pred, &p.from.t, cancelled) else {
                break;
            };
            let f = p.test.value(&e.orbit);
            if !f.is_finite() {
                break;
            }
            best = Some((u, e, f));
            if f.abs() < 1e-14 {
                break;
            }
            if (f < 0.0) == (f_lo < 0.0) {
                s_lo = s;
                f_lo = f;
                if side == -1 {
                    f_hi *= 0.5;
                }
                side = -1;
            } else {
                s_hi = s;
                f_hi = f;
                if side == 1 {
                    f_lo *= 0.5;
                }
                side = 1;
            }
            if s_hi - s_lo < 1e-13 {
                break;
            }
        }
        let Some((u, e, f)) = best else {
            return;
        };
        let slope = ((f_hi - f_lo) / (s_hi - s_lo)).abs();
        let accuracy = (s_hi - s_lo).min(if slope > 0.0 {
            f.abs() / slope
        } else {
            f64::INFINITY
        });
        let o = &e.orbit;
        let period = sys.period();
        let name = parameter_name(self.settings.parameter);
        let mut line = Bifurcation {
            branch: track.curve.unwrap_or(track.branch),
            kind: p.test.name().to_string(),
            value: u[2],
            values: None,
            period: period as u32,
            poincare: o.points.clone(),
            floquet_multipliers: Self::multipliers(o),
            x_min: o.x_min,
            x_max: o.x_max,
            detail: String::new(),
            impact_before: None,
            impact_after: None,
            new_branch: None,
            accuracy,
        };
        if let Some(curve) = self.settings.curve.filter(|_| track.curve.is_some()) {
            let curve_name = match curve.kind {
                CurveKind::PeriodDoubling => "period-doubling",
                CurveKind::Fold => "fold",
                CurveKind::Grazing => "grazing",
            };
            line.kind = format!("{curve_name}+{}", p.test.name());
            line.values = Some(self.values(&u));
        }
        match p.test {
            Test::PeriodDoubling => {
                line.detail = format!(
                    "a Floquet multiplier crosses −1: the period-{period} orbit changes stability \
                     and a period-{} orbit is born at {name} = {}",
                    2 * period,
                    u[2]
                );
                let may_switch = self.settings.branch_switching
                    && self.settings.curve.is_none()
                    && track.curve.is_none()
                    && 2 * period <= u64::from(self.settings.max_period);
                if may_switch {
                    let [[a, b], [c, d]] = o.matrix;
                    let (v1, v2) = ([-b, a + 1.0], [d + 1.0, -c]);
                    let v = if v1[0].hypot(v1[1]) >= v2[0].hypot(v2[1]) {
                        v1
                    } else {
                        v2
                    };
                    let n = v[0].hypot(v[1]);
                    if n > 0.0 {
                        let id = self.new_branch();
                        line.new_branch = Some(id);
                        self.queue.push_back(Queued {
                            branch: id,
                            period: 2 * period,
                            at: u.clone(),
                            eigenvector: [v[0] / n, v[1] / n],
                            cycle: o.points.clone(),
                        });
                    }
                }
            }
            Test::Fold => {
                line.detail = if track.curve.is_some() {
                    "a second Floquet multiplier reaches +1 on the curve".into()
                } else {
                    format!(
                        "a Floquet multiplier crosses +1 and the branch turns back in {name}: a \
                         saddle-node of period-{period} orbits, stability changes"
                    )
                };
            }
            Test::NeimarkSacker => {
                line.detail =
                    "a complex pair of Floquet multipliers crosses the unit circle".into();
            }
            Test::Grazing(k) => {
                line.detail = format!(
                    "{}; the impact state changes from {} to {}",
                    grazing_words(k),
                    p.impact_from.as_str(),
                    p.impact_to.as_str()
                );
                line.impact_before = Some(p.impact_from);
                line.impact_after = Some(p.impact_to);
            }
        }
        self.bifurcations += 1;
        let start_curve = self.settings.curve.is_some_and(|c| {
            !self.curve_started && track.curve.is_none() && p.test.same_kind(c.kind)
        });
        if start_curve {
            self.curve_started = true;
            self.curve_condition = Some(p.test);
            let t = p.from.t.clone();
            self.queue_curves(track.branch, u, e, t, period, cancelled);
        }
        lines.push(Line::Bifurcation(line));
    }

    /// The two directions of the curve through a located bifurcation.
    fn queue_curves(
        &mut self,
        branch: u32,
        u: Vec<f64>,
        _e: Eval,
        _t: Vec<f64>,
        period: u64,
        cancelled: &dyn Fn() -> bool,
    ) {
        let Some(c) = self.settings.curve else { return };
        let Some(l2) = parameter_value(&self.settings.base, c.parameter) else {
            return;
        };
        let sys = System::Curve {
            period,
            condition: self.curve_condition.unwrap_or(Test::PeriodDoubling),
        };
        let u4 = vec![u[0], u[1], u[2], l2];
        // Corrected at the second parameter's value: the located point solves the curve's
        // equations to the location's accuracy already.
        let Ok((u4, eval, _)) = self.correct(sys, &u4, &[0.0, 0.0, 0.0, 1.0], cancelled) else {
            return;
        };
        let t = Self::tangent(&eval.j, &[0.0, 0.0, 0.0, 1.0])
            .or_else(|| Self::tangent(&eval.j, &[0.0, 0.0, 1.0, 0.0]));
        let Some(t) = t else { return };
        for sign in [1.0, -1.0] {
            let id = self.next_curve;
            self.next_curve += 1;
            let node = Node {
                u: u4.clone(),
                t: t.iter().map(|v| sign * v).collect(),
                eval: eval.clone(),
            };
            self.curve_queue.push_back((id, node, branch));
        }
    }
}

// Compile-time check: the stepper moves to whichever pool thread runs its next step.
const _: fn() = || {
    fn send<T: Send>() {}
    send::<Continuation>();
};
