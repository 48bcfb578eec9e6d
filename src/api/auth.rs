//! Who may call: API keys, the authentication layer and per-key quotas.
//!
//! Keys live in a TOML file (`--api-keys-file`) as SHA-256 hashes, never in clear:
//!
//! ```toml
//! [[key]]
//! name = "lab-a"                 # the principal jobs belong to
//! sha256 = "9f86d0…"             # hex SHA-256 of the key's text
//! max_concurrent_jobs = 2        # optional; else --key-max-concurrent-jobs
//! rate_per_minute = 30           # optional; else --key-rate-per-minute
//! ```
//!
//! A key is `gdk_` and 64 hex digits: 256 bits from the operating system's random source.
//! A plain SHA-256 suffices for keys of that entropy (no salt or slow hash is needed: there
//! is no dictionary to search), and it lets a request be checked with one hash.
//!
//! When keys are configured every route except [`PUBLIC_PATHS`] (and [`HEALTH_PATHS`]
//! unless `protect_health`) needs `Authorization: Bearer <key>`; the layer then puts the
//! key's [`Principal`] into the request's extensions. Submissions (every `POST`: each starts
//! a computation) are counted against the principal's quotas: a rate per minute (governor's
//! GCRA) and a bound on concurrent jobs. Over either is a 429 problem with `Retry-After`.

use std::collections::HashMap;
use std::fmt;
use std::num::NonZeroU32;
use std::path::Path;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use governor::clock::Clock;
use governor::{DefaultDirectRateLimiter, Quota, RateLimiter};
use http_body::{Frame, SizeHint};
use serde::Deserialize;
use sha2::{Digest, Sha256};
use subtle::ConstantTimeEq;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

use super::error::{Problem, PROBLEM_JSON};
use super::principal::Principal;

/// Routes anyone may read, keys or not: the dashboard, the API docs page and the OpenAPI
/// document it renders (the pages carry no data; their calls to the API need the key).
pub const PUBLIC_PATHS: &[&str] = &["/", "/docs", "/openapi.json"];

/// Routes for probes and scrapers, public unless `protect_health` is set.
pub const HEALTH_PATHS: &[&str] = &["/healthz", "/metrics"];

/// The prefix of every key `generate_key` makes (so that a leaked key is recognisable).
pub const KEY_PREFIX: &str = "gdk_";

/// A principal's quotas. 0 means no bound of that kind (the global
/// `max_concurrent_jobs` admission still applies).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct KeyLimits {
    /// Jobs (submissions) this principal may have running at once.
    pub max_concurrent_jobs: u32,
    /// Submissions a minute (bursts up to the same number).
    pub rate_per_minute: u32,
}

/// One configured key: its name and the SHA-256 of its text.
#[derive(Clone, PartialEq, Eq)]
pub struct ApiKey {
    pub name: String,
    sha256: [u8; 32],
    max_concurrent_jobs: Option<u32>,
    rate_per_minute: Option<u32>,
}

impl ApiKey {
    /// The key's quotas, its own where the file gives them, else `defaults`.
    pub fn limits(&self, defaults: KeyLimits) -> KeyLimits {
        KeyLimits {
            max_concurrent_jobs: self
                .max_concurrent_jobs
                .unwrap_or(defaults.max_concurrent_jobs),
            rate_per_minute: self.rate_per_minute.unwrap_or(defaults.rate_per_minute),
        }
    }
}

// Names only: the settings are logged at start, and even a hash has no place in a log.
impl fmt::Debug for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ApiKey")
            .field("name", &self.name)
            .field("max_concurrent_jobs", &self.max_concurrent_jobs)
            .field("rate_per_minute", &self.rate_per_minute)
            .finish_non_exhaustive()
    }
}

