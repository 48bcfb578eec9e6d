//! The JSON body extractor: every way a body can be wrong becomes a problem naming the field.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{header, HeaderMap, StatusCode};
use serde::de::DeserializeOwned;
use serde_json::error::Category;
use serde_json::Value;
use serde_path_to_error::Segment;
use std::collections::HashMap;
use std::sync::OnceLock;

use super::error::ApiError;
use super::state::AppState;
use crate::model::FieldProblem;

/// A JSON request body. Unlike `axum::Json` its rejections are problem+json:
/// - not declared as JSON → 415;
/// - over the body limit → 413;
/// - a syntax error, a truncated body or trailing characters → 400;
/// - a wrong type, an unknown field or a missing required field → 422, naming the field by
///   its path (`model.stiffness.contact_ratio`, `initial[1]`; `.` is the whole body).
pub struct ApiJson<T>(pub T);

impl<T: DeserializeOwned> FromRequest<AppState> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, ApiError> {
        if !is_json(req.headers()) {
            return Err(ApiError::UnsupportedMediaType);
        }
        let bytes = Bytes::from_request(req, state).await.map_err(|e| {
            if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
                ApiError::BodyTooLarge {
                    limit: state.config().max_body_bytes,
                }
            } else {
                ApiError::MalformedJson(e.body_text())
            }
        })?;
        // Every request body is an object; serde would also read a struct from an array
        // (`[]` meaning every default), which no client means.
        let first = bytes.iter().find(|b| !b.is_ascii_whitespace());
        if first.is_some_and(|&b| b != b'{')
            && serde_json::from_slice::<serde_json::Value>(&bytes).is_ok()
        {
            return Err(ApiError::Invalid(vec![FieldProblem {
                field: ".".into(),
                message: "the body must be a JSON object".into(),
            }]));
        }
        parse(&bytes).map(ApiJson)
    }
}

/// `application/json` or any `+json` type, parameters (charset) allowed.
fn is_json(headers: &HeaderMap) -> bool {
    let Some(ct) = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let essence = ct
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"))
}

/// Most problems reported for one body (each found by one more deserialization attempt).
const MAX_PROBLEMS: usize = 32;

/// Parses a body, classifying the failure (see [`ApiJson`]).
///
/// A body that is valid JSON but does not fit `T` gets every problem reported at once: after
/// each error the offending member is taken out of the document and the rest is tried again
/// (bounded by [`MAX_PROBLEMS`]); a member so removed that `T` requires is not reported again
/// as missing.
pub fn parse<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    let mut value: Value = serde_json::from_slice(bytes).map_err(|e| match e.classify() {
        // Only a number out of range can be a data error of a bare `Value`.
        Category::Data => ApiError::Invalid(vec![FieldProblem {
            field: ".".into(),
            message: humane(&strip_position(&e.to_string())),
        }]),
        _ => ApiError::MalformedJson(e.to_string()),
    })?;
    let mut problems: Vec<FieldProblem> = Vec::new();
    let mut removed: Vec<String> = Vec::new();
    for _ in 0..MAX_PROBLEMS {
        let error = match serde_path_to_error::deserialize::<_, T>(&value) {
            Ok(parsed) if problems.is_empty() => return Ok(parsed),
            Ok(_) => break,
            Err(e) => e,
        };
        let segments: Vec<Segment> = error.path().iter().cloned().collect();
        let raw = strip_position(&error.inner().to_string());
        let problem = field_problem(&error.path().to_string(), &raw);
        if raw.starts_with("missing field `") {
            // A required member that is absent (or that an earlier round took out) cannot be
            // mended by removing more.
            if !removed.contains(&problem.field) {
                problems.push(problem);
            }
            break;
        }
        // What to take out: the unknown member itself, else the innermost object member on
        // the path (a whole array when one of its elements is wrong).
        let target = match named_field(&raw, "unknown field `") {
            // serde reports it at the holding object or at the member itself.
            Some(name) => {
                let mut parent = segments.clone();
                if matches!(parent.last(), Some(Segment::Map { key }) if key == name) {
                    parent.pop();
                }
                Some((parent, name.to_string()))
            }
            None => segments
                .iter()
                .rposition(|s| matches!(s, Segment::Map { .. } | Segment::Enum { .. }))
                .and_then(|k| match &segments[k] {
                    Segment::Map { key } => Some((segments[..k].to_vec(), key.clone())),
                    Segment::Enum { variant } => Some((segments[..k].to_vec(), variant.clone())),
                    _ => None,
                }),
        };
        problems.push(problem);
        let Some((parent, key)) = target else { break };
        let Some(object) = member_object(&mut value, &parent) else {
            break;
        };
        if object.remove(&key).is_none() {
            break;
        }
        removed.push(join_path(&parent, &key));
    }
    Err(ApiError::Invalid(problems))
}

