//! `GET /`: the dashboard, one page with every asset inline (no CDN, nothing fetched), and
//! `GET /docs/`: the interactive API documentation (Swagger UI, bundled into the binary) of
//! the service's own `/openapi.json`.

use std::sync::{Arc, OnceLock};

use axum::extract::Path;
use axum::http::header;
use axum::response::{IntoResponse, Redirect, Response};
use axum::routing::get;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;
use utoipa_swagger_ui::Config as SwaggerConfig;

use super::error::ApiError;
use super::state::AppState;

const PAGE: &str = include_str!("../../static/index.html");

/// Where the API documentation is served (the dashboard links to it).
pub const API_DOCS_PATH: &str = "/docs/";

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(dashboard))
        // Swagger UI's page loads its assets by relative URL: it lives under /docs/.
        .route(
            "/docs",
            get(|| async { Redirect::permanent(API_DOCS_PATH) }),
        )
        .route(API_DOCS_PATH, get(|| api_docs_file(String::new())))
        .route(
            "/docs/{*file}",
            get(|Path(file): Path<String>| api_docs_file(file)),
        )
}

/// The dashboard.
///
/// A page that runs everything the API does — simulations (every stiffness kind, both
/// solvers), sweeps of every parameter (streamed, with progress and cancel), impact maps by
/// both methods (attractors as a table), mesh stiffness from gear geometry — draws the
/// results, offers each figure as SVG and shows the API's errors beside the fields they
/// name. The API documentation is at `/docs/`.
#[utoipa::path(
    get,
    path = "/",
    tag = "service",
    responses((status = 200, description = "The dashboard page.", body = String, content_type = "text/html"))
)]
async fn dashboard() -> impl IntoResponse {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        PAGE,
    )
}

/// Swagger UI reading this service's OpenAPI document, "try it out" on.
fn swagger_config() -> Arc<SwaggerConfig<'static>> {
    static CONFIG: OnceLock<Arc<SwaggerConfig<'static>>> = OnceLock::new();
    CONFIG
        .get_or_init(|| {
            Arc::new(
                SwaggerConfig::new(["/openapi.json"])
                    .try_it_out_enabled(true)
                    .display_request_duration(true),
            )
        })
        .clone()
}

/// One file of the bundled Swagger UI (`""` is its index page).
async fn api_docs_file(file: String) -> Response {
    match utoipa_swagger_ui::serve(&file, swagger_config()) {
        Ok(Some(found)) => (
            [
                (header::CONTENT_TYPE, found.content_type),
                (header::CACHE_CONTROL, "no-cache".to_string()),
            ],
            found.bytes.into_owned(),
        )
            .into_response(),
        Ok(None) => ApiError::NotFound {
            method: "GET".into(),
            path: format!("{API_DOCS_PATH}{file}"),
        }
        .into_response(),
        Err(e) => {
            ApiError::Internal(format!("the API documentation page failed: {e}")).into_response()
        }
    }
}
