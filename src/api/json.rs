//! The JSON body extractor: every way a body can be wrong becomes a problem naming the field.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{header, HeaderMap, StatusCode};
use serde::de::DeserializeOwned;
use serde_json::error::Category;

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

/// Parses a body, classifying the failure (see [`ApiJson`]).
pub fn parse<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        match inner.classify() {
            Category::Data => ApiError::Invalid(vec![field_problem(&path, &inner)]),
            _ => ApiError::MalformedJson(inner.to_string()),
        }
    })?;
    de.end()
        .map_err(|e| ApiError::MalformedJson(e.to_string()))?;
    Ok(value)
}

/// The field and message of a data error. serde reports a missing field (and, inside an
/// internally tagged enum such as `stiffness`, an unknown one) at the path of the object
/// that holds it, so the field's own name is appended when the path lacks it.
fn field_problem(path: &str, e: &serde_json::Error) -> FieldProblem {
    let full = e.to_string();
    // serde_json appends " at line L column C"; the field path says where.
    let message = match full.rfind(" at line ") {
        Some(i) => full[..i].to_string(),
        None => full,
    };
    let named = ["unknown field `", "missing field `"]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|rest| rest.split('`').next());
    let field = match named {
        Some(name) if path == name || path.ends_with(&format!(".{name}")) => path.to_string(),
        Some(name) if path == "." => name.to_string(),
        Some(name) => format!("{path}.{name}"),
        None => path.to_string(),
    };
    FieldProblem { field, message }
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
}
