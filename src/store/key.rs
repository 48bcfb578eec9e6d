//! Content addresses of requests: the canonical form of a validated request (defaults filled
//! in, object keys sorted) with its kind and the service version, hashed with SHA-256.

use serde::Serialize;
use serde_json::Value;
use sha2::{Digest, Sha256};

/// Bumped whenever the bytes a request produces change for the same request (a new line
/// field, a different number format, a solver change): cached results from before then
/// no longer match any key.
pub const RESULT_FORMAT_VERSION: u32 = 1;

/// The version that cached results are tied to: the crate version and the result format.
pub fn service_version() -> String {
    format!(
        "{}+results.{}",
        env!("CARGO_PKG_VERSION"),
        RESULT_FORMAT_VERSION
    )
}

/// A request in canonical form and its content address.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CanonicalRequest {
    /// The job kind (`sweep`, `simulation`, `impact-map`, …).
    pub kind: String,
    /// The spec as JSON with every object's keys sorted and no whitespace.
    pub spec: String,
    /// SHA-256 of the kind, the service version and `spec`, as 64 lowercase hex digits.
    pub key: String,
}

impl CanonicalRequest {
    /// `spec` should be the validated, typed request: serializing it writes every field,
    /// defaults included, so that `{}` and the same request spelled out have one key.
    pub fn new<S: Serialize>(kind: &str, spec: &S) -> Result<Self, serde_json::Error> {
        let value = serde_json::to_value(spec)?;
        let mut canonical = String::new();
        write_canonical(&value, &mut canonical);
        let key = sha256_hex(
            format!(
                "geardyn-request\n{}\n{kind}\n{canonical}",
                service_version()
            )
            .as_bytes(),
        );
        Ok(CanonicalRequest {
            kind: kind.to_string(),
            spec: canonical,
            key,
        })
    }

    /// A hash of the kind and spec without the service version: what an `Idempotency-Key`
    /// is tied to (a new version of the service still recognises the same body).
    pub fn body_hash(&self) -> String {
        sha256_hex(format!("geardyn-body\n{}\n{}", self.kind, self.spec).as_bytes())
    }
}

/// JSON with sorted object keys and no whitespace; numbers and strings as serde_json writes
/// them (shortest round-trip form for floats).
pub fn write_canonical(value: &Value, out: &mut String) {
    match value {
        Value::Object(map) => {
            let mut entries: Vec<(&String, &Value)> = map.iter().collect();
            entries.sort_by(|a, b| a.0.cmp(b.0));
            out.push('{');
            for (i, (k, v)) in entries.into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String(k.clone()).to_string());
                out.push(':');
                write_canonical(v, out);
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(v, out);
            }
            out.push(']');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

/// SHA-256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut hex = String::with_capacity(64);
    for b in digest.iter() {
        hex.push(char::from(HEX[usize::from(b >> 4)]));
        hex.push(char::from(HEX[usize::from(b & 0xf)]));
    }
    hex
}

const HEX: &[u8; 16] = b"0123456789abcdef";
