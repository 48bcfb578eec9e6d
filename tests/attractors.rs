//! Converged labels, attractors of one model and attractors across a parameter (issue 14),
//! each checked against an independent computation: a plain longer run, sampled direct runs
//! against cell mapping, and continuation through a period doubling.

use std::ops::ControlFlow;

use geardyn::analysis::attractors::{mean_set_distance, set_distance};
use geardyn::analysis::{ImpactState, Motion};
use geardyn::jobs::{
    attractor_sweep, attractors, run_trajectory, AttractorMethod, AttractorOptions, AttractorSpec,
    AttractorSweepPoint, AttractorsResult, Cancel, JobError, Limits, RunSettings, SweepSpec,
    TrajectoryOptions, WorkCounters,
};
use geardyn::model::GearPair;
use geardyn::solve::{SolverMethod, SolverSettings};

fn pool() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
}

const EXACT: SolverSettings = SolverSettings {
    method: SolverMethod::Exact,
    rtol: 1e-9,
    atol: 1e-9,
};

fn run(omega: f64, rs: &RunSettings) -> geardyn::jobs::Trajectory {
    let model = GearPair {
        omega,
        ..GearPair::default()
    };
    run_trajectory(
        &model.equation(),
        rs,
        [0.0, 0.0],
        TrajectoryOptions::default(),
        &Cancel::new(),
    )
    .unwrap()
}

/// The cycle of a periodic run (its first `period` Poincaré points).
fn cycle(t: &geardyn::jobs::Trajectory) -> &[[f64; 2]] {
    match t.motion {
        Motion::Periodic { period } => &t.poincare[..period as usize],
        _ => panic!("not periodic: {:?}", t.motion),
    }
}

#[test]
fn a_slowly_converging_run_is_extended_until_its_cycle_is_verified() {
    // The case: Ω = 1.66, 600 transient periods, dopri5 at 1e-10.
    let rs = RunSettings {
        transient_periods: 600,
        record_periods: 100,
        max_period: 40,
        solver: SolverSettings {
            method: SolverMethod::Dopri5,
            rtol: 1e-10,
            atol: 1e-10,
        },
        ..RunSettings::default()
    };
    let fixed = run(
        1.66,
        &RunSettings {
            max_transient_periods: 0,
            ..rs
        },
    );
    assert_eq!(fixed.motion, Motion::Aperiodic);
    assert_eq!(fixed.transient_periods_used, 600);
    let extended = run(1.66, &rs);
    assert_eq!(extended.motion, Motion::Periodic { period: 2 });
    assert!(
        extended.transient_periods_used > 600 && extended.transient_periods_used < 3000,
        "{}",
        extended.transient_periods_used
    );
    // Independently: a plain run with a transient 2000 periods longer finds the same cycle.
    let long = run(
        1.66,
        &RunSettings {
            transient_periods: extended.transient_periods_used + 2000,
            max_transient_periods: 0,
            ..rs
        },
    );
    assert_eq!(long.motion, Motion::Periodic { period: 2 });
    let d = set_distance(cycle(&extended), cycle(&long));
    assert!(d < 1e-5, "cycles {d} apart");

    // Just before the second doubling (exact solver): period 4 once converged.
    let rs = RunSettings {
        solver: EXACT,
        ..RunSettings::default()
    };
    let fixed = run(
        0.76625,
        &RunSettings {
            max_transient_periods: 0,
            ..rs
        },
    );
    assert_eq!(fixed.motion, Motion::Aperiodic);
    let extended = run(0.76625, &rs);
    assert_eq!(extended.motion, Motion::Periodic { period: 4 });
    assert!(extended.transient_periods_used > 300);
    let long = run(
        0.76625,
        &RunSettings {
            transient_periods: extended.transient_periods_used + 3000,
            max_transient_periods: 0,
            ..rs
        },
    );
    let d = set_distance(cycle(&extended), cycle(&long));
    assert!(d < 1e-5, "cycles {d} apart");
}

#[test]
fn a_chaotic_run_is_not_extended_to_the_maximum() {
    let rs = RunSettings {
        transient_periods: 600,
        record_periods: 100,
        max_period: 40,
        solver: EXACT,
        ..RunSettings::default()
    };
    for omega in [0.85, 1.6] {
        let t = run(omega, &rs);
        assert_eq!(t.motion, Motion::Chaotic, "Ω = {omega}");
        assert!(
            t.transient_periods_used + rs.record_periods < rs.max_transient_periods,
            "Ω = {omega}: extended to {}",
            t.transient_periods_used
        );
        assert!(t.lyapunov_exponent.unwrap() > 0.02);
    }
}

