//! Parameter-map benchmark: the paper's (Ω, ζ) plane, Ω ∈ [0.7, 1.7] × ζ ∈ [0, 0.1] on a
//! 200 × 100 grid, 300 transient + 100 recorded periods, exact solver, on 2 threads.
//!
//! Run: `cargo bench --bench parameter_map`.

use std::ops::ControlFlow;
use std::time::Instant;

use geardyn::jobs::{
    parameter_map, Cancel, Limits, MapAxis, ParameterMapSpec, SweepParameter, WorkCounters,
};

fn main() {
    // `cargo bench` passes --bench; `cargo test --all-targets` runs a 10 × 5 smoke run.
    let full = std::env::args().any(|a| a == "--bench");
    let (nx, ny) = if full { (200, 100) } else { (10, 5) };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for continuation in [false, true] {
        let spec = ParameterMapSpec {
            x_parameter: MapAxis {
                parameter: SweepParameter::Omega,
                start: 0.7,
                stop: 1.7,
                points: nx,
            },
            y_parameter: MapAxis {
                parameter: SweepParameter::Zeta,
                start: 0.0,
                stop: 0.1,
                points: ny,
            },
            transient_periods: 300,
            record_periods: 100,
            max_period: 32,
            continuation,
            ..ParameterMapSpec::default()
        };
        let counters = WorkCounters::default();
        let t = Instant::now();
        let r = parameter_map(
            &spec,
            &Limits::default(),
            &pool,
            &Cancel::new(),
            &counters,
            true,
            |_| ControlFlow::Continue(()),
        )
        .expect("parameter map");
        let s = t.elapsed().as_secs_f64();
        let periods = counters.periods.load(std::sync::atomic::Ordering::Relaxed);
        println!(
            "(Ω, ζ) map {nx} × {ny}, continuation {continuation}, 2 threads: {s:.2} s, \
             {periods} periods ({:.2} µs/period/thread), motions {:?}",
            s * 2.0 / periods as f64 * 1e6,
            r.summary.motions
        );
    }
}
