//! Jobs that outlive their request, over real TCP: the life cycle, `?from=N`, following a
//! running job, idempotency, ownership, listing, cancellation, the result cache of the
//! synchronous endpoints, an unusable store, concurrent submissions, and — with the built
//! binary — a SIGKILL in the middle of a sweep and a SIGTERM that keeps a job queued.

mod common;
use common::{spawn_service, wait_for, Service};

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use axum::serve::ListenerExt;
use geardyn::api::Principal;
use geardyn::store::{JobStatus, Store, StoreConfig};
use geardyn::{AppState, Config};
use serde_json::{json, Value};

struct Server {
    base: String,
    state: AppState,
    client: reqwest::Client,
    /// The job store, when there is one (the same handle the service writes through).
    store: Option<Store>,
}

/// A service on 127.0.0.1:0; with a data dir, with the job store in it. Requests carrying
/// `x-test-principal` are made by that principal (as an authentication layer would set it).
async fn start(data_dir: Option<&Path>) -> Server {
    let state = AppState::new(Config {
        threads: 2,
        ..Config::default()
    })
    .expect("pool");
    let store = data_dir.map(|dir| {
        let store = Store::open(StoreConfig::new(dir)).expect("store");
        state.attach_store(store.clone()).expect("attached");
        store
    });
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state.clone()).layer(axum::middleware::from_fn(
        |mut req: axum::extract::Request, next: axum::middleware::Next| async move {
            if let Some(name) = req
                .headers()
                .get("x-test-principal")
                .and_then(|v| v.to_str().ok())
            {
                let p = Principal { name: name.into() };
                req.extensions_mut().insert(p);
            }
            next.run(req).await
        },
    ));
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    Server {
        base: format!("http://{addr}"),
        state,
        client: reqwest::Client::new(),
        store,
    }
}

impl Server {
    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }
}

async fn submit(client: &reqwest::Client, base: &str, body: &Value) -> reqwest::Response {
    client
        .post(format!("{base}/v1/jobs"))
        .json(body)
        .send()
        .await
        .unwrap()
}

async fn get_json(client: &reqwest::Client, url: &str) -> Value {
    let r = client.get(url).send().await.unwrap();
    assert_eq!(r.status(), 200, "{url}");
    r.json().await.unwrap()
}

fn is_finished(j: &Value) -> bool {
    matches!(
        j["status"].as_str(),
        Some("succeeded" | "failed" | "cancelled")
    )
}

fn small_sweep(points: u64) -> Value {
    json!({"parameter": "omega", "start": 0.8, "stop": 1.6, "points": points,
           "transient_periods": 30, "record_periods": 8, "max_period": 4})
}

/// A sweep line without its timing field (`elapsed_ms` of the `done` line).
fn untimed(line: &str) -> Value {
    let mut v: Value = serde_json::from_str(line).unwrap();
    if let Some(o) = v.as_object_mut() {
        o.remove("elapsed_ms");
    }
    v
}

fn lines(body: &str) -> Vec<String> {
    body.lines().map(str::to_string).collect()
}

/// The synchronous sweep on a service without a store (no cache): the reference.
async fn reference_sweep(spec: &Value) -> Vec<String> {
    let s = start(None).await;
    let r = s
        .client
        .post(s.url("/v1/sweeps"))
        .json(spec)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    lines(&r.text().await.unwrap())
}

fn assert_same_sweep(got: &[String], want: &[String]) {
    assert_eq!(got.len(), want.len(), "line count");
    // Points byte for byte; the done line apart from its wall time.
    assert_eq!(got[..got.len() - 1], want[..want.len() - 1]);
    assert_eq!(untimed(&got[got.len() - 1]), untimed(&want[want.len() - 1]));
    assert!(got[got.len() - 1].starts_with(r#"{"type":"done""#));
}

#[tokio::test]
async fn job_life_cycle_and_result_equal_to_the_synchronous_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let spec = small_sweep(6);
    let r = submit(&s.client, &s.base, &json!({"kind": "sweep", "spec": spec})).await;
    assert_eq!(r.status(), 202);
    let location = r.headers()["location"].to_str().unwrap().to_string();
    let doc: Value = r.json().await.unwrap();
    let id = doc["id"].as_str().unwrap().to_string();
    assert_eq!(location, format!("/v1/jobs/{id}"));
    assert_eq!(doc["kind"], "sweep");
    assert!(matches!(doc["status"].as_str(), Some("queued" | "running")));
    assert_eq!(doc["progress"]["total"], 6);
    assert_eq!(doc["result_url"], format!("/v1/jobs/{id}/result"));
    assert!(doc["created_at"].as_str().unwrap().ends_with('Z'));
    assert_eq!(uuid_version(&id), Some(4), "ids are UUID v4 (random): {id}");

    let done = wait_for(&s.client, &s.base, &id, is_finished).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["progress"], json!({"done": 6, "total": 6}));
    assert!(done["started_at"].as_str().unwrap() <= done["finished_at"].as_str().unwrap());
    assert!(done.get("error").is_none());

    let r = s
        .client
        .get(s.url(&location) + "/result")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(r.headers()["content-type"], "application/x-ndjson");
    let etag = r.headers()["etag"].to_str().unwrap().to_string();
    let got = lines(&r.text().await.unwrap());
    let want = reference_sweep(&spec).await;
    assert_same_sweep(&got, &want);

    // ?from=N resumes at line N.
    let tail = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result?from=4")))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_eq!(lines(&tail), got[4..].to_vec());
    // The figure, and revalidation.
    let svg = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result")))
        .header("accept", "image/svg+xml")
        .send()
        .await
        .unwrap();
    assert_eq!(svg.status(), 200);
    assert_eq!(svg.headers()["content-type"], "image/svg+xml");
    assert!(svg.text().await.unwrap().starts_with("<svg"));
    let r = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result")))
        .header("if-none-match", &etag)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 304);

    // Finished: DELETE removes it.
    let r = s.client.delete(s.url(&location)).send().await.unwrap();
    assert_eq!(r.status(), 204);
    let r = s.client.get(s.url(&location)).send().await.unwrap();
    assert_eq!(r.status(), 404);
    assert_eq!(r.headers()["content-type"], "application/problem+json");
}

fn uuid_version(id: &str) -> Option<u32> {
    // xxxxxxxx-xxxx-Vxxx-Nxxx-xxxxxxxxxxxx
    let parts: Vec<&str> = id.split('-').collect();
    (parts.len() == 5 && parts.iter().map(|p| p.len()).eq([8, 4, 4, 4, 12]))
        .then(|| parts[2].chars().next()?.to_digit(16))
        .flatten()
}

