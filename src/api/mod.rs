//! The HTTP API: handlers, the JSON extractor, problem+json errors, the NDJSON responder,
//! content negotiation and the OpenAPI document. No physics here: handlers validate,
//! admit, and hand the work to `jobs` on the compute pool.
//!
//! One router per area (`simulations`, `sweeps`, `continuations`, `impact_maps`, `mesh_stiffness`, `health`,
//! `dashboard`); each registers
//! its handlers with utoipa-axum so that the OpenAPI document comes from the same code.

mod attractors;
pub mod auth;
mod continuations;
mod dashboard;
mod error;
mod figures;
mod health;
mod impact_maps;
mod jobs;
mod json;
mod mesh_stiffness;
mod metrics;
pub mod ndjson;
pub mod negotiate;
mod openapi_clean;
mod parameter_maps;
mod pipeline;
mod principal;
pub mod security_headers;
mod simulations;
mod state;
mod sweeps;

pub use continuations::ContinuationLine;
pub use error::{ApiError, Problem, StreamError, PROBLEM_JSON};
pub use health::{Health, ServiceStatus, WorkTotals};
pub use impact_maps::ImpactMapLine;
pub use jobs::{JobDocument, JobKind, JobList, JobProgress, JobSubmission};
pub use json::{parse as parse_json, ApiJson};
pub use parameter_maps::ParameterMapLine;
pub use principal::Principal;
pub use state::{AppState, Config, TestHooks};
pub use sweeps::SweepLine;

use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::{header, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::Router;
use std::sync::Arc;
use tower::ServiceBuilder;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::trace::{DefaultMakeSpan, DefaultOnResponse, TraceLayer};
use tracing::Level;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "geardyn",
        description = "Nonlinear dynamics of a spur gear pair with backlash, time-varying mesh \
stiffness and transmission-error excitation: simulations, streamed bifurcation sweeps and \
impact maps. Errors are `application/problem+json` (RFC 9457)."
    ),
    tags(
        (name = "simulations", description = "One trajectory"),
        (name = "sweeps", description = "Bifurcation sweeps, streamed as NDJSON"),
        (name = "continuations", description = "Numerical continuation of periodic orbits and their bifurcations, streamed as NDJSON"),
        (name = "impact-maps", description = "Impact states over a grid of initial states"),
        (name = "attractors", description = "Every attractor from many initial states, with basin fractions"),
        (name = "parameter-maps", description = "Motion over a grid of two parameters"),
        (name = "mesh-stiffness", description = "Mesh stiffness from gear geometry"),
        (name = "jobs", description = "Jobs that outlive their request: stored, resumed after a restart, read back later"),
        (name = "service", description = "Health and this document")
    )
)]
struct ApiDoc;

/// Every route with its OpenAPI description; the state is given later.
fn api_router() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(simulations::router())
        .merge(sweeps::router())
        .merge(continuations::router())
        .merge(impact_maps::router())
        .merge(attractors::router())
        .merge(parameter_maps::router())
        .merge(mesh_stiffness::router())
        .merge(jobs::router())
        .merge(health::router())
        .merge(metrics::router())
        .merge(dashboard::router())
}

/// The OpenAPI document (what `gen-openapi` writes and `/openapi.json` serves), rewritten
/// so that client generators accept it (see `openapi_clean`).
pub fn openapi_document() -> utoipa::openapi::OpenApi {
    let mut doc = api_router().into_openapi();
    auth::describe_in_openapi(&mut doc);
    openapi_clean::make_generator_clean(&mut doc);
    doc
}

/// The whole service, ready to serve or to test without a server.
pub fn router(state: AppState) -> Router {
    let (routes, _doc) = api_router().split_for_parts();
    let body_limit = state.config().max_body_bytes;
    let security = &state.config().security;
    let gate = Arc::new(auth::Gate::new(security, state.config().retry_after_s));
    let cors = security_headers::cors_layer(&security.cors_origins);
    let policies = Arc::new(security_headers::PolicyCache::default());
    routes
        // Inside the router, where the matched route template is known.
        .route_layer(middleware::from_fn_with_state(
            state.clone(),
            metrics::track_latency,
        ))
        .fallback(not_found)
        // Inside the body limit: it reads the (limited) body to find a cached result.
        .layer(middleware::from_fn_with_state(
            state.clone(),
            jobs::result_cache,
        ))
        .with_state(state.clone())
        // Layers: the first listed is the outermost.
        .layer(
            ServiceBuilder::new()
                // Outermost, so that the span and the logged status cover everything below.
                .layer(
                    TraceLayer::new_for_http()
                        .make_span_with(DefaultMakeSpan::new().level(Level::INFO))
                        .on_response(DefaultOnResponse::new().level(Level::INFO)),
                )
                // On every response, the CORS preflight's and the 401's included.
                .layer(middleware::from_fn_with_state(
                    policies,
                    security_headers::security_headers,
                ))
                // Above authentication: a preflight carries no key, and a 401 must reach
                // the calling page readable.
                .option_layer(cors)
                // Turns every bare error response from below (axum's 405, the body limit's
                // 413, a caught panic's 500) into problem+json; so it sits above them.
                .layer(middleware::from_fn_with_state(state, ensure_problem_json))
                // API keys and per-key quotas; before any route, so that an unknown path
                // without a key is a 401 too (nothing can be probed).
                .layer(middleware::from_fn_with_state(gate, auth::authenticate))
                .layer(CatchPanicLayer::custom(|_| {
                    ApiError::Internal("the request handler failed unexpectedly".into())
                        .into_response()
                }))
                // Counts the bytes of the body as it is read (and refuses a Content-Length
                // over the limit at once); axum's own default limit is off so this one rules.
                .layer(RequestBodyLimitLayer::new(body_limit))
                .layer(DefaultBodyLimit::disable()),
        )
}

async fn not_found(req: Request) -> ApiError {
    ApiError::NotFound {
        method: req.method().to_string(),
        path: req.uri().path().to_string(),
    }
}

/// Error responses not made by `ApiError` become problem documents, keeping their status
/// and headers (Allow, Retry-After).
async fn ensure_problem_json(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let method = req.method().to_string();
    let path = req.uri().path().to_string();
    let res = next.run(req).await;
    let status = res.status();
    let is_problem = res
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|ct| ct.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return res;
    }
    let err = match status {
        StatusCode::NOT_FOUND => ApiError::NotFound { method, path },
        StatusCode::METHOD_NOT_ALLOWED => ApiError::MethodNotAllowed {
            method,
            path,
            allow: res.headers().get(header::ALLOW).cloned(),
        },
        StatusCode::PAYLOAD_TOO_LARGE => ApiError::BodyTooLarge {
            limit: state.config().max_body_bytes,
        },
        StatusCode::INTERNAL_SERVER_ERROR => {
            ApiError::Internal("the request failed unexpectedly".into())
        }
        s => ApiError::Other {
            status: s,
            detail: format!(
                "{method} {path}: {}",
                s.canonical_reason().unwrap_or("error")
            ),
        },
    };
    let mut out = err.into_response();
    *out.status_mut() = status;
    for name in [header::ALLOW, header::RETRY_AFTER] {
        if let Some(v) = res.headers().get(&name) {
            out.headers_mut().insert(name, v.clone());
        }
    }
    out
}

/// The OpenAPI document as committed in openapi/openapi.json: pretty JSON and a newline.
pub fn openapi_json_text() -> String {
    let mut s = openapi_document()
        .to_pretty_json()
        .expect("the OpenAPI document serializes");
    s.push('\n');
    s
}
