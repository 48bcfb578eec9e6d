//! Who may call, and how much: API keys on every route of the OpenAPI document, per-key
//! rate and concurrency quotas, CORS, security headers and the pages' CSP, `geardyn keys
//! add`, the refusal to serve anonymously off loopback, and keys kept out of the logs.
//! Each test starts its own server on 127.0.0.1:0.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use axum::serve::ListenerExt;
use base64::Engine;
use futures_util::StreamExt;
use geardyn::api::auth::{self, ApiKeys, KeyLimits, SecurityConfig};
use geardyn::{AppState, Config};
use serde_json::{json, Value};
use sha2::{Digest, Sha256};

const KEY_A: &str = "gdk_0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
const KEY_B: &str = "gdk_fedcba9876543210fedcba9876543210fedcba9876543210fedcba9876543210";
const NOT_A_KEY: &str = "gdk_1111111111111111111111111111111111111111111111111111111111111111";

struct Server {
    base: String,
    client: reqwest::Client,
}

async fn start(config: Config) -> Server {
    let state = AppState::new(config).expect("pool");
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state);
    let listener = listener.tap_io(|tcp| {
        let _ = tcp.set_nodelay(true);
    });
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    Server {
        base: format!("http://{addr}"),
        client: reqwest::Client::new(),
    }
}

/// Two keys: lab-a with the given quotas, lab-b without any.
fn keyed(max_jobs_a: Option<u32>, rate_a: Option<u32>) -> Config {
    Config {
        threads: 2,
        retry_after_s: 7,
        security: SecurityConfig {
            api_keys: Some(
                ApiKeys::from_clear([
                    ("lab-a", KEY_A, max_jobs_a, rate_a),
                    ("lab-b", KEY_B, None, None),
                ])
                .unwrap(),
            ),
            ..SecurityConfig::default()
        },
        ..Config::default()
    }
}

fn small_simulation() -> Value {
    json!({"transient_periods": 50, "record_periods": 16, "max_period": 8})
}

/// A sweep long enough to be still running while the test looks (it is dropped early).
fn long_sweep() -> Value {
    json!({"parameter": "omega", "start": 0.7, "stop": 1.7, "points": 400,
           "transient_periods": 150, "record_periods": 50, "max_period": 16})
}

impl Server {
    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }
    async fn request(
        &self,
        method: &str,
        path: &str,
        key: Option<&str>,
        body: Option<&Value>,
    ) -> reqwest::Response {
        let mut req = self.client.request(method.parse().unwrap(), self.url(path));
        if let Some(k) = key {
            req = req.bearer_auth(k);
        }
        if let Some(b) = body {
            req = req.json(b);
        }
        req.send().await.unwrap()
    }
}

fn header(r: &reqwest::Response, name: &str) -> String {
    r.headers()
        .get(name)
        .map(|v| v.to_str().unwrap().to_string())
        .unwrap_or_default()
}

/// Every (method, path) of the OpenAPI document, path parameters filled with a value.
fn operations() -> Vec<(String, String, String)> {
    let doc = serde_json::to_value(geardyn::openapi()).unwrap();
    let mut ops = Vec::new();
    for (path, item) in doc["paths"].as_object().unwrap() {
        let concrete: String = {
            // `{id}` → a syntactically plausible id; what matters is that it needs a key.
            let mut out = String::new();
            let mut in_param = false;
            for c in path.chars() {
                match c {
                    '{' => {
                        in_param = true;
                        out.push_str("01234567-89ab-4def-8123-456789abcdef");
                    }
                    '}' => in_param = false,
                    _ if in_param => {}
                    _ => out.push(c),
                }
            }
            out
        };
        for method in ["get", "post", "put", "patch", "delete"] {
            if item.get(method).is_some() {
                ops.push((method.to_uppercase(), path.clone(), concrete.clone()));
            }
        }
    }
    ops
}

fn is_public(path: &str) -> bool {
    auth::PUBLIC_PATHS.contains(&path) || auth::HEALTH_PATHS.contains(&path)
}