#[tokio::test]
async fn a_running_job_is_followed_to_its_end_and_every_kind_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let spec = small_sweep(24);
    let r = submit(&s.client, &s.base, &json!({"kind": "sweep", "spec": spec})).await;
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    // Asked for at once: the stream sends what is stored and follows until done.
    let followed = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result")))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_same_sweep(&lines(&followed), &reference_sweep(&spec).await);

    // An impact map and a simulation as jobs: the JSON documents of the synchronous
    // endpoints (apart from wall times).
    let reference = start(None).await;
    for (kind, path, spec) in [
        (
            "impact-map",
            "/v1/impact-maps",
            json!({"grid": [5, 4], "transient_periods": 20, "record_periods": 8, "max_period": 4}),
        ),
        (
            "simulation",
            "/v1/simulations",
            json!({"transient_periods": 50, "record_periods": 8, "max_period": 4}),
        ),
    ] {
        let r = submit(&s.client, &s.base, &json!({"kind": kind, "spec": spec})).await;
        assert_eq!(r.status(), 202, "{kind}");
        let id = r.json::<Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_string();
        let done = wait_for(&s.client, &s.base, &id, is_finished).await;
        assert_eq!(done["status"], "succeeded", "{kind}: {done}");
        let got = get_json(&s.client, &s.url(&format!("/v1/jobs/{id}/result"))).await;
        let want: Value = reference
            .client
            .post(reference.url(path))
            .json(&spec)
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        assert_eq!(without_timing(got), without_timing(want), "{kind}");
    }
}

/// A document without its wall-time fields (`elapsed_ms` anywhere).
fn without_timing(mut v: Value) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(o) => {
                o.remove("elapsed_ms");
                o.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[tokio::test]
async fn idempotency_keys_and_invalid_submissions() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let body = json!({"kind": "sweep", "spec": small_sweep(3)});
    let post = |body: Value, key: &'static str| {
        let c = s.client.clone();
        let url = s.url("/v1/jobs");
        async move {
            c.post(url)
                .header("idempotency-key", key)
                .json(&body)
                .send()
                .await
                .unwrap()
        }
    };
    let first = post(body.clone(), "key-1").await;
    assert_eq!(first.status(), 202);
    let first: Value = first.json().await.unwrap();
    let again = post(body.clone(), "key-1").await;
    assert_eq!(again.status(), 200);
    assert_eq!(again.json::<Value>().await.unwrap()["id"], first["id"]);
    let other = post(json!({"kind": "sweep", "spec": small_sweep(4)}), "key-1").await;
    assert_eq!(other.status(), 422);
    let p: Value = other.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "Idempotency-Key");
    // A new key is a new job.
    let fresh = post(body.clone(), "key-2").await;
    assert_eq!(fresh.status(), 202);
    assert_ne!(fresh.json::<Value>().await.unwrap()["id"], first["id"]);

    // The spec is validated as the synchronous endpoint does, its fields under `spec.`.
    for (body, field) in [
        (
            json!({"kind": "sweep", "spec": {"points": 0}}),
            "spec.points",
        ),
        (
            json!({"kind": "sweep", "spec": {"pionts": 3}}),
            "spec.pionts",
        ),
        (json!({"kind": "teleport", "spec": {}}), "kind"),
        (json!({"kind": "sweep"}), "spec"),
    ] {
        let r = submit(&s.client, &s.base, &body).await;
        assert_eq!(r.status(), 422, "{body}");
        assert_eq!(r.headers()["content-type"], "application/problem+json");
        let p: Value = r.json().await.unwrap();
        assert_eq!(p["errors"][0]["field"], field, "{p}");
    }
    let r = s
        .client
        .get(s.url("/v1/jobs/00000000-0000-4000-8000-000000000000"))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
}

#[tokio::test]
async fn jobs_belong_to_their_owner_and_list_newest_first_with_a_cursor() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let as_who = |who: &'static str, body: Value| {
        let c = s.client.clone();
        let url = s.url("/v1/jobs");
        async move {
            let r = c
                .post(url)
                .header("x-test-principal", who)
                .json(&body)
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 202);
            r.json::<Value>().await.unwrap()["id"]
                .as_str()
                .unwrap()
                .to_string()
        }
    };
    let mut alice = Vec::new();
    for i in 0..5 {
        let spec = json!({"transient_periods": 10 + i, "record_periods": 4, "max_period": 2});
        alice.push(as_who("alice", json!({"kind": "simulation", "spec": spec})).await);
    }
    let bob = as_who("bob", json!({"kind": "simulation", "spec": {"record_periods": 4, "max_period": 2, "transient_periods": 10}})).await;
    // Bob's job does not exist for Alice.
    for path in [format!("/v1/jobs/{bob}"), format!("/v1/jobs/{bob}/result")] {
        let r = s
            .client
            .get(s.url(&path))
            .header("x-test-principal", "alice")
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 404, "{path}");
    }
    let r = s
        .client
        .delete(s.url(&format!("/v1/jobs/{bob}")))
        .header("x-test-principal", "alice")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 404);
    // Alice's list: only hers, newest first, two a page.
    alice.reverse();
    let mut seen = Vec::new();
    let mut cursor: Option<String> = None;
    for _ in 0..10 {
        let mut url = s.url("/v1/jobs?limit=2");
        if let Some(c) = &cursor {
            url += &format!("&cursor={c}");
        }
        let page: Value = s
            .client
            .get(url)
            .header("x-test-principal", "alice")
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        let jobs = page["jobs"].as_array().unwrap();
        assert!(jobs.len() <= 2);
        seen.extend(jobs.iter().map(|j| j["id"].as_str().unwrap().to_string()));
        cursor = page["next_cursor"].as_str().map(str::to_string);
        if cursor.is_none() {
            break;
        }
    }
    assert_eq!(seen, alice);
    for bad in ["limit=0", "limit=x", "cursor=zzz"] {
        let r = s
            .client
            .get(s.url(&format!("/v1/jobs?{bad}")))
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 422, "{bad}");
        let p: Value = r.json().await.unwrap();
        assert_eq!(p["errors"][0]["field"], bad.split('=').next().unwrap());
    }
}

