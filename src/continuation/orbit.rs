//! One evaluation of the p-th iterate of the Poincaré map: the end state, the monodromy
//! matrix (exact solver: the product of the segment transition matrices), the orbit's
//! Poincaré points and the exact extremes of x over the p periods — all from one run.

use std::ops::ControlFlow;

use serde::{Deserialize, Serialize};

use super::bits;

use crate::model::GearEquation;
use crate::solve::{integrate, Observer, RunLimits, SolverSettings, SolverStats, StopReason};

/// `P^p` at a state, with what the continuation needs to know about the piece of orbit.
/// (Serialized, as in a continuation's snapshot, with its floats as their bits.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitEval {
    /// `P^p(start)`.
    #[serde(with = "bits")]
    pub end: [f64; 2],
    /// The Jacobian of `P^p` at `start` (the monodromy matrix when `start` is on the orbit).
    #[serde(with = "bits")]
    pub matrix: [[f64; 2]; 2],
    /// The states at τ = 0, T, …, (p − 1)T.
    #[serde(with = "bits")]
    pub points: Vec<[f64; 2]>,
    /// Exact extremes of x over the p periods.
    #[serde(with = "bits")]
    pub x_min: f64,
    #[serde(with = "bits")]
    pub x_max: f64,
    pub stats: SolverStats,
}

impl OrbitEval {
    /// `det(M + I)`: zero when a multiplier is −1 (period doubling).
    pub fn period_doubling_test(&self) -> f64 {
        let [[a, b], [c, d]] = self.matrix;
        (a + 1.0) * (d + 1.0) - b * c
    }
    /// `det(M − I)`: zero when a multiplier is +1 (fold); it is also the parameter component
    /// of the (unnormalised) branch tangent, so its sign change is where the branch turns.
    pub fn fold_test(&self) -> f64 {
        let [[a, b], [c, d]] = self.matrix;
        (a - 1.0) * (d - 1.0) - b * c
    }
    /// `|μ|² − 1` of a complex pair (`det M − 1`), `None` for real multipliers. With ζ > 0
    /// Liouville gives `det M = e^{−2ζpT} < 1`, so a Neimark–Sacker crossing cannot happen in
    /// this model; the test is kept so that the report says so with numbers.
    pub fn neimark_sacker_test(&self) -> Option<f64> {
        let [[a, b], [c, d]] = self.matrix;
        let half_diff = 0.5 * (a - d);
        let disc = half_diff.mul_add(half_diff, b * c);
        (disc < 0.0).then_some(a * d - b * c - 1.0)
    }
    /// The grazing test functions `x_min − 1`, `x_min + 1`, `x_max − 1`: their zeros are the
    /// boundaries between the impact states (docs/model.md §3).
    pub fn grazing_tests(&self) -> [f64; 3] {
        [self.x_min - 1.0, self.x_min + 1.0, self.x_max - 1.0]
    }
}

/// Why an evaluation failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EvalError {
    /// |x| passed the bound or the state stopped being finite.
    Unbounded,
    /// The cancellation flag was raised.
    Cancelled,
    /// The integrator could not complete (step limit, step-size underflow).
    Failed,
}

struct OrbitObserver<'a> {
    periods: u64,
    product: [[f64; 2]; 2],
    points: Vec<[f64; 2]>,
    x_min: f64,
    x_max: f64,
    cancelled: &'a dyn Fn() -> bool,
}

impl OrbitObserver<'_> {
    fn note(&mut self, x: f64) {
        self.x_min = self.x_min.min(x);
        self.x_max = self.x_max.max(x);
    }
}

impl Observer<6> for OrbitObserver<'_> {
    fn turning_point(&mut self, _t: f64, x: f64) {
        self.note(x);
    }

    fn poincare(&mut self, n: u64, _t: f64, y: &mut [f64; 6]) -> ControlFlow<()> {
        self.note(y[0]);
        if n < self.periods {
            self.points.push([y[0], y[1]]);
        }
        // One period's transition matrix into the product, tangents back to the identity
        // (keeps them O(1) over long orbits).
        let phi = [[y[2], y[4]], [y[3], y[5]]];
        let p = self.product;
        for (i, row) in self.product.iter_mut().enumerate() {
            for (j, q) in row.iter_mut().enumerate() {
                *q = phi[i][0] * p[0][j] + phi[i][1] * p[1][j];
            }
        }
        y[2..].copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
        if (self.cancelled)() {
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }
}

/// Integrates `p` mesh periods from `start` (at τ = 0) with the variational equation.
pub fn evaluate(
    eq: &GearEquation,
    solver: &SolverSettings,
    start: [f64; 2],
    p: u64,
    limits: &RunLimits,
    cancelled: &dyn Fn() -> bool,
) -> Result<OrbitEval, EvalError> {
    if !(start[0].is_finite() && start[1].is_finite()) || start[0].abs() > limits.x_bound {
        return Err(EvalError::Unbounded);
    }
    let mut obs = OrbitObserver {
        periods: p,
        product: [[1.0, 0.0], [0.0, 1.0]],
        points: vec![start],
        x_min: start[0],
        x_max: start[0],
        cancelled,
    };
    let y0 = [start[0], start[1], 1.0, 0.0, 0.0, 1.0];
    let out = integrate(eq, solver, y0, p, limits, &mut obs);
    match out.reason {
        StopReason::Completed => {}
        StopReason::Stopped => return Err(EvalError::Cancelled),
        StopReason::Unbounded => return Err(EvalError::Unbounded),
        StopReason::StepLimit | StopReason::StepSizeUnderflow => return Err(EvalError::Failed),
    }
    if !obs.product.iter().flatten().all(|m| m.is_finite()) {
        return Err(EvalError::Unbounded);
    }
    Ok(OrbitEval {
        end: [out.y[0], out.y[1]],
        matrix: obs.product,
        points: obs.points,
        x_min: obs.x_min,
        x_max: obs.x_max,
        stats: out.stats,
    })
}