#[tokio::test]
async fn every_route_of_the_openapi_document_needs_a_key() {
    let s = start(keyed(None, None)).await;
    let ops = operations();
    let protected: Vec<_> = ops.iter().filter(|(_, p, _)| !is_public(p)).collect();
    // The compute endpoints at least; a document that lost them would make this vacuous.
    for must in [
        "/v1/simulations",
        "/v1/sweeps",
        "/v1/impact-maps",
        "/v1/mesh-stiffness",
    ] {
        assert!(
            protected.iter().any(|(m, p, _)| m == "POST" && p == must),
            "POST {must} is in the document"
        );
    }
    for (method, path, concrete) in &protected {
        let body = (method == "POST").then(small_simulation);
        for (key, invalid) in [(None, false), (Some(NOT_A_KEY), true), (Some(""), true)] {
            let r = s.request(method, concrete, key, body.as_ref()).await;
            assert_eq!(
                r.status(),
                401,
                "{method} {path} with key {key:?} must need a valid key"
            );
            assert_eq!(header(&r, "content-type"), "application/problem+json");
            let challenge = header(&r, "www-authenticate");
            assert!(
                challenge.starts_with("Bearer realm=\"geardyn\""),
                "{challenge}"
            );
            assert_eq!(challenge.contains("invalid_token"), invalid, "{challenge}");
            let p: Value = r.json().await.unwrap();
            assert_eq!(p["type"], "urn:geardyn:problem:unauthorized");
            assert_eq!(p["status"], 401);
        }
    }
    // Routes outside the document too: an unknown path reveals nothing without a key.
    let r = s.request("GET", "/v1/no-such-thing", None, None).await;
    assert_eq!(r.status(), 401);
    let r = s
        .request("GET", "/v1/no-such-thing", Some(KEY_A), None)
        .await;
    assert_eq!(r.status(), 404);
    // The exempt routes of the document answer without a key.
    for (method, path, concrete) in ops.iter().filter(|(_, p, _)| is_public(p)) {
        let r = s.request(method, concrete, None, None).await;
        assert_eq!(r.status(), 200, "{method} {path} is public");
    }
}

#[tokio::test]
async fn health_can_be_protected_too() {
    let mut config = keyed(None, None);
    config.security.protect_health = true;
    let s = start(config).await;
    assert_eq!(s.request("GET", "/healthz", None, None).await.status(), 401);
    assert_eq!(
        s.request("GET", "/healthz", Some(KEY_B), None)
            .await
            .status(),
        200
    );
    // The dashboard and the document stay public.
    assert_eq!(s.request("GET", "/", None, None).await.status(), 200);
    assert_eq!(
        s.request("GET", "/openapi.json", None, None).await.status(),
        200
    );
}

#[tokio::test]
async fn a_valid_key_gets_the_same_answer_as_an_open_service() {
    let keyed = start(keyed(None, None)).await;
    let open = start(Config {
        threads: 2,
        ..Config::default()
    })
    .await;
    let with_key = keyed
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_A),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(with_key.status(), 200);
    let with_key: Value = with_key.json().await.unwrap();
    let without = open
        .request("POST", "/v1/simulations", None, Some(&small_simulation()))
        .await;
    assert_eq!(without.status(), 200);
    let without: Value = without.json().await.unwrap();
    // The same numbers (elapsed time aside): authentication changes nothing of the result.
    assert_eq!(with_key["motion"], without["motion"]);
    assert_eq!(with_key["x_min"], without["x_min"]);
    assert_eq!(with_key["x_max"], without["x_max"]);
    assert!(with_key["motion"].is_object(), "{with_key}");
}