#[tokio::test]
async fn delete_cancels_a_running_job() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let spec = json!({"parameter": "omega", "start": 0.8, "stop": 1.6, "points": 400,
                      "transient_periods": 300, "record_periods": 50, "max_period": 8});
    let r = submit(&s.client, &s.base, &json!({"kind": "sweep", "spec": spec})).await;
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    wait_for(&s.client, &s.base, &id, |j| {
        j["progress"]["done"].as_u64() >= Some(1)
    })
    .await;
    assert_eq!(cancel(&s, &id).await["status"], "cancelled");
    // The job stops: its slot is released and its progress stays below the total.
    for _ in 0..3000 {
        if s.state.running_jobs() == 0 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    assert_eq!(s.state.running_jobs(), 0);
    let j = get_json(&s.client, &s.url(&format!("/v1/jobs/{id}"))).await;
    assert_eq!(j["status"], "cancelled");
    assert!(j["progress"]["done"].as_u64().unwrap() < 400);
    // A cancelled job has no document to give.
    let r = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result")))
        .header("accept", "image/svg+xml")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 409);
}

async fn work_done(s: &Server) -> (u64, u64) {
    let h = get_json(&s.client, &s.url("/healthz")).await;
    (
        h["work"]["trajectories"].as_u64().unwrap(),
        h["work"]["periods"].as_u64().unwrap(),
    )
}

#[tokio::test]
async fn a_cached_sweep_is_answered_without_new_work_and_revalidates() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let spec = small_sweep(5);
    let first = s
        .client
        .post(s.url("/v1/sweeps"))
        .json(&spec)
        .send()
        .await
        .unwrap();
    assert_eq!(first.status(), 200);
    let etag = first.headers()["etag"].to_str().unwrap().to_string();
    let first_body = first.bytes().await.unwrap();
    let before = work_done(&s).await;
    assert!(before.0 >= 5, "the first answer computed five points");
    // The cache is written once the stream has ended (a few ms later): retry until an
    // answer does no work, i.e. came from the cache.
    let mut hit = None;
    for _ in 0..500 {
        let w0 = work_done(&s).await;
        let r = s
            .client
            .post(s.url("/v1/sweeps"))
            .json(&spec)
            .send()
            .await
            .unwrap();
        let etag_now = r.headers()["etag"].to_str().unwrap().to_string();
        let body = r.bytes().await.unwrap();
        if work_done(&s).await == w0 {
            hit = Some((etag_now, body));
            break;
        }
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let (etag2, hit) = hit.expect("an answer from the cache");
    assert_eq!(etag2, etag);
    let (hit_lines, first_lines) = (
        lines(std::str::from_utf8(&hit).unwrap()),
        lines(std::str::from_utf8(&first_body).unwrap()),
    );
    assert_same_sweep(&hit_lines, &first_lines);
    // Every later answer: the same bytes, no work.
    let settled = work_done(&s).await;
    let r = s
        .client
        .post(s.url("/v1/sweeps"))
        .json(&spec)
        .send()
        .await
        .unwrap();
    assert_eq!(r.bytes().await.unwrap(), hit);
    assert_eq!(work_done(&s).await, settled, "a cache hit does no work");
    // Revalidation.
    let r = s
        .client
        .post(s.url("/v1/sweeps"))
        .header("if-none-match", &etag)
        .json(&spec)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 304);
    assert_eq!(r.headers()["etag"].to_str().unwrap(), etag);
    assert!(r.headers()["cache-control"]
        .to_str()
        .unwrap()
        .contains("no-cache"));
    // The same request spelled with its defaults has the same key; another does not.
    let mut spelled = spec.clone();
    spelled["direction"] = json!("up");
    let r = s
        .client
        .post(s.url("/v1/sweeps"))
        .json(&spelled)
        .send()
        .await
        .unwrap();
    assert_eq!(r.headers()["etag"].to_str().unwrap(), etag);
    // A job of the cached request succeeds at once, without work.
    let r = submit(&s.client, &s.base, &json!({"kind": "sweep", "spec": spec})).await;
    assert_eq!(r.status(), 202);
    let doc: Value = r.json().await.unwrap();
    assert_eq!(doc["status"], "succeeded");
    assert_eq!(work_done(&s).await, settled);
}

#[tokio::test]
async fn concurrent_submissions_from_many_clients_lose_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let clients = 24;
    let handles: Vec<_> = (0..clients)
        .map(|i| {
            let base = s.base.clone();
            tokio::spawn(async move {
                // Each client its own connection pool.
                let c = reqwest::Client::new();
                let spec =
                    json!({"transient_periods": 10 + i, "record_periods": 4, "max_period": 2});
                let r = submit(&c, &base, &json!({"kind": "simulation", "spec": spec})).await;
                assert_eq!(r.status(), 202);
                r.json::<Value>().await.unwrap()["id"]
                    .as_str()
                    .unwrap()
                    .to_string()
            })
        })
        .collect();
    let mut ids = Vec::new();
    for h in handles {
        ids.push(h.await.unwrap());
    }
    let distinct: std::collections::HashSet<&String> = ids.iter().collect();
    assert_eq!(distinct.len(), clients as usize);
    for id in &ids {
        let j = wait_for(&s.client, &s.base, id, is_finished).await;
        assert_eq!(j["status"], "succeeded", "{j}");
    }
    let page = get_json(&s.client, &s.url("/v1/jobs?limit=100")).await;
    assert_eq!(page["jobs"].as_array().unwrap().len(), clients as usize);
}

#[tokio::test]
async fn an_unusable_store_answers_503_naming_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join(geardyn::store::DB_FILE), vec![0x5au8; 8192]).unwrap();
    let err = Store::open(StoreConfig::new(tmp.path()))
        .err()
        .expect("a garbage file is refused");
    let s = start(None).await;
    s.state.store_unavailable(err.to_string());
    let r = submit(
        &s.client,
        &s.base,
        &json!({"kind": "sweep", "spec": small_sweep(2)}),
    )
    .await;
    assert_eq!(r.status(), 503);
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:storage-unavailable");
    let detail = p["detail"].as_str().unwrap();
    assert!(detail.contains(geardyn::store::DB_FILE), "{detail}");
    // The synchronous endpoints still work.
    let r = s
        .client
        .post(s.url("/v1/sweeps"))
        .json(&small_sweep(2))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
}

// ---- the binary: crash and shutdown ----

/// Enough points to be killed midway: tens of ms each on one thread.
fn crash_sweep() -> Value {
    json!({"parameter": "omega", "start": 0.8, "stop": 1.6, "points": 40,
           "transient_periods": 400, "record_periods": 32, "max_period": 8})
}

