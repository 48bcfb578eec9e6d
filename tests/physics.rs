//! Physics validation of the compute core (the validation cases (docs/model.md)): closed forms, the independent
//! reference cycles, convergence, events, Lyapunov exponents and guards.

use std::ops::ControlFlow;

use geardyn::analysis::{ImpactState, Motion};
use geardyn::jobs::{
    run_trajectory, simulate, Cancel, Limits, RunSettings, SimulationSpec, TrajectoryOptions,
    WorkCounters,
};
use geardyn::model::{Contact, GearPair, MeshStiffness};
use geardyn::solve::{integrate, Dense, Observer, RunLimits, SolverSettings, StopReason};

fn settings(rtol: f64) -> SolverSettings {
    SolverSettings {
        rtol,
        atol: rtol,
        ..SolverSettings::default()
    }
}

/// The linear limit: constant stiffness, a load that keeps the teeth in contact.
fn linear_limit() -> GearPair {
    GearPair {
        omega: 0.7,
        zeta: 0.02,
        fm: 1.0,
        fah: 0.01,
        phi: 0.3,
        stiffness: MeshStiffness::Constant { k0: 1.5 },
        ..GearPair::default()
    }
}

#[test]
fn linear_limit_matches_the_closed_form_amplitude_and_phase() {
    let m = linear_limit();
    let (k0, w, z) = (1.5, m.omega, m.zeta);
    let amp = m.fah * w * w / ((k0 - w * w).powi(2) + (2.0 * z * w).powi(2)).sqrt();
    let delta = (2.0 * z * w).atan2(k0 - w * w);
    let spec = SimulationSpec {
        model: m.clone(),
        solver: settings(1e-10),
        transient_periods: 300,
        record_periods: 8,
        max_period: 4,
        samples_per_period: 16,
        ..SimulationSpec::default()
    };
    let r = simulate(
        &spec,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap();
    assert_eq!(r.motion, Motion::Periodic { period: 1 });
    assert_eq!(r.impact, Some(ImpactState::NoImpact));
    let mean = 1.0 + m.fm / k0;
    // At τ = nT: x = mean + A sin(φ − δ), v = A Ω cos(φ − δ).
    let p = r.poincare[0];
    let amp_num = ((p[0] - mean).powi(2) + (p[1] / w).powi(2)).sqrt();
    let phase_num = (p[0] - mean).atan2(p[1] / w);
    assert!((amp_num - amp).abs() < 1e-6, "amplitude {amp_num} vs {amp}");
    assert!(
        (phase_num - (m.phi - delta)).abs() < 1e-6,
        "phase {phase_num} vs {}",
        m.phi - delta
    );
    // Exact extremes and every sample of the time series.
    assert!((r.x_max.unwrap() - (mean + amp)).abs() < 1e-7);
    assert!((r.x_min.unwrap() - (mean - amp)).abs() < 1e-7);
    let ts = r.time_series.unwrap();
    assert_eq!(ts.tau.len(), 8 * 16 + 1);
    for (t, x) in ts.tau.iter().zip(&ts.x) {
        let exact = mean + amp * (w * t + m.phi - delta).sin();
        assert!(
            (x - exact).abs() < 1e-7,
            "x({t}) = {x}, closed form {exact}"
        );
    }
}

#[test]
fn linear_limit_lyapunov_exponent_is_minus_zeta() {
    let spec = SimulationSpec {
        model: linear_limit(),
        transient_periods: 50,
        record_periods: 400,
        lyapunov: true,
        ..SimulationSpec::default()
    };
    let r = simulate(
        &spec,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap();
    let l = r.lyapunov_exponent.unwrap();
    assert!((l + 0.02).abs() < 1e-3, "λ = {l}");
}

#[test]
fn free_flight_in_the_dead_zone_matches_the_closed_form() {
    let m = GearPair {
        fm: 0.0,
        fah: 0.0,
        zeta: 0.05,
        ..GearPair::default()
    };
    let (x0, v0, z) = (-0.4, 0.05, 0.05);
    // The flight ends at x0 + v0/(2ζ) = 0.1: inside the gap forever.
    let eq = m.equation();
    struct Points(Vec<(f64, [f64; 2])>);
    impl Observer<2> for Points {
        fn poincare(&mut self, _n: u64, t: f64, y: &mut [f64; 2]) -> ControlFlow<()> {
            self.0.push((t, *y));
            ControlFlow::Continue(())
        }
    }
    let mut obs = Points(Vec::new());
    let out = integrate(
        &eq,
        &settings(1e-10),
        [x0, v0],
        20,
        &RunLimits::default(),
        &mut obs,
    );
    assert_eq!(out.reason, StopReason::Completed);
    assert_eq!(obs.0.len(), 20);
    for (t, y) in obs.0 {
        let x = x0 + v0 * (1.0 - (-2.0 * z * t).exp()) / (2.0 * z);
        let v = v0 * (-2.0 * z * t).exp();
        assert!(
            (y[0] - x).abs() < 1e-9 && (y[1] - v).abs() < 1e-9,
            "τ = {t}: {y:?} vs ({x}, {v})"
        );
    }
}

#[derive(serde::Deserialize)]
struct ReferenceCase {
    omega: f64,
    zeta: f64,
    initial: [f64; 2],
    transient_periods: u64,
    period_exact: u32,
    cycle: Vec<[f64; 2]>,
}

fn reference_cases() -> Vec<ReferenceCase> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/poincare_cycles.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/data/poincare_cycles.json");
    serde_json::from_str(&text).unwrap()
}

/// Largest distance from a point of `a` to its nearest point of `b`, both ways.
fn set_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let one_way = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one_way(a, b).max(one_way(b, a))
}