fn paper_box(method: AttractorMethod, samples: u64, grid: [u64; 2]) -> AttractorSpec {
    AttractorSpec {
        method,
        samples,
        grid,
        seed: 7,
        transient_periods: 300,
        record_periods: 64,
        max_period: 16,
        ..AttractorSpec::default()
    }
}

fn find(spec: &AttractorSpec) -> AttractorsResult {
    attractors(
        spec,
        &Limits::default(),
        &pool(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap()
}

/// The basin fraction of the attractor with this period and impact state (0 if absent).
fn fraction(r: &AttractorsResult, period: u32, impact: ImpactState) -> (f64, Option<f64>) {
    r.attractors
        .iter()
        .find(|a| a.period == Some(period) && a.impact == Some(impact))
        .map_or((0.0, None), |a| (a.basin_fraction, a.basin_fraction_error))
}

#[test]
fn the_paper_point_has_three_attractors_with_agreeing_basin_fractions() {
    // Ω = 0.7, ζ = 0.02 (the preset), over the paper's box [−2, 2] × [−2, 1].
    // Cell mapping with 8 periods a step (4 merges the small period-3 basin into period 2).
    let cm = find(&AttractorSpec {
        map_periods: 8,
        ..paper_box(AttractorMethod::CellMapping, 0, [80, 60])
    });
    let mc = find(&paper_box(AttractorMethod::Direct, 4000, [1, 1]));
    for r in [&cm, &mc] {
        let total: f64 = r.attractors.iter().map(|a| a.basin_fraction).sum();
        assert!((total - 1.0).abs() < 1e-12, "fractions sum to {total}");
    }
    let wanted = [
        (1, ImpactState::DoubleSided),
        (2, ImpactState::SingleSided),
        (3, ImpactState::DoubleSided),
    ];
    for (period, impact) in wanted {
        let (f_cm, _) = fraction(&cm, period, impact);
        let (f_mc, err) = fraction(&mc, period, impact);
        let err = err.expect("sampled states have an error");
        assert!(
            f_cm > 0.0 && f_mc > 0.0,
            "period {period} {impact:?}: {f_cm} {f_mc}"
        );
        // Within four standard errors of the sample combined with the binomial error of
        // the cell-mapping grid (which samples the same basins on 4800 cells). Measured:
        // period 1 0.223 vs 0.219, period 2 0.724 vs 0.714, period 3 0.054 vs 0.069
        // (3.6σ: cell mapping's rounding to cell centres shrinks the small, fragmented
        // period-3 basin; the direct 80 × 60 grid gives 0.059).
        let err_cm = (f_cm * (1.0 - f_cm) / 4800.0).sqrt();
        let z = (f_cm - f_mc).abs() / (err * err + err_cm * err_cm).sqrt();
        assert!(
            z < 4.0,
            "period {period} {impact:?}: cell mapping {f_cm:.4}, sampled {f_mc:.4} ± {err:.4}"
        );
    }
    // Nothing else of any weight: the three hold (nearly) every initial state.
    let three: f64 = wanted.iter().map(|&(p, i)| fraction(&mc, p, i).0).sum();
    assert!(three > 0.97, "{three}: {:?}", mc.attractors);
}

#[test]
fn states_on_one_chaotic_attractor_are_one_attractor() {
    // Ω = 1.6 (chaotic from rest): the states of a chaotic run's window, used as initial
    // states, all stay on its strange attractor; they must make one attractor, not many.
    let t = run(
        1.6,
        &RunSettings {
            solver: EXACT,
            ..RunSettings::default()
        },
    );
    assert_eq!(t.motion, Motion::Chaotic);
    let (xs, vs): (Vec<f64>, Vec<f64>) = t.poincare.iter().map(|p| (p[0], p[1])).unzip();
    let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // A small box around one point of the attractor: every state in it starts on (or next
    // to) the attractor.
    let p = t.poincare[10];
    let spec = AttractorSpec {
        model: GearPair {
            omega: 1.6,
            ..GearPair::default()
        },
        x_range: [p[0] - 1e-3, p[0] + 1e-3],
        v_range: [p[1] - 1e-3, p[1] + 1e-3],
        grid: [4, 3],
        ..AttractorSpec::default()
    };
    let r = find(&spec);
    assert_eq!(r.attractors.len(), 1, "{:?}", r.attractors);
    let a = &r.attractors[0];
    assert_eq!(a.motion, Motion::Chaotic);
    assert_eq!(a.basin_fraction, 1.0);
    assert!(a.lyapunov_exponent.unwrap() > 0.02);
    // Its cloud is the run's cloud: each point of either has a point of the other nearby
    // (the mean nearest distance a small part of the cloud's size).
    let size = (hi(&xs) - lo(&xs)).hypot(hi(&vs) - lo(&vs));
    let d = mean_set_distance(&t.poincare, &a.poincare);
    assert!(d < 0.1 * size, "{d} vs size {size}");
}

#[test]
fn an_attractor_keeps_its_id_through_a_period_doubling() {
    // From Ω = 0.755 (period 2 from rest) to 0.775 (period 4): the 2 → 4 doubling near 0.766.
    let spec = SweepSpec {
        start: 0.755,
        stop: 0.775,
        points: 9,
        solver: EXACT,
        transient_periods: 300,
        record_periods: 64,
        max_period: 16,
        attractors: Some(AttractorOptions {
            x_range: [-0.1, 0.1],
            v_range: [-0.1, 0.1],
            grid: [2, 2],
            ..AttractorOptions::default()
        }),
        ..SweepSpec::default()
    };
    let mut points: Vec<AttractorSweepPoint> = Vec::new();
    let summary = attractor_sweep(
        &spec,
        spec.attractors.as_ref().unwrap(),
        &Limits::default(),
        &pool(),
        &Cancel::new(),
        &WorkCounters::default(),
        |p| {
            points.push(p);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(summary.points, 9);
    let first = &points[0];
    let p2 = first
        .attractors
        .iter()
        .find(|a| a.period == Some(2) && a.impact == Some(ImpactState::SingleSided))
        .expect("period 2 at the start");
    let id = p2.id;
    assert_eq!(first.born.len(), first.attractors.len());
    // Present at every value, never lost, and period 4 at the end.
    let mut periods = Vec::new();
    for p in &points {
        let a = p
            .attractors
            .iter()
            .find(|a| a.id == id)
            .unwrap_or_else(|| panic!("id {id} lost at Ω = {}: {:?}", p.value, p.attractors));
        assert!(!p.lost.contains(&id));
        periods.push(a.period);
    }
    assert_eq!(periods[0], Some(2));
    assert_eq!(*periods.last().unwrap(), Some(4), "{periods:?}");
    // Independently: the direct run from rest at the last value is that period-4 orbit.
    let t = run(
        0.775,
        &RunSettings {
            solver: EXACT,
            max_period: 16,
            ..RunSettings::default()
        },
    );
    let last = points.last().unwrap();
    let a = last.attractors.iter().find(|a| a.id == id).unwrap();
    assert!(set_distance(cycle(&t), &a.poincare) < 1e-4);
}

#[test]
fn bad_options_are_named() {
    let spec = AttractorSpec {
        method: AttractorMethod::CellMapping,
        samples: 10,
        x_range: [1.0, -1.0],
        grid: [0, 5],
        ..AttractorSpec::default()
    };
    let Err(JobError::Invalid(p)) = spec.validate(&Limits::default()) else {
        panic!("accepted");
    };
    let fields: Vec<&str> = p.0.iter().map(|e| e.field.as_str()).collect();
    for f in ["samples", "x_range", "grid[0]"] {
        assert!(fields.contains(&f), "{fields:?}");
    }
    let spec = SweepSpec {
        attractors: Some(AttractorOptions {
            match_distance: 0.0,
            ..AttractorOptions::default()
        }),
        ..SweepSpec::default()
    };
    let Err(JobError::Invalid(p)) = spec.validate(&Limits::default()) else {
        panic!("accepted");
    };
    assert_eq!(p.0[0].field, "attractors.match_distance");
    // Over the work limit: named by the field that sets the size.
    let spec = AttractorSpec {
        samples: 200_000,
        ..AttractorSpec::default()
    };
    match spec.validate(&Limits::default()) {
        Err(JobError::OverLimit { field, .. }) => assert_eq!(field, "samples"),
        other => panic!("{other:?}"),
    }
}