#[tokio::test]
async fn a_sweep_job_survives_sigkill_and_ends_equal_to_the_synchronous_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let client = reqwest::Client::new();
    let spec = crash_sweep();
    let id = {
        let mut svc = spawn_service(tmp.path()).await;
        let r = submit(&client, &svc.base, &json!({"kind": "sweep", "spec": spec})).await;
        assert_eq!(r.status(), 202);
        let id = r.json::<Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_string();
        let j = wait_for(&client, &svc.base, &id, |j| {
            j["progress"]["done"].as_u64() >= Some(5) || is_finished(j)
        })
        .await;
        assert_eq!(j["status"], "running", "killed midway: {j}");
        svc.child.kill().unwrap(); // SIGKILL
        svc.child.wait().unwrap();
        id
    };
    let svc = spawn_service(tmp.path()).await;
    let j = wait_for(&client, &svc.base, &id, is_finished).await;
    assert_eq!(j["status"], "succeeded", "{j}");
    assert_eq!(j["progress"], json!({"done": 40, "total": 40}));
    let got = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_same_sweep(&lines(&got), &reference_sweep(&spec).await);
}

#[tokio::test]
async fn sigterm_keeps_a_running_job_queued() {
    let tmp = tempfile::tempdir().unwrap();
    let client = reqwest::Client::new();
    let mut svc = spawn_service(tmp.path()).await;
    let r = submit(
        &client,
        &svc.base,
        &json!({"kind": "sweep", "spec": crash_sweep()}),
    )
    .await;
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let j = wait_for(&client, &svc.base, &id, |j| {
        j["progress"]["done"].as_u64() >= Some(2) || is_finished(j)
    })
    .await;
    assert_eq!(j["status"], "running");
    let pid = svc.child.id().to_string();
    let term = Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill runs");
    assert!(term.success());
    let exit = svc.child.wait().unwrap();
    assert!(exit.success(), "a graceful exit: {exit:?}");
    let store = Store::open(StoreConfig::new(tmp.path())).unwrap();
    let job = store.job(&id).unwrap().unwrap();
    assert_eq!(
        job.status,
        JobStatus::Queued,
        "queued for the next start, not failed"
    );
    assert!(job.done >= 2 && job.done < 40, "{job:?}");
    assert_eq!(store.line_count(&id).unwrap(), job.done);
}

// ---- every kind as a job ----

/// The body of the synchronous endpoint for `spec` on a service without a store (no
/// cache): the reference a job's result must equal.
async fn reference_body(path: &str, spec: &Value, accept: &str) -> String {
    let s = start(None).await;
    let r = s
        .client
        .post(s.url(path))
        .header("accept", accept)
        .json(spec)
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200, "{path}");
    r.text().await.unwrap()
}

/// A job's result by `accept`.
async fn job_result(s: &Server, id: &str, accept: &str) -> (u16, String, String) {
    let r = s
        .client
        .get(s.url(&format!("/v1/jobs/{id}/result")))
        .header("accept", accept)
        .send()
        .await
        .unwrap();
    let ct = r.headers()["content-type"].to_str().unwrap().to_string();
    (r.status().as_u16(), ct, r.text().await.unwrap())
}

/// NDJSON bodies equal line for line, apart from wall times.
fn assert_same_lines(got: &str, want: &str, what: &str) {
    let parse = |b: &str| -> Vec<Value> {
        b.lines()
            .map(|l| without_timing(serde_json::from_str(l).unwrap()))
            .collect()
    };
    let (g, w) = (parse(got), parse(want));
    assert_eq!(g.len(), w.len(), "{what}: line count");
    assert_eq!(g, w, "{what}");
}

#[tokio::test]
async fn continuation_parameter_map_attractors_and_attractor_sweeps_run_as_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let attractor_options = json!({"grid": [3, 2], "x_range": [-1.0, 1.0], "v_range": [-1.0, 0.5]});
    let cases = [
        (
            "continuation",
            "/v1/continuations",
            json!({"start": 1.75, "stop": 1.70}),
            &["application/x-ndjson", "image/svg+xml"][..],
        ),
        (
            "parameter-map",
            "/v1/parameter-maps",
            json!({
                "x_parameter": {"parameter": "omega", "start": 0.7, "stop": 1.7, "points": 4},
                "y_parameter": {"parameter": "zeta", "start": 0.0, "stop": 0.1, "points": 3},
                "transient_periods": 60, "record_periods": 16, "max_period": 4
            }),
            &["application/json", "application/x-ndjson", "image/svg+xml"][..],
        ),
        (
            "attractors",
            "/v1/attractors",
            json!({"grid": [4, 3], "transient_periods": 60, "record_periods": 16, "max_period": 4}),
            &["application/json"][..],
        ),
        (
            "sweep",
            "/v1/sweeps",
            json!({"start": 1.2, "stop": 1.4, "points": 3, "transient_periods": 60,
                   "record_periods": 16, "max_period": 4, "attractors": attractor_options}),
            &["application/x-ndjson", "image/svg+xml"][..],
        ),
    ];
    for (kind, path, spec, formats) in cases {
        let r = submit(&s.client, &s.base, &json!({"kind": kind, "spec": spec})).await;
        assert_eq!(r.status(), 202, "{kind}");
        let doc: Value = r.json().await.unwrap();
        assert_eq!(doc["kind"], kind);
        let id = doc["id"].as_str().unwrap().to_string();
        let done = wait_for(&s.client, &s.base, &id, is_finished).await;
        assert_eq!(done["status"], "succeeded", "{kind}: {done}");
        for &accept in formats {
            let (status, ct, got) = job_result(&s, &id, accept).await;
            assert_eq!((status, ct.as_str()), (200, accept), "{kind} {accept}");
            let want = reference_body(path, &spec, accept).await;
            match accept {
                "application/x-ndjson" => assert_same_lines(&got, &want, kind),
                "application/json" => assert_eq!(
                    without_timing(serde_json::from_str(&got).unwrap()),
                    without_timing(serde_json::from_str(&want).unwrap()),
                    "{kind}"
                ),
                // A figure has no timing in it: the same bytes.
                _ => assert_eq!(got, want, "{kind} {accept}"),
            }
        }
        if kind == "parameter-map" {
            assert_eq!(done["progress"], json!({"done": 3, "total": 3}));
        }
    }
}