/// The keys of a keys file.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ApiKeys {
    keys: Vec<ApiKey>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KeysFile {
    #[serde(default)]
    key: Vec<KeyEntry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct KeyEntry {
    name: String,
    sha256: String,
    max_concurrent_jobs: Option<u32>,
    rate_per_minute: Option<u32>,
}

/// Whether `name` can name a key: 1–64 of `A–Z a–z 0–9 . _ -`, and not `anonymous`.
pub fn check_key_name(name: &str) -> Result<(), String> {
    let ok_chars = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if name.is_empty() || name.len() > 64 || !ok_chars {
        return Err(format!(
            "key name {name:?}: use 1 to 64 of the characters A-Z a-z 0-9 . _ -"
        ));
    }
    if name == Principal::ANONYMOUS {
        return Err(format!(
            "key name {name:?} is reserved for callers without a key"
        ));
    }
    Ok(())
}

impl ApiKeys {
    /// Parses a keys file's text. Errors name the entry and the field.
    pub fn parse(text: &str) -> Result<ApiKeys, String> {
        let file: KeysFile = toml::from_str(text).map_err(|e| e.to_string())?;
        let mut keys: Vec<ApiKey> = Vec::with_capacity(file.key.len());
        for (i, entry) in file.key.into_iter().enumerate() {
            let at = format!("key[{i}]");
            check_key_name(&entry.name).map_err(|e| format!("{at}.name: {e}"))?;
            let sha256 = parse_hex32(&entry.sha256).ok_or_else(|| {
                format!("{at}.sha256: expected 64 hex digits (the SHA-256 of the key)")
            })?;
            if keys.iter().any(|k| k.name == entry.name) {
                return Err(format!("{at}.name: {:?} is given twice", entry.name));
            }
            if keys.iter().any(|k| k.sha256 == sha256) {
                return Err(format!("{at}.sha256: the same key is given twice"));
            }
            keys.push(ApiKey {
                name: entry.name,
                sha256,
                max_concurrent_jobs: entry.max_concurrent_jobs,
                rate_per_minute: entry.rate_per_minute,
            });
        }
        Ok(ApiKeys { keys })
    }

    /// Reads and parses a keys file; it must hold at least one key.
    pub fn load(path: &Path) -> Result<ApiKeys, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read the API keys file {}: {e}", path.display()))?;
        let keys =
            ApiKeys::parse(&text).map_err(|e| format!("API keys file {}: {e}", path.display()))?;
        if keys.keys.is_empty() {
            return Err(format!(
                "API keys file {} holds no key: add one with `geardyn keys add NAME`",
                path.display()
            ));
        }
        Ok(keys)
    }

    /// Keys given in clear (for tests and embedding): `(name, key, limits)`, each limit
    /// `None` for the default.
    pub fn from_clear<'a>(
        keys: impl IntoIterator<Item = (&'a str, &'a str, Option<u32>, Option<u32>)>,
    ) -> Result<ApiKeys, String> {
        let mut text = String::new();
        for (name, key, max_jobs, rate) in keys {
            text.push_str(&key_entry_toml(name, key, max_jobs, rate));
        }
        ApiKeys::parse(&text)
    }

    pub fn len(&self) -> usize {
        self.keys.len()
    }

    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    pub fn iter(&self) -> impl Iterator<Item = &ApiKey> {
        self.keys.iter()
    }

    /// The key whose hash is that of `presented`, if any. Every stored hash is compared,
    /// each in constant time, so the time taken says nothing of which bytes matched.
    pub fn verify(&self, presented: &str) -> Option<&ApiKey> {
        let digest = sha256(presented.as_bytes());
        let mut found = None;
        for key in &self.keys {
            if bool::from(key.sha256.ct_eq(&digest)) {
                found = Some(key);
            }
        }
        found
    }
}

fn sha256(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn parse_hex32(s: &str) -> Option<[u8; 32]> {
    let s = s.trim();
    if s.len() != 64 || !s.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let mut out = [0u8; 32];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&s[2 * i..2 * i + 2], 16).ok()?;
    }
    Some(out)
}

/// The hex SHA-256 of a key, as the keys file stores it.
pub fn key_hash_hex(key: &str) -> String {
    hex(&sha256(key.as_bytes()))
}

/// A new key: `gdk_` and 64 hex digits of the operating system's random source.
pub fn generate_key() -> Result<String, String> {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes).map_err(|e| format!("no random source: {e}"))?;
    Ok(format!("{KEY_PREFIX}{}", hex(&bytes)))
}

