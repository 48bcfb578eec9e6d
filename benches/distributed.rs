//! The NATS path, measured (`cargo bench --bench distributed`; under `cargo test` a small
//! smoke version runs). Needs `nats-server` on PATH (skipped with a notice otherwise); it is
//! started on a free loopback port, with `geardyn worker` processes of the built binary.
//!
//! 1. Per-task overhead: a sweep of near-empty points (1 + 2 periods), one point a task,
//!    through NATS to one one-thread worker against the in-process scheduler on one thread:
//!    (t_nats − t_local) / tasks is what a task's publish, pull, ack and result cost.
//! 2. Work unit B (200 Ω values, 300 + 100 periods, dopri5 1e-9) distributed to 2 workers
//!    of 1 thread each, at the chunk size the server chooses (`chunk_for`), against the
//!    in-process scheduler on 2 threads. Target: throughput ratio ≥ 0.9.
//! 3. Per-task overhead of the attractor searches' and cell mapping's kinds: a direct
//!    search of near-empty samples (task kind `trajectories`, one sample a task), and a
//!    cell-mapping impact map of two-period images (`cell_images`, one chunk of 16 cells a
//!    task, and its groups' `trajectories`), as in 1.
//! 4. A direct attractor search (4000 samples, 300 + 64 periods, the exact solver) and a
//!    cell-mapping impact map (160 × 120 cells, 4-period images) on 2 workers × 1 thread
//!    at the automatic chunk size against 2 in-process threads: throughput ratios.
//!
//! With `GEARDYN_BENCH_LOG_DIR=<dir>`, each worker's log (every task's start and end) goes
//! to `<dir>/worker-<n>.log` and each sweep run prints when it started and ended.

use std::ops::ControlFlow;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use geardyn::distributed::{self, Dispatcher, NatsSettings};
use geardyn::jobs::{self, AttractorSpec, Cancel, ImpactMapSpec, Limits, SweepSpec, WorkCounters};
use serde_json::json;

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