#[tokio::test]
async fn new_kinds_refuse_the_specs_their_endpoints_refuse() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let reference = start(None).await;
    for (kind, path, spec) in [
        (
            "continuation",
            "/v1/continuations",
            json!({"min_step": 0.1, "step": 0.01}),
        ),
        (
            "parameter-map",
            "/v1/parameter-maps",
            json!({"x_parameter": {"parameter": "omega", "start": 0.7, "stop": 1.7, "points": 0}}),
        ),
        ("attractors", "/v1/attractors", json!({"grid": [0, 3]})),
    ] {
        let sync = reference
            .client
            .post(reference.url(path))
            .json(&spec)
            .send()
            .await
            .unwrap();
        assert_eq!(sync.status(), 422, "{kind}");
        let sync: Value = sync.json().await.unwrap();
        let r = submit(&s.client, &s.base, &json!({"kind": kind, "spec": spec})).await;
        assert_eq!(r.status(), 422, "{kind}");
        assert_eq!(r.headers()["content-type"], "application/problem+json");
        let job: Value = r.json().await.unwrap();
        // The same problems, with their fields under `spec.`.
        let fields = |p: &Value, prefix: &str| -> Vec<String> {
            p["errors"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| format!("{prefix}{}", e["field"].as_str().unwrap()))
                .collect()
        };
        assert!(!fields(&sync, "").is_empty(), "{kind}: {sync}");
        assert_eq!(fields(&job, ""), fields(&sync, "spec."), "{kind}");
    }
}

// ---- resuming at the last stored task ----

/// Submits `kind` to a fresh binary, SIGKILLs it once `kill_at` tasks are done, reads the
/// tasks stored by then from the data directory, restarts the binary on it and waits for
/// the job: the job's id, the stored task lines at the kill, the restarted service.
async fn killed_and_restarted(
    dir: &Path,
    kind: &str,
    spec: &Value,
    kill_at: u64,
) -> (String, u64, Service) {
    killed_and_restarted_with(dir, kind, spec, kill_at, |store, id| {
        store.line_count(id).unwrap()
    })
    .await
}

/// `killed_and_restarted`, reading what it needs from the store between the kill and the
/// restart with `inspect(store, id)`.
async fn killed_and_restarted_with<T>(
    dir: &Path,
    kind: &str,
    spec: &Value,
    kill_at: u64,
    inspect: impl FnOnce(&Store, &str) -> T,
) -> (String, T, Service) {
    let client = reqwest::Client::new();
    let id = {
        let mut svc = spawn_service(dir).await;
        let r = submit(&client, &svc.base, &json!({"kind": kind, "spec": spec})).await;
        assert_eq!(r.status(), 202);
        let id = r.json::<Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_string();
        let j = wait_for(&client, &svc.base, &id, |j| {
            j["progress"]["done"].as_u64() >= Some(kill_at) || is_finished(j)
        })
        .await;
        assert_eq!(j["status"], "running", "killed midway: {j}");
        svc.child.kill().unwrap(); // SIGKILL
        svc.child.wait().unwrap();
        id
    };
    let stored = {
        let store = Store::open(StoreConfig::new(dir)).unwrap();
        inspect(&store, &id)
    };
    let svc = spawn_service(dir).await;
    let j = wait_for(&client, &svc.base, &id, is_finished).await;
    assert_eq!(j["status"], "succeeded", "{j}");
    (id, stored, svc)
}

#[tokio::test]
async fn a_continuation_sweep_resumes_at_its_last_stored_point() {
    let tmp = tempfile::tempdir().unwrap();
    let mut spec = crash_sweep();
    spec["continuation"] = json!(true);
    spec["direction"] = json!("both");
    let (id, stored, svc) = killed_and_restarted(tmp.path(), "sweep", &spec, 5).await;
    assert!((5..80).contains(&stored), "stored {stored} of 80 points");
    let client = reqwest::Client::new();
    let h = get_json(&client, &format!("{}/healthz", svc.base)).await;
    // One trajectory a point: the restarted service integrated only the missing points.
    assert_eq!(h["work"]["trajectories"].as_u64(), Some(80 - stored), "{h}");
    let got = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    // Byte for byte the uninterrupted sweep (each point from the state the point before
    // ended in), and a done line with the work counters of all 80 points.
    assert_same_sweep(&lines(&got), &reference_sweep(&spec).await);
}

#[tokio::test]
async fn an_impact_map_resumes_at_its_last_stored_row() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = json!({"grid": [5, 12], "transient_periods": 400, "record_periods": 32,
                      "max_period": 8});
    let (id, stored, svc) = killed_and_restarted(tmp.path(), "impact-map", &spec, 2).await;
    assert!((2..12).contains(&stored), "stored {stored} of 12 rows");
    let client = reqwest::Client::new();
    let h = get_json(&client, &format!("{}/healthz", svc.base)).await;
    // One trajectory a node: only the rows after the stored ones were integrated.
    assert_eq!(
        h["work"]["trajectories"].as_u64(),
        Some(5 * (12 - stored)),
        "{h}"
    );
    for accept in ["application/x-ndjson", "application/json", "image/svg+xml"] {
        let got = client
            .get(format!("{}/v1/jobs/{id}/result", svc.base))
            .header("accept", accept)
            .send()
            .await
            .unwrap()
            .text()
            .await
            .unwrap();
        let want = reference_body("/v1/impact-maps", &spec, accept).await;
        match accept {
            "application/x-ndjson" => {
                // Rows byte for byte, the summary (counts, solver counters) apart from its
                // wall time.
                let (g, w) = (lines(&got), lines(&want));
                assert_eq!(g.len(), 13);
                assert_eq!(g[..12], w[..12]);
                assert_same_lines(&g[12], &w[12], "summary");
            }
            // Byte for byte apart from the wall time (the stored rows read back exactly).
            "application/json" => {
                assert_eq!(without_elapsed_text(&got), without_elapsed_text(&want))
            }
            _ => assert_eq!(got, want, "the figure"),
        }
    }
}

