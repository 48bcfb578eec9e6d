//! The HTTP service over real TCP: each endpoint, streaming, cancellation, admission,
//! bad inputs and determinism. Each test starts its own server on 127.0.0.1:0.

use std::time::{Duration, Instant};

use axum::serve::ListenerExt;
use futures_util::StreamExt;
use geardyn::jobs::Limits;
use geardyn::{AppState, Config};
use serde_json::{json, Value};

struct Server {
    base: String,
    state: AppState,
    client: reqwest::Client,
}

async fn start(config: Config) -> Server {
    let state = AppState::new(config).expect("pool");
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state.clone());
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    Server {
        base: format!("http://{addr}"),
        state,
        client: reqwest::Client::new(),
    }
}

fn config(threads: usize) -> Config {
    Config {
        threads,
        ..Config::default()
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
    async fn health(&self) -> Value {
        self.client
            .get(self.url("/healthz"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap()
    }
}

fn content_type(r: &reqwest::Response) -> String {
    r.headers()
        .get("content-type")
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default()
}

/// Reads an NDJSON body to the end, line by line, with the time each line arrived.
async fn read_lines(r: reqwest::Response, started: Instant) -> Vec<(Duration, String)> {
    let mut stream = r.bytes_stream();
    let mut buf = Vec::new();
    let mut lines = Vec::new();
    while let Some(chunk) = stream.next().await {
        buf.extend_from_slice(&chunk.unwrap());
        while let Some(i) = buf.iter().position(|&b| b == b'\n') {
            let line: Vec<u8> = buf.drain(..=i).collect();
            lines.push((
                started.elapsed(),
                String::from_utf8(line[..line.len() - 1].to_vec()).unwrap(),
            ));
        }
    }
    assert!(buf.is_empty(), "the stream ends with a newline");
    lines
}

/// A sweep over Ω of the paper preset with short runs.
fn short_sweep(points: u64, transient: u64, record: u64) -> Value {
    json!({
        "parameter": "omega", "start": 0.7, "stop": 1.7, "points": points,
        "transient_periods": transient, "record_periods": record, "max_period": record / 2,
    })
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn simulation_of_the_paper_preset_at_omega_0_7_is_the_reference_period_2_cycle() {
    let s = start(config(2)).await;
    let r = s
        .post(
            "/v1/simulations",
            &json!({"model": {"omega": 0.7}, "initial": [0, 0], "transient_periods": 600,
                     "record_periods": 8, "max_period": 4, "spectrum": true, "samples_per_period": 4}),
        )
        .await;
    assert_eq!(r.status(), 200);
    assert_eq!(content_type(&r), "application/json");
    let v: Value = r.json().await.unwrap();
    assert_eq!(v["motion"], json!({"kind": "periodic", "period": 2}));

    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/poincare_cycles.json"
        ))
        .expect("tests/data/poincare_cycles.json"),
    )
    .unwrap();
    let case = reference
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["omega"] == json!(0.7)
                && c["zeta"] == json!(0.02)
                && c["initial"] == json!([0.0, 0.0])
        })
        .expect("the reference case");
    let cycle: Vec<[f64; 2]> = serde_json::from_value(case["cycle"].clone()).unwrap();
    let poincare: Vec<[f64; 2]> = serde_json::from_value(v["poincare"].clone()).unwrap();
    assert_eq!(poincare.len(), 8);
    let near =
        |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6;
    for p in &poincare {
        assert!(
            cycle.iter().any(|c| near(p, c)),
            "{p:?} is not on the reference cycle {cycle:?}"
        );
    }
    for c in &cycle {
        assert!(
            poincare.iter().any(|p| near(p, c)),
            "{c:?} is missing from {poincare:?}"
        );
    }
    // The extremes bracket the Poincaré points; the samples and the spectrum are there.
    let x_min = v["x_min"].as_f64().unwrap();
    let x_max = v["x_max"].as_f64().unwrap();
    assert!(cycle.iter().all(|c| x_min <= c[0] && c[0] <= x_max));
    assert!(v["impact"].is_string());
    assert_eq!(v["time_series"]["x"].as_array().unwrap().len(), 8 * 4 + 1);
    assert!(!v["spectrum"]["amplitude"].as_array().unwrap().is_empty());
    assert!(v["stats"]["accepted_steps"].as_u64().unwrap() > 600);
    assert!(v["stats"]["elapsed_ms"].as_f64().unwrap() >= 0.0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sweep_streams_points_in_index_order_then_done() {
    let s = start(config(2)).await;
    let r = s.post("/v1/sweeps", &short_sweep(11, 40, 8)).await;
    assert_eq!(r.status(), 200);
    assert_eq!(content_type(&r), "application/x-ndjson");
    let lines = read_lines(r, Instant::now()).await;
    assert_eq!(lines.len(), 12);
    for (i, (_, l)) in lines[..11].iter().enumerate() {
        let v: Value = serde_json::from_str(l).unwrap();
        assert_eq!(v["type"], "point");
        assert_eq!(v["index"], i as u64);
        assert!((v["value"].as_f64().unwrap() - (0.7 + 0.1 * i as f64)).abs() < 1e-12);
        assert_eq!(v["direction"], "up");
        assert!(v["motion"]["kind"].is_string());
        assert_eq!(v["poincare"].as_array().unwrap().len(), 8);
        assert!(v.get("final_state").is_none());
    }
    let done: Value = serde_json::from_str(&lines[11].1).unwrap();
    assert_eq!(done["type"], "done");
    assert_eq!(done["points"], 11);
    assert!(done["stats"]["accepted_steps"].as_u64().unwrap() > 11 * 48);
    // The paper preset at Ω = 0.7 from rest, even after a short transient, is not chaos
    // at the first point; the exact type is checked by the simulation test.
    let h = s.health().await;
    assert_eq!(h["work"]["trajectories"], 11);
    assert_eq!(h["work"]["periods"], 11 * 48);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sweep_with_continuation_both_ways_goes_up_then_down() {
    let s = start(config(2)).await;
    let mut body = short_sweep(4, 30, 6);
    body["continuation"] = json!(true);
    body["direction"] = json!("both");
    let r = s.post("/v1/sweeps", &body).await;
    assert_eq!(r.status(), 200);
    let lines = read_lines(r, Instant::now()).await;
    assert_eq!(lines.len(), 9);
    let pts: Vec<Value> = lines[..8]
        .iter()
        .map(|(_, l)| serde_json::from_str(l).unwrap())
        .collect();
    let dirs: Vec<&str> = pts
        .iter()
        .map(|p| p["direction"].as_str().unwrap())
        .collect();
    assert_eq!(
        dirs,
        ["up", "up", "up", "up", "down", "down", "down", "down"]
    );
    let values: Vec<f64> = pts.iter().map(|p| p["value"].as_f64().unwrap()).collect();
    for i in 0..4 {
        assert!((values[i] - values[7 - i]).abs() < 1e-12, "{values:?}");
    }
    assert!((values[0] - 0.7).abs() < 1e-12 && (values[3] - 1.7).abs() < 1e-12);
    let done: Value = serde_json::from_str(&lines[8].1).unwrap();
    assert_eq!(done["type"], "done");
    assert_eq!(done["points"], 8);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_first_line_arrives_long_before_the_stream_ends() {
    // One compute thread and continuation: points are computed one after the other, so the
    // last one cannot be done when the first is sent.
    let s = start(config(1)).await;
    let mut body = short_sweep(6, 1500, 16);
    body["continuation"] = json!(true);
    let started = Instant::now();
    let r = s.post("/v1/sweeps", &body).await;
    assert_eq!(r.status(), 200);
    let lines = read_lines(r, started).await;
    assert_eq!(lines.len(), 7);
    let first = lines[0].0;
    let end = lines[6].0;
    assert!(
        first.as_secs_f64() < 0.5 * end.as_secs_f64(),
        "first line at {first:?}, end at {end:?}"
    );
    // Lines arrived spread out, not all at once at the end.
    assert!(lines[2].0 < lines[5].0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn impact_map_as_json_and_as_ndjson_rows() {
    let s = start(config(2)).await;
    let body = json!({"x_range": [-2, 2], "v_range": [-2, 1], "grid": [3, 2],
                      "transient_periods": 40, "record_periods": 8, "max_period": 4});
    let r = s.post("/v1/impact-maps", &body).await;
    assert_eq!(r.status(), 200);
    assert_eq!(content_type(&r), "application/json");
    let map: Value = r.json().await.unwrap();
    assert_eq!(map["x0"], json!([-2.0, 0.0, 2.0]));
    assert_eq!(map["v0"], json!([-2.0, 1.0]));
    let rows = map["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert!(rows
        .iter()
        .all(|r| r["impact"].as_array().unwrap().len() == 3));
    let counts = &map["counts"];
    let total: u64 = [
        "no-impact",
        "single-sided",
        "double-sided",
        "no-drive-contact",
        "unbounded",
    ]
    .iter()
    .map(|k| counts[k].as_u64().unwrap())
    .sum();
    assert_eq!(total, 6);
    assert_eq!(map["stats"]["cells"], 6);

    let r = s
        .client
        .post(s.url("/v1/impact-maps"))
        .header("accept", "application/x-ndjson")
        .json(&body)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(content_type(&r), "application/x-ndjson");
    let lines = read_lines(r, Instant::now()).await;
    assert_eq!(lines.len(), 3);
    for (j, (_, l)) in lines[..2].iter().enumerate() {
        let mut v: Value = serde_json::from_str(l).unwrap();
        assert_eq!(v["type"], "row");
        v.as_object_mut().unwrap().remove("type");
        assert_eq!(v, rows[j], "row {j} streamed as in the document");
    }
    let summary: Value = serde_json::from_str(&lines[2].1).unwrap();
    assert_eq!(summary["type"], "summary");
    assert_eq!(summary["counts"], *counts);
    assert!(summary.get("rows").is_none());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn healthz_and_openapi_json() {
    let s = start(Config {
        threads: 2,
        max_concurrent_jobs: 3,
        ..Config::default()
    })
    .await;
    let h = s.health().await;
    assert_eq!(h["status"], "ok");
    assert_eq!(h["threads"], 2);
    assert_eq!(h["running_jobs"], 0);
    assert_eq!(h["max_concurrent_jobs"], 3);
    assert_eq!(h["work"], json!({"trajectories": 0, "periods": 0}));

    let r = s.client.get(s.url("/openapi.json")).send().await.unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(content_type(&r), "application/json");
    let text = r.text().await.unwrap();
    assert_eq!(text, geardyn::api::openapi_json_text());
    let doc: Value = serde_json::from_str(&text).unwrap();
    for path in [
        "/v1/simulations",
        "/v1/sweeps",
        "/v1/impact-maps",
        "/healthz",
        "/openapi.json",
    ] {
        assert!(doc["paths"].get(path).is_some(), "{path} is documented");
    }
}

/// Polls /healthz until no job runs; returns the work counters then.
async fn wait_until_idle(s: &Server, within: Duration) -> Value {
    let started = Instant::now();
    loop {
        let h = s.health().await;
        if h["running_jobs"] == 0 {
            return h["work"].clone();
        }
        assert!(
            started.elapsed() < within,
            "jobs still running after {within:?}: {h}"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_dropped_stream_stops_its_computation_and_frees_the_pool() {
    let s = start(Config {
        threads: 2,
        max_concurrent_jobs: 1,
        ..Config::default()
    })
    .await;
    // 400 points of 2000 periods: far more than the test runs for.
    let r = s.post("/v1/sweeps", &short_sweep(400, 2000, 16)).await;
    assert_eq!(r.status(), 200);
    let mut stream = r.bytes_stream();
    let first = stream.next().await.unwrap().unwrap();
    assert!(first.starts_with(b"{\"type\":\"point\",\"index\":0,"));
    drop(stream);
    let dropped = Instant::now();

    let work = wait_until_idle(&s, Duration::from_secs(2)).await;
    let stopped_after = dropped.elapsed();
    tokio::time::sleep(Duration::from_millis(300)).await;
    let later = s.health().await["work"].clone();
    assert_eq!(work, later, "the counters stopped growing");
    let done = work["trajectories"].as_u64().unwrap();
    assert!(done < 100, "{done} of 400 points were computed");
    eprintln!("stopped {stopped_after:?} after the drop, {done} points computed");

    // The pool and the single job slot are free: the next request is served at once.
    let t = Instant::now();
    let r = s
        .post(
            "/v1/simulations",
            &json!({"transient_periods": 20, "record_periods": 4, "max_period": 2}),
        )
        .await;
    assert_eq!(r.status(), 200);
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_abandoned_simulation_stops() {
    let s = start(config(2)).await;
    // A simulation far longer than the client waits for.
    let r = s
        .client
        .post(s.url("/v1/simulations"))
        .timeout(Duration::from_millis(300))
        .json(&json!({"transient_periods": 100000, "record_periods": 8, "max_period": 4}))
        .send()
        .await;
    assert!(r.is_err(), "the client gave up");
    let work = wait_until_idle(&s, Duration::from_secs(2)).await;
    assert_eq!(work["trajectories"], 0, "the trajectory was not finished");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn over_the_admission_limit_is_503_with_retry_after() {
    let s = start(Config {
        threads: 2,
        max_concurrent_jobs: 1,
        ..Config::default()
    })
    .await;
    let long = s.post("/v1/sweeps", &short_sweep(400, 2000, 16)).await;
    assert_eq!(long.status(), 200);
    let r = s
        .post(
            "/v1/simulations",
            &json!({"transient_periods": 10, "record_periods": 4, "max_period": 2}),
        )
        .await;
    assert_eq!(r.status(), 503);
    assert_eq!(content_type(&r), "application/problem+json");
    assert_eq!(r.headers()["retry-after"], "1");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:overloaded");
    assert_eq!(p["status"], 503);
    // Invalid requests are still told what is wrong.
    let r = s
        .post("/v1/simulations", &json!({"model": {"omega": -1}}))
        .await;
    assert_eq!(r.status(), 422);
    drop(long);
    wait_until_idle(&s, Duration::from_secs(2)).await;
    let r = s
        .post(
            "/v1/simulations",
            &json!({"transient_periods": 10, "record_periods": 4, "max_period": 2}),
        )
        .await;
    assert_eq!(r.status(), 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn time_limit_and_shutdown_end_jobs_with_a_problem() {
    let s = start(Config {
        threads: 2,
        time_limit_ms: 200,
        ..Config::default()
    })
    .await;
    let t = Instant::now();
    let r = s
        .post(
            "/v1/simulations",
            &json!({"transient_periods": 100000, "record_periods": 8, "max_period": 4}),
        )
        .await;
    assert_eq!(r.status(), 503);
    assert!(t.elapsed() < Duration::from_secs(2));
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:time-limit");
    assert!(p["detail"].as_str().unwrap().contains("200 ms"));
    // A stream that runs past the limit ends with an error line.
    let r = s.post("/v1/sweeps", &short_sweep(400, 2000, 16)).await;
    assert_eq!(r.status(), 200);
    let lines = read_lines(r, Instant::now()).await;
    let last: Value = serde_json::from_str(&lines.last().unwrap().1).unwrap();
    assert_eq!(last["type"], "error");
    assert_eq!(last["status"], 503);
    assert_eq!(last["title"], "Time limit exceeded");
    assert_eq!(last["problem_type"], "urn:geardyn:problem:time-limit");

    // Shutdown cancels a running stream and refuses new jobs.
    let s = start(config(2)).await;
    let r = s.post("/v1/sweeps", &short_sweep(400, 2000, 16)).await;
    assert_eq!(r.status(), 200);
    tokio::time::sleep(Duration::from_millis(50)).await;
    s.state.shutdown();
    let lines = read_lines(r, Instant::now()).await;
    let last: Value = serde_json::from_str(&lines.last().unwrap().1).unwrap();
    assert_eq!(last["type"], "error");
    assert_eq!(last["problem_type"], "urn:geardyn:problem:shutting-down");
    assert_eq!(last["status"], 503);
    let r = s.post("/v1/simulations", &json!({})).await;
    assert_eq!(r.status(), 503);
    assert_eq!(s.health().await["status"], "shutting_down");
}

/// (method, path, content type, body, status, field named, text in detail or errors)
type BadInput = (
    &'static str,
    &'static str,
    &'static str,
    String,
    u16,
    Option<&'static str>,
    &'static str,
);

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_inputs_get_problem_json_naming_the_field() {
    let s = start(Config {
        threads: 1,
        limits: Limits::default(),
        ..Config::default()
    })
    .await;
    let cases: Vec<BadInput> = vec![
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"model":"#.into(),
            400,
            None,
            "not valid JSON",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{} {}"#.into(),
            400,
            None,
            "trailing",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"model":{"omega":"fast"}}"#.into(),
            422,
            Some("model.omega"),
            "expected a number, got the string",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"initial":[0,"a"]}"#.into(),
            422,
            Some("initial[1]"),
            "expected a number, got the string",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"transient_periods":-3}"#.into(),
            422,
            Some("transient_periods"),
            "expected a whole number, 0 or more, got the number -3",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"modle":{}}"#.into(),
            422,
            Some("modle"),
            "unknown field",
        ),
        (
            "POST",
            "/v1/sweeps",
            "application/json",
            r#"{"model":{"stiffness":{"kind":"rectangular","ratio":1.5}}}"#.into(),
            422,
            Some("model.stiffness.ratio"),
            "unknown field",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"model":{"omega":0}}"#.into(),
            422,
            Some("model.omega"),
            "0 < omega",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"model":{"omega":-0.5}}"#.into(),
            422,
            Some("model.omega"),
            "0 < omega",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"model":{"stiffness":{"kind":"rectangular","contact_ratio":2.5}}}"#.into(),
            422,
            Some("model.stiffness.contact_ratio"),
            "contact_ratio",
        ),
        (
            "POST",
            "/v1/sweeps",
            "application/json",
            r#"{"points":0}"#.into(),
            422,
            Some("points"),
            "at least 1",
        ),
        (
            "POST",
            "/v1/sweeps",
            "application/json",
            r#"{"points":30000}"#.into(),
            422,
            Some("points"),
            "limit of 20000",
        ),
        (
            "POST",
            "/v1/sweeps",
            "application/json",
            r#"{"parameter":"omega","start":-1}"#.into(),
            422,
            Some("start"),
            "model.omega",
        ),
        (
            "POST",
            "/v1/simulations",
            "application/json",
            r#"{"transient_periods":300000}"#.into(),
            422,
            Some("transient_periods"),
            "limit of 200000",
        ),
        (
            "POST",
            "/v1/impact-maps",
            "application/json",
            r#"{"grid":[1000,1000]}"#.into(),
            422,
            Some("grid"),
            "limit of 250000",
        ),
        (
            "POST",
            "/v1/impact-maps",
            "application/json",
            r#"{"grid":[0,5]}"#.into(),
            422,
            Some("grid[0]"),
            "at least 1",
        ),
        (
            "POST",
            "/v1/impact-maps",
            "application/json",
            r#"{"x_range":[2,-2]}"#.into(),
            422,
            Some("x_range"),
            "increasing",
        ),
        (
            "POST",
            "/v1/simulations",
            "text/plain",
            "{}".into(),
            415,
            None,
            "Content-Type",
        ),
        ("GET", "/v1/nope", "", String::new(), 404, None, "/v1/nope"),
        (
            "GET",
            "/v1/simulations",
            "",
            String::new(),
            405,
            None,
            "does not take GET",
        ),
        (
            "DELETE",
            "/healthz",
            "",
            String::new(),
            405,
            None,
            "does not take DELETE",
        ),
    ];
    for (method, path, ct, body, status, field, detail) in cases {
        let mut req = s
            .client
            .request(method.parse().unwrap(), s.url(path))
            .body(body.clone());
        if !ct.is_empty() {
            req = req.header("content-type", ct);
        }
        let r = req.send().await.unwrap();
        let what = format!("{method} {path} {}", &body[..body.len().min(80)]);
        assert_eq!(r.status(), status, "{what}");
        assert_eq!(content_type(&r), "application/problem+json", "{what}");
        if status == 405 {
            let allow = r.headers()["allow"].to_str().unwrap().to_string();
            let expected = if path == "/healthz" { "GET" } else { "POST" };
            assert!(allow.contains(expected), "{what}: Allow: {allow}");
        }
        let p: Value = r.json().await.unwrap();
        assert_eq!(p["status"], status, "{what}");
        assert!(
            p["type"]
                .as_str()
                .unwrap()
                .starts_with("urn:geardyn:problem:"),
            "{what}"
        );
        assert!(p["title"].is_string(), "{what}");
        let text = format!("{} {}", p["detail"], p["errors"]);
        assert!(text.contains(detail), "{what}: {p}");
        match field {
            Some(f) => {
                let fields: Vec<&str> = p["errors"]
                    .as_array()
                    .unwrap_or_else(|| panic!("{what}: {p}"))
                    .iter()
                    .map(|e| e["field"].as_str().unwrap())
                    .collect();
                assert!(fields.contains(&f), "{what}: {fields:?} should name {f}");
            }
            None => assert!(p.get("errors").is_none(), "{what}: {p}"),
        }
    }

    // A body over the limit (1 MiB by default) is refused from its Content-Length, before
    // it is sent: raw TCP, so that the client reads the answer instead of writing 2 MiB.
    let addr = s.base.trim_start_matches("http://").to_string();
    let answer = tokio::task::spawn_blocking(move || {
        use std::io::{Read, Write};
        let mut tcp = std::net::TcpStream::connect(addr).unwrap();
        tcp.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        write!(
            tcp,
            "POST /v1/simulations HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n\
             Content-Length: {}\r\n\r\n{{",
            2 << 20
        )
        .unwrap();
        let mut out = String::new();
        let _ = tcp.read_to_string(&mut out);
        out
    })
    .await
    .unwrap();
    assert!(answer.starts_with("HTTP/1.1 413"), "{answer}");
    assert!(
        answer
            .to_ascii_lowercase()
            .contains("content-type: application/problem+json"),
        "{answer}"
    );
    assert!(
        answer.contains("over this service's limit of 1048576 bytes"),
        "{answer}"
    );
    assert!(
        answer.contains("urn:geardyn:problem:body-too-large"),
        "{answer}"
    );

    assert_eq!(s.health().await["work"]["trajectories"], 0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_same_sweep_gives_the_same_lines_on_1_and_2_threads() {
    let one = start(config(1)).await;
    let two = start(config(2)).await;
    // A stretch of Ω with periodic and non-periodic motion, so Lyapunov exponents appear.
    let body = json!({"parameter": "omega", "start": 0.7, "stop": 1.7, "points": 12,
                      "transient_periods": 60, "record_periods": 16, "max_period": 8});
    let (a, b) = tokio::join!(one.post("/v1/sweeps", &body), two.post("/v1/sweeps", &body));
    let a = read_lines(a, Instant::now()).await;
    let b = read_lines(b, Instant::now()).await;
    assert_eq!(a.len(), 13);
    assert_eq!(a.len(), b.len());
    for (i, ((_, la), (_, lb))) in a.iter().zip(&b).enumerate().take(12) {
        assert_eq!(la, lb, "line {i}");
    }
    let strip = |l: &str| {
        let mut v: Value = serde_json::from_str(l).unwrap();
        assert!(v["elapsed_ms"].is_number());
        v.as_object_mut().unwrap().remove("elapsed_ms");
        v
    };
    assert_eq!(strip(&a[12].1), strip(&b[12].1));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_binary_lists_its_settings_checks_health_and_stops_on_sigterm() {
    let exe = env!("CARGO_BIN_EXE_geardyn");
    let help = std::process::Command::new(exe)
        .arg("--help")
        .env_clear()
        .output()
        .unwrap();
    let help = String::from_utf8(help.stdout).unwrap();
    for setting in [
        "GEARDYN_ADDR=] [default: 127.0.0.1:8080]",
        "GEARDYN_THREADS=] [default: 0]",
        "GEARDYN_MAX_BODY_BYTES=] [default: 1048576]",
        "GEARDYN_MAX_GRID_CELLS=] [default: 250000]",
        "GEARDYN_MAX_SWEEP_POINTS=] [default: 20000]",
        "GEARDYN_MAX_PERIODS=] [default: 200000]",
        "GEARDYN_MAX_WORK=] [default: 50000000]",
        "GEARDYN_TIME_LIMIT_MS=] [default: 600000]",
        "GEARDYN_MAX_CONCURRENT_JOBS=] [default: 64]",
        "GEARDYN_MAX_INFLIGHT_WORK=] [default: 200000000]",
        "GEARDYN_MAX_INFLIGHT_MEMORY_MB=] [default: 512]",
        "GEARDYN_STALL_TIMEOUT_S=] [default: 60]",
        "GEARDYN_MAX_OUTPUT_POINTS=] [default: 2000000]",
    ] {
        assert!(help.contains(setting), "--help lists {setting}:\n{help}");
    }

    // A free port for the real service.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let healthcheck = || {
        std::process::Command::new(exe)
            .args(["--addr", &addr, "healthcheck"])
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap()
            .success()
    };
    assert!(!healthcheck(), "nothing listens yet");
    let mut child = std::process::Command::new(exe)
        .env("GEARDYN_ADDR", &addr)
        .env(
            "GEARDYN_DATA_DIR",
            std::env::temp_dir().join(format!("geardyn-test-sigterm-{}", std::process::id())),
        )
        .env("GEARDYN_THREADS", "1")
        .env("RUST_LOG", "warn")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !healthcheck() {
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "the service came up"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // A stream in flight at shutdown ends with an error line, and the process exits 0.
    let client = reqwest::Client::new();
    let r = client
        .post(format!("http://{addr}/v1/sweeps"))
        .json(&short_sweep(400, 2000, 16))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let kill = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let lines = read_lines(r, Instant::now()).await;
    let last: Value = serde_json::from_str(&lines.last().unwrap().1).unwrap();
    assert_eq!(last["problem_type"], "urn:geardyn:problem:shutting-down");
    let stopping = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "{status}");
            break;
        }
        assert!(
            stopping.elapsed() < Duration::from_secs(5),
            "stopped after SIGTERM"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}