#[tokio::test]
async fn submissions_past_the_rate_limit_get_429_with_retry_after() {
    // 2 a minute: a burst of 2, then one every 30 s.
    let s = start(keyed(None, Some(2))).await;
    for i in 0..2 {
        let r = s
            .request(
                "POST",
                "/v1/simulations",
                Some(KEY_A),
                Some(&small_simulation()),
            )
            .await;
        assert_eq!(r.status(), 200, "submission {i} is within the rate");
    }
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_A),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(r.status(), 429);
    assert_eq!(header(&r, "content-type"), "application/problem+json");
    // The next cell is due 60/2 = 30 s after the first; a few ms have passed since.
    let retry: u64 = header(&r, "retry-after").parse().unwrap();
    assert!((29..=30).contains(&retry), "Retry-After {retry}");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:rate-limited");
    assert!(p["detail"].as_str().unwrap().contains("lab-a"), "{p}");
    // Per key: lab-b is not limited by lab-a's use, and reads are not submissions.
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_B),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(r.status(), 200);
    assert_eq!(
        s.request("GET", "/openapi.json", Some(KEY_A), None)
            .await
            .status(),
        200
    );
}

#[tokio::test]
async fn concurrent_jobs_past_the_key_quota_get_429() {
    let s = start(keyed(Some(1), None)).await;
    // lab-a's one job: a sweep whose stream is kept open.
    let running = s
        .request("POST", "/v1/sweeps", Some(KEY_A), Some(&long_sweep()))
        .await;
    assert_eq!(running.status(), 200);
    let mut stream = running.bytes_stream();
    let first = stream.next().await.expect("a first line").unwrap();
    assert!(first.starts_with(b"{\"type\":\"point\""));

    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_A),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(r.status(), 429);
    assert_eq!(header(&r, "retry-after"), "7");
    let p: Value = r.json().await.unwrap();
    assert_eq!(p["type"], "urn:geardyn:problem:quota-exceeded");
    // Another key is not held back by lab-a's quota. (An invalid request: it passes the
    // quota and is answered at once, where a real one would queue behind the sweep's
    // points on the pool.)
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_B),
            Some(&json!({"max_period": 0})),
        )
        .await;
    assert_eq!(r.status(), 422);
    // The same invalid request from lab-a is stopped by its quota first.
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_A),
            Some(&json!({"max_period": 0})),
        )
        .await;
    assert_eq!(r.status(), 429);

    // Dropping the stream ends the job and frees the slot (bounded wait).
    drop(stream);
    let mut status = 0;
    for _ in 0..200 {
        status = s
            .request(
                "POST",
                "/v1/simulations",
                Some(KEY_A),
                Some(&small_simulation()),
            )
            .await
            .status()
            .as_u16();
        if status != 429 {
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert_eq!(status, 200, "lab-a's slot is free once its stream is gone");
}

#[tokio::test]
async fn cors_preflight_is_allowed_for_listed_origins_only() {
    let mut config = keyed(None, None);
    config.security.cors_origins = vec!["https://lab.example.org".into()];
    let s = start(config).await;
    let preflight = |origin: &'static str| {
        s.client
            .request(reqwest::Method::OPTIONS, s.url("/v1/simulations"))
            .header("origin", origin)
            .header("access-control-request-method", "POST")
            .header(
                "access-control-request-headers",
                "authorization, content-type",
            )
            .send()
    };
    let ok = preflight("https://lab.example.org").await.unwrap();
    assert_eq!(
        ok.status(),
        200,
        "a preflight carries no key and is answered"
    );
    assert_eq!(
        header(&ok, "access-control-allow-origin"),
        "https://lab.example.org"
    );
    let allowed_headers = header(&ok, "access-control-allow-headers").to_lowercase();
    assert!(
        allowed_headers.contains("authorization"),
        "{allowed_headers}"
    );
    assert!(
        allowed_headers.contains("content-type"),
        "{allowed_headers}"
    );
    assert!(header(&ok, "access-control-allow-methods").contains("POST"));

    let refused = preflight("https://elsewhere.example.com").await.unwrap();
    assert_eq!(header(&refused, "access-control-allow-origin"), "");

    // A real call from the listed origin: a 401 the page can read, then the answer.
    let r = s
        .client
        .post(s.url("/v1/simulations"))
        .header("origin", "https://lab.example.org")
        .json(&small_simulation())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 401);
    assert_eq!(
        header(&r, "access-control-allow-origin"),
        "https://lab.example.org"
    );
    let r = s
        .client
        .post(s.url("/v1/simulations"))
        .header("origin", "https://lab.example.org")
        .bearer_auth(KEY_A)
        .json(&small_simulation())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);
    assert_eq!(
        header(&r, "access-control-allow-origin"),
        "https://lab.example.org"
    );
}

