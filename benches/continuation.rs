//! Continuation benchmark: the paper preset's branch over Ω ∈ [0.7, 1.9] with branch
//! switching (default request: the period-2 orbit reached from [0, 0] at Ω = 0.7, periods up
//! to 16), against a brute-force sweep of the same range at 1000 points (exact solver,
//! 300 transient + 64 recorded periods a point), on the same pool.
//!
//! Run: `cargo bench --bench continuation` (under `cargo test` it smoke-runs a short range).

use std::ops::ControlFlow;
use std::time::Instant;

use geardyn::continuation::Line;
use geardyn::jobs::{
    continuation, sweep, Cancel, ContinuationSpec, Limits, SweepSpec, WorkCounters,
};
use geardyn::solve::{SolverMethod, SolverSettings};

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let (stop, points) = if full { (1.9, 1000) } else { (0.75, 20) };
    let pool = rayon::ThreadPoolBuilder::new().build().unwrap();
    println!(
        "Ω ∈ [0.7, {stop}] on {} threads",
        pool.current_num_threads()
    );
    let exact = SolverSettings {
        method: SolverMethod::Exact,
        ..SolverSettings::default()
    };
    let spec = ContinuationSpec {
        start: 0.7,
        stop,
        ..ContinuationSpec::default()
    };
    let (mut branch_points, mut bifurcations, mut ends) = (0, 0, 0);
    let t = Instant::now();
    let counters = WorkCounters::default();
    let summary = continuation(
        &spec,
        &Limits::default(),
        &pool,
        &Cancel::new(),
        &counters,
        |l| {
            match l {
                Line::Point(_) | Line::CurvePoint(_) => branch_points += 1,
                Line::Bifurcation(_) => bifurcations += 1,
                Line::BranchEnd(_) => ends += 1,
            }
            ControlFlow::Continue(())
        },
    )
    .expect("continuation");
    let t_cont = t.elapsed().as_secs_f64();
    println!(
        "continuation: {:.3} s, {} branches, {branch_points} points, {bifurcations} bifurcations, \
         {ends} branch ends, {} runs of P^p, {} periods",
        t_cont, summary.branches, summary.stats.evaluations, summary.stats.periods
    );
    let sweep_spec = SweepSpec {
        start: 0.7,
        stop,
        points,
        solver: exact,
        ..SweepSpec::default()
    };
    let t = Instant::now();
    let s = sweep(
        &sweep_spec,
        &Limits::default(),
        &pool,
        &Cancel::new(),
        &WorkCounters::default(),
        |_| ControlFlow::Continue(()),
    )
    .expect("sweep");
    let t_sweep = t.elapsed().as_secs_f64();
    println!(
        "brute-force sweep: {:.3} s, {} points × {} periods",
        t_sweep,
        s.points,
        sweep_spec.transient_periods + sweep_spec.record_periods
    );
    println!("ratio sweep / continuation: {:.2}", t_sweep / t_cont);
}