fn reference_run(case: &ReferenceCase, rtol: f64) -> geardyn::jobs::Trajectory {
    let model = GearPair {
        omega: case.omega,
        zeta: case.zeta,
        ..GearPair::default()
    };
    let rs = RunSettings {
        transient_periods: case.transient_periods,
        record_periods: 16,
        max_period: 8,
        period_tolerance: 1e-6,
        solver: settings(rtol),
        ..RunSettings::default()
    };
    run_trajectory(
        &model.equation(),
        &rs,
        case.initial,
        TrajectoryOptions::default(),
        &Cancel::new(),
    )
    .unwrap()
}

#[test]
fn every_reference_cycle_is_reproduced() {
    for case in reference_cases() {
        let t = reference_run(&case, 1e-9);
        assert_eq!(
            t.motion,
            Motion::Periodic {
                period: case.period_exact
            },
            "Ω = {}, initial {:?}",
            case.omega,
            case.initial
        );
        let p = case.period_exact as usize;
        let d = set_distance(&t.poincare[..p], &case.cycle);
        assert!(d < 1e-6, "Ω = {}: cycle off by {d}", case.omega);
    }
}

#[test]
fn tightening_the_tolerance_converges_to_the_reference() {
    for case in reference_cases() {
        let p = case.period_exact as usize;
        let err = |rtol| set_distance(&reference_run(&case, rtol).poincare[..p], &case.cycle);
        let (coarse, fine) = (err(1e-7), err(1e-9));
        assert!(
            fine < coarse,
            "Ω = {}: error {coarse} at 1e-7, {fine} at 1e-9",
            case.omega
        );
        assert!(fine < 1e-6);
    }
}

/// Checks that every step sees one stiffness and one contact regime throughout.
struct StraddleCheck<'a> {
    eq: &'a geardyn::model::GearEquation,
    steps: u64,
    straddles: u64,
    max_gap_violation: f64,
}

impl Observer<2> for StraddleCheck<'_> {
    fn step<D: Dense<2>>(&mut self, piece: &D) {
        self.steps += 1;
        let (t0, t1) = (piece.t0(), piece.t1());
        let h = t1 - t0;
        let k0 = self.eq.stiffness_at(t0 + 1e-9 * h);
        let k1 = self.eq.stiffness_at(t1 - 1e-9 * h);
        let regime = |s: f64| Contact::of(piece.at(t0 + s * h)[0]);
        let r0 = regime(0.02);
        let mut straddle = k0 != k1;
        for i in 1..50 {
            let s = i as f64 / 50.0;
            if regime(s) != r0 {
                // Rounding-close to the boundary is allowed, crossing it is not.
                let x = piece.at(t0 + s * h)[0];
                let dist = (x.abs() - 1.0).abs();
                self.max_gap_violation = self.max_gap_violation.max(dist);
                if dist > 1e-9 {
                    straddle = true;
                }
            }
        }
        if straddle {
            self.straddles += 1;
        }
    }
}

#[test]
fn no_step_straddles_a_stiffness_switch_or_a_contact() {
    // A chaotic, double-sided case: many crossings of both x = 1 and x = −1.
    for omega in [0.7, 1.25] {
        let m = GearPair {
            omega,
            ..GearPair::default()
        };
        let eq = m.equation();
        let mut check = StraddleCheck {
            eq: &eq,
            steps: 0,
            straddles: 0,
            max_gap_violation: 0.0,
        };
        let out = integrate(
            &eq,
            &settings(1e-9),
            [0.0, 0.0],
            200,
            &RunLimits::default(),
            &mut check,
        );
        assert_eq!(out.reason, StopReason::Completed);
        assert!(
            out.stats.crossings > 100,
            "Ω = {omega}: {} crossings",
            out.stats.crossings
        );
        assert_eq!(
            check.straddles, 0,
            "Ω = {omega}: {} of {} steps straddle",
            check.straddles, check.steps
        );
    }
}

