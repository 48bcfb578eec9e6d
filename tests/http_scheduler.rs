//! The service shared by several clients (issue: a shared service): a stalled reader does
//! not freeze other jobs and is cancelled after the stall timeout; a short job is not
//! starved by a long one; a panic in a job ends its stream with an error line; admission by
//! capacity; every output bounded; /metrics. Over real TCP, each test with its own server.

use std::io::Write;
use std::time::{Duration, Instant};

use futures_util::StreamExt;
use geardyn::{AppState, Config, TestHooks};
use serde_json::{json, Value};

struct Server {
    base: String,
    addr: std::net::SocketAddr,
    client: reqwest::Client,
}

async fn start(config: Config) -> Server {
    let state = AppState::new(config).expect("pool");
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state);
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    Server {
        base: format!("http://{addr}"),
        addr,
        client: reqwest::Client::builder()
            // Generous, so that a frozen service fails the test instead of hanging it.
            .timeout(Duration::from_secs(60))
            .build()
            .unwrap(),
    }
}

impl Server {
    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }
    async fn post(&self, path: &str, body: &Value) -> reqwest::Response {
        self.client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .unwrap()
    }
    async fn get_json(&self, path: &str) -> Value {
        self.client
            .get(self.url(path))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap()
    }
    async fn metrics(&self) -> String {
        let r = self.client.get(self.url("/metrics")).send().await.unwrap();
        assert_eq!(r.status(), 200);
        assert!(r.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("application/openmetrics-text"));
        r.text().await.unwrap()
    }
    async fn trajectories(&self) -> u64 {
        self.get_json("/healthz").await["work"]["trajectories"]
            .as_u64()
            .unwrap()
    }
}

/// The value of one metric sample line (`name{labels} value`), 0 when absent.
fn metric(text: &str, sample: &str) -> f64 {
    text.lines()
        .find_map(|l| l.strip_prefix(sample)?.strip_prefix(' ')?.parse().ok())
        .unwrap_or(0.0)
}

