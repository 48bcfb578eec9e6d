//! Period detection and motion classification.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// A largest Lyapunov exponent above this (per unit of τ) counts as clearly positive:
/// chaos. It sits well above the estimation noise of an exponent from a few hundred τ of
/// a regular motion (about 1/τ_window) and below the exponents of the paper's chaotic cases.
pub const CHAOS_THRESHOLD: f64 = 0.005;

/// The kind of steady motion over the recorded window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Motion {
    /// Every recorded Poincaré point returns to within the tolerance after `period` mesh periods.
    Periodic {
        /// The smallest such number of mesh periods.
        period: u32,
    },
    /// Not periodic, and the largest Lyapunov exponent is clearly positive.
    Chaotic,
    /// Not periodic up to `max_period`, with no clearly positive exponent, and not converging
    /// to a cycle (quasi-periodic or of a longer period): a run whose Poincaré points still
    /// converged geometrically was extended up to `max_transient_periods` first.
    Aperiodic,
    /// |x| passed the bound (or the state stopped being finite).
    Unbounded,
}

/// The smallest `p ≤ max_period` such that every recorded Poincaré point returns to within
/// `tol` (Euclidean distance in (x, v)) of itself after `p` periods; `None` when no such p
/// can be verified (fewer than p + 1 points count as unverified).
pub fn detect_period(points: &[[f64; 2]], max_period: usize, tol: f64) -> Option<usize> {
    (1..=max_period).find(|&p| {
        points.len() > p
            && points.iter().zip(&points[p..]).all(|(a, b)| {
                let dx = a[0] - b[0];
                let dv = a[1] - b[1];
                (dx * dx + dv * dv).sqrt() <= tol
            })
    })
}

/// Poincaré points converging geometrically to a cycle: the distance `d_n = |P_{n+p} − P_n|`
/// to the p-shifted sequence shrinks by a steady factor per period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// The shift p (mesh periods) whose distances shrink.
    pub period: usize,
    /// The factor by which `d_n` shrinks per mesh period, 0 < factor < 1.
    pub factor: f64,
    /// Further mesh periods, counted from the end of the recorded points, after which a
    /// window of `points.len()` points starting there has every `d_n` within half the
    /// tolerance (extrapolated at the measured factor).
    pub periods_needed: u64,
    /// Largest distance in the first and in the last quarter of the recorded points.
    pub first_max: f64,
    pub last_max: f64,
}

/// Whether the recorded Poincaré points converge geometrically to a cycle of period
/// `p ≤ max_period` (the smallest such p). The distances `d_n` are split into four equal
/// quarters; their maxima (robust to the oscillation of a focus) must fall from quarter to
/// quarter, each fall within a factor 3 (in log) of the others: a steady factor. A chaotic
/// or quasi-periodic sequence, whose distances do not shrink, gives `None`. A sequence
/// whose last quarter is already within `tol` (but not its start) needs one more window.
pub fn detect_convergence(points: &[[f64; 2]], max_period: usize, tol: f64) -> Option<Convergence> {
    let dist = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    (1..=max_period).find_map(|p| {
        let d: Vec<f64> = points
            .iter()
            .zip(points.get(p..)?)
            .map(|(a, b)| dist(a, b))
            .collect();
        let q = d.len() / 4;
        if q < 2 {
            return None;
        }
        let tail = &d[d.len() - 4 * q..];
        let maxima: Vec<f64> = tail
            .chunks(q)
            .map(|c| c.iter().copied().fold(0.0, f64::max))
            .collect();
        if !maxima.iter().all(|m| m.is_finite()) || maxima[0] <= tol {
            return None;
        }
        if maxima[3] <= tol {
            // Settled within the window (the last distances may sit at the rounding floor):
            // a window starting at the end of this one lies within tol as well.
            return Some(Convergence {
                period: p,
                factor: ((maxima[3].max(f64::MIN_POSITIVE) / maxima[0]).ln() / (3 * q) as f64)
                    .exp(),
                periods_needed: 1,
                first_max: maxima[0],
                last_max: maxima[3],
            });
        }
        let falls: Vec<f64> = maxima.windows(2).map(|w| (w[1] / w[0]).ln()).collect();
        let steepest = falls.iter().copied().fold(f64::INFINITY, f64::min);
        let shallowest = falls.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Each quarter must at least shrink by 1 % (shallower is a plateau, not convergence).
        if shallowest >= -0.01 || steepest < 3.0 * shallowest {
            return None;
        }
        let ln_factor = (maxima[3] / maxima[0]).ln() / (3 * q) as f64;
        // From the start of the last quarter (where its maximum may sit) to a first distance
        // of tol / 2; the new window then starts there.
        let from_last_quarter = ((0.5 * tol / maxima[3]).ln() / ln_factor).ceil();
        let after_end = from_last_quarter - (q + p) as f64;
        Some(Convergence {
            period: p,
            factor: ln_factor.exp(),
            periods_needed: after_end.clamp(1.0, 1e12) as u64,
            first_max: maxima[0],
            last_max: maxima[3],
        })
    })
}

