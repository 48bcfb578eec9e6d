//! The qualitative phenomena of the paper that geardyn must show on its preset
//! (the validation cases (docs/model.md)), found with the sweep job from the initial state (0, 0), θ0 = 0.
//! The values were located by sweeps; each assertion is a property of the dynamics that an
//! independent solver reproduces (see tests/data/poincare_cycles.json for two of them).

use std::ops::ControlFlow;

use geardyn::analysis::{ImpactState, Motion};
use geardyn::jobs::{sweep, Cancel, Limits, SweepParameter, SweepSpec, WorkCounters};

/// Motion at each value of a sweep over `values` (one sweep, computed in parallel).
fn motions(
    parameter: SweepParameter,
    values: &[f64],
    initial: [f64; 2],
) -> Vec<(Motion, Option<ImpactState>)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut out = Vec::new();
    for &v in values {
        let spec = SweepSpec {
            parameter,
            start: v,
            stop: v,
            points: 1,
            initial,
            transient_periods: 600,
            record_periods: 100,
            max_period: 40,
            ..SweepSpec::default()
        };
        sweep(
            &spec,
            &Limits::default(),
            &pool,
            &Cancel::new(),
            &WorkCounters::default(),
            |p| {
                out.push((p.motion, p.impact));
                ControlFlow::Continue(())
            },
        )
        .unwrap();
    }
    out
}

fn periods(m: &[(Motion, Option<ImpactState>)]) -> Vec<Option<u32>> {
    m.iter()
        .map(|(m, _)| match m {
            Motion::Periodic { period } => Some(*period),
            _ => None,
        })
        .collect()
}

#[test]
fn omega_sweep_doubles_the_period_into_chaos() {
    // 2 → 4 → 8 → chaos as Ω grows from 0.725 to 0.85.
    let m = motions(
        SweepParameter::Omega,
        &[0.725, 0.775, 0.8, 0.85],
        [0.0, 0.0],
    );
    assert_eq!(periods(&m[..3]), [Some(2), Some(4), Some(8)]);
    assert_eq!(m[3].0, Motion::Chaotic);
}

#[test]
fn omega_sweep_undoes_the_doublings_after_chaos() {
    // Chaos at 1.6, period 2 at 1.66, period 1 at 1.8: reverse period-doubling.
    let m = motions(SweepParameter::Omega, &[1.6, 1.66, 1.8], [0.0, 0.0]);
    assert_eq!(m[0].0, Motion::Chaotic);
    assert_eq!(periods(&m[1..]), [Some(2), Some(1)]);
}

#[test]
fn omega_sweep_has_a_period_3_window_inside_the_chaotic_band() {
    let m = motions(SweepParameter::Omega, &[1.25, 1.3, 1.35, 1.45], [0.0, 0.0]);
    assert_eq!(m[0].0, Motion::Chaotic);
    assert_eq!(periods(&m[1..3]), [Some(3), Some(3)]);
    assert_eq!(m[3].0, Motion::Chaotic);
}

#[test]
fn damping_stabilises_the_motion() {
    // Ω = 0.7: chaotic and double-sided without damping, periodic from ζ = 0.01 on (ζ = 0.005 still has long chaotic transients).
    let m = motions(SweepParameter::Zeta, &[0.0, 0.01, 0.02, 0.05], [0.0, 0.0]);
    assert_eq!(m[0], (Motion::Chaotic, Some(ImpactState::DoubleSided)));
    for (motion, _) in &m[1..] {
        assert!(matches!(motion, Motion::Periodic { .. }), "{motion:?}");
    }
}

#[test]
fn attractors_coexist_at_the_paper_point() {
    // Ω = 0.7, ζ = 0.02: from (0, 0) a single-sided period-2 orbit; from the state of
    // tests/data/poincare_cycles.json a double-sided period-1 orbit.
    let a = motions(SweepParameter::Omega, &[0.7], [0.0, 0.0]);
    let b = motions(SweepParameter::Omega, &[0.7], [-1.8361, -1.9504]);
    assert_eq!(
        a[0],
        (
            Motion::Periodic { period: 2 },
            Some(ImpactState::SingleSided)
        )
    );
    assert_eq!(
        b[0],
        (
            Motion::Periodic { period: 1 },
            Some(ImpactState::DoubleSided)
        )
    );
}