/// The object at `path` inside `value`, if there is one.
fn member_object<'a>(
    value: &'a mut Value,
    path: &[Segment],
) -> Option<&'a mut serde_json::Map<String, Value>> {
    let mut at = value;
    for segment in path {
        at = match segment {
            Segment::Map { key } | Segment::Enum { variant: key } => at.get_mut(key.as_str())?,
            Segment::Seq { index } => at.get_mut(*index)?,
            Segment::Unknown => return None,
        };
    }
    at.as_object_mut()
}

/// `path` and then `key`, written as serde_path_to_error writes paths (`a.b[0].c`).
fn join_path(path: &[Segment], key: &str) -> String {
    let mut out = String::new();
    for segment in path {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Unknown => out.push_str(if out.is_empty() { "?" } else { ".?" }),
        }
    }
    if !out.is_empty() {
        out.push('.');
    }
    out.push_str(key);
    out
}

/// serde_json appends " at line L column C"; the field path says where.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// The name between backticks after `prefix`, when `message` starts with it.
fn named_field<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    message
        .strip_prefix(prefix)
        .and_then(|rest| rest.split('`').next())
}

/// The field and message of a data error. serde reports a missing field (and, inside an
/// internally tagged enum such as `stiffness`, an unknown one) at the path of the object
/// that holds it, so the field's own name is appended when the path lacks it.
fn field_problem(path: &str, message: &str) -> FieldProblem {
    let named = ["unknown field `", "missing field `"]
        .iter()
        .find_map(|p| named_field(message, p));
    let field = match named {
        Some(name) if path == name || path.ends_with(&format!(".{name}")) => path.to_string(),
        Some(name) if path == "." => name.to_string(),
        Some(name) => format!("{path}.{name}"),
        None => path.to_string(),
    };
    FieldProblem {
        field,
        message: humane(message),
    }
}

/// serde's message in words a person reads: JSON's names for types (a number, an object,
/// an array) instead of Rust's (`f64`, `struct SolverSettings`, `a sequence`), what was
/// expected first and what came second.
fn humane(message: &str) -> String {
    let (head, expected) = match message.split_once(", expected ") {
        Some((h, e)) => (h, Some(e)),
        None => (message, None),
    };
    if let Some(name) = named_field(head, "unknown field `") {
        return match expected {
            Some(list) => format!("unknown field `{name}`; expected {list}"),
            None => format!("unknown field `{name}`: this object takes no fields"),
        };
    }
    if let Some(name) = named_field(head, "unknown variant `") {
        return format!(
            "unknown value `{name}`; expected {}",
            expected.unwrap_or("another value")
        );
    }
    if let Some(name) = named_field(head, "missing field `") {
        return format!("the field `{name}` is required");
    }
    let Some(expected) = expected else {
        return message.to_string();
    };
    let expected = expected_in_words(expected);
    if let Some(got) = head
        .strip_prefix("invalid type: ")
        .or_else(|| head.strip_prefix("invalid value: "))
    {
        return format!("expected {expected}, got {}", got_in_words(got));
    }
    if let Some(n) = head.strip_prefix("invalid length ") {
        let noun = if n == "1" { "element" } else { "elements" };
        return format!("expected {expected}, got {n} {noun}");
    }
    format!("{head}, expected {expected}")
}