#[tokio::test]
async fn cors_is_off_by_default() {
    let s = start(Config {
        threads: 1,
        ..Config::default()
    })
    .await;
    let r = s
        .client
        .request(reqwest::Method::OPTIONS, s.url("/v1/simulations"))
        .header("origin", "https://lab.example.org")
        .header("access-control-request-method", "POST")
        .send()
        .await
        .unwrap();
    assert_ne!(r.status(), 200);
    assert_eq!(header(&r, "access-control-allow-origin"), "");
}

/// The text of each `<tag>…</tag>` (start tag without attributes) in `html`.
fn blocks(html: &str, tag: &str) -> Vec<String> {
    let open = format!("<{tag}>");
    let close = format!("</{tag}>");
    html.split(&open)
        .skip(1)
        .map(|rest| rest.split(&close).next().unwrap().to_string())
        .collect()
}

fn csp_hash(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    format!(
        "'sha256-{}'",
        base64::engine::general_purpose::STANDARD.encode(digest)
    )
}

/// The sources of one directive of a policy.
fn directive(csp: &str, name: &str) -> Vec<String> {
    csp.split(';')
        .map(str::trim)
        .find_map(|d| d.strip_prefix(&format!("{name} ")))
        .unwrap_or_else(|| panic!("{name} in {csp}"))
        .split_whitespace()
        .map(String::from)
        .collect()
}

#[tokio::test]
async fn html_pages_carry_a_csp_of_their_own_inline_code_and_every_response_the_headers() {
    let s = start(keyed(None, None)).await;
    // Every HTML page of the document: the dashboard, and the docs page once it is there.
    let mut pages = 0;
    for (method, path, concrete) in operations() {
        if method != "GET" {
            continue;
        }
        let r = s.request("GET", &concrete, Some(KEY_A), None).await;
        if !header(&r, "content-type").starts_with("text/html") {
            continue;
        }
        pages += 1;
        let csp = header(&r, "content-security-policy");
        assert_eq!(header(&r, "x-content-type-options"), "nosniff", "{path}");
        assert_eq!(header(&r, "x-frame-options"), "DENY", "{path}");
        assert_eq!(header(&r, "referrer-policy"), "no-referrer", "{path}");
        let html = r.text().await.unwrap().replace("\r\n", "\n");
        assert!(!csp.contains("unsafe-inline"), "{path}: {csp}");
        assert!(!csp.contains("unsafe-eval"), "{path}: {csp}");
        assert_eq!(directive(&csp, "default-src"), ["'none'"], "{path}");
        assert_eq!(directive(&csp, "frame-ancestors"), ["'none'"], "{path}");
        assert_eq!(directive(&csp, "base-uri"), ["'none'"], "{path}");
        // Hashes computed here, independently, from the page as served.
        let scripts = blocks(&html, "script");
        let styles = blocks(&html, "style");
        let script_src = directive(&csp, "script-src");
        let style_src = directive(&csp, "style-src");
        for code in &scripts {
            assert!(
                script_src.contains(&csp_hash(code)),
                "{path}: a script's hash"
            );
        }
        for code in &styles {
            assert!(
                style_src.contains(&csp_hash(code)),
                "{path}: a style's hash"
            );
        }
        // style="…" attributes (outside the scripts) need their hashes and 'unsafe-hashes'.
        let markup: String = html
            .split("<script>")
            .map(|part| part.split("</script>").last().unwrap())
            .collect();
        let attributes: Vec<&str> = markup
            .split(" style=\"")
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap())
            .collect();
        for a in &attributes {
            assert!(style_src.contains(&csp_hash(a)), "{path}: style=\"{a}\"");
        }
        if !attributes.is_empty() {
            assert!(style_src.contains(&"'unsafe-hashes'".to_string()));
        }
        // Nothing else is allowed: one hash per distinct inline block or attribute.
        let distinct = |v: Vec<String>| {
            let mut v = v;
            v.sort();
            v.dedup();
            v.len()
        };
        let script_hashes = script_src
            .iter()
            .filter(|s| s.starts_with("'sha256-"))
            .count();
        assert_eq!(
            script_hashes,
            distinct(scripts.iter().map(|c| csp_hash(c)).collect())
        );
        let style_hashes = style_src
            .iter()
            .filter(|s| s.starts_with("'sha256-"))
            .count();
        assert_eq!(
            style_hashes,
            distinct(
                styles
                    .iter()
                    .map(|c| csp_hash(c))
                    .chain(attributes.iter().map(|a| csp_hash(a)))
                    .collect()
            )
        );
    }
    assert!(pages >= 1, "the dashboard at least");
    let dashboard = s.request("GET", "/", None, None).await;
    assert!(header(&dashboard, "content-security-policy").contains("script-src 'sha256-"));

    // JSON, problems and 401s get the headers too.
    for r in [
        s.request("GET", "/healthz", None, None).await,
        s.request("GET", "/openapi.json", None, None).await,
        s.request("POST", "/v1/simulations", None, Some(&small_simulation()))
            .await,
    ] {
        assert_eq!(header(&r, "x-content-type-options"), "nosniff");
        assert_eq!(header(&r, "x-frame-options"), "DENY");
        assert_eq!(header(&r, "referrer-policy"), "no-referrer");
    }
}

