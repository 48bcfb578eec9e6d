//! `POST /v1/impact-maps`: impact states over a grid of initial states.

use std::ops::ControlFlow;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::error::{ApiError, Problem, StreamError};
use super::figures;
use super::json::ApiJson;
use super::ndjson;
use super::negotiate::{negotiate, Format};
use super::pipeline;
use super::state::{AppState, Estimate};
use crate::jobs::{self, ImpactMapResult, ImpactMapRow, ImpactMapSpec};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(create_impact_map))
}

/// One line of an impact-map stream (`Accept: application/x-ndjson`).
#[derive(Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
#[allow(dead_code)]
pub enum ImpactMapLine {
    /// One row of the grid (all nodes with the same v0); rows come in index order.
    Row(ImpactMapRow),
    /// The last line of a map that completed: the map without its rows.
    Summary(Box<ImpactMapResult>),
    /// The last line of a map that failed midway.
    Error(StreamError),
}

/// Compute impact states over a grid of initial states.
///
/// Integrates from every grid node `(x0, v0)` (method `direct`) and classifies the motion
/// and impact state reached, or (method `cell-mapping`) maps every cell over a few periods
/// and finds the attractors and their basins by Hsu's simple cell mapping. Answers one JSON
/// document by default; with `Accept: image/svg+xml` the coloured grid; with
/// `Accept: application/x-ndjson` the rows stream as they are done (`row` lines in order,
/// then a `summary` line, or an `error` line if it fails midway). Disconnecting stops the
/// computation.
#[utoipa::path(
    post,
    path = "/v1/impact-maps",
    tag = "impact-maps",
    request_body(content = ImpactMapSpec, content_type = "application/json"),
    responses(
        (status = 200, description = "The map: one JSON document, or NDJSON lines when asked for with Accept.",
            content(
                (ImpactMapResult = "application/json"),
                (ImpactMapLine = "application/x-ndjson"),
                (String = "image/svg+xml"),
            )),
        (status = 400, description = "The body is not valid JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is over the size limit.", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The body is not declared as JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field has the wrong type, is unknown or is out of range, the request is over a limit (grid, work), or the integration failed; `errors` names the fields.", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "All job slots are busy (with Retry-After), the job ran past the time limit, or the service is shutting down.", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds after which to retry; sent when all job slots are busy."))),
    )
)]
async fn create_impact_map(
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(spec): ApiJson<ImpactMapSpec>,
) -> Result<Response, ApiError> {
    spec.validate(&state.config().limits)?;
    let format = negotiate(&headers, &[Format::Json, Format::Ndjson, Format::Svg]);
    // A row of nx nodes is about 32 bytes a node as JSON (and as figure cells).
    let row_bytes = spec.grid[0].saturating_mul(32).saturating_add(256);
    let whole = Estimate {
        work: spec.work(),
        memory_bytes: row_bytes.saturating_mul(spec.grid[1]),
    };
    match format {
        Format::Svg => {
            pipeline::svg(&state, "impact-map", whole, move |ctx| {
                let r = jobs::impact_map(
                    &spec,
                    ctx.limits,
                    ctx.pool,
                    ctx.cancel,
                    ctx.counters,
                    true,
                    |_| ControlFlow::Continue(()),
                )?;
                Ok(figures::impact_map(&r, &spec))
            })
            .await
        }
        Format::Ndjson => {
            let estimate = Estimate {
                work: whole.work,
                memory_bytes: row_bytes.saturating_mul(ndjson::BUFFER_LINES as u64),
            };
            pipeline::stream(
                &state,
                "impact-map",
                estimate,
                "summary",
                |_| Ok(()),
                move |ctx, (), lines| {
                    jobs::impact_map(
                        &spec,
                        ctx.limits,
                        ctx.pool,
                        ctx.cancel,
                        ctx.counters,
                        false,
                        |row| lines.send("row", row),
                    )
                },
            )
            .await
        }
        _ => {
            pipeline::json(&state, "impact-map", whole, move |ctx| {
                jobs::impact_map(
                    &spec,
                    ctx.limits,
                    ctx.pool,
                    ctx.cancel,
                    ctx.counters,
                    true,
                    |_| ControlFlow::Continue(()),
                )
            })
            .await
        }
    }
}