struct Proc(Child);
impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn wait_for_port(port: u16) {
    let deadline = Instant::now() + Duration::from_secs(20);
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(Instant::now() < deadline, "nothing listens on {port}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A `geardyn worker` of one thread. With `GEARDYN_BENCH_LOG_DIR` set, its log (task
/// starts and ends, timestamped) goes to a file there, to see where a run's time goes.
fn worker(url: &str) -> Proc {
    static WORKERS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = WORKERS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let log = std::env::var_os("GEARDYN_BENCH_LOG_DIR")
        .map(|dir| std::fs::File::create(Path::new(&dir).join(format!("worker-{n}.log"))).unwrap());
    Proc(
        Command::new(env!("CARGO_BIN_EXE_geardyn"))
            .args(["worker", "--nats", url, "--threads", "1"])
            .args(["--addr", &format!("127.0.0.1:{}", free_port())])
            .env(
                "RUST_LOG",
                if log.is_some() {
                    "geardyn=info"
                } else {
                    "warn"
                },
            )
            .stdout(Stdio::null())
            .stderr(log.map_or_else(Stdio::null, Stdio::from))
            .spawn()
            .unwrap(),
    )
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// Runs `spec` (an independent sweep) and returns its wall time; distributed when
/// `dispatcher` is given.
fn run(spec: &SweepSpec, pool: &rayon::ThreadPool, dispatcher: Option<&Arc<Dispatcher>>) -> f64 {
    let _remote = distributed::enter(dispatcher.cloned());
    let cancel = Cancel::new();
    let counters = WorkCounters::default();
    let mut points = 0u64;
    let t0 = Instant::now();
    jobs::sweep(spec, &Limits::default(), pool, &cancel, &counters, |_| {
        points += 1;
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(points, spec.total_points());
    let elapsed = t0.elapsed().as_secs_f64();
    if std::env::var_os("GEARDYN_BENCH_LOG_DIR").is_some() {
        // When the run ended (Unix seconds) and took, beside the workers' logs.
        let end = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_secs_f64();
        let how = if dispatcher.is_some() {
            "NATS"
        } else {
            "in-process"
        };
        println!(
            "  run {how}: {} points from {:.3} to {end:.3} ({elapsed:.3} s)",
            points,
            end - elapsed
        );
    }
    elapsed
}

/// Runs an attractor search; returns its wall time and the pool tasks it counted.
fn search(
    spec: &AttractorSpec,
    pool: &rayon::ThreadPool,
    dispatcher: Option<&Arc<Dispatcher>>,
) -> (f64, u64) {
    let _remote = distributed::enter(dispatcher.cloned());
    let counters = Arc::new(WorkCounters::default());
    let cancel = Cancel::new().with_counters(counters.clone());
    let t0 = Instant::now();
    let result = jobs::attractors(spec, &limits(), pool, &cancel, &counters).unwrap();
    assert!(!result.attractors.is_empty());
    let tasks = counters.tasks.load(std::sync::atomic::Ordering::Relaxed);
    (t0.elapsed().as_secs_f64(), tasks)
}

/// Runs an impact map; returns its wall time and the pool tasks it counted.
fn impact_map(
    spec: &ImpactMapSpec,
    pool: &rayon::ThreadPool,
    dispatcher: Option<&Arc<Dispatcher>>,
) -> (f64, u64) {
    let _remote = distributed::enter(dispatcher.cloned());
    let counters = Arc::new(WorkCounters::default());
    let cancel = Cancel::new().with_counters(counters.clone());
    let t0 = Instant::now();
    jobs::impact_map(spec, &limits(), pool, &cancel, &counters, false, |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    let tasks = counters.tasks.load(std::sync::atomic::Ordering::Relaxed);
    (t0.elapsed().as_secs_f64(), tasks)
}

fn limits() -> Limits {
    Limits {
        max_work: u64::MAX,
        ..Limits::default()
    }
}

/// The best of `reps` runs of `f`, in-process and through NATS.
fn best_of(reps: usize, mut f: impl FnMut(bool) -> (f64, u64)) -> ((f64, u64), (f64, u64)) {
    let (mut local, mut remote) = ((f64::INFINITY, 0), (f64::INFINITY, 0));
    for _ in 0..reps {
        let l = f(false);
        if l.0 < local.0 {
            local = l;
        }
        let r = f(true);
        if r.0 < remote.0 {
            remote = r;
        }
    }
    (local, remote)
}

fn spec(value: serde_json::Value) -> SweepSpec {
    serde_json::from_value(value).unwrap()
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let (tiny_points, b_points, reps) = if full {
        (2000, 200, 3)
    } else {
        println!("smoke run; `cargo bench --bench distributed` runs the full benchmark");
        (40, 8, 1)
    };
    if Command::new("nats-server")
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_err()
    {
        println!("SKIPPED: nats-server is not on PATH");
        return;
    }
    let store = tempfile::tempdir().unwrap();
    let port = free_port();
    let _nats = Proc(
        Command::new("nats-server")
            .args(["-js", "-a", "127.0.0.1", "-p", &port.to_string(), "-sd"])
            .arg(Path::new(store.path()).join("js"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    wait_for_port(port);
    let url = format!("nats://127.0.0.1:{port}");
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap();
    let connect = |chunk: usize| {
        let settings = NatsSettings {
            chunk,
            ..NatsSettings::default()
        };
        Arc::new(
            runtime
                .block_on(Dispatcher::connect(
                    &url,
                    settings,
                    runtime.handle().clone(),
                ))
                .unwrap(),
        )
    };

    // 1. Per-task overhead, one point a task, one worker of one thread.
    let tiny = spec(json!({"points": tiny_points, "start": 0.7, "stop": 1.7,
                           "transient_periods": 1, "record_periods": 2, "max_period": 1}));
    let one = pool(1);
    let per_task = connect(1);
    let w1 = worker(&url);
    run(&tiny, &one, Some(&per_task)); // warm-up (the worker's connection, the consumer)
    let (mut local, mut remote) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        local = local.min(run(&tiny, &one, None));
        remote = remote.min(run(&tiny, &one, Some(&per_task)));
    }
    let n = tiny_points as f64;
    println!(
        "per task ({tiny_points} tasks of one 3-period point, 1 worker × 1 thread): in-process \
         {:.3} ms a task, NATS {:.3} ms a task: overhead {:.3} ms a task",
        local / n * 1e3,
        remote / n * 1e3,
        (remote - local) / n * 1e3
    );

    // 2. Unit B: 2 workers of 1 thread against 2 in-process threads.
    let unit_b = spec(json!({"points": b_points, "start": 0.7, "stop": 1.7,
                             "transient_periods": 300, "record_periods": 100, "max_period": 32}));
    let auto = connect(0);
    let _w2 = worker(&url);
    let two = pool(2);
    let chunk = distributed::server::chunk_for(b_points, 400, 100 * 48 + 512);
    let (mut local, mut remote) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..reps {
        local = local.min(run(&unit_b, &two, None));
        remote = remote.min(run(&unit_b, &one, Some(&auto)));
    }
    let periods = (b_points * 400) as f64;
    println!(
        "unit B ({b_points} points × 400 periods): in-process 2 threads {:.2} s ({:.1} µs a \
         period-thread), NATS 2 workers × 1 thread at {chunk} points a task {:.2} s; \
         throughput ratio {:.3} (target ≥ 0.9)",
        local,
        local * 2.0 / periods * 1e6,
        remote,
        local / remote
    );
    drop(_w2);

    // 3. Per-task overhead of the new kinds, one index a task, one worker of one thread.
    let tiny_search: AttractorSpec = serde_json::from_value(json!({
        "samples": tiny_points, "transient_periods": 1, "record_periods": 2, "max_period": 1
    }))
    .unwrap();
    let ((local, _), (remote, tasks)) = best_of(reps, |nats| {
        search(&tiny_search, &one, nats.then_some(&per_task))
    });
    let n = tiny_points as f64;
    println!(
        "per task, trajectories ({tiny_points} tasks of one 3-period sample, 1 worker × 1 \
         thread): in-process {:.3} ms a task, NATS {:.3} ms a task: overhead {:.3} ms a \
         task ({tasks} pool tasks counted)",
        local / n * 1e3,
        remote / n * 1e3,
        (remote - local) / n * 1e3
    );
    // 2 periods an image: the first wave's 2 × side² × 3/4 periods are over the 20 000
    // below which a wave stays in-process.
    let side = if full { 160 } else { 120 };
    let tiny_cells: ImpactMapSpec = serde_json::from_value(json!({
        "method": "cell-mapping", "grid": [side, side * 3 / 4], "map_periods": 2,
        "transient_periods": 1, "record_periods": 2, "max_period": 1
    }))
    .unwrap();
    let ((local, local_tasks), (remote, tasks)) = best_of(reps, |nats| {
        impact_map(&tiny_cells, &one, nats.then_some(&per_task))
    });
    assert_eq!(local_tasks, tasks, "the same tasks counted either way");
    println!(
        "per task, cell images ({side} × {} cells of 2-period images, {tasks} tasks of 16 \
         cells or one group, waves under 20 000 periods in-process, 1 worker × 1 thread): \
         in-process {:.3} s, NATS {:.3} s: at most {:.3} ms a task",
        side * 3 / 4,
        local,
        remote,
        (remote - local) / tasks as f64 * 1e3
    );
    drop(w1);

    // 4. Throughput of an attractor search and of a cell mapping, 2 workers × 1 thread
    // against 2 in-process threads, at the automatic chunk size.
    let _w1 = worker(&url);
    let _w2 = worker(&url);
    let samples = if full { 4000 } else { 100 };
    let direct: AttractorSpec =
        serde_json::from_value(json!({"samples": samples, "seed": 3})).unwrap();
    let ((local, _), (remote, _)) = best_of(reps, |nats| {
        search(
            &direct,
            if nats { &one } else { &two },
            nats.then_some(&auto),
        )
    });
    let per_sample = 300 + 64;
    println!(
        "direct attractor search ({samples} samples × {per_sample} periods, exact solver): \
         in-process 2 threads {local:.2} s ({:.1} µs a period-thread), NATS 2 workers × 1 \
         thread at {} samples a task {remote:.2} s; throughput ratio {:.3}",
        local * 2.0 / (samples * per_sample) as f64 * 1e6,
        distributed::server::chunk_for(samples, per_sample as u64, 64 * 44 + 600),
        local / remote
    );
    let cells = if full { [160, 120] } else { [24, 18] };
    let cell_map: ImpactMapSpec =
        serde_json::from_value(json!({"method": "cell-mapping", "grid": cells})).unwrap();
    let ((local, _), (remote, _)) = best_of(reps, |nats| {
        impact_map(
            &cell_map,
            if nats { &one } else { &two },
            nats.then_some(&auto),
        )
    });
    println!(
        "cell-mapping impact map ({} × {} cells, 4-period images, default run settings): \
         in-process 2 threads {local:.2} s, NATS 2 workers × 1 thread {remote:.2} s; \
         throughput ratio {:.3}",
        cells[0],
        cells[1],
        local / remote
    );
}