/// One `[[key]]` table of a keys file.
fn key_entry_toml(name: &str, key: &str, max_jobs: Option<u32>, rate: Option<u32>) -> String {
    let mut s = format!(
        "\n[[key]]\nname = \"{name}\"\nsha256 = \"{}\"\n",
        key_hash_hex(key)
    );
    if let Some(n) = max_jobs {
        s.push_str(&format!("max_concurrent_jobs = {n}\n"));
    }
    if let Some(n) = rate {
        s.push_str(&format!("rate_per_minute = {n}\n"));
    }
    s
}

/// `geardyn keys add NAME`: makes a key, appends its hash to the keys file (created, mode
/// 0600, when missing) and returns the key, which is stored nowhere else.
pub fn add_key_to_file(
    path: &Path,
    name: &str,
    max_jobs: Option<u32>,
    rate: Option<u32>,
) -> Result<String, String> {
    check_key_name(name)?;
    let existing = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
    };
    let keys = ApiKeys::parse(&existing).map_err(|e| format!("{}: {e}", path.display()))?;
    if keys.iter().any(|k| k.name == name) {
        return Err(format!(
            "{} already has a key named {name:?}",
            path.display()
        ));
    }
    let key = generate_key()?;
    let mut entry = String::new();
    if existing.is_empty() {
        entry.push_str(
            "# geardyn API keys: the SHA-256 (hex) of each key, never the key itself.\n\
             # Add one with `geardyn keys add NAME`.\n",
        );
    } else if !existing.ends_with('\n') {
        entry.push('\n');
    }
    entry.push_str(&key_entry_toml(name, &key, max_jobs, rate));
    // What we append must parse with what is there (a name given twice, say, is refused).
    ApiKeys::parse(&format!("{existing}{entry}"))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut options = std::fs::OpenOptions::new();
    options.create(true).append(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o600);
    }
    let mut file = options
        .open(path)
        .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    std::io::Write::write_all(&mut file, entry.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(key)
}

/// Who may call, and how much. Part of `Config`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SecurityConfig {
    /// The API keys; `None`: no authentication, every caller is `anonymous`.
    pub api_keys: Option<ApiKeys>,
    /// Require a key on `/healthz` and `/metrics` too.
    pub protect_health: bool,
    /// Quotas of keys that do not set their own, and of `anonymous` (0 = none).
    pub default_limits: KeyLimits,
    /// Origins allowed to call the API from a browser (CORS); empty: CORS off.
    pub cors_origins: Vec<String>,
}

impl SecurityConfig {
    /// Whether `path` needs a key (when keys are configured).
    pub fn requires_key(&self, path: &str) -> bool {
        !(PUBLIC_PATHS.contains(&path) || (!self.protect_health && HEALTH_PATHS.contains(&path)))
    }
}

/// One principal's quota state.
struct KeyQuota {
    limits: KeyLimits,
    rate: Option<DefaultDirectRateLimiter>,
    slots: Option<Arc<Semaphore>>,
}

impl KeyQuota {
    fn new(limits: KeyLimits) -> Self {
        KeyQuota {
            limits,
            rate: NonZeroU32::new(limits.rate_per_minute)
                .map(|n| RateLimiter::direct(Quota::per_minute(n))),
            slots: (limits.max_concurrent_jobs > 0)
                .then(|| Arc::new(Semaphore::new(limits.max_concurrent_jobs as usize))),
        }
    }
}

/// What the authentication layer needs at run time: built once per router.
pub(crate) struct Gate {
    config: SecurityConfig,
    quotas: HashMap<String, KeyQuota>,
    retry_after_s: u64,
}

impl Gate {
    pub(crate) fn new(config: &SecurityConfig, retry_after_s: u64) -> Gate {
        let mut quotas = HashMap::new();
        quotas.insert(
            Principal::ANONYMOUS.to_string(),
            KeyQuota::new(config.default_limits),
        );
        for key in config.api_keys.iter().flat_map(|k| k.iter()) {
            quotas.insert(
                key.name.clone(),
                KeyQuota::new(key.limits(config.default_limits)),
            );
        }
        Gate {
            config: config.clone(),
            quotas,
            retry_after_s: retry_after_s.max(1),
        }
    }
}