fn geardyn() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_geardyn"));
    c.env(
        "GEARDYN_DATA_DIR",
        std::env::temp_dir().join(format!("geardyn-test-security-{}", std::process::id())),
    );
    c
}

fn keys_add(file: &Path, name: &str, extra: &[&str]) -> std::process::Output {
    geardyn()
        .arg("--api-keys-file")
        .arg(file)
        .args(["keys", "add", name])
        .args(extra)
        .env_remove("GEARDYN_API_KEYS_FILE")
        .output()
        .unwrap()
}

#[test]
fn keys_add_prints_a_new_key_once_and_stores_its_hash() {
    let dir = tempdir();
    let file = dir.join("keys.toml");
    let out = keys_add(&file, "lab-a", &["--rate-per-minute", "12"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let key = String::from_utf8(out.stdout).unwrap().trim().to_string();
    let digits = key.strip_prefix("gdk_").expect("gdk_ prefix");
    assert_eq!(digits.len(), 64);
    assert!(digits.bytes().all(|c| c.is_ascii_hexdigit()));
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(!text.contains(digits), "the key itself is not stored");
    let hash: String = Sha256::digest(key.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert!(text.contains(&format!("sha256 = \"{hash}\"")), "{text}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&file).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600, "only its owner reads the keys file");
    }

    let second = keys_add(&file, "lab-b", &[]);
    assert!(second.status.success());
    let key_b = String::from_utf8(second.stdout).unwrap().trim().to_string();
    assert_ne!(key, key_b);
    let again = keys_add(&file, "lab-a", &[]);
    assert!(!again.status.success(), "a name is taken once");
    assert!(String::from_utf8_lossy(&again.stderr).contains("lab-a"));

    let keys = ApiKeys::load(&file).unwrap();
    assert_eq!(keys.len(), 2);
    assert_eq!(keys.verify(&key).unwrap().name, "lab-a");
    assert_eq!(keys.verify(&key_b).unwrap().name, "lab-b");
    let limits = keys.verify(&key).unwrap().limits(KeyLimits::default());
    assert_eq!(limits.rate_per_minute, 12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_non_loopback_address_without_keys_is_refused() {
    let out = geardyn()
        .args(["--addr", "0.0.0.0:0"])
        .env_remove("GEARDYN_API_KEYS_FILE")
        .env_remove("GEARDYN_ALLOW_ANONYMOUS")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("refusing to listen on 0.0.0.0:0"), "{err}");
    assert!(err.contains("--allow-anonymous"), "{err}");
}

fn tempdir() -> std::path::PathBuf {
    let mut bytes = [0u8; 8];
    getrandom::fill(&mut bytes).unwrap();
    let name: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
    let dir = std::env::temp_dir().join(format!("geardyn-security-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn strip_ansi(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for d in chars.by_ref() {
                if d.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// Runs the binary with every log target at trace level, uses a valid and an invalid key,
/// and scans the whole log for either key and for the stored hash.
#[tokio::test]
async fn keys_never_appear_in_the_log() {
    let dir = tempdir();
    let file = dir.join("keys.toml");
    let out = keys_add(&file, "lab-a", &[]);
    assert!(out.status.success());
    let key = String::from_utf8(out.stdout).unwrap().trim().to_string();
    let log_path = dir.join("geardyn.log");
    let log = std::fs::File::create(&log_path).unwrap();
    let mut child = geardyn()
        .args(["--addr", "127.0.0.1:0", "--threads", "1"])
        .arg("--api-keys-file")
        .arg(&file)
        .env("RUST_LOG", "trace")
        .env_remove("GEARDYN_ADDR")
        .stdout(Stdio::null())
        .stderr(Stdio::from(log))
        .spawn()
        .unwrap();
    let read_log = || strip_ansi(&std::fs::read_to_string(&log_path).unwrap_or_default());
    let mut addr = None;
    for _ in 0..200 {
        addr = read_log().lines().find_map(|l| {
            l.contains("geardyn listening")
                .then(|| l.split("addr=").nth(1))
                .flatten()
                .and_then(|rest| rest.split_whitespace().next().map(String::from))
        });
        if addr.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let addr = addr.expect("the service logs its address");
    let s = Server {
        base: format!("http://{addr}"),
        client: reqwest::Client::new(),
    };
    let ok = s
        .request(
            "POST",
            "/v1/simulations",
            Some(&key),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(ok.status(), 200);
    let bad = s
        .request(
            "POST",
            "/v1/simulations",
            Some(NOT_A_KEY),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(bad.status(), 401);
    let _ = s.request("GET", "/openapi.json", Some(&key), None).await;
    child.kill().unwrap();
    child.wait().unwrap();

    let mut text = String::new();
    std::fs::File::open(&log_path)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    let text = strip_ansi(&text);
    // The scan means something: the log holds both requests, at trace level.
    assert!(text.contains("status=200"), "the log records the 200");
    assert!(text.contains("status=401"), "the log records the 401");
    assert!(text.contains(" TRACE "), "a trace-level log");
    assert!(
        text.contains("started processing request"),
        "debug lines too"
    );
    let hash: String = Sha256::digest(key.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let digits = key.strip_prefix("gdk_").unwrap();
    for (what, secret) in [
        ("the key", &digits[..16]),
        ("the key's end", &digits[48..]),
        ("the invalid key", &NOT_A_KEY[4..20]),
        ("the key's hash", &hash[..16]),
    ] {
        assert!(!text.contains(secret), "{what} appears in the log");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_document_asks_for_the_key_exactly_where_the_service_does() {
    let doc = serde_json::to_value(geardyn::openapi()).unwrap();
    assert_eq!(
        doc["components"]["securitySchemes"]["api_key"]["scheme"],
        "bearer"
    );
    for (method, path, _) in operations() {
        let security = &doc["paths"][&path][method.to_lowercase()]["security"];
        if is_public(&path) {
            assert!(security.is_null(), "{method} {path} is public: {security}");
        } else {
            // The key, or nothing when the service runs without keys.
            assert_eq!(security, &json!([{"api_key": []}, {}]), "{method} {path}");
        }
    }
}

/// A keyed service with a job store in `dir`.
async fn start_with_store(config: Config, dir: &Path) -> Server {
    let state = AppState::new(config).expect("pool");
    let store = geardyn::store::Store::open(geardyn::store::StoreConfig::new(dir)).expect("store");
    state.attach_store(store).expect("attached");
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = geardyn::app(state);
    tokio::spawn(async move { axum::serve(listener, app).await.unwrap() });
    Server {
        base: format!("http://{addr}"),
        client: reqwest::Client::new(),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn another_keys_job_is_404_on_every_job_route_and_lists_are_per_key() {
    let dir = tempfile::tempdir().unwrap();
    let s = start_with_store(keyed(None, None), dir.path()).await;
    let submit = |key: &'static str, transient: u64| {
        let s = &s;
        async move {
            let body = json!({"kind": "simulation", "spec": {"transient_periods": transient,
                              "record_periods": 8, "max_period": 4}});
            let r = s.request("POST", "/v1/jobs", Some(key), Some(&body)).await;
            assert_eq!(r.status(), 202);
            r.json::<Value>().await.unwrap()["id"]
                .as_str()
                .unwrap()
                .to_string()
        }
    };
    let a1 = submit(KEY_A, 20).await;
    let a2 = submit(KEY_A, 21).await;
    let b = submit(KEY_B, 22).await;
    // Every job route of lab-b's job is 404 for lab-a, as for an id that does not exist.
    for (method, path) in [
        ("GET", format!("/v1/jobs/{b}")),
        ("GET", format!("/v1/jobs/{b}/result")),
        ("DELETE", format!("/v1/jobs/{b}")),
    ] {
        let r = s.request(method, &path, Some(KEY_A), None).await;
        assert_eq!(r.status(), 404, "{method} {path}");
        assert_eq!(header(&r, "content-type"), "application/problem+json");
    }
    // The owner sees it (and it was not deleted by the other key's DELETE).
    let r = s
        .request("GET", &format!("/v1/jobs/{b}"), Some(KEY_B), None)
        .await;
    assert_eq!(r.status(), 200);
    // Each list holds the caller's jobs only, newest first.
    let ids = |v: Value| -> Vec<String> {
        v["jobs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j["id"].as_str().unwrap().to_string())
            .collect()
    };
    let r = s.request("GET", "/v1/jobs", Some(KEY_A), None).await;
    assert_eq!(r.status(), 200);
    assert_eq!(ids(r.json().await.unwrap()), vec![a2, a1]);
    let r = s.request("GET", "/v1/jobs", Some(KEY_B), None).await;
    assert_eq!(ids(r.json().await.unwrap()), vec![b]);
    // Without a key: 401, not an empty list.
    let r = s.request("GET", "/v1/jobs", None, None).await;
    assert_eq!(r.status(), 401);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_asynchronous_job_holds_its_keys_concurrency_slot_until_it_ends() {
    let dir = tempfile::tempdir().unwrap();
    let s = start_with_store(keyed(Some(1), None), dir.path()).await;
    // A long job for lab-a (one slot): answered 202 at once, and still running after.
    let body = json!({"kind": "sweep", "spec": long_sweep()});
    let r = s
        .request("POST", "/v1/jobs", Some(KEY_A), Some(&body))
        .await;
    assert_eq!(r.status(), 202);
    let id = r.json::<Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    // While it runs, a second submission of lab-a is over its quota; lab-b is not limited.
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_A),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(r.status(), 429);
    assert_eq!(header(&r, "retry-after"), "7");
    let r = s
        .request(
            "POST",
            "/v1/simulations",
            Some(KEY_B),
            Some(&small_simulation()),
        )
        .await;
    assert_eq!(r.status(), 200);
    // Cancelling the job frees the slot.
    let r = s
        .request("DELETE", &format!("/v1/jobs/{id}"), Some(KEY_A), None)
        .await;
    assert!(r.status().is_success(), "{}", r.status());
    let deadline = std::time::Instant::now() + Duration::from_secs(30);
    loop {
        let r = s
            .request(
                "POST",
                "/v1/simulations",
                Some(KEY_A),
                Some(&small_simulation()),
            )
            .await;
        if r.status() == 200 {
            break;
        }
        assert_eq!(r.status(), 429);
        assert!(
            std::time::Instant::now() < deadline,
            "the slot was not freed"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}