/// What serde expected, in JSON's words.
fn expected_in_words(expected: &str) -> String {
    let expected = expected.trim();
    match expected {
        "f64" | "f32" => return "a number".into(),
        "u8" | "u16" | "u32" | "u64" | "u128" | "usize" => {
            return "a whole number, 0 or more".into()
        }
        "i8" | "i16" | "i32" | "i64" | "i128" | "isize" => return "a whole number".into(),
        "a boolean" | "bool" => return "true or false".into(),
        "a sequence" => return "an array".into(),
        "a map" => return "an object".into(),
        "fewer elements in array" => return "fewer elements".into(),
        "variant identifier" | "field identifier" => return "a name (a string)".into(),
        _ => {}
    }
    if let Some(n) = expected
        .strip_prefix("a tuple of size ")
        .or_else(|| expected.strip_prefix("an array of length "))
    {
        return format!("an array of {n} elements");
    }
    if let Some(name) = expected.strip_prefix("struct ") {
        return match schema_words(name) {
            Some(SchemaWords::Fields(fields)) if !fields.is_empty() => {
                format!("an object with fields {}", fields.join(", "))
            }
            _ => "an object".into(),
        };
    }
    if let Some(name) = expected.strip_prefix("enum ") {
        return match schema_words(name) {
            Some(SchemaWords::Values(values)) if !values.is_empty() => {
                format!("one of {}", values.join(", "))
            }
            _ => "one of the names the API documents".into(),
        };
    }
    if expected.starts_with("internally tagged enum ") {
        return "an object whose `kind` names its variant".into();
    }
    expected.to_string()
}

/// What the body held instead, in JSON's words (serde's `Unexpected`).
fn got_in_words(got: &str) -> String {
    let unquote = |s: &str| s.trim_matches('`').to_string();
    if let Some(s) = got.strip_prefix("string ") {
        return format!("the string {s}");
    }
    if let Some(n) = got
        .strip_prefix("floating point ")
        .or_else(|| got.strip_prefix("integer "))
    {
        return format!("the number {}", unquote(n));
    }
    if let Some(b) = got.strip_prefix("boolean ") {
        return unquote(b);
    }
    match got {
        "map" => "an object".into(),
        "sequence" => "an array".into(),
        "unit value" | "null" => "null".into(),
        other => other.into(),
    }
}

enum SchemaWords {
    Fields(Vec<String>),
    Values(Vec<String>),
}