impl Motion {
    /// Classifies from the period (if one was found) and the largest Lyapunov exponent.
    pub fn classify(period: Option<usize>, lyapunov: Option<f64>) -> Motion {
        match period {
            Some(p) => Motion::Periodic { period: p as u32 },
            None => match lyapunov {
                Some(l) if l > CHAOS_THRESHOLD => Motion::Chaotic,
                _ => Motion::Aperiodic,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_smallest_period() {
        let cycle = [[0.1, 0.2], [0.5, -0.3], [0.9, 0.0]];
        let pts: Vec<[f64; 2]> = (0..30).map(|i| cycle[i % 3]).collect();
        assert_eq!(detect_period(&pts, 32, 1e-9), Some(3));
        assert_eq!(detect_period(&pts, 2, 1e-9), None);
        let fixed = vec![[1.0, 1.0]; 10];
        assert_eq!(detect_period(&fixed, 8, 1e-9), Some(1));
        // A drift larger than the tolerance is not periodic.
        let drift: Vec<[f64; 2]> = (0..10).map(|i| [i as f64 * 1e-5, 0.0]).collect();
        assert_eq!(detect_period(&drift, 5, 1e-6), None);
        assert_eq!(detect_period(&drift, 5, 1e-4), Some(1));
    }

    /// A period-2 cycle approached as `c + A λⁿ` (a focus: the approach also rotates).
    fn converging_cycle(lambda: f64, n: usize) -> Vec<[f64; 2]> {
        let cycle = [[0.3, -0.2], [1.1, 0.4]];
        (0..n)
            .map(|k| {
                let a = lambda.powi(k as i32);
                let ph = 0.7 * k as f64;
                [
                    cycle[k % 2][0] + a * ph.cos(),
                    cycle[k % 2][1] + a * ph.sin(),
                ]
            })
            .collect()
    }

    #[test]
    fn geometric_convergence_is_recognised_and_extrapolated() {
        let pts = converging_cycle(0.95, 64);
        assert_eq!(detect_period(&pts, 8, 1e-6), None);
        let c = detect_convergence(&pts, 8, 1e-6).expect("converging");
        assert_eq!(c.period, 2);
        assert!((c.factor - 0.95).abs() < 0.01, "factor {}", c.factor);
        // Continuing the same sequence by periods_needed, the next 64 points are periodic.
        let longer = converging_cycle(0.95, 64 + c.periods_needed as usize + 64);
        let window = &longer[64 + c.periods_needed as usize..];
        assert_eq!(detect_period(window, 8, 1e-6), Some(2));
        // And not much later than needed: with a quarter of the extension it is not yet.
        let early = &longer[64 + c.periods_needed as usize / 4..][..64];
        assert_eq!(detect_period(early, 8, 1e-6), None);
    }

    #[test]
    fn no_convergence_for_a_chaotic_or_plateaued_sequence() {
        // The logistic map at r = 4 (chaotic), embedded in (x, 0).
        let mut x = 0.1234_f64;
        let chaotic: Vec<[f64; 2]> = (0..64)
            .map(|_| {
                x = 4.0 * x * (1.0 - x);
                [x, 0.0]
            })
            .collect();
        assert_eq!(detect_convergence(&chaotic, 8, 1e-6), None);
        // Quasi-periodic: a rotation by an irrational angle never converges.
        let rotation: Vec<[f64; 2]> = (0..64)
            .map(|k| {
                let a = k as f64 * 2.0_f64.sqrt();
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(detect_convergence(&rotation, 8, 1e-6), None);
        // Settled inside the window: the next window (right after it) is periodic.
        let fast = converging_cycle(0.5, 128);
        let c = detect_convergence(&fast[..64], 8, 1e-6).expect("settled");
        assert_eq!(c.periods_needed, 1);
        assert_eq!(detect_period(&fast[65..], 8, 1e-6), Some(2));
    }

    #[test]
    fn motion_json_shape() {
        let m = Motion::classify(Some(2), None);
        assert_eq!(
            serde_json::to_string(&m).unwrap(),
            r#"{"kind":"periodic","period":2}"#
        );
        assert_eq!(Motion::classify(None, Some(0.05)), Motion::Chaotic);
        assert_eq!(Motion::classify(None, Some(0.001)), Motion::Aperiodic);
    }
}