fn small_simulation() -> Value {
    json!({"transient_periods": 50, "record_periods": 16, "max_period": 8})
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_stalled_reader_freezes_nothing_and_is_cancelled_after_the_stall_timeout() {
    let server = start(Config {
        threads: 2,
        stall_timeout_s: 1,
        ..Config::default()
    })
    .await;
    // A client that asks for a large sweep (lines of 200 Poincaré points, ~10 kB each: far
    // more than the sockets' buffers hold) and never reads.
    let body = json!({"points": 4000, "start": 0.7, "stop": 1.7, "transient_periods": 10,
                      "record_periods": 200, "max_period": 8, "solver": {"method": "exact"}})
    .to_string();
    let mut stalled = std::net::TcpStream::connect(server.addr).unwrap();
    write!(
        stalled,
        "POST /v1/sweeps HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    // Wait until the sweep has filled the buffers and paused.
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let m = server.metrics().await;
        if metric(&m, "geardyn_streams_paused") >= 1.0 {
            break;
        }
        assert!(Instant::now() < deadline, "the sweep never paused:\n{m}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    // While it is paused, other clients' simulations complete normally.
    for _ in 0..5 {
        let r = server.post("/v1/simulations", &small_simulation()).await;
        assert_eq!(r.status(), 200);
        let v: Value = r.json().await.unwrap();
        assert_eq!(v["poincare"].as_array().unwrap().len(), 16);
    }
    // After the stall timeout the job is cancelled, counted, and its slot is free.
    loop {
        let m = server.metrics().await;
        if metric(&m, "geardyn_jobs_cancelled_total{reason=\"stalled\"}") == 1.0 {
            assert_eq!(metric(&m, "geardyn_streams_paused"), 0.0);
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the stalled job was not cancelled:\n{m}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    loop {
        if server.get_json("/healthz").await["running_jobs"] == 0 {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the stalled job's slot was not freed"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    drop(stalled);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_short_job_is_not_starved_by_a_long_sweep() {
    // One compute thread: without fair scheduling the simulation would wait for the whole
    // sweep (2000 points).
    let server = start(Config {
        threads: 1,
        ..Config::default()
    })
    .await;
    let sweep = json!({"points": 2000, "start": 0.7, "stop": 1.7, "transient_periods": 40,
                       "record_periods": 8, "max_period": 4});
    let r = server.post("/v1/sweeps", &sweep).await;
    assert_eq!(r.status(), 200);
    let mut stream = r.bytes_stream();
    // Read the sweep as it comes, in the background.
    let reader = tokio::spawn(async move {
        let mut lines = 0usize;
        while let Some(chunk) = stream.next().await {
            lines += chunk.unwrap().iter().filter(|&&b| b == b'\n').count();
        }
        lines
    });
    while server.trajectories().await < 20 {
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    let before = server.trajectories().await;
    let r = server.post("/v1/simulations", &small_simulation()).await;
    assert_eq!(r.status(), 200);
    let after = server.trajectories().await;
    // The simulation itself, plus the sweep's tasks in flight when it arrived (the window
    // of a one-thread pool is 2) and one or two more while the requests travel.
    let sweep_points_meanwhile = after - before - 1;
    assert!(
        sweep_points_meanwhile <= 6,
        "the simulation waited for {sweep_points_meanwhile} sweep points"
    );
    assert_eq!(
        reader.await.unwrap(),
        2001,
        "the sweep completes: 2000 points and done"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_panic_in_a_job_ends_its_stream_with_an_error_line_and_the_service_goes_on() {
    let server = start(Config {
        threads: 2,
        test_hooks: TestHooks {
            panic_at_sweep_index: Some(3),
        },
        ..Config::default()
    })
    .await;
    let sweep =
        json!({"points": 10, "transient_periods": 20, "record_periods": 8, "max_period": 4});
    let r = server.post("/v1/sweeps", &sweep).await;
    assert_eq!(r.status(), 200);
    let text = r.text().await.unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // Points 0, 1, 2, then the error.
    assert_eq!(lines.len(), 4, "{text}");
    assert!(lines[..3].iter().all(|l| l["type"] == "point"));
    let last = &lines[3];
    assert_eq!(last["type"], "error");
    assert_eq!(last["status"], 500);
    assert_eq!(last["problem_type"], "urn:geardyn:problem:internal");
    // The service keeps serving.
    let r = server.post("/v1/simulations", &small_simulation()).await;
    assert_eq!(r.status(), 200);
    let r = server
        .client
        .get(server.url("/healthz"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn admission_is_by_capacity_and_an_idle_service_runs_any_valid_job() {
    let server = start(Config {
        threads: 1,
        // Smaller than the first job alone.
        max_inflight_work: 1_000,
        ..Config::default()
    })
    .await;
    let long =
        json!({"points": 400, "transient_periods": 40, "record_periods": 8, "max_period": 4});
    let r = server.post("/v1/sweeps", &long).await;
    // Admitted although over the bound: nothing else was running.
    assert_eq!(r.status(), 200);
    let mut stream = r.bytes_stream();
    let _ = stream.next().await;
    // A second job while it runs is over the in-flight work: 503 with Retry-After, naming
    // the bound.
    let r = server.post("/v1/simulations", &small_simulation()).await;
    assert_eq!(r.status(), 503);
    assert_eq!(r.headers()["retry-after"], "1");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:overloaded");
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("--max-inflight-work"),
        "{p}"
    );
    // A bad request is still a 422 while busy.
    let r = server
        .post("/v1/simulations", &json!({"record_periods": 0}))
        .await;
    assert_eq!(r.status(), 422);
    let m = server.metrics().await;
    assert_eq!(
        metric(&m, "geardyn_jobs_rejected_total{reason=\"work\"}"),
        1.0
    );
    drop(stream);
}

#[tokio::test]
async fn every_output_is_bounded_by_a_limit_naming_its_field() {
    let mut config = Config {
        threads: 1,
        ..Config::default()
    };
    config.limits.max_output_points = 1_000;
    config.limits.max_samples = 1_000;
    let server = start(config).await;
    // 101 points × 64 Poincaré points = 6464 > 1000.
    let r = server.post("/v1/sweeps", &json!({"points": 101})).await;
    assert_eq!(r.status(), 422);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "points");
    assert!(p["detail"].as_str().unwrap().contains("1000"), "{p}");
    // The spectrum takes 32 samples a period: 64 × 32 = 2048 > 1000.
    let r = server
        .post("/v1/simulations", &json!({"spectrum": true}))
        .await;
    assert_eq!(r.status(), 422);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "spectrum");
    let r = server
        .post(
            "/v1/simulations",
            &json!({"spectrum": true, "record_periods": 30, "max_period": 8}),
        )
        .await;
    assert_eq!(r.status(), 200);
}

#[tokio::test]
async fn a_geometry_sweep_is_checked_on_its_fit_before_streaming() {
    let server = start(Config {
        threads: 1,
        ..Config::default()
    })
    .await;
    // a = -2 is no valid stiffness: known only on the computed fit, and still a 422 with a
    // problem document rather than a stream that fails.
    let body = json!({"model": {"stiffness": {"kind": "gear_geometry", "geometry": {"z1": 34, "z2": 34}}},
                      "parameter": "a", "start": -2.0, "stop": 0.2, "points": 3});
    let r = server.post("/v1/sweeps", &body).await;
    assert_eq!(r.status(), 422);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "start", "{p}");
    // The same sweep within range streams its three points.
    let body = json!({"model": {"stiffness": {"kind": "gear_geometry", "geometry": {"z1": 34, "z2": 34}}},
                      "parameter": "a", "start": 0.1, "stop": 0.2, "points": 3,
                      "transient_periods": 20, "record_periods": 8, "max_period": 4});
    let r = server.post("/v1/sweeps", &body).await;
    assert_eq!(r.status(), 200);
    let text = r.text().await.unwrap();
    assert_eq!(text.lines().filter(|l| l.contains("\"point\"")).count(), 3);
}

#[tokio::test]
async fn metrics_count_tasks_work_and_request_latency_by_route() {
    let server = start(Config {
        threads: 2,
        ..Config::default()
    })
    .await;
    for _ in 0..3 {
        let r = server.post("/v1/simulations", &small_simulation()).await;
        assert_eq!(r.status(), 200);
    }
    let m = server.metrics().await;
    assert_eq!(
        metric(
            &m,
            "geardyn_http_request_duration_seconds_count{method=\"POST\",route=\"/v1/simulations\",status=\"200\"}"
        ),
        3.0,
        "{m}"
    );
    assert_eq!(
        metric(&m, "geardyn_jobs_admitted_total{kind=\"simulation\"}"),
        3.0
    );
    assert_eq!(metric(&m, "geardyn_trajectories_total"), 3.0);
    assert_eq!(metric(&m, "geardyn_periods_total"), 3.0 * 66.0);
    // One task each (the simulation); a non-periodic run would add none.
    assert!(metric(&m, "geardyn_tasks_completed_total") >= 3.0);
    assert_eq!(metric(&m, "geardyn_jobs_running"), 0.0);
    assert!(m.ends_with("# EOF\n"));
}