#[test]
fn a_chaotic_case_has_a_clearly_positive_exponent_and_a_periodic_one_negative() {
    // Ω = 1.25 on the paper preset: a chaotic band of the Ω sweep (double-sided impacts).
    let run = |omega: f64| {
        let spec = SimulationSpec {
            model: GearPair {
                omega,
                ..GearPair::default()
            },
            transient_periods: 300,
            record_periods: 400,
            lyapunov: true,
            ..SimulationSpec::default()
        };
        simulate(
            &spec,
            &Limits::default(),
            &Cancel::new(),
            &WorkCounters::default(),
        )
        .unwrap()
    };
    let chaotic = run(1.25);
    assert_eq!(chaotic.motion, Motion::Chaotic);
    let l = chaotic.lyapunov_exponent.unwrap();
    assert!(l > 0.03, "λ = {l}");
    let periodic = run(1.3);
    assert_eq!(periodic.motion, Motion::Periodic { period: 3 });
    let l = periodic.lyapunov_exponent.unwrap();
    assert!(l < -1e-3, "λ = {l}");
}

#[test]
fn undamped_strong_forcing_ends_finite_or_unbounded() {
    for (omega, fah) in [(1.0, 50.0), (0.7, 100.0), (2.0, 20.0)] {
        let spec = SimulationSpec {
            model: GearPair {
                omega,
                zeta: 0.0,
                fah,
                stiffness: MeshStiffness::Constant { k0: 1.0 },
                ..GearPair::default()
            },
            transient_periods: 200,
            record_periods: 16,
            max_period: 8,
            ..SimulationSpec::default()
        };
        let r = simulate(
            &spec,
            &Limits::default(),
            &Cancel::new(),
            &WorkCounters::default(),
        )
        .unwrap();
        let json = serde_json::to_string(&r).unwrap();
        assert!(
            !json.contains("null") || r.motion == Motion::Unbounded,
            "{json}"
        );
        for p in &r.poincare {
            assert!(p[0].is_finite() && p[1].is_finite());
        }
        if r.motion != Motion::Unbounded {
            assert!(r.x_min.unwrap().is_finite() && r.x_max.unwrap().is_finite());
        }
    }
}

#[test]
fn bad_parameters_are_rejected_with_field_names() {
    let spec = SimulationSpec {
        model: GearPair {
            zeta: -0.1,
            stiffness: MeshStiffness::Rectangular {
                contact_ratio: 2.5,
                a: 0.1,
                b: 0.4,
                phase: 0.0,
            },
            ..GearPair::default()
        },
        initial: [f64::NAN, 0.0],
        record_periods: 10,
        max_period: 10,
        ..SimulationSpec::default()
    };
    let err = simulate(
        &spec,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap_err();
    let geardyn::jobs::JobError::Invalid(p) = err else {
        panic!("expected a validation error, got {err:?}")
    };
    let fields: Vec<_> = p.0.iter().map(|e| e.field.as_str()).collect();
    assert_eq!(
        fields,
        [
            "model.zeta",
            "model.stiffness.contact_ratio",
            "initial[0]",
            "max_period"
        ]
    );
}

#[test]
fn a_geometry_stiffness_runs_as_its_fit() {
    // The paper's 34/34 pair by geometry: the simulation equals one with the rectangular
    // fit pasted in by hand, bit for bit.
    let geometry: MeshStiffness = serde_json::from_str(
        r#"{"kind": "gear_geometry", "geometry": {"z1": 34, "z2": 34}, "phase": 0.25}"#,
    )
    .unwrap();
    let fitted = geometry.resolved("model.stiffness").unwrap();
    let MeshStiffness::Rectangular {
        contact_ratio,
        phase,
        ..
    } = fitted
    else {
        panic!("expected the rectangular fit, got {fitted:?}")
    };
    assert!((contact_ratio - 1.68).abs() < 1e-3);
    assert_eq!(phase, 0.25);
    let run = |stiffness: MeshStiffness| {
        let spec = SimulationSpec {
            model: GearPair {
                stiffness,
                ..GearPair::default()
            },
            transient_periods: 20,
            record_periods: 8,
            max_period: 4,
            ..SimulationSpec::default()
        };
        simulate(
            &spec,
            &Limits::default(),
            &Cancel::new(),
            &WorkCounters::default(),
        )
        .unwrap()
    };
    assert_eq!(run(geometry).poincare, run(fitted).poincare);
    // An invalid geometry is named by its path.
    let bad: MeshStiffness =
        serde_json::from_str(r#"{"kind": "gear_geometry", "geometry": {"module_mm": -1}}"#)
            .unwrap();
    let spec = SimulationSpec {
        model: GearPair {
            stiffness: bad,
            ..GearPair::default()
        },
        ..SimulationSpec::default()
    };
    let err = simulate(
        &spec,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap_err();
    assert!(
        format!("{err}").contains("model.stiffness.geometry.module_mm"),
        "{err}"
    );
}
