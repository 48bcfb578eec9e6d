//! The shared scheduler, measured (`cargo bench --bench scheduler`; under `cargo test` a
//! small smoke version runs):
//!
//! 1. Small-simulation latency on a 2-thread in-process service, idle and while a
//!    2000-point dopri5 sweep streams to another client, p50 / p99. Target: p99 during the
//!    sweep ≤ max(50 ms, 5 × idle p50).
//! 2. Throughput of work unit B (200 Ω values, 300 + 100 periods, dopri5 1e-9) through the
//!    scheduler (`jobs::sweep`, tasks in a per-job window on the pool's FIFO queue) against
//!    the former way of running it (one loop per pool thread pulling indices from a shared
//!    counter until the range is done, which is what starved other jobs), in alternating
//!    repetitions of the same run. Target: ratio ≤ 1.05.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use geardyn::jobs::{
    self, Cancel, Limits, RunSettings, SweepSpec, TrajectoryOptions, WorkCounters,
};
use geardyn::{AppState, Config};
use serde_json::json;

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

async fn latencies(client: &reqwest::Client, base: &str, n: usize) -> Vec<Duration> {
    let body = json!({"transient_periods": 100, "record_periods": 16, "max_period": 8});
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let t0 = Instant::now();
        let r = client
            .post(format!("{base}/v1/simulations"))
            .json(&body)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
        r.bytes().await.unwrap();
        out.push(t0.elapsed());
    }
    out.sort();
    out
}

/// The former scheduling of a parallel sweep: one loop per pool thread over a shared index.
fn former_sweep(pool: &rayon::ThreadPool, spec: &SweepSpec) -> u64 {
    let rs: RunSettings = spec.run_settings();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let cancel = Cancel::new().with_time_limit(600_000);
    let n = spec.total_points() as usize;
    pool.scope(|s| {
        for _ in 0..pool.current_num_threads() {
            s.spawn(|_| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    return;
                }
                let (value, _) = spec.value_at(i as u64);
                let model = spec.parameter.apply(&spec.model, value).unwrap();
                let t = jobs::run_trajectory(
                    &model.equation(),
                    &rs,
                    spec.initial,
                    TrajectoryOptions::default(),
                    &cancel,
                )
                .unwrap();
                std::hint::black_box(&t);
                done.fetch_add(1, Ordering::Relaxed);
            });
        }
    });
    done.load(Ordering::Relaxed) as u64
}

fn scheduled_sweep(pool: &rayon::ThreadPool, spec: &SweepSpec) -> u64 {
    let mut n = 0;
    jobs::sweep(
        spec,
        &Limits::default(),
        pool,
        &Cancel::new().with_time_limit(600_000),
        &WorkCounters::default(),
        |p| {
            std::hint::black_box(&p);
            n += 1;
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    n
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let (sweep_points, samples, b_points, reps) = if full {
        (2000, 100, 200, 3)
    } else {
        println!("smoke run; `cargo bench --bench scheduler` runs the full benchmark");
        (40, 5, 8, 1)
    };

    // 1. Latency, idle and during a long sweep.
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(async {
        let state = AppState::new(Config {
            threads: 2,
            ..Config::default()
        })
        .unwrap();
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let addr = listener.local_addr().unwrap();
        tokio::spawn(async move { axum::serve(listener, geardyn::app(state)).await.unwrap() });
        let base = format!("http://{addr}");
        let client = reqwest::Client::new();
        let idle = latencies(&client, &base, samples).await;

        let sweep = json!({"points": sweep_points, "start": 0.7, "stop": 1.7,
                           "transient_periods": 300, "record_periods": 100, "max_period": 32});
        let r = client
            .post(format!("{base}/v1/sweeps"))
            .json(&sweep)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
        let mut stream = r.bytes_stream();
        let reader = tokio::spawn(async move {
            let mut lines = 0;
            while let Some(c) = stream.next().await {
                lines += c.unwrap().iter().filter(|&&b| b == b'\n').count();
            }
            lines
        });
        tokio::time::sleep(Duration::from_millis(200)).await;
        let busy = latencies(&client, &base, samples).await;
        let sweep_running = !reader.is_finished();
        reader.abort();
        let (i50, i99) = (percentile(&idle, 0.5), percentile(&idle, 0.99));
        let (b50, b99) = (percentile(&busy, 0.5), percentile(&busy, 0.99));
        let target = Duration::from_millis(50).max(i50 * 5);
        println!(
            "small simulation ({samples} requests each): idle p50 {:.1} ms p99 {:.1} ms; during a \
             {sweep_points}-point sweep p50 {:.1} ms p99 {:.1} ms (sweep still running at the end: \
             {sweep_running}); target p99 ≤ {:.1} ms: {}",
            i50.as_secs_f64() * 1e3,
            i99.as_secs_f64() * 1e3,
            b50.as_secs_f64() * 1e3,
            b99.as_secs_f64() * 1e3,
            target.as_secs_f64() * 1e3,
            if b99 <= target { "met" } else { "NOT met" }
        );
    });

    // 2. Throughput of unit B: scheduler against the former loop, alternating.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let spec = SweepSpec {
        points: b_points,
        transient_periods: 300,
        record_periods: 100,
        max_period: 32,
        ..SweepSpec::default()
    };
    let mut ratios = Vec::new();
    let (mut best_new, mut best_old) = (f64::INFINITY, f64::INFINITY);
    for rep in 0..reps {
        let run = |new: bool| {
            let t0 = Instant::now();
            let n = if new {
                scheduled_sweep(&pool, &spec)
            } else {
                former_sweep(&pool, &spec)
            };
            assert_eq!(n, b_points);
            t0.elapsed().as_secs_f64()
        };
        let (a, b) = if rep % 2 == 0 {
            let a = run(true);
            (a, run(false))
        } else {
            let b = run(false);
            (run(true), b)
        };
        best_new = best_new.min(a);
        best_old = best_old.min(b);
        ratios.push(a / b);
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "unit B ({b_points} points, 2 threads, {reps} alternating repetitions): scheduler best \
         {:.0} ms, former loop best {:.0} ms; ratio best/best {:.3}, median of paired ratios {:.3} \
         (target ≤ 1.05)",
        best_new * 1e3,
        best_old * 1e3,
        best_new / best_old,
        ratios[ratios.len() / 2]
    );
}
