//! Continuation of periodic orbits, checked against numbers found independently: closed
//! forms of the linear limit, brute-force runs on both sides of each located bifurcation,
//! the reference cycles of tests/data, and one-parameter points on a two-parameter curve.

use std::ops::ControlFlow;

use geardyn::analysis::{periodic_orbit, ImpactState, Motion, Recorder, RecorderConfig};
use geardyn::continuation::{
    Bifurcation, BranchEnd, BranchPoint, CurveKind, CurvePoint, EndReason, Line,
};
use geardyn::jobs::{
    continuation, run_trajectory, Cancel, ContinuationSpec, CurveSpec, JobError, Limits,
    RunSettings, SweepParameter, TrajectoryOptions, WorkCounters,
};
use geardyn::model::{GearPair, MeshStiffness};
use geardyn::solve::{integrate, RunLimits, SolverMethod, SolverSettings};

/// Ω_c of the paper preset's period doubling near 1.7464 (tests/exact.rs, by bisection on
/// the multiplier of Newton orbits).
const PAPER_PD: f64 = 1.746413791;

fn exact() -> SolverSettings {
    SolverSettings {
        method: SolverMethod::Exact,
        ..SolverSettings::default()
    }
}

struct Run {
    points: Vec<BranchPoint>,
    bifurcations: Vec<Bifurcation>,
    ends: Vec<BranchEnd>,
    curve: Vec<CurvePoint>,
}

fn run(spec: &ContinuationSpec) -> Run {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut out = Run {
        points: vec![],
        bifurcations: vec![],
        ends: vec![],
        curve: vec![],
    };
    let counters = WorkCounters::default();
    continuation(
        spec,
        &Limits::default(),
        &pool,
        &Cancel::new(),
        &counters,
        |l| {
            match l {
                Line::Point(p) => out.points.push(p),
                Line::Bifurcation(b) => out.bifurcations.push(b),
                Line::BranchEnd(e) => out.ends.push(e),
                Line::CurvePoint(c) => out.curve.push(c),
            }
            ControlFlow::Continue(())
        },
    )
    .expect("the continuation runs");
    assert!(counters.periods.load(std::sync::atomic::Ordering::Relaxed) > 0);
    out
}

fn paper(omega: f64, zeta: f64) -> GearPair {
    GearPair {
        omega,
        zeta,
        ..GearPair::default()
    }
}

