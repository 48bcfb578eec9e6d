//! The exact piecewise-analytic solver against dopri5, closed forms and the reference cycles of tests/data;
//! Floquet multipliers.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use geardyn::analysis::{
    detect_period, monodromy, periodic_orbit, Complex, ImpactState, Motion, Recorder,
    RecorderConfig,
};
use geardyn::jobs::{
    impact_map, simulate, sweep, Cancel, ImpactMapSpec, JobError, Limits, SimulationSpec,
    SweepSpec, WorkCounters,
};
use geardyn::model::{
    ExcitationHarmonic, GearEquation, GearPair, MeshStiffness, StiffnessHarmonic,
};
use geardyn::solve::{
    integrate, integrate_exact, Observer, RunLimits, SolverMethod, SolverSettings, SolverStats,
    StopReason,
};

/// Counts this thread's allocations (tests run on several threads).
struct CountingAlloc;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn allocations() -> u64 {
    ALLOCATIONS.with(|c| c.get())
}

fn settings(method: SolverMethod, tol: f64) -> SolverSettings {
    SolverSettings {
        method,
        rtol: tol,
        atol: tol,
    }
}

fn exact() -> SolverSettings {
    settings(SolverMethod::Exact, 1e-9)
}

/// Poincaré points of `record` periods after `transient` periods.
fn poincare(
    eq: &GearEquation,
    s: &SolverSettings,
    initial: [f64; 2],
    transient: u64,
    record: u64,
) -> (Vec<[f64; 2]>, SolverStats) {
    let never = || false;
    let cfg = RecorderConfig {
        period: eq.period,
        transient_periods: transient,
        record_periods: record,
        samples_per_period: 0,
        spectrum_samples_per_period: 0,
        extremes_over_whole_run: false,
    };
    let mut rec = Recorder::<2>::new(cfg, &never);
    let out = integrate(
        eq,
        s,
        initial,
        transient + record,
        &RunLimits::default(),
        &mut rec,
    );
    assert_eq!(out.reason, StopReason::Completed);
    (rec.poincare, out.stats)
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Largest distance from a point of `a` to the nearest point of `b`, both ways.
fn set_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let one = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .map(|p| b.iter().map(|q| dist(*p, *q)).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

fn paper(omega: f64, zeta: f64) -> GearEquation {
    GearPair {
        omega,
        zeta,
        ..GearPair::default()
    }
    .equation()
}

#[test]
fn exact_agrees_with_dopri5_and_the_reference_on_every_case() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/poincare_cycles.json"
    ))
    .expect("reference file");
    let cases: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = cases.as_array().unwrap();
    assert!(!cases.is_empty());
    for c in cases {
        let omega = c["omega"].as_f64().unwrap();
        let zeta = c["zeta"].as_f64().unwrap();
        let init = [
            c["initial"][0].as_f64().unwrap(),
            c["initial"][1].as_f64().unwrap(),
        ];
        let transient = c["transient_periods"].as_u64().unwrap();
        let period = c["period_exact"].as_u64().unwrap() as usize;
        let cycle: Vec<[f64; 2]> = c["cycle"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
            .collect();
        let eq = paper(omega, zeta);
        let record = 4 * period as u64;
        let (pe, st) = poincare(&eq, &exact(), init, transient, record);
        let (pd, _) = poincare(
            &eq,
            &settings(SolverMethod::Dopri5, 1e-12),
            init,
            transient,
            record,
        );
        assert_eq!(
            detect_period(&pe, 8, 1e-9),
            Some(period),
            "Ω = {omega}: exact period"
        );
        assert_eq!(
            detect_period(&pd, 8, 1e-9),
            Some(period),
            "Ω = {omega}: dopri5 period"
        );
        let d_dp = set_distance(&pe[..period], &pd[..period]);
        let d_ref = set_distance(&pe[..period], &cycle);
        // Same phase within the cycle too: the runs start alike.
        let d_pointwise = pe
            .iter()
            .zip(&pd)
            .map(|(a, b)| dist(*a, *b))
            .fold(0.0, f64::max);
        println!(
            "Ω = {omega}, ζ = {zeta}, x0 = {init:?}: period {period}, exact vs dopri5 1e-12 {d_dp:.2e} (pointwise {d_pointwise:.2e}), vs reference {d_ref:.2e}; {} segments, {} crossings, {} grazings",
            st.segments, st.crossings, st.grazings
        );
        assert!(d_dp < 1e-9, "Ω = {omega}: exact vs dopri5 {d_dp:e}");
        assert!(d_ref < 1e-6, "Ω = {omega}: exact vs reference {d_ref:e}");
        assert!(st.segments > 0 && st.crossings > 0);
    }
}

