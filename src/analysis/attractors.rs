//! Attractors from many trajectories: which runs ended on the same attractor (periodic
//! orbits as cycles, chaotic and aperiodic motion as sets of Poincaré points), and which
//! attractor at one parameter value continues which at the previous one. Pure: no I/O.

use super::Motion;

/// Largest distance from a point of either set to the nearest point of the other (the
/// Hausdorff distance); infinite when one set is empty and the other is not.
pub fn set_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    if a.is_empty() && b.is_empty() {
        return 0.0;
    }
    one_way(a, b).max(one_way(b, a))
}

/// Distance from each point of `a` to the nearest point of `b`, the largest of them.
fn one_way(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    nearest(a, b).fold(0.0, f64::max)
}

fn nearest<'a>(a: &'a [[f64; 2]], b: &'a [[f64; 2]]) -> impl Iterator<Item = f64> + 'a {
    a.iter().map(move |p| {
        b.iter()
            .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(f64::INFINITY, f64::min)
    })
}

/// Mean over both sets of the distance to the nearest point of the other set: how far two
/// samples of clouds are apart, robust to the few far points a finite sample has.
pub fn mean_set_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    if a.is_empty() || b.is_empty() {
        return if a.len() == b.len() {
            0.0
        } else {
            f64::INFINITY
        };
    }
    let s: f64 = nearest(a, b).sum::<f64>() + nearest(b, a).sum::<f64>();
    s / (a.len() + b.len()) as f64
}