/// The fields (of an object) or the values (of a string enum) of the schema component `name`
/// in the service's own OpenAPI document: the names a client sends, in declaration order.
fn schema_words(name: &str) -> Option<&'static SchemaWords> {
    use utoipa::openapi::{RefOr, Schema};
    static WORDS: OnceLock<HashMap<String, SchemaWords>> = OnceLock::new();
    fn enum_values(schema: &RefOr<Schema>) -> Vec<String> {
        match schema {
            RefOr::T(Schema::Object(o)) => o
                .enum_values
                .iter()
                .flatten()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect(),
            RefOr::T(Schema::OneOf(one)) => one.items.iter().flat_map(enum_values).collect(),
            _ => Vec::new(),
        }
    }
    let words = WORDS.get_or_init(|| {
        let doc = super::openapi_document();
        let Some(components) = doc.components else {
            return HashMap::new();
        };
        components
            .schemas
            .iter()
            .map(|(name, schema)| {
                let words = match schema {
                    RefOr::T(Schema::Object(o)) if !o.properties.is_empty() => {
                        SchemaWords::Fields(o.properties.keys().cloned().collect())
                    }
                    other => SchemaWords::Values(enum_values(other)),
                };
                (name.clone(), words)
            })
            .collect()
    });
    words.get(name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::jobs::SimulationSpec;

    fn fields(r: Result<SimulationSpec, ApiError>) -> (u16, Vec<String>) {
        let e = r.expect_err("an error");
        let p = e.problem();
        (p.status, p.errors.into_iter().map(|f| f.field).collect())
    }

    #[test]
    fn classifies_body_errors() {
        assert_eq!(fields(parse(b"{\"model\":")).0, 400);
        assert_eq!(fields(parse(b"{} x")).0, 400);
        assert_eq!(fields(parse(b"")).0, 400);
        assert_eq!(
            fields(parse(br#"{"model":{"omega":"fast"}}"#)),
            (422, vec!["model.omega".to_string()])
        );
        assert_eq!(
            fields(parse(br#"{"initial":[0,"a"]}"#)),
            (422, vec!["initial[1]".to_string()])
        );
        assert_eq!(
            fields(parse(br#"{"bogus":1}"#)),
            (422, vec!["bogus".to_string()])
        );
        assert_eq!(
            fields(parse(
                br#"{"model":{"stiffness":{"kind":"constant","k1":2}}}"#
            )),
            (422, vec!["model.stiffness.k1".to_string()])
        );
        assert_eq!(
            fields(parse(
                br#"{"model":{"excitation_harmonics":[{"amplitude":1}]}}"#
            )),
            (422, vec!["model.excitation_harmonics[0].order".to_string()])
        );
        assert_eq!(fields(parse(b"\"x\"")), (422, vec![".".to_string()]));
    }

    fn problems(body: &[u8]) -> Vec<(String, String)> {
        let e = parse::<SimulationSpec>(body).expect_err("an error");
        let p = e.problem();
        assert_eq!(p.status, 422);
        p.errors.into_iter().map(|f| (f.field, f.message)).collect()
    }

    #[test]
    fn messages_use_json_words_not_rust_types() {
        assert_eq!(
            problems(br#"{"model":{"omega":"fast"}}"#),
            vec![(
                "model.omega".into(),
                "expected a number, got the string \"fast\"".into()
            )]
        );
        assert_eq!(
            problems(br#"{"solver":"exact"}"#),
            vec![(
                "solver".into(),
                "expected an object with fields method, rtol, atol, got the string \"exact\""
                    .into()
            )]
        );
        assert_eq!(
            problems(br#"{"record_periods":1.5}"#),
            vec![(
                "record_periods".into(),
                "expected a whole number, 0 or more, got the number 1.5".into()
            )]
        );
        assert_eq!(
            problems(br#"{"spectrum":1}"#),
            vec![(
                "spectrum".into(),
                "expected true or false, got the number 1".into()
            )]
        );
        assert_eq!(
            problems(br#"{"initial":[0,1,2]}"#),
            vec![(
                "initial".into(),
                "expected fewer elements, got 3 elements".into()
            )]
        );
        assert_eq!(
            problems(br#"{"initial":[0]}"#),
            vec![(
                "initial".into(),
                "expected an array of 2 elements, got 1 element".into()
            )]
        );
        assert_eq!(
            problems(br#"{"solver":{"method":"rk4"}}"#),
            vec![(
                "solver.method".into(),
                "unknown value `rk4`; expected `dopri5` or `exact`".into()
            )]
        );
        // No message names a Rust type.
        for body in [
            &br#"{"model":{"omega":"fast"}}"#[..],
            br#"{"solver":"exact"}"#,
            br#"{"max_period":-1}"#,
            br#"{"model":{"stiffness":3}}"#,
            br#"{"initial":{"x":0}}"#,
        ] {
            for (field, message) in problems(body) {
                for rust in ["f64", "u64", "u32", "struct ", "sequence", "map"] {
                    assert!(!message.contains(rust), "{field}: {message}");
                }
            }
        }
    }

    #[test]
    fn every_problem_of_a_body_that_parses_is_reported() {
        let got = problems(
            br#"{"model":{"omega":"fast","zeta":[1],"bogus":0},"solver":"exact","record_periods":-2,"initial":[0,"a"]}"#,
        );
        let mut fields: Vec<&str> = got.iter().map(|(f, _)| f.as_str()).collect();
        fields.sort_unstable();
        assert_eq!(
            fields,
            [
                "initial[1]",
                "model.bogus",
                "model.omega",
                "model.zeta",
                "record_periods",
                "solver"
            ],
            "{got:?}"
        );
        // A member taken out to find the next problem is not then reported as missing:
        // a harmonic's `order` is required.
        let got = problems(
            br#"{"model":{"excitation_harmonics":[{"order":"two","amplitude":1}]},"lyapunov":2}"#,
        );
        let mut fields: Vec<&str> = got.iter().map(|(f, _)| f.as_str()).collect();
        fields.sort_unstable();
        assert_eq!(
            fields,
            ["lyapunov", "model.excitation_harmonics[0].order"],
            "{got:?}"
        );
        // A body with one problem reports one.
        assert_eq!(problems(br#"{"lyapunov":"yes"}"#).len(), 1);
    }
}