/// Time series of x over `record` periods after `transient` (`samples` per period, both ends).
fn series(
    eq: &GearEquation,
    s: &SolverSettings,
    initial: [f64; 2],
    transient: u64,
    record: u64,
    samples: u32,
) -> (Vec<f64>, Vec<f64>, f64, f64) {
    let never = || false;
    let cfg = RecorderConfig {
        period: eq.period,
        transient_periods: transient,
        record_periods: record,
        samples_per_period: samples,
        spectrum_samples_per_period: 0,
        extremes_over_whole_run: false,
    };
    let mut rec = Recorder::<2>::new(cfg, &never);
    if transient == 0 {
        rec.note_x(initial[0]);
    }
    let out = integrate(
        eq,
        s,
        initial,
        transient + record,
        &RunLimits::default(),
        &mut rec,
    );
    assert_eq!(out.reason, StopReason::Completed);
    let ts = rec.time_series;
    (ts.tau, ts.x, rec.x_min, rec.x_max)
}

fn model(omega: f64, zeta: f64, fm: f64, fah: f64, stiffness: MeshStiffness) -> GearPair {
    GearPair {
        omega,
        zeta,
        fm,
        fah,
        stiffness,
        ..GearPair::default()
    }
}

/// the validation cases (docs/model.md): constant stiffness, teeth never separate: after the transient
/// x = 1 + fm/k0 + A sin(Ωτ + φ − δ). The exact solver matches to 1e-12 (samples and extremes),
/// and the Floquet multipliers are e^{(−ζ ± iωd)T}: modulus e^{−ζT}.
#[test]
fn linear_limit_matches_its_closed_form_and_multipliers() {
    for &(omega, zeta, k0, phi) in &[
        (0.8, 0.05, 1.3, 0.3),
        (1.7, 0.02, 1.0, 0.0),
        (0.4, 0.3, 2.0, -1.0),
    ] {
        let (fm, fah) = (1.0, 0.01);
        let mut g = model(omega, zeta, fm, fah, MeshStiffness::Constant { k0 });
        g.phi = phi;
        let eq = g.equation();
        let a = fah * omega * omega
            / ((k0 - omega * omega).powi(2) + (2.0 * zeta * omega).powi(2)).sqrt();
        let delta = (2.0 * zeta * omega).atan2(k0 - omega * omega);
        let transient = (40.0 / (zeta * eq.period)).ceil() as u64; // e^{−40} decay
        let (tau, x, x_min, x_max) = series(&eq, &exact(), [0.0, 0.0], transient, 5, 32);
        let worst = tau
            .iter()
            .zip(&x)
            .map(|(t, x)| (x - (1.0 + fm / k0 + a * (omega * t + phi - delta).sin())).abs())
            .fold(0.0, f64::max);
        println!("linear limit Ω = {omega}: worst |x − closed form| = {worst:.2e}, extremes {:.2e} {:.2e}",
            x_min - (1.0 + fm / k0 - a), x_max - (1.0 + fm / k0 + a));
        assert!(worst < 1e-12, "Ω = {omega}: {worst:e}");
        assert!((x_min - (1.0 + fm / k0 - a)).abs() < 1e-12);
        assert!((x_max - (1.0 + fm / k0 + a)).abs() < 1e-12);

        let spec = SimulationSpec {
            model: g.clone(),
            transient_periods: transient,
            solver: exact(),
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
        assert_eq!(r.motion, Motion::Periodic { period: 1 });
        assert_eq!(r.impact, Some(ImpactState::NoImpact));
        let mu = r
            .floquet_multipliers
            .expect("multipliers of a periodic motion");
        let t = eq.period;
        let wd = (k0 - zeta * zeta).sqrt();
        for m in &mu {
            assert!(
                (m.norm() - (-zeta * t).exp()).abs() < 1e-12,
                "|μ| = {} vs {}",
                m.norm(),
                (-zeta * t).exp()
            );
        }
        // The pair e^{−ζT} e^{±iωdT}.
        let want = Complex {
            re: (-zeta * t).exp() * (wd * t).cos(),
            im: (-zeta * t).exp() * (wd * t).sin().abs(),
        };
        assert!((mu[0].re - want.re).abs() < 1e-12 && (mu[0].im.abs() - want.im).abs() < 1e-12);
        // The Lyapunov exponent of the orbit: ln|μ|/T = −ζ.
        assert!((r.lyapunov_exponent.unwrap() + zeta).abs() < 1e-12);
        // dopri5's variational equation (tangents carried along, not error-controlled).
        let spec = SimulationSpec {
            solver: settings(SolverMethod::Dopri5, 1e-12),
            ..spec
        };
        let r = simulate(
            &spec,
            &Limits::default(),
            &Cancel::new(),
            &WorkCounters::default(),
        )
        .unwrap();
        for m in r.floquet_multipliers.unwrap() {
            let d = m.norm() - (-zeta * t).exp();
            println!("  dopri5 1e-12: |μ| − e^(−ζT) = {d:.2e}");
            assert!(d.abs() < 1e-9, "dopri5 |μ| = {}", m.norm());
        }
    }
}

/// the validation cases (docs/model.md): free flight in the dead zone with fm = fah = 0:
/// x = x0 + v0 (1 − e^{−2ζτ})/(2ζ), and x0 + v0 τ at ζ = 0.
#[test]
fn free_flight_matches_its_closed_form() {
    for &(zeta, x0, v0) in &[
        (0.02, -0.3, 0.03),
        (0.0, -0.5, 1e-3),
        (10.0, 0.9, -30.0),
        (1e-9, 0.0, 1e-3),
    ] {
        let eq = model(0.7, zeta, 0.0, 0.0, MeshStiffness::default()).equation();
        let (tau, x, _, _) = series(&eq, &exact(), [x0, v0], 0, 20, 16);
        let worst = tau
            .iter()
            .zip(&x)
            .map(|(t, x)| {
                let z: f64 = 2.0 * zeta * t;
                let flight = if zeta == 0.0 {
                    *t
                } else {
                    -(-z).exp_m1() / (2.0 * zeta)
                };
                (x - (x0 + v0 * flight)).abs()
            })
            .fold(0.0, f64::max);
        println!("free flight ζ = {zeta}: worst {worst:.2e}");
        assert!(x.iter().all(|x| x.is_finite() && x.abs() < 1.0));
        assert!(worst < 1e-13, "ζ = {zeta}: {worst:e}");
    }
}

/// ζ = 0 at an exact resonance k0 = Ω² in contact: the secular solution
/// x = 2 + (a/(2Ω²)) sin Ωτ − (a/(2Ω)) τ cos Ωτ (a = fah Ω², from x = 2, v = 0) stays finite.
#[test]
fn undamped_exact_resonance_follows_the_secular_solution() {
    let omega: f64 = 1.0;
    let (fm, fah) = (1.0, 0.01);
    let eq = model(
        omega,
        0.0,
        fm,
        fah,
        MeshStiffness::Constant { k0: omega * omega },
    )
    .equation();
    let a = fah * omega * omega;
    let (tau, x, _, _) = series(&eq, &exact(), [2.0, 0.0], 0, 20, 16);
    let worst = tau
        .iter()
        .zip(&x)
        .map(|(t, x)| {
            let want = 2.0 + a / (2.0 * omega * omega) * (omega * t).sin()
                - a / (2.0 * omega) * t * (omega * t).cos();
            (x - want).abs()
        })
        .fold(0.0, f64::max);
    println!("undamped resonance: worst {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Exact against dopri5 across the regimes the closed forms distinguish: over-, critically
/// and undamped contact, a stiffness phase that puts the switches off the Poincaré instants,
/// several excitation harmonics, fast and slow meshing, back-side impacts. From the same
/// initial state: the same contact changes; Poincaré points within 1e-9 of dopri5 at 1e-12
/// over the first periods (before any chaotic transient amplifies dopri5's own error), and
/// dopri5 converging to the exact solution as its tolerance falls (1e-12 → 1e-14).
#[test]
fn exact_agrees_with_dopri5_across_regimes() {
    let rect = |phase: f64| MeshStiffness::Rectangular {
        contact_ratio: 1.68,
        a: 0.116,
        b: 0.414,
        phase,
    };
    let mut harmonics = model(0.9, 0.05, 0.1, 0.2, rect(0.37));
    harmonics.excitation_harmonics = vec![
        ExcitationHarmonic {
            order: 2,
            amplitude: 0.05,
            phase: 0.3,
        },
        ExcitationHarmonic {
            order: 3,
            amplitude: 0.02,
            phase: -1.2,
        },
    ];
    let cases: Vec<(&str, GearPair, [f64; 2], u64)> = vec![
        (
            "over-damped",
            model(0.8, 1.5, 0.1, 3.0, rect(0.0)),
            [0.0, 0.0],
            10,
        ),
        (
            "critical k0 = ζ² = 1",
            model(0.8, 1.0, 0.1, 3.0, MeshStiffness::Constant { k0: 1.0 }),
            [0.0, 0.0],
            10,
        ),
        (
            "undamped",
            model(1.3, 0.0, 0.1, 0.2, rect(0.0)),
            [0.0, 0.0],
            10,
        ),
        ("phase 0.37 + harmonics", harmonics, [0.0, 0.0], 10),
        (
            "fast mesh Ω = 5",
            model(5.0, 0.05, 0.1, 0.05, rect(0.0)),
            [0.0, 0.0],
            20,
        ),
        (
            "slow mesh Ω = 0.2",
            model(0.2, 0.05, 0.1, 0.5, rect(0.2)),
            [0.0, 0.0],
            10,
        ),
        (
            "back-side impacts",
            model(1.6, 0.05, 0.1, 0.2, rect(0.0)),
            [-1.5, -1.0],
            10,
        ),
    ];
    for (name, g, init, periods) in cases {
        let eq = g.equation();
        let (pe, st) = poincare(&eq, &exact(), init, 0, periods);
        let (p12, s12) = poincare(
            &eq,
            &settings(SolverMethod::Dopri5, 1e-12),
            init,
            0,
            periods,
        );
        let (p14, _) = poincare(
            &eq,
            &settings(SolverMethod::Dopri5, 1e-14),
            init,
            0,
            periods,
        );
        let worst = |p: &[[f64; 2]]| {
            pe.iter()
                .zip(p)
                .map(|(a, b)| dist(*a, *b))
                .fold(0.0, f64::max)
        };
        let (e12, e14) = (worst(&p12), worst(&p14));
        println!(
            "{name}: {periods} periods, worst |exact − dopri5| {e12:.2e} at 1e-12, {e14:.2e} at 1e-14; {} segments, {} crossings ({} dopri5), {} grazings",
            st.segments, st.crossings, s12.crossings, st.grazings
        );
        assert!(
            st.crossings > 0,
            "{name}: no impacts, the case tests nothing"
        );
        assert_eq!(st.crossings, s12.crossings, "{name}");
        assert!(e12 < 1e-9, "{name}: {e12:e}");
        assert!(
            e14 < 0.5 * e12 || e14 < 1e-13,
            "{name}: dopri5 does not converge to exact: {e12:e} → {e14:e}"
        );
    }
}

/// Sweeps and impact maps take `solver.method = "exact"` through the same dispatch and give
/// the motions and impact states dopri5 gives.
#[test]
fn sweeps_and_impact_maps_run_with_the_exact_solver() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    // Regular parts of the paper's Ω axis (period 2, then period 1). From (0, 0) the runs
    // may pass a chaotic transient, where the solvers' tiny differences grow until the
    // trajectories part (they then reach the attractor at different phases): compare the
    // recorded cycles as sets, after a transient long enough for both to settle.
    let run = |solver: SolverSettings, start: f64, stop: f64| {
        let spec = SweepSpec {
            start,
            stop,
            points: 3,
            transient_periods: 600,
            record_periods: 40,
            max_period: 16,
            solver,
            ..SweepSpec::default()
        };
        let mut pts = Vec::new();
        sweep(
            &spec,
            &Limits::default(),
            &pool,
            &Cancel::new(),
            &WorkCounters::default(),
            |p| {
                pts.push(p);
                std::ops::ControlFlow::Continue(())
            },
        )
        .unwrap();
        pts
    };
    let mut pe = run(exact(), 1.64, 1.72);
    pe.extend(run(exact(), 2.0, 2.4));
    let mut pd = run(settings(SolverMethod::Dopri5, 1e-12), 1.64, 1.72);
    pd.extend(run(settings(SolverMethod::Dopri5, 1e-12), 2.0, 2.4));
    assert!(pe
        .iter()
        .all(|p| matches!(p.motion, Motion::Periodic { .. })));
    for (a, b) in pe.iter().zip(&pd) {
        assert_eq!(a.motion, b.motion, "Ω = {}", a.value);
        assert_eq!(a.impact, b.impact, "Ω = {}", a.value);
        if matches!(a.motion, Motion::Periodic { .. }) {
            let d = set_distance(&a.poincare, &b.poincare);
            assert!(d < 1e-8, "Ω = {}: {d:e}", a.value);
            assert!(a.stats.segments > 0 && b.stats.segments == 0);
        }
    }
    let map = |solver: SolverSettings| {
        let spec = ImpactMapSpec {
            grid: [4, 3],
            transient_periods: 200,
            record_periods: 32,
            max_period: 16,
            solver,
            ..ImpactMapSpec::default()
        };
        impact_map(
            &spec,
            &Limits::default(),
            &pool,
            &Cancel::new(),
            &WorkCounters::default(),
            true,
            |_| std::ops::ControlFlow::Continue(()),
        )
        .unwrap()
    };
    let me = map(exact());
    let md = map(settings(SolverMethod::Dopri5, 1e-12));
    assert_eq!(me.rows, md.rows);
    assert_eq!(me.counts, md.counts);
    assert!(me.stats.solver.segments > 0);
}

/// The exact solver needs a piecewise-constant stiffness: a Fourier stiffness with it is an
/// invalid request (a 422 in the API) naming `solver.method` and saying why.
#[test]
fn fourier_stiffness_with_the_exact_solver_is_rejected_on_solver_method() {
    let fourier = MeshStiffness::Fourier {
        k0: 1.0,
        harmonics: vec![StiffnessHarmonic {
            order: 1,
            amplitude: 0.2,
            phase: 0.0,
        }],
    };
    let spec = SimulationSpec {
        model: GearPair {
            stiffness: fourier.clone(),
            ..GearPair::default()
        },
        solver: exact(),
        ..SimulationSpec::default()
    };
    match simulate(
        &spec,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    ) {
        Err(JobError::Invalid(p)) => {
            assert_eq!(p.0.len(), 1, "{p:?}");
            assert_eq!(p.0[0].field, "solver.method");
            assert!(
                p.0[0].message.contains("piecewise constant") && p.0[0].message.contains("Fourier")
            );
        }
        other => panic!("expected an invalid request, got {other:?}"),
    }
    // The same request with dopri5 is fine, and so is exact with the other stiffness models.
    let ok = SimulationSpec {
        solver: SolverSettings::default(),
        transient_periods: 10,
        ..spec.clone()
    };
    assert!(simulate(
        &ok,
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default()
    )
    .is_ok());
    let sweep_spec = SweepSpec {
        model: spec.model.clone(),
        solver: exact(),
        ..SweepSpec::default()
    };
    match sweep_spec.validate(&Limits::default()) {
        Err(JobError::Invalid(p)) => assert_eq!(p.0[0].field, "solver.method"),
        other => panic!("{other:?}"),
    }
    for stiffness in [
        MeshStiffness::default(),
        MeshStiffness::Constant { k0: 1.0 },
    ] {
        let s = SimulationSpec {
            model: GearPair {
                stiffness,
                ..GearPair::default()
            },
            solver: exact(),
            ..SimulationSpec::default()
        };
        assert!(s.validate(&Limits::default()).is_ok());
    }
}

/// No allocation in the segment loop: a run of 2000 periods allocates exactly what a run of
/// 10 periods does (the per-run buffers).
#[test]
fn the_segment_loop_does_not_allocate() {
    struct Nothing;
    impl<const N: usize> Observer<N> for Nothing {}
    let g = GearPair {
        excitation_harmonics: vec![ExcitationHarmonic {
            order: 2,
            amplitude: 0.05,
            phase: 0.3,
        }],
        ..GearPair::default()
    };
    let eq = g.equation();
    let count = |periods: u64| {
        let before = allocations();
        let out = integrate_exact(
            &eq,
            [0.0, 0.0, 1.0, 0.0],
            periods,
            &RunLimits::default(),
            &mut Nothing,
        );
        assert_eq!(out.reason, StopReason::Completed);
        (allocations() - before, out.stats.segments)
    };
    let (short, s1) = count(10);
    let (long, s2) = count(2000);
    assert!(s2 > 100 * s1 / 2);
    assert_eq!(
        short, long,
        "allocations: {short} for 10 periods, {long} for 2000"
    );
}

/// A period doubling in the Ω sweep of the paper preset (ζ = 0.02): the period-1 orbit
/// (Ω ≈ 1.748 from (0, 0)) gives way to a period-2 orbit (Ω ≈ 1.746) as Ω decreases.
/// The period-1 orbit is followed through the bifurcation by Newton's method on the Poincaré
/// map (so also where it is unstable) and Ω_c is located by bisection on μ₁ + 1. Asserted:
/// - before (Ω > Ω_c): the critical multiplier is real, in (−1, 0), and its modulus grows
///   towards 1 as Ω → Ω_c, at a non-zero rate (a transversal crossing);
/// - past it (Ω < Ω_c): the period-1 orbit is unstable with a real multiplier below −1
///   moving away from −1, and a stable period-2 orbit exists (a plain run from (0, 0) settles
///   on it) whose multipliers are real in (0, 1), the largest tending to 1 as Ω → Ω_c;
/// - the normal form of a supercritical flip: period-2 points at a distance ∝ √(Ω_c − Ω) from
///   the period-1 point, `1 − μ(P2) ≈ 4 (|μ(P1)| − 1)`, and the other period-2 multiplier the
///   square of the period-1 orbit's other multiplier;
/// - dopri5's variational equation gives the same multipliers (same side of −1);
/// - every monodromy satisfies Liouville, μ₁μ₂ = e^{−2ζpT}.
#[test]
fn a_multiplier_passes_through_minus_one_at_a_period_doubling() {
    let zeta = 0.02;
    let eq = |omega: f64| model(omega, zeta, 0.1, 0.2, MeshStiffness::default()).equation();
    let lim = RunLimits::default();
    let liouville = |m: &geardyn::analysis::Monodromy| {
        let [[a, b], [c, d]] = m.matrix;
        let want = (-2.0 * zeta * m.duration).exp();
        assert!(
            ((a * d - b * c) - want).abs() < 1e-12 * want,
            "det {} vs {want}",
            a * d - b * c
        );
    };
    // The period-1 orbit at Ω = 1.75 from a plain run.
    let start = {
        let r = simulate(
            &SimulationSpec {
                model: model(1.75, zeta, 0.1, 0.2, MeshStiffness::default()),
                transient_periods: 600,
                solver: exact(),
                ..SimulationSpec::default()
            },
            &Limits::default(),
            &Cancel::new(),
            &WorkCounters::default(),
        )
        .unwrap();
        assert_eq!(r.motion, Motion::Periodic { period: 1 });
        r.final_state
    };
    let p1 = |omega: f64| {
        let o = periodic_orbit(&eq(omega), &exact(), start, 1, 1e-13, 30, &lim)
            .expect("Newton converges");
        liouville(&o.monodromy);
        (o.monodromy.multipliers(), o.state)
    };
    let (mut lo, mut hi) = (1.745, 1.749);
    assert!(p1(lo).0[0].re < -1.0 && p1(hi).0[0].re > -1.0);
    while hi - lo > 1e-10 {
        let m = 0.5 * (lo + hi);
        if p1(m).0[0].re < -1.0 {
            lo = m
        } else {
            hi = m
        }
    }
    let oc = 0.5 * (lo + hi);
    println!("period doubling at Ω_c = {oc:.9}");
    assert!(oc > 1.746 && oc < 1.748, "Ω_c = {oc}");

    // Before: real, in (−1, 0), modulus increasing towards 1.
    let mut last = 0.0;
    for d in [2e-3, 1e-3, 5e-4, 1e-4, 1e-5] {
        let (mu, _) = p1(oc + d);
        println!(
            "  Ω_c + {d:e}: period 1, μ = {:.8}, {:.8}",
            mu[0].re, mu[1].re
        );
        assert!(mu[0].im == 0.0 && mu[1].im == 0.0);
        assert!(mu[0].re > -1.0 && mu[0].re < 0.0);
        assert!(mu[0].norm() > last);
        last = mu[0].norm();
        let speed = (1.0 - mu[0].norm()) / d;
        assert!(speed > 10.0 && speed < 20.0, "d|μ|/dΩ ≈ {speed}");
    }
    assert!(1.0 - last < 2e-4);

    // Past: the period-1 orbit is unstable, and a stable period-2 orbit is born.
    let far = oc - 2e-3;
    let r = simulate(
        &SimulationSpec {
            model: model(far, zeta, 0.1, 0.2, MeshStiffness::default()),
            transient_periods: 2000,
            solver: exact(),
            ..SimulationSpec::default()
        },
        &Limits::default(),
        &Cancel::new(),
        &WorkCounters::default(),
    )
    .unwrap();
    assert_eq!(r.motion, Motion::Periodic { period: 2 });
    let mu_run = r.floquet_multipliers.unwrap();
    let mut y2 = r.final_state;
    let mut last_p1 = f64::INFINITY;
    let mut last_p2 = 0.0;
    let mut sep_ratio = Vec::new();
    let mu_other_c = p1(oc).0[1].re;
    for d in [2e-3, 1e-3, 5e-4, 1e-4, 1e-5] {
        let (mu1, y1) = p1(oc - d);
        let o2 =
            periodic_orbit(&eq(oc - d), &exact(), y2, 2, 1e-13, 50, &lim).expect("period-2 orbit");
        liouville(&o2.monodromy);
        y2 = o2.state;
        let mu2 = o2.monodromy.multipliers();
        let ratio = (1.0 - mu2[0].re) / (mu1[0].norm() - 1.0);
        let sep = dist(y1, y2) / d.sqrt();
        println!("  Ω_c − {d:e}: period 1 μ = {:.8}; period 2 μ = {:.8}, {:.8}; (1 − μ₂)/(|μ₁| − 1) = {ratio:.4}; |P2 − P1|/√d = {sep:.4}",
            mu1[0].re, mu2[0].re, mu2[1].re);
        assert!(mu1[0].im == 0.0 && mu1[0].re < -1.0);
        assert!(mu1[0].norm() < last_p1);
        last_p1 = mu1[0].norm();
        if d == 2e-3 {
            // The plain run's multipliers are those of the Newton orbit.
            assert!(
                (mu_run[0].re - mu2[0].re).abs() < 1e-8 && (mu_run[0].im - mu2[0].im).abs() < 1e-8
            );
        }
        if d <= 1e-3 {
            assert!(mu2[0].im == 0.0 && mu2[1].im == 0.0);
            assert!(mu2[0].re > 0.0 && mu2[0].re < 1.0 && mu2[1].re > 0.0);
            assert!(mu2[0].re > last_p2);
            last_p2 = mu2[0].re;
        }
        sep_ratio.push(sep);
        if d == 1e-5 {
            assert!((ratio - 4.0).abs() < 0.05, "normal form ratio {ratio}");
            assert!((mu2[1].re - mu_other_c * mu_other_c).abs() < 1e-3);
            assert!(1.0 - mu2[0].re < 1e-3);
        }
    }
    let (smin, smax) = sep_ratio
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
    assert!(smax / smin < 1.05, "|P2 − P1| ∝ √(Ω_c − Ω): {sep_ratio:?}");

    // dopri5's variational equation on both sides.
    for d in [1e-4, -1e-4] {
        let (mu, y) = p1(oc + d);
        let m = monodromy(
            &eq(oc + d),
            &settings(SolverMethod::Dopri5, 1e-12),
            y,
            1,
            &lim,
            &|| false,
        )
        .unwrap();
        let mu_dp = m.multipliers();
        assert!(
            (mu_dp[0].re - mu[0].re).abs() < 1e-6,
            "{} vs {}",
            mu_dp[0].re,
            mu[0].re
        );
        assert_eq!(mu_dp[0].re < -1.0, d < 0.0);
    }
}

/// A gap crossed within one dopri5 step (|v| ≈ 390 against a gap of width 2): dopri5 once
/// flipped to the boundary just left and skipped the gap (Drive → Gap → Drive at one instant,
/// then Drive → Back). Both solvers now see the same sequence of contact changes, at the same
/// times.
#[test]
fn a_gap_crossed_within_one_step_is_seen_by_both_solvers() {
    use geardyn::model::Contact;
    struct Changes(Vec<(f64, Contact, Contact)>);
    impl Observer<2> for Changes {
        fn contact_change(&mut self, t: f64, from: Contact, to: Contact) {
            self.0.push((t, from, to));
        }
    }
    let eq = model(
        0.252,
        2.529e-4,
        -0.89,
        0.40,
        MeshStiffness::Constant {
            k0: 0.011337148905538622,
        },
    )
    .equation();
    let init = [353.60085287350853, -388.8147774723602];
    let run = |s: SolverSettings| {
        let mut c = Changes(Vec::new());
        let out = integrate(&eq, &s, init, 5, &RunLimits::default(), &mut c);
        assert_eq!(out.reason, StopReason::Completed);
        c.0
    };
    let ce = run(exact());
    let cd = run(settings(SolverMethod::Dopri5, 1e-12));
    assert_eq!(ce.len(), 10);
    assert_eq!(ce.len(), cd.len(), "{cd:?}");
    for (a, b) in ce.iter().zip(&cd) {
        assert_eq!((a.1, a.2), (b.1, b.2));
        assert!((a.0 - b.0).abs() < 1e-9, "{} vs {}", a.0, b.0);
    }
    // Each gap visit lasts |2/v| ≈ 5 ms.
    for w in ce.windows(2).filter(|w| w[0].2 == Contact::Gap) {
        assert!(w[1].0 - w[0].0 > 4e-3 && w[1].0 - w[0].0 < 6e-3);
    }
}