/// Diameter of the bounding box of a set.
fn extent(a: &[[f64; 2]]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in a {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    if lo[0] > hi[0] {
        0.0
    } else {
        (hi[0] - lo[0]).hypot(hi[1] - lo[1])
    }
}

/// The Poincaré set that represents an attractor: one cycle for periodic motion (p points),
/// the whole recorded cloud otherwise.
pub fn representative(motion: Motion, poincare: &[[f64; 2]]) -> &[[f64; 2]] {
    match motion {
        Motion::Periodic { period } => &poincare[..(period as usize).min(poincare.len())],
        _ => poincare,
    }
}

/// Whether two runs (motion, recorded Poincaré points) ended on the same attractor at the
/// same parameter values: periodic orbits whose cycles are within `cycle_tol` as sets (the
/// phase along the cycle does not matter), of the same period or of periods one of which
/// divides the other — a run still spiralling into a period-p orbit (complex multipliers)
/// can close its Poincaré points to the period tolerance at a multiple kp first (measured
/// at the paper point Ω = 0.7: 2 of 4000 sampled runs labelled period 6 are on the period-2
/// orbit, and are period 2 after a longer transient); chaotic (or aperiodic)
/// motions whose clouds overlap — the mean nearest-point distance below a tenth of the
/// clouds' extent — so that two initial states on one strange attractor are one attractor;
/// unbounded runs are all one "attractor" at infinity.
pub fn same_attractor(a: (Motion, &[[f64; 2]]), b: (Motion, &[[f64; 2]]), cycle_tol: f64) -> bool {
    match (a.0, b.0) {
        (Motion::Periodic { period: p }, Motion::Periodic { period: q }) => {
            (p % q == 0 || q % p == 0)
                && set_distance(representative(a.0, a.1), representative(b.0, b.1)) <= cycle_tol
        }
        (Motion::Unbounded, Motion::Unbounded) => true,
        (m, n) if m == n => {
            let scale = extent(a.1).max(extent(b.1)).max(1e-3);
            mean_set_distance(a.1, b.1) <= 0.1 * scale
        }
        _ => false,
    }
}

/// Groups runs into attractors: `runs[k]` is (motion, Poincaré points); returns the
/// attractor index of each run, attractors numbered in order of first appearance (so the
/// result does not depend on how the runs were computed, only on their order). A periodic
/// attractor is represented by its run of the smallest period (the others are multiples
/// of it: runs not yet settled).
pub fn group_runs(runs: &[(Motion, &[[f64; 2]])], cycle_tol: f64) -> (Vec<usize>, Vec<usize>) {
    let mut representatives: Vec<usize> = Vec::new();
    let of_run = runs
        .iter()
        .enumerate()
        .map(|(k, r)| {
            match representatives
                .iter()
                .position(|&i| same_attractor(runs[i], *r, cycle_tol))
            {
                Some(a) => {
                    if period_of(r.0) < period_of(runs[representatives[a]].0) {
                        representatives[a] = k;
                    }
                    a
                }
                None => {
                    representatives.push(k);
                    representatives.len() - 1
                }
            }
        })
        .collect();
    (of_run, representatives)
}

/// The period of periodic motion, else `u32::MAX` (never preferred as a representative).
fn period_of(m: Motion) -> u32 {
    match m {
        Motion::Periodic { period } => period,
        _ => u32::MAX,
    }
}

/// Matches the attractors found at a new parameter value to those at the previous one.
///
/// `continued[k]`: the new attractor that previous attractor k's continuation (a run from
/// its final state at the new value) ended on, if any; it decides first, as it follows the
/// attractor itself through a change of period. Unmatched pairs are then matched greedily
/// by the distance of their Poincaré sets (nearest first), up to `max_distance`. Returns
/// for each new attractor the previous attractor it continues, if any.
pub fn match_attractors(
    previous: &[&[[f64; 2]]],
    new: &[&[[f64; 2]]],
    continued: &[Option<usize>],
    max_distance: f64,
) -> Vec<Option<usize>> {
    let mut of_new: Vec<Option<usize>> = vec![None; new.len()];
    let mut taken = vec![false; previous.len()];
    for (k, c) in continued.iter().enumerate().take(previous.len()) {
        if let Some(j) = *c {
            if j < new.len() && of_new[j].is_none() {
                of_new[j] = Some(k);
                taken[k] = true;
            }
        }
    }
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (k, p) in previous.iter().enumerate().filter(|(k, _)| !taken[*k]) {
        for (j, n) in new.iter().enumerate().filter(|(j, _)| of_new[*j].is_none()) {
            let d = set_distance(p, n);
            if d <= max_distance {
                pairs.push((d, k, j));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (_, k, j) in pairs {
        if !taken[k] && of_new[j].is_none() {
            taken[k] = true;
            of_new[j] = Some(k);
        }
    }
    of_new
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_of_sets() {
        let a = [[0.0, 0.0], [1.0, 0.0]];
        let b = [[1.0, 0.0], [0.0, 0.5]];
        assert_eq!(set_distance(&a, &b), 0.5);
        assert_eq!(set_distance(&a, &a), 0.0);
        assert_eq!(mean_set_distance(&a, &b), 0.25);
        assert!(set_distance(&a, &[]).is_infinite());
    }

    #[test]
    fn cycles_match_whatever_their_phase_and_clouds_by_overlap() {
        let p2 = Motion::Periodic { period: 2 };
        let c1 = [[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]];
        let c2 = [[1.0, 1.0 + 1e-9], [0.0, 0.0], [1.0, 1.0]];
        assert!(same_attractor((p2, &c1), (p2, &c2), 1e-6));
        assert!(!same_attractor(
            (p2, &c1),
            (Motion::Periodic { period: 1 }, &c1[..1]),
            1e-6
        ));
        // Two samples of one cloud (a circle) are one chaotic attractor; a shifted circle is not.
        let circle = |k0: usize, shift: f64| -> Vec<[f64; 2]> {
            (0..64)
                .map(|k| {
                    let a = (k0 + 3 * k) as f64 * 0.1;
                    [a.cos() + shift, a.sin()]
                })
                .collect()
        };
        let (a, b, c) = (circle(0, 0.0), circle(1, 0.0), circle(0, 1.5));
        assert!(same_attractor(
            (Motion::Chaotic, &a),
            (Motion::Chaotic, &b),
            1e-6
        ));
        assert!(!same_attractor(
            (Motion::Chaotic, &a),
            (Motion::Chaotic, &c),
            1e-6
        ));
        let (of_run, reps) = group_runs(
            &[
                (Motion::Chaotic, &a),
                (p2, &c1),
                (Motion::Chaotic, &b),
                (p2, &c2),
            ],
            1e-6,
        );
        assert_eq!(of_run, [0, 1, 0, 1]);
        assert_eq!(reps, [0, 1]);
    }

    #[test]
    fn a_cycle_closed_at_a_multiple_of_its_period_is_the_same_attractor() {
        // Six points of a run still converging to the 2-cycle {a, b}: within 1e-7 of it.
        let (a, b) = ([0.3, -0.2], [0.9, 0.1]);
        let near = |p: [f64; 2], e: f64| [p[0] + e, p[1] - e];
        let six = [
            near(a, 1e-7),
            near(b, -1e-7),
            near(a, 5e-8),
            near(b, 2e-8),
            near(a, -3e-8),
            near(b, 1e-8),
        ];
        let two = [a, b];
        let (p2, p3, p6) = (
            Motion::Periodic { period: 2 },
            Motion::Periodic { period: 3 },
            Motion::Periodic { period: 6 },
        );
        assert!(same_attractor((p6, &six), (p2, &two), 1e-6));
        assert!(same_attractor((p2, &two), (p6, &six), 1e-6));
        // Not when the sets are apart, nor for periods that do not divide each other.
        assert!(!same_attractor((p6, &six), (p2, &[a, [0.9, 0.2]]), 1e-6));
        assert!(!same_attractor((p3, &six[..3]), (p2, &two), 1e-6));
        // The period-2 run represents the attractor even when the period-6 one came first.
        let (of_run, reps) = group_runs(&[(p6, &six), (p2, &two), (p6, &six)], 1e-6);
        assert_eq!(of_run, [0, 0, 0]);
        assert_eq!(reps, [1]);
    }

    #[test]
    fn matching_prefers_continuation_then_distance() {
        let p = [[0.0, 0.0]];
        let q = [[5.0, 0.0]];
        let near_q = [[5.1, 0.0], [4.9, 0.0]];
        let near_p = [[0.05, 0.0]];
        // By distance: new 0 (near q) continues previous 1, new 1 (near p) previous 0.
        assert_eq!(
            match_attractors(&[&p, &q], &[&near_q, &near_p], &[None, None], 1.0),
            [Some(1), Some(0)]
        );
        // Too far: born.
        assert_eq!(match_attractors(&[&p], &[&q], &[None], 1.0), [None]);
        // Continuation overrides distance.
        assert_eq!(
            match_attractors(&[&p], &[&q, &near_p], &[Some(0)], 1.0),
            [Some(0), None]
        );
    }
}