/// A job slot of a principal's `max_concurrent_jobs`, held while the job lives. The layer
/// puts a clone in the request's extensions: a handler whose job outlives the response
/// (an asynchronous job resource) keeps a clone with the job; the slot is free when the
/// last clone is dropped.
#[derive(Clone)]
// Held, never read: its drop frees the slot.
pub struct QuotaSlot(#[allow(dead_code)] Option<Arc<OwnedSemaphorePermit>>);

/// A response body that holds a quota slot until it has been sent or dropped (a streamed
/// sweep's job runs as long as its stream).
struct HeldBody {
    inner: Body,
    _slot: QuotaSlot,
}

impl http_body::Body for HeldBody {
    type Data = bytes::Bytes;
    type Error = axum::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Self::Data>, Self::Error>>> {
        Pin::new(&mut self.inner).poll_frame(cx)
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.inner.size_hint()
    }
}

/// A 401, 429 or other problem made here (the `ApiError` kinds are those of handlers).
fn problem_response(status: StatusCode, kind: &str, title: &str, detail: String) -> Response {
    let problem = Problem {
        kind: format!("urn:geardyn:problem:{kind}"),
        title: title.into(),
        status: status.as_u16(),
        detail,
        errors: vec![],
    };
    let body = serde_json::to_vec(&problem).unwrap_or_default();
    let mut res = (status, body).into_response();
    res.headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
    res
}

fn unauthorized(presented: bool) -> Response {
    let (detail, challenge) = if presented {
        (
            "the API key is not valid",
            r#"Bearer realm="geardyn", error="invalid_token""#,
        )
    } else {
        (
            "this service requires an API key: send `Authorization: Bearer <key>`",
            r#"Bearer realm="geardyn""#,
        )
    };
    let mut res = problem_response(
        StatusCode::UNAUTHORIZED,
        "unauthorized",
        "Unauthorized",
        detail.into(),
    );
    res.headers_mut().insert(
        header::WWW_AUTHENTICATE,
        HeaderValue::from_static(challenge),
    );
    res
}

fn too_many(kind: &str, title: &str, detail: String, retry_after_s: u64) -> Response {
    let mut res = problem_response(StatusCode::TOO_MANY_REQUESTS, kind, title, detail);
    res.headers_mut()
        .insert(header::RETRY_AFTER, HeaderValue::from(retry_after_s));
    res
}

/// The token of `Authorization: Bearer <token>` (scheme case-insensitive, RFC 7235).
/// `Some("")` for a header that is there but not a bearer token: it counts as presented.
fn bearer_token(headers: &HeaderMap) -> Option<&str> {
    let value = headers.get(header::AUTHORIZATION)?;
    let Ok(text) = value.to_str() else {
        return Some("");
    };
    let text = text.trim();
    match text.split_once(' ') {
        Some((scheme, token)) if scheme.eq_ignore_ascii_case("bearer") => Some(token.trim()),
        _ => Some(""),
    }
}

/// The authentication and quota layer (see the module's documentation).
pub(crate) async fn authenticate(
    State(gate): State<Arc<Gate>>,
    mut req: Request,
    next: Next,
) -> Response {
    let principal = match &gate.config.api_keys {
        Some(keys) if gate.config.requires_key(req.uri().path()) => {
            let key = match bearer_token(req.headers()) {
                None => return unauthorized(false),
                Some(token) => match keys.verify(token) {
                    Some(key) => key,
                    None => return unauthorized(true),
                },
            };
            Principal {
                name: key.name.clone(),
            }
        }
        // Without keys (or on a public route) the caller is anonymous, unless a layer of
        // the embedding application already said who it is (extensions come only from
        // server-side code, never from the client).
        _ => req
            .extensions()
            .get::<Principal>()
            .cloned()
            .unwrap_or_else(Principal::anonymous),
    };
    let mut slot = QuotaSlot(None);
    if req.method() == Method::POST {
        if let Some(quota) = gate.quotas.get(&principal.name) {
            if let Some(rate) = &quota.rate {
                if let Err(not_until) = rate.check() {
                    let wait = not_until.wait_time_from(rate.clock().now());
                    // Whole seconds, rounded up: retrying at once after a rounded-down
                    // wait would be refused again.
                    let retry_after_s = wait.as_secs() + u64::from(wait.subsec_nanos() > 0);
                    return too_many(
                        "rate-limited",
                        "Rate limit exceeded",
                        format!(
                            "{} may submit {} jobs a minute; retry in {retry_after_s} s",
                            principal.name, quota.limits.rate_per_minute
                        ),
                        retry_after_s.max(1),
                    );
                }
            }
            if let Some(slots) = &quota.slots {
                match slots.clone().try_acquire_owned() {
                    Ok(permit) => slot = QuotaSlot(Some(Arc::new(permit))),
                    Err(_) => {
                        return too_many(
                            "quota-exceeded",
                            "Too many concurrent jobs",
                            format!(
                                "{} may run {} jobs at once and all are running; retry later",
                                principal.name, quota.limits.max_concurrent_jobs
                            ),
                            gate.retry_after_s,
                        )
                    }
                }
            }
        }
    }
    req.extensions_mut().insert(principal);
    req.extensions_mut().insert(slot.clone());
    let res = next.run(req).await;
    if slot.0.is_none() {
        return res;
    }
    res.map(|inner| Body::new(HeldBody { inner, _slot: slot }))
}

/// Describes the key in the OpenAPI document: a bearer scheme `api_key`, asked for by every
/// operation that needs one when keys are configured; `{}` beside it says that a service
/// run without keys needs none.
pub fn describe_in_openapi(doc: &mut utoipa::openapi::OpenApi) {
    use utoipa::openapi::security::{
        HttpAuthScheme, HttpBuilder, SecurityRequirement, SecurityScheme,
    };
    let components = doc.components.get_or_insert_with(Default::default);
    components.add_security_scheme(
        "api_key",
        SecurityScheme::Http(
            HttpBuilder::new()
                .scheme(HttpAuthScheme::Bearer)
                .description(Some(
                    "An API key (`gdk_` and 64 hex digits) from `geardyn keys add`, when the \
                     service runs with --api-keys-file; a missing or wrong key is a 401.",
                ))
                .build(),
        ),
    );
    let defaults = SecurityConfig::default();
    for (path, item) in doc.paths.paths.iter_mut() {
        if !defaults.requires_key(path) {
            continue;
        }
        for op in [
            &mut item.get,
            &mut item.put,
            &mut item.post,
            &mut item.delete,
            &mut item.patch,
        ]
        .into_iter()
        .flatten()
        {
            op.security = Some(vec![
                SecurityRequirement::new("api_key", Vec::<String>::new()),
                SecurityRequirement::default(),
            ]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::routing::get;
    use tower::ServiceExt;

    const KEY_A: &str = "gdk_aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";
    const KEY_B: &str = "gdk_bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb";

    #[test]
    fn key_hash_is_sha256_hex() {
        // FIPS 180-2 test vector.
        assert_eq!(
            key_hash_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn verify_finds_the_key_by_its_hash_and_nothing_else() {
        let keys = ApiKeys::from_clear([
            ("lab-a", KEY_A, Some(2), None),
            ("lab-b", KEY_B, None, Some(30)),
        ])
        .unwrap();
        assert_eq!(keys.verify(KEY_A).map(|k| k.name.as_str()), Some("lab-a"));
        assert_eq!(keys.verify(KEY_B).map(|k| k.name.as_str()), Some("lab-b"));
        assert!(keys.verify("").is_none());
        assert!(keys.verify(&KEY_A[..KEY_A.len() - 1]).is_none());
        let defaults = KeyLimits {
            max_concurrent_jobs: 5,
            rate_per_minute: 60,
        };
        let a = keys.verify(KEY_A).unwrap().limits(defaults);
        let b = keys.verify(KEY_B).unwrap().limits(defaults);
        assert_eq!((a.max_concurrent_jobs, a.rate_per_minute), (2, 60));
        assert_eq!((b.max_concurrent_jobs, b.rate_per_minute), (5, 30));
    }

    #[test]
    fn keys_file_errors_name_the_entry_and_field() {
        let good = key_hash_hex(KEY_A);
        let cases = [
            (
                format!("[[key]]\nname = \"a\"\nsha256 = \"{}\"\n", &good[..60]),
                "key[0].sha256",
            ),
            (
                format!("[[key]]\nname = \"anonymous\"\nsha256 = \"{good}\"\n"),
                "key[0].name",
            ),
            (
                format!("[[key]]\nname = \"a b\"\nsha256 = \"{good}\"\n"),
                "key[0].name",
            ),
            (
                format!(
                    "[[key]]\nname = \"a\"\nsha256 = \"{good}\"\n[[key]]\nname = \"a\"\nsha256 = \"{}\"\n",
                    key_hash_hex(KEY_B)
                ),
                "key[1].name",
            ),
            (
                format!("[[key]]\nname = \"a\"\nsha256 = \"{good}\"\n[[key]]\nname = \"b\"\nsha256 = \"{good}\"\n"),
                "key[1].sha256",
            ),
            (
                format!("[[key]]\nname = \"a\"\nsha256 = \"{good}\"\nrate = 3\n"),
                "rate",
            ),
        ];
        for (text, field) in cases {
            let err = ApiKeys::parse(&text).unwrap_err();
            assert!(err.contains(field), "{field} not in {err:?}");
        }
    }

    #[test]
    fn debug_shows_names_not_hashes() {
        let keys = ApiKeys::from_clear([("lab-a", KEY_A, None, None)]).unwrap();
        let shown = format!("{keys:?}");
        assert!(shown.contains("lab-a"), "{shown}");
        assert!(!shown.contains(&key_hash_hex(KEY_A)[..16]), "{shown}");
    }

    #[test]
    fn generated_keys_are_256_random_bits() {
        let a = generate_key().unwrap();
        let b = generate_key().unwrap();
        assert_ne!(a, b);
        for k in [&a, &b] {
            let digits = k.strip_prefix(KEY_PREFIX).unwrap();
            assert_eq!(digits.len(), 64);
            assert!(digits.bytes().all(|c| c.is_ascii_hexdigit()));
        }
    }

    #[test]
    fn bearer_scheme_is_case_insensitive() {
        let mut h = HeaderMap::new();
        assert_eq!(bearer_token(&h), None);
        h.insert(
            header::AUTHORIZATION,
            HeaderValue::from_static("bEaReR  tok "),
        );
        assert_eq!(bearer_token(&h), Some("tok"));
        h.insert(
            header::AUTHORIZATION,
            HeaderValue::from_static("Basic dXNlcjpwYXNz"),
        );
        assert_eq!(bearer_token(&h), Some(""));
    }

    /// The layer puts the key's principal into the request: a handler sees its name.
    #[tokio::test]
    async fn the_layer_sets_the_principal() {
        let security = SecurityConfig {
            api_keys: Some(ApiKeys::from_clear([("lab-a", KEY_A, None, None)]).unwrap()),
            ..SecurityConfig::default()
        };
        let gate = Arc::new(Gate::new(&security, 1));
        let app = axum::Router::new()
            .route("/who", get(|p: Principal| async move { p.name }))
            .route("/healthz", get(|p: Principal| async move { p.name }))
            .layer(axum::middleware::from_fn_with_state(gate, authenticate));
        let call = |path: &str, key: Option<&str>| {
            let mut req = Request::builder().uri(path);
            if let Some(k) = key {
                req = req.header("authorization", format!("Bearer {k}"));
            }
            app.clone().oneshot(req.body(Body::empty()).unwrap())
        };
        let res = call("/who", Some(KEY_A)).await.unwrap();
        assert_eq!(res.status(), StatusCode::OK);
        let body = axum::body::to_bytes(res.into_body(), 1024).await.unwrap();
        assert_eq!(&body[..], b"lab-a");
        let res = call("/who", Some(KEY_B)).await.unwrap();
        assert_eq!(res.status(), StatusCode::UNAUTHORIZED);
        // Public routes run as anonymous.
        let res = call("/healthz", None).await.unwrap();
        let body = axum::body::to_bytes(res.into_body(), 1024).await.unwrap();
        assert_eq!(&body[..], Principal::ANONYMOUS.as_bytes());
    }
}