#[tokio::test]
async fn two_simultaneous_identical_requests_compute_once() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    // Long enough (a few hundred ms) that the second arrives while the first computes.
    let spec = json!({"parameter": "omega", "start": 0.8, "stop": 1.6, "points": 12,
                      "transient_periods": 400, "record_periods": 32, "max_period": 8});
    let send = || async {
        let r = s
            .client
            .post(s.url("/v1/sweeps"))
            .json(&spec)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
        let etag = r.headers()["etag"].to_str().unwrap().to_string();
        (etag, r.text().await.unwrap())
    };
    let (a, b) = tokio::join!(send(), send());
    assert_eq!(a, b, "the same bytes and ETag");
    assert_eq!(lines(&a.1).len(), 13);
    // One trajectory a point: 12 points integrated once, not twice.
    assert_eq!(work_done(&s).await.0, 12);
    // The SVG is another representation: computed once more, for itself, and then cached.
    let svg = || async {
        let r = s
            .client
            .post(s.url("/v1/sweeps"))
            .header("accept", "image/svg+xml")
            .json(&spec)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 200);
        r.text().await.unwrap()
    };
    let (x, y) = tokio::join!(svg(), svg());
    assert_eq!(x, y);
    assert!(
        x.starts_with("<svg") || x.starts_with("<?xml"),
        "{}",
        &x[..40]
    );
    assert_eq!(work_done(&s).await.0, 24);
}

#[tokio::test]
async fn a_parameter_map_resumes_at_its_last_stored_row() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = json!({
        "x_parameter": {"parameter": "omega", "start": 0.7, "stop": 1.7, "points": 6},
        "y_parameter": {"parameter": "zeta", "start": 0.02, "stop": 0.1, "points": 12},
        "transient_periods": 1500, "record_periods": 64, "max_period": 8
    });
    let (id, stored, svc) = killed_and_restarted(tmp.path(), "parameter-map", &spec, 2).await;
    assert!((2..12).contains(&stored), "stored {stored} of 12 rows");
    let client = reqwest::Client::new();
    let h = get_json(&client, &format!("{}/healthz", svc.base)).await;
    // One trajectory a node: only the rows after the stored ones were integrated.
    assert_eq!(
        h["work"]["trajectories"].as_u64(),
        Some(6 * (12 - stored)),
        "{h}"
    );
    for accept in ["application/x-ndjson", "application/json", "image/svg+xml"] {
        let got = client
            .get(format!("{}/v1/jobs/{id}/result", svc.base))
            .header("accept", accept)
            .send()
            .await
            .unwrap()
            .text()
            .await
            .unwrap();
        let want = reference_body("/v1/parameter-maps", &spec, accept).await;
        match accept {
            "application/x-ndjson" => {
                let (g, w) = (lines(&got), lines(&want));
                assert_eq!(g.len(), 13);
                assert_eq!(g[..12], w[..12]);
                assert_same_lines(&g[12], &w[12], "done");
            }
            // The document repeats the stored rows' floats: the same bits, read back
            // from the checkpoints.
            "application/json" => {
                assert_eq!(without_elapsed_text(&got), without_elapsed_text(&want));
            }
            _ => assert_eq!(got, want, "the figure"),
        }
    }
}

/// A JSON text with the number of each `"elapsed_ms":` cut out, the rest byte for byte.
fn without_elapsed_text(text: &str) -> String {
    let key = "\"elapsed_ms\":";
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find(key) {
        out.push_str(&rest[..at + key.len()]);
        rest = &rest[at + key.len()..];
        let end = rest.find([',', '}']).unwrap_or(rest.len());
        rest = &rest[end..];
    }
    out.push_str(rest);
    assert!(out.len() < text.len() || !text.contains(key));
    out
}

/// The default continuation (the paper preset's tree from Ω = 0.7, branch switching up to
/// period 16, about 1900 points): long enough to be killed midway.
fn crash_continuation() -> Value {
    json!({"max_points": 1500})
}

#[tokio::test]
async fn a_continuation_resumes_at_its_last_stored_step() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = crash_continuation();
    // At the kill: the stored lines, and the work counters in the last stored checkpoint
    // (the stepper's state after its last stored step, from which the job resumes).
    let (id, (stored, at_checkpoint), svc) =
        killed_and_restarted_with(tmp.path(), "continuation", &spec, 100, |store, id| {
            let rows = store.lines_with_checkpoints(id, 0, usize::MAX).unwrap();
            // One stepper snapshot is kept, the latest, however many steps are stored.
            let snapshots = rows.iter().filter(|(_, c)| c.is_some()).count();
            assert_eq!(snapshots, 1, "of {} stored lines", rows.len());
            let stats = rows
                .iter()
                .rev()
                .find_map(|(_, c)| {
                    let c: Value = serde_json::from_slice(c.as_deref()?).unwrap();
                    let stats = &c["continuation"]["stats"];
                    Some((stats["evaluations"].as_u64()?, stats["periods"].as_u64()?))
                })
                .expect("a stored step with its snapshot");
            (rows.len(), stats)
        })
        .await;
    let client = reqwest::Client::new();
    let got = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let want = reference_body("/v1/continuations", &spec, "application/x-ndjson").await;
    let (g, w) = (lines(&got), lines(&want));
    assert!(
        (100..w.len() - 1).contains(&stored),
        "stored {stored} of {} lines",
        w.len()
    );
    // Byte for byte the uninterrupted continuation, the done line (counts and work
    // counters of the whole run) apart from its wall time.
    assert_eq!(g.len(), w.len());
    assert_eq!(g[..g.len() - 1], w[..w.len() - 1]);
    assert_same_lines(&g[g.len() - 1], &w[w.len() - 1], "done");
    let done: Value = serde_json::from_str(&g[g.len() - 1]).unwrap();
    let total = (
        done["stats"]["evaluations"].as_u64().unwrap(),
        done["stats"]["periods"].as_u64().unwrap(),
    );
    // The restarted service ran only the steps after the checkpoint (no start
    // simulation, no step before): the whole run's counters less the checkpoint's.
    let h = get_json(&client, &format!("{}/healthz", svc.base)).await;
    assert!(
        at_checkpoint.0 > 0 && at_checkpoint.0 < total.0,
        "{at_checkpoint:?}"
    );
    assert_eq!(
        (
            h["work"]["trajectories"].as_u64().unwrap(),
            h["work"]["periods"].as_u64().unwrap()
        ),
        (total.0 - at_checkpoint.0, total.1 - at_checkpoint.1),
        "{h}"
    );
    // Succeeded: not even the latest snapshot is kept (nothing resumes a finished job).
    let conn = rusqlite::Connection::open_with_flags(
        tmp.path().join(geardyn::store::DB_FILE),
        rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY,
    )
    .unwrap();
    let kept: i64 = conn
        .query_row(
            "SELECT count(*) FROM job_lines WHERE job_id = ?1 AND checkpoint IS NOT NULL",
            [&id],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(kept, 0);
    // The figure drawn from the stored lines read back and the new ones: the same bytes.
    let svg = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .header("accept", "image/svg+xml")
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_eq!(
        svg,
        reference_body("/v1/continuations", &spec, "image/svg+xml").await
    );
}