fn set_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let one = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .map(|p| {
                b.iter()
                    .map(|q| (p[0] - q[0]).hypot(p[1] - q[1]))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

/// Distance from `y` to the nearest point of `cycle`.
fn nearest(y: [f64; 2], cycle: &[[f64; 2]]) -> f64 {
    cycle
        .iter()
        .map(|q| (y[0] - q[0]).hypot(y[1] - q[1]))
        .fold(f64::INFINITY, f64::min)
}

/// A brute-force run: the period reached from `initial` after a long transient.
fn brute_force(model: &GearPair, initial: [f64; 2], transient: u64) -> (Motion, Vec<[f64; 2]>) {
    let rs = RunSettings {
        transient_periods: transient,
        record_periods: 64,
        max_period: 32,
        period_tolerance: 1e-6,
        solver: exact(),
        // A plain run of that transient: no extension by the converged-label rule.
        max_transient_periods: transient,
    };
    let t = run_trajectory(
        &model.equation(),
        &rs,
        initial,
        TrajectoryOptions::default(),
        &Cancel::new(),
    )
    .unwrap();
    (t.motion, t.poincare)
}

/// Exact x_min, x_max over p periods of the orbit through `y` (an independent observer).
fn extremes(model: &GearPair, y: [f64; 2], p: u64) -> (f64, f64) {
    let never = || false;
    let cfg = RecorderConfig {
        period: model.period(),
        transient_periods: 0,
        record_periods: p,
        samples_per_period: 0,
        spectrum_samples_per_period: 0,
        extremes_over_whole_run: false,
    };
    let mut rec = Recorder::<2>::new(cfg, &never);
    rec.note_x(y[0]);
    integrate(
        &model.equation(),
        &exact(),
        y,
        p,
        &RunLimits::default(),
        &mut rec,
    );
    (rec.x_min, rec.x_max)
}

fn paper_branch(
    start: f64,
    stop: f64,
    initial: Option<[f64; 2]>,
    period: Option<u32>,
) -> ContinuationSpec {
    ContinuationSpec {
        start,
        stop,
        initial,
        period,
        ..ContinuationSpec::default()
    }
}

#[test]
fn linear_limit_multipliers_follow_the_closed_form_and_nothing_bifurcates() {
    let (k0, zeta) = (1.0f64, 0.02f64);
    let spec = ContinuationSpec {
        model: GearPair {
            zeta,
            fm: 1.0,
            fah: 0.01,
            stiffness: MeshStiffness::Constant { k0 },
            ..GearPair::default()
        },
        start: 0.5,
        stop: 1.5,
        ..ContinuationSpec::default()
    };
    let r = run(&spec);
    assert!(r.bifurcations.is_empty(), "{:?}", r.bifurcations);
    assert!(r.points.len() > 20);
    let last = r.points.last().unwrap();
    assert!(
        last.value > 1.45,
        "the branch covers the range: {}",
        last.value
    );
    let wd = (k0 - zeta * zeta).sqrt();
    for p in &r.points {
        let t = std::f64::consts::TAU / p.value;
        let modulus = (-zeta * t).exp();
        let (c, s) = ((wd * t).cos(), (wd * t).sin());
        let want = [[modulus * c, modulus * s], [modulus * c, -modulus * s]];
        let got: Vec<[f64; 2]> = p.floquet_multipliers.iter().map(|m| [m.re, m.im]).collect();
        // As sets: the order of a complex pair is fixed, a real pair may swap.
        let d = set_distance(&got, &want);
        // Near Ω = ω_d/n the pair is a double eigenvalue: there rounding is amplified to √ε.
        let tol = if s.abs() < 1e-3 { 1e-7 } else { 1e-10 };
        assert!(d < tol, "Ω = {}: {got:?} vs {want:?}", p.value);
        assert!(p.stable && p.impact == ImpactState::NoImpact);
    }
}

#[test]
fn the_paper_period_doubling_is_located_and_confirmed_by_brute_force() {
    let r = run(&paper_branch(1.75, 1.70, None, None));
    let pd: Vec<&Bifurcation> = r
        .bifurcations
        .iter()
        .filter(|b| b.kind == "period-doubling" && b.period == 1)
        .collect();
    assert_eq!(pd.len(), 1, "{:?}", r.bifurcations);
    let pd = pd[0];
    assert!((pd.value - PAPER_PD).abs() < 1e-8, "Ω_c = {}", pd.value);
    assert!((pd.floquet_multipliers[0].re + 1.0).abs() < 1e-8);
    // Brute force on both sides, from the orbit.
    let y = pd.poincare[0];
    let (above, _) = brute_force(&paper(pd.value + 2e-3, 0.02), y, 3000);
    let (below, cycle) = brute_force(&paper(pd.value - 2e-3, 0.02), y, 3000);
    assert_eq!(above, Motion::Periodic { period: 1 });
    assert_eq!(below, Motion::Periodic { period: 2 });
    // The period-2 branch switched onto there holds the brute-force cycle.
    let b2 = pd.new_branch.expect("branch switching");
    let near = r
        .points
        .iter()
        .filter(|p| p.branch == b2)
        .min_by(|a, b| {
            (a.value - (pd.value - 2e-3))
                .abs()
                .total_cmp(&(b.value - (pd.value - 2e-3)).abs())
        })
        .unwrap();
    assert!(near.stable && (near.value - (pd.value - 2e-3)).abs() < 0.02);
    let (motion, near_cycle) = brute_force(&paper(near.value, 0.02), y, 3000);
    assert_eq!(motion, Motion::Periodic { period: 2 });
    assert!(
        set_distance(&near.poincare, &near_cycle) < 1e-6,
        "{:?} vs {near_cycle:?}",
        near.poincare
    );
    assert!(set_distance(&cycle, &near_cycle) < 0.1);
    // The period-1 branch past it is unstable: a multiplier below −1.
    assert!(r
        .points
        .iter()
        .filter(|p| p.branch == 0 && p.value < pd.value - 1e-3)
        .all(|p| !p.stable && p.floquet_multipliers[0].re < -1.0));
}

/// The branch of the paper's period-2 orbit at Ω = 0.7 (the first reference cycle) up to its
/// reconnection with the period-1 orbit near Ω_c; period 2 only.
fn period_two_branch() -> Run {
    run(&ContinuationSpec {
        initial: Some([0.3462900566446692, -0.25624980707862277]),
        period: Some(2),
        max_period: 2,
        ..paper_branch(0.7, 1.9, None, None)
    })
}

#[test]
fn cascade_period_doublings_are_confirmed_by_brute_force() {
    // p = 2 → 4 on the period-2 branch, and p = 4 → 8 on the branch born there.
    let r = run(&ContinuationSpec {
        initial: Some([0.3462900566446692, -0.25624980707862277]),
        period: Some(2),
        max_period: 8,
        max_points: 400,
        ..paper_branch(0.7, 0.85, None, None)
    });
    let mut checked = 0;
    for p in [2, 4] {
        let pd = r
            .bifurcations
            .iter()
            .find(|b| {
                b.kind == "period-doubling" && b.period == p && b.value > 0.72 && b.value < 0.85
            })
            .unwrap_or_else(|| panic!("a period doubling of period {p}: {:?}", r.bifurcations));
        let y = pd.poincare[0];
        let d = 1e-3;
        let sides = [pd.value - d, pd.value + d].map(|w| brute_force(&paper(w, 0.02), y, 4000).0);
        let want = [
            Motion::Periodic { period: p },
            Motion::Periodic { period: 2 * p },
        ];
        assert!(
            sides == want || sides == [want[1], want[0]],
            "period {p} at Ω = {}: {sides:?}",
            pd.value
        );
        checked += 1;
    }
    assert_eq!(checked, 2);
}

#[test]
fn the_reference_cycles_lie_on_branches_found_again_out_and_back() {
    for (initial, period, cycle) in [
        (
            [0.3462900566446692, -0.25624980707862277],
            2u32,
            vec![
                [0.3462900566446692, -0.25624980707862277],
                [0.9285345018116034, -0.2809608245890937],
            ],
        ),
        (
            [-2.3364963255042643, 1.542631644036216],
            1,
            vec![[-2.3364963255042643, 1.542631644036216]],
        ),
    ] {
        let out = run(&ContinuationSpec {
            initial: Some(initial),
            period: Some(period),
            max_period: period,
            max_step: 0.01,
            ..paper_branch(0.7, 0.74, None, None)
        });
        let first = &out.points[0];
        assert!(
            set_distance(&first.poincare, &cycle) < 1e-8,
            "{:?}",
            first.poincare
        );
        let last = out.points.iter().rfind(|p| p.branch == 0).unwrap();
        assert!(last.value > 0.73, "{:?} {:?}", out.ends, out.bifurcations);
        // Back from the far end, past 0.7.
        let back = run(&ContinuationSpec {
            initial: Some(last.poincare[0]),
            period: Some(period),
            max_period: period,
            ..paper_branch(last.value, 0.68, None, None)
        });
        let pts: Vec<&BranchPoint> = back.points.iter().filter(|p| p.branch == 0).collect();
        let k = pts
            .windows(2)
            .position(|w| (w[0].value - 0.7) * (w[1].value - 0.7) <= 0.0)
            .expect("the way back passes 0.7");
        let (a, b) = (pts[k], pts[k + 1]);
        let s = (0.7 - a.value) / (b.value - a.value);
        let y = [
            a.poincare[0][0] + s * (b.poincare[0][0] - a.poincare[0][0]),
            a.poincare[0][1] + s * (b.poincare[0][1] - a.poincare[0][1]),
        ];
        assert!(nearest(y, &cycle) < 1e-2, "interpolated {y:?}");
        let o = periodic_orbit(
            &paper(0.7, 0.02).equation(),
            &exact(),
            y,
            u64::from(period),
            1e-12,
            30,
            &RunLimits::default(),
        )
        .unwrap();
        assert!(nearest(o.state, &cycle) < 1e-8, "{:?}", o.state);
    }
}

#[test]
fn a_fold_turns_the_branch_and_changes_stability() {
    let r = period_two_branch();
    let fold = r
        .bifurcations
        .iter()
        .find(|b| b.kind == "fold" && b.value > 1.0 && b.value < 1.1)
        .expect("the fold near Ω = 1.091");
    assert!(
        (fold.floquet_multipliers[0].re - 1.0).abs() < 1e-7,
        "{:?}",
        fold.floquet_multipliers
    );
    // Points on either side of the fold along the branch both lie below it in Ω.
    let k = r
        .points
        .iter()
        .position(|p| p.value > fold.value - 0.02 && p.value < fold.value && p.branch == 0)
        .unwrap();
    let around: Vec<&BranchPoint> = r.points[k..]
        .iter()
        .take_while(|p| (p.value - fold.value).abs() < 0.1)
        .collect();
    assert!(around.iter().all(|p| p.value <= fold.value + 1e-12));
    let stable: Vec<bool> = around.iter().map(|p| p.stable).collect();
    assert!(
        stable.first() != stable.last(),
        "stability changes: {stable:?}"
    );
    // Brute force: the stable orbit exists just below the fold and is gone just above it.
    let y = fold.poincare[0];
    let (below, cycle) = brute_force(&paper(fold.value - 1e-3, 0.02), y, 3000);
    assert_eq!(below, Motion::Periodic { period: 2 });
    assert!(set_distance(&cycle, &fold.poincare) < 0.05);
    let (_, after) = brute_force(&paper(fold.value + 1e-3, 0.02), y, 3000);
    assert!(set_distance(&after, &fold.poincare) > 0.05, "{after:?}");
}

#[test]
fn grazing_is_located_to_1e_9_and_the_impact_state_changes_as_reported() {
    let r = period_two_branch();
    let grazings: Vec<&Bifurcation> = r
        .bifurcations
        .iter()
        .filter(|b| b.kind == "grazing")
        .collect();
    assert!(!grazings.is_empty());
    for g in grazings {
        let (lo, hi) = extremes(&paper(g.value, 0.02), g.poincare[0], 2);
        let touches = [(lo - 1.0).abs(), (lo + 1.0).abs(), (hi - 1.0).abs()];
        assert!(
            touches.iter().any(|d| *d < 1e-9),
            "x_min {lo}, x_max {hi} at Ω = {}",
            g.value
        );
        let (before, after) = (g.impact_before.unwrap(), g.impact_after.unwrap());
        assert_ne!(before, after);
        // Newton orbits just either side, classified by an independent observer.
        let side = |d: f64| {
            let m = paper(g.value + d, 0.02);
            let o = periodic_orbit(
                &m.equation(),
                &exact(),
                g.poincare[0],
                2,
                1e-12,
                30,
                &RunLimits::default(),
            )
            .unwrap();
            let (a, b) = extremes(&m, o.state, 2);
            ImpactState::classify(a, b)
        };
        let states = [side(-1e-5), side(1e-5)];
        assert!(
            states == [before, after] || states == [after, before],
            "{states:?} vs {before:?} → {after:?} at {}",
            g.value
        );
    }
}

#[test]
fn the_period_doubling_curve_passes_through_one_parameter_points() {
    let r = run(&ContinuationSpec {
        max_period: 1,
        step: 0.001,
        max_step: 0.001,
        curve: Some(CurveSpec {
            kind: CurveKind::PeriodDoubling,
            parameter: SweepParameter::Zeta,
            start: 0.015,
            stop: 0.03,
        }),
        ..paper_branch(1.75, 1.70, None, None)
    });
    assert!(r.ends.iter().any(|e| e.reason == EndReason::CurveStarted));
    assert!(r.curve.len() > 4, "{:?}", r.ends);
    for zeta in [0.018, 0.025] {
        // The one-parameter period doubling at this ζ.
        // Started from the curve point nearest this ζ, a little above its Ω.
        let c = r
            .curve
            .iter()
            .min_by(|a, b| {
                (a.values["zeta"] - zeta)
                    .abs()
                    .total_cmp(&(b.values["zeta"] - zeta).abs())
            })
            .unwrap();
        let start = c.values["omega"] + 0.01;
        let one = run(&ContinuationSpec {
            model: paper(0.7, zeta),
            max_period: 1,
            initial: Some(c.poincare[0]),
            period: Some(1),
            ..paper_branch(start, start - 0.05, None, None)
        });
        let pd = one
            .bifurcations
            .iter()
            .find(|b| b.kind == "period-doubling" && b.period == 1)
            .expect("a period doubling");
        // The curve point bracketing this ζ, interpolated.
        let pts: Vec<[f64; 2]> = r
            .curve
            .iter()
            .map(|c| [c.values["omega"], c.values["zeta"]])
            .collect();
        let mut best = f64::INFINITY;
        for w in pts.windows(2) {
            if (w[0][1] - zeta) * (w[1][1] - zeta) <= 0.0 && w[0][1] != w[1][1] {
                let s = (zeta - w[0][1]) / (w[1][1] - w[0][1]);
                best = best.min((w[0][0] + s * (w[1][0] - w[0][0]) - pd.value).abs());
            }
        }
        assert!(
            best < 1e-5,
            "ζ = {zeta}: one-parameter Ω = {}, curve off by {best}",
            pd.value
        );
    }
    for c in &r.curve {
        assert!(
            (c.floquet_multipliers[1].re + 1.0).abs() < 1e-7
                || (c.floquet_multipliers[0].re + 1.0).abs() < 1e-7,
            "{:?}",
            c.floquet_multipliers
        );
    }
}

#[test]
fn bad_requests_name_their_fields() {
    let limits = Limits::default();
    let fields = |spec: &ContinuationSpec| match spec.validate(&limits) {
        Err(JobError::Invalid(p)) => p.0.into_iter().map(|e| e.field).collect::<Vec<_>>(),
        Err(JobError::OverLimit { field, .. }) => vec![field],
        other => panic!("{other:?}"),
    };
    let base = ContinuationSpec::default();
    assert_eq!(
        fields(&ContinuationSpec {
            step: 1.0,
            ..base.clone()
        }),
        ["step"]
    );
    assert_eq!(
        fields(&ContinuationSpec {
            stop: 0.7,
            ..base.clone()
        }),
        ["stop"]
    );
    assert_eq!(
        fields(&ContinuationSpec {
            period: Some(0),
            ..base.clone()
        }),
        ["period"]
    );
    assert_eq!(
        fields(&ContinuationSpec {
            tolerance: 0.0,
            ..base.clone()
        }),
        ["tolerance"]
    );
    assert_eq!(
        fields(&ContinuationSpec {
            max_points: 1_000_000,
            ..base.clone()
        }),
        ["max_points"]
    );
    let curve = CurveSpec {
        kind: CurveKind::Fold,
        parameter: SweepParameter::Omega,
        start: 0.01,
        stop: 0.03,
    };
    assert!(fields(&ContinuationSpec {
        curve: Some(curve),
        ..base.clone()
    })
    .contains(&"curve.parameter".to_string()));
    let curve = CurveSpec {
        parameter: SweepParameter::Zeta,
        start: 0.03,
        stop: 0.05,
        ..curve
    };
    assert_eq!(
        fields(&ContinuationSpec {
            curve: Some(curve),
            ..base.clone()
        }),
        ["curve.start"]
    );
    assert!(base.validate(&limits).is_ok());
}

/// Over HTTP: the stream's lines as the issue specifies them, the figure, and a 422 naming
/// the field (on a loopback server of this process).
#[tokio::test]
async fn the_endpoint_streams_lines_draws_and_rejects_bad_fields() {
    let state = geardyn::AppState::new(geardyn::Config {
        threads: 2,
        ..geardyn::Config::default()
    })
    .expect("pool");
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state);
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    let url = format!("http://{addr}/v1/continuations");
    let client = reqwest::Client::new();
    let body = serde_json::json!({"start": 1.75, "stop": 1.70});
    let r = client.post(&url).json(&body).send().await.unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "application/x-ndjson");
    let text = r.text().await.unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let pd = lines
        .iter()
        .find(|l| l["type"] == "bifurcation")
        .expect("a bifurcation line");
    assert_eq!(pd["kind"], "period-doubling");
    assert!((pd["value"].as_f64().unwrap() - PAPER_PD).abs() < 1e-8);
    let point = lines.iter().find(|l| l["type"] == "point").unwrap();
    for key in [
        "branch",
        "index",
        "value",
        "period",
        "poincare",
        "stable",
        "floquet_multipliers",
        "x_min",
        "x_max",
        "impact",
    ] {
        assert!(point.get(key).is_some(), "{key} in {point}");
    }
    assert!(lines.iter().any(|l| l["type"] == "branch-end"));
    assert_eq!(lines.last().unwrap()["type"], "done");
    let svg = client
        .post(&url)
        .header("accept", "image/svg+xml")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(svg.headers()["content-type"], "image/svg+xml");
    let svg = svg.text().await.unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    assert!(doc
        .descendants()
        .any(|n| n.has_tag_name("text") && n.text().is_some_and(|t| t.trim() == "PD")));
    let bad = client
        .post(&url)
        .json(&serde_json::json!({"min_step": 0.1, "step": 0.01}))
        .send()
        .await
        .unwrap();
    assert_eq!(bad.status(), 422);
    assert_eq!(bad.headers()["content-type"], "application/problem+json");
    let problem: serde_json::Value = bad.json().await.unwrap();
    assert_eq!(problem["errors"][0]["field"], "step");
}
