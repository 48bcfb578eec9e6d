//! Persistence benchmark: work unit B (the paper preset swept over 200 values of Ω in
//! [0.7, 1.7], 300 transient + 100 recorded periods each, rtol = atol = 1e-9) run as a job
//! (`POST /v1/jobs`, then its result followed to the end; every point stored in SQLite on
//! the way) against the synchronous `POST /v1/sweeps` on the same in-process service (the
//! result cache off, so both compute). Then the time to answer a cached sweep.
//! `cargo bench --bench jobs` (REPS=n: repetitions, alternating; best and median reported).

use std::time::{Duration, Instant};

use axum::serve::ListenerExt;
use geardyn::store::{Store, StoreConfig};
use geardyn::{AppState, Config};
use serde_json::{json, Value};

fn work_unit_b(points: u64, transient: u64, record: u64) -> Value {
    json!({
        "parameter": "omega", "start": 0.7, "stop": 1.7, "points": points,
        "transient_periods": transient, "record_periods": record, "max_period": record.min(64) / 2,
        "solver": {"method": "dopri5", "rtol": 1e-9, "atol": 1e-9}
    })
}

async fn serve(threads: usize, store: Store) -> String {
    let state = AppState::new(Config {
        threads,
        ..Config::default()
    })
    .unwrap();
    state.attach_store(store).unwrap();
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state);
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    format!("http://{addr}")
}

fn assert_done(body: &str) {
    let last = body.lines().last().unwrap_or("");
    assert!(
        last.starts_with(r#"{"type":"done""#),
        "ends with done: {last}"
    );
}

async fn sync_sweep(client: &reqwest::Client, base: &str, spec: &Value) -> Duration {
    let started = Instant::now();
    let r = client
        .post(format!("{base}/v1/sweeps"))
        .json(spec)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let body = r.text().await.unwrap();
    let t = started.elapsed();
    assert_done(&body);
    t
}

async fn job_sweep(client: &reqwest::Client, base: &str, spec: &Value) -> Duration {
    let started = Instant::now();
    let r = client
        .post(format!("{base}/v1/jobs"))
        .json(&json!({"kind": "sweep", "spec": spec}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 202);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let body = client
        .get(format!("{base}/v1/jobs/{id}/result"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let t = started.elapsed();
    assert_done(&body);
    t
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let full = std::env::args().any(|a| a == "--bench");
    let reps: usize = std::env::var("REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(if full { 3 } else { 1 });
    let (points, transient, record) = if full { (200, 300, 100) } else { (8, 20, 8) };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let spec = work_unit_b(points, transient, record);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let client = reqwest::Client::new();

    let mut uncached = StoreConfig::new(tmp.path().join("uncached"));
    uncached.cache_max_bytes = 0;
    let base = rt.block_on(serve(threads, Store::open(uncached).unwrap()));
    if !full {
        println!("smoke run ({points} points); `cargo bench --bench jobs` runs work unit B");
    }
    println!(
        "work unit B: {points} × ({transient} + {record}) periods, {threads} compute threads, {reps} repetitions each, alternating"
    );
    let (mut sync_s, mut job_s, mut ratios) = (vec![], vec![], vec![]);
    for rep in 0..reps {
        let (s, j) = rt.block_on(async {
            if rep % 2 == 0 {
                let s = sync_sweep(&client, &base, &spec).await;
                (s, job_sweep(&client, &base, &spec).await)
            } else {
                let j = job_sweep(&client, &base, &spec).await;
                (sync_sweep(&client, &base, &spec).await, j)
            }
        });
        let (s, j) = (s.as_secs_f64(), j.as_secs_f64());
        println!(
            "  rep {rep}: synchronous {s:.3} s, job {j:.3} s, ratio {:.3}",
            j / s
        );
        sync_s.push(s);
        job_s.push(j);
        ratios.push(j / s);
    }
    let best = |v: &[f64]| v.iter().cloned().fold(f64::INFINITY, f64::min);
    println!(
        "synchronous sweep: best {:.3} s, median {:.3} s",
        best(&sync_s),
        median(sync_s.clone())
    );
    println!(
        "as a job (stored): best {:.3} s, median {:.3} s",
        best(&job_s),
        median(job_s.clone())
    );
    println!(
        "persistence overhead ratio job / synchronous: best-to-best {:.3}, median of ratios {:.3} (target ≤ 1.05)",
        best(&job_s) / best(&sync_s),
        median(ratios)
    );

    // A cached sweep: computed once, then answered from the store.
    let cached = rt.block_on(serve(
        threads,
        Store::open(StoreConfig::new(tmp.path().join("cached"))).unwrap(),
    ));
    let mut hits = Vec::new();
    let mut first = bytes::Bytes::new();
    rt.block_on(async {
        // The entry is committed a few ms after a stream ends (a request racing it computes
        // and stores again): warm up until two answers in a row are the same bytes.
        let mut last = bytes::Bytes::new();
        for _ in 0..1000 {
            let r = client
                .post(format!("{cached}/v1/sweeps"))
                .json(&spec)
                .send()
                .await
                .unwrap();
            let body = r.bytes().await.unwrap();
            if body == last {
                break;
            }
            last = body;
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
        first = last;
        for _ in 0..if full { 50 } else { 5 } {
            let started = Instant::now();
            let r = client
                .post(format!("{cached}/v1/sweeps"))
                .json(&spec)
                .send()
                .await
                .unwrap();
            let body = r.bytes().await.unwrap();
            hits.push(started.elapsed().as_secs_f64() * 1000.0);
            assert_eq!(body, first, "answered from the cache");
        }
    });
    println!(
        "cached sweep ({} bytes): median {:.2} ms, best {:.2} ms over {} requests",
        first.len(),
        median(hits.clone()),
        best(&hits),
        hits.len()
    );
}