#[tokio::test]
async fn a_sweep_with_attractors_resumes_at_its_first_value_not_stored() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = json!({"start": 0.8, "stop": 1.6, "points": 30, "transient_periods": 400,
                      "record_periods": 32, "max_period": 8,
                      "attractors": {"grid": [4, 3], "x_range": [-1.0, 1.0],
                                     "v_range": [-1.0, 0.5]}});
    // At the kill: the stored values, and the trajectories their checkpoints counted.
    let (id, (stored, trajectories_stored), svc) =
        killed_and_restarted_with(tmp.path(), "sweep", &spec, 3, |store, id| {
            let rows = store.lines_with_checkpoints(id, 0, usize::MAX).unwrap();
            let t: u64 = rows
                .iter()
                .map(|(_, c)| {
                    let c: Value = serde_json::from_slice(c.as_deref().unwrap()).unwrap();
                    c["trajectories"].as_u64().unwrap()
                })
                .sum();
            (rows.len() as u64, t)
        })
        .await;
    assert!((3..30).contains(&stored), "stored {stored} of 30 values");
    let client = reqwest::Client::new();
    let got = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let want = reference_body("/v1/sweeps", &spec, "application/x-ndjson").await;
    let (g, w) = (lines(&got), lines(&want));
    // Every value byte for byte (ids matched across the restart as without one), the
    // summary (attractor count, work counters of all 30 values) apart from its wall time.
    assert_eq!(g.len(), 31);
    assert_eq!(g[..30], w[..30]);
    assert_same_lines(&g[30], &w[30], "summary");
    let summary: Value = serde_json::from_str(&g[30]).unwrap();
    let total = summary["stats"]["trajectories"].as_u64().unwrap();
    // The restarted service searched only the values after the stored ones.
    let h = get_json(&client, &format!("{}/healthz", svc.base)).await;
    assert!(trajectories_stored > 0 && trajectories_stored < total);
    assert_eq!(
        h["work"]["trajectories"].as_u64(),
        Some(total - trajectories_stored),
        "{h}"
    );
    let svg = client
        .get(format!("{}/v1/jobs/{id}/result", svc.base))
        .header("accept", "image/svg+xml")
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert_eq!(
        svg,
        reference_body("/v1/sweeps", &spec, "image/svg+xml").await
    );
}

// ---- single flight for jobs ----

async fn submit_id(s: &Server, body: &Value, idempotency_key: Option<&str>) -> String {
    let mut r = s.client.post(s.url("/v1/jobs")).json(body);
    if let Some(k) = idempotency_key {
        r = r.header("idempotency-key", k);
    }
    let r = r.send().await.unwrap();
    assert_eq!(r.status(), 202);
    r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string()
}

#[tokio::test]
async fn identical_jobs_submitted_together_compute_once() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let body = json!({"kind": "sweep", "spec": crash_sweep()});
    // Different idempotency keys, and none: three jobs, one computation.
    let (a, b, c) = tokio::join!(
        submit_id(&s, &body, Some("first")),
        submit_id(&s, &body, Some("second")),
        submit_id(&s, &body, None)
    );
    assert!(a != b && b != c && a != c);
    let want = reference_sweep(&crash_sweep()).await;
    for id in [&a, &b, &c] {
        let j = wait_for(&s.client, &s.base, id, is_finished).await;
        assert_eq!(j["status"], "succeeded", "{j}");
        assert_eq!(j["progress"], json!({"done": 40, "total": 40}));
        let (_, _, got) = job_result(&s, id, "application/x-ndjson").await;
        assert_same_sweep(&lines(&got), &want);
        let (status, _, svg) = job_result(&s, id, "image/svg+xml").await;
        assert_eq!(status, 200);
        assert!(svg.contains("<svg"), "{id}");
    }
    // One trajectory a point: the 40 points were integrated once for the three jobs.
    assert_eq!(work_done(&s).await.0, 40);
}

#[tokio::test]
async fn cancelling_the_first_of_two_identical_jobs_leaves_the_other_its_result() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    // Five times the crash sweep's transient: long enough on an idle machine that the
    // first is still running when the second has followed it for 20 points.
    let mut spec = crash_sweep();
    spec["transient_periods"] = json!(2000);
    let body = json!({"kind": "sweep", "spec": spec});
    let first = submit_id(&s, &body, None).await;
    wait_for(&s.client, &s.base, &first, |j| j["status"] == "running").await;
    let second = submit_id(&s, &body, None).await;
    // The second follows the first: it reports the first's progress as it is made.
    let j = wait_for(&s.client, &s.base, &second, |j| {
        j["progress"]["done"].as_u64() >= Some(20) || is_finished(j)
    })
    .await;
    assert_eq!(j["status"], "running", "{j}");
    cancel_and_wait(&s, &first).await;
    let b = wait_for(&s.client, &s.base, &second, is_finished).await;
    assert_eq!(b["status"], "succeeded", "{b}");
    let (_, _, got) = job_result(&s, &second, "application/x-ndjson").await;
    assert_same_sweep(&lines(&got), &reference_sweep(&spec).await);
    // The second took the computation over after the points the first had stored (not
    // from the start, which would be at least 40 + 20): only the points the first had
    // computed but not delivered when it was cancelled are integrated twice — at most one
    // task in flight and 8 results waiting per pool thread (2 threads), see
    // jobs::scheduler::{WINDOW_PER_THREAD, REORDER_PER_THREAD}.
    let trajectories = work_done(&s).await.0;
    assert!(
        (40..=40 + UNDELIVERED).contains(&trajectories),
        "{trajectories} trajectories for 40 points"
    );
}

/// Cancels job `id`: DELETE answers 200; returns the job it answers with.
async fn cancel(s: &Server, id: &str) -> Value {
    let r = s
        .client
        .delete(s.url(&format!("/v1/jobs/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    r.json().await.unwrap()
}

/// Cancels job `id` and waits until it has stopped as cancelled.
async fn cancel_and_wait(s: &Server, id: &str) {
    cancel(s, id).await;
    let j = wait_for(&s.client, &s.base, id, is_finished).await;
    assert_eq!(j["status"], "cancelled", "{j}");
}

/// The spec of the single-flight tests: long enough that the first job still runs while
/// the second has followed it for 10 points (on an idle machine, with a margin).
fn long_sweep() -> Value {
    let mut spec = crash_sweep();
    spec["transient_periods"] = json!(2000);
    spec
}

/// Two identical sweep jobs, the second submitted once the first runs and returned once it
/// has followed the first for `followed` points.
async fn leader_and_follower(s: &Server, followed: u64) -> (String, String) {
    let body = json!({"kind": "sweep", "spec": long_sweep()});
    let first = submit_id(s, &body, None).await;
    wait_for(&s.client, &s.base, &first, |j| j["status"] == "running").await;
    let second = submit_id(s, &body, None).await;
    let j = wait_for(&s.client, &s.base, &second, |j| {
        j["progress"]["done"].as_u64() >= Some(followed) || is_finished(j)
    })
    .await;
    assert_eq!(j["status"], "running", "{j}");
    let a = get_json(&s.client, &s.url(&format!("/v1/jobs/{first}"))).await;
    assert_eq!(a["status"], "running", "the first still computes: {a}");
    (first, second)
}

/// Points computed more than once when a follower takes over: at most those the first had
/// computed but not delivered (see the cancel test above): a task in flight and the
/// results waiting for reordering, per thread of the tests' two-thread pool.
const UNDELIVERED: u64 = (2
    * (geardyn::jobs::scheduler::WINDOW_PER_THREAD + geardyn::jobs::scheduler::REORDER_PER_THREAD))
    as u64;

#[tokio::test]
async fn cancelling_a_follower_leaves_its_leader_computing_once() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let (first, second) = leader_and_follower(&s, 5).await;
    cancel_and_wait(&s, &second).await;
    let a = wait_for(&s.client, &s.base, &first, is_finished).await;
    assert_eq!(a["status"], "succeeded", "{a}");
    assert_eq!(a["progress"], json!({"done": 40, "total": 40}));
    let (_, _, got) = job_result(&s, &first, "application/x-ndjson").await;
    assert_same_sweep(&lines(&got), &reference_sweep(&long_sweep()).await);
    // One trajectory a point: the follower computed nothing, the leader each point once.
    assert_eq!(work_done(&s).await.0, 40);
}

#[tokio::test]
async fn a_follower_whose_leader_is_deleted_takes_over_after_the_lines_it_copied() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let (first, second) = leader_and_follower(&s, 10).await;
    // Cancelled, then deleted at once: the follower finds it gone.
    let url = s.url(&format!("/v1/jobs/{first}"));
    assert_eq!(s.client.delete(&url).send().await.unwrap().status(), 200);
    assert_eq!(s.client.delete(&url).send().await.unwrap().status(), 204);
    assert_eq!(s.client.get(&url).send().await.unwrap().status(), 404);
    let b = wait_for(&s.client, &s.base, &second, is_finished).await;
    assert_eq!(b["status"], "succeeded", "{b}");
    let (_, _, got) = job_result(&s, &second, "application/x-ndjson").await;
    assert_same_sweep(&lines(&got), &reference_sweep(&long_sweep()).await);
    // Taken over after the copied points (10 or more), not from the start.
    let trajectories = work_done(&s).await.0;
    assert!(
        (40..=40 + UNDELIVERED).contains(&trajectories),
        "{trajectories} trajectories for 40 points"
    );
}

#[tokio::test]
async fn a_follower_whose_leader_fails_takes_over_without_the_leaders_error() {
    let tmp = tempfile::tempdir().unwrap();
    let s = start(Some(tmp.path())).await;
    let store = s.store.clone().unwrap();
    let (first, second) = leader_and_follower(&s, 10).await;
    // The first job's end stored as a failure, with its error line, as `run_job` stores a
    // failed job's (the computation itself goes on: nothing it stores is kept any more).
    let copied = store.job(&first).unwrap().unwrap().done;
    store.append_task(
        &first,
        vec![bytes::Bytes::from_static(
            br#"{"type":"error","status":500,"title":"Internal error"}"#,
        )],
        copied,
    );
    store
        .finish_job(
            &first,
            geardyn::store::Outcome::Failed {
                problem: r#"{"status":500,"title":"Internal error"}"#.into(),
            },
        )
        .done()
        .await
        .unwrap();
    let b = wait_for(&s.client, &s.base, &second, is_finished).await;
    assert_eq!(b["status"], "succeeded", "{b}");
    let (_, _, got) = job_result(&s, &second, "application/x-ndjson").await;
    // The follower's result is the request's, without the leader's error line.
    assert_same_sweep(&lines(&got), &reference_sweep(&long_sweep()).await);
    let a = get_json(&s.client, &s.url(&format!("/v1/jobs/{first}"))).await;
    assert_eq!(a["status"], "failed", "{a}");
    // The leader computed its 40 points; the follower took over after the points it had
    // copied (at least 10) — or, the leader's result cached by then, computed nothing.
    let trajectories = work_done(&s).await.0;
    assert!(
        (40..=40 + (40 - 10) + UNDELIVERED).contains(&trajectories),
        "{trajectories} trajectories"
    );
}

#[tokio::test]
async fn a_continuation_whose_start_is_no_orbit_is_a_422_before_the_stream() {
    let s = start(None).await;
    // The paper preset's motion at Ω = 1.2 from [0, 0] is chaotic: the start simulation
    // ends on no orbit of period ≤ 2.
    let r = s
        .client
        .post(s.url("/v1/continuations"))
        .json(&json!({"start": 1.2, "stop": 1.3, "max_period": 2}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 422);
    assert_eq!(
        r.headers()["content-type"].to_str().unwrap(),
        "application/problem+json"
    );
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["errors"][0]["field"], "initial", "{p}");
    assert!(
        p["errors"][0]["message"]
            .as_str()
            .unwrap()
            .contains("not periodic"),
        "{p}"
    );
    // With the period given, the request is a stream (Newton from the simulation's end;
    // a branch that finds no orbit ends with its reason), ending with its done line.
    let r = s
        .client
        .post(s.url("/v1/continuations"))
        .json(&json!({"start": 1.2, "stop": 1.3, "max_period": 2, "period": 1, "max_points": 5}))
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    let body = r.text().await.unwrap();
    assert!(
        body.lines().last().unwrap().contains("\"type\":\"done\""),
        "{body}"
    );
}
