//! `POST /v1/sweeps`: a bifurcation sweep, streamed as NDJSON.

use std::ops::ControlFlow;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::error::{ApiError, Problem, StreamError};
use super::figures;
use super::json::ApiJson;
use super::ndjson;
use super::negotiate::{negotiate, Format};
use super::state::{AppState, CancelOnDrop};
use crate::jobs::{
    self, AttractorSweepPoint, AttractorSweepSummary, JobError, SweepPoint, SweepSpec, SweepSummary,
};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(create_sweep))
}

/// One line of a sweep stream (the schema of each line; the stream itself is NDJSON).
#[derive(Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
#[allow(dead_code)]
pub enum SweepLine {
    /// One computed point; points come in index order.
    Point(SweepPoint),
    /// The last line of a sweep that completed.
    Done(SweepSummary),
    /// The last line of a sweep that failed midway (time limit, shutdown, integration).
    Error(StreamError),
}

/// One line of a sweep with `attractors` (NDJSON).
#[derive(Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
#[allow(dead_code)]
pub enum AttractorSweepLine {
    /// The attractors at one parameter value, with persistent ids, born and lost.
    Attractors(AttractorSweepPoint),
    /// The last line of a sweep that completed.
    Done(AttractorSweepSummary),
    /// The last line of a sweep that failed midway.
    Error(StreamError),
}

/// Run a bifurcation sweep of one parameter.
///
/// Streams `application/x-ndjson`: one `point` line per parameter value in index order, each
/// written as soon as it and all before it are computed, then a `done` line; a sweep that
/// fails midway ends with an `error` line instead. Points are computed in parallel (or in
/// sequence with `continuation: true`); the numbers do not depend on the thread count.
/// Invalid requests are answered before streaming starts, with a problem document.
/// Disconnecting stops the computation. With `attractors`, each value's line is an
/// `attractors` line instead (every attractor with a persistent id and its basin fraction,
/// plus the ids born and lost), and the SVG shows stacked basin fractions and the
/// bifurcation diagram coloured by attractor id.
#[utoipa::path(
    post,
    path = "/v1/sweeps",
    tag = "sweeps",
    request_body(content = SweepSpec, content_type = "application/json"),
    responses(
        (status = 200, description = "The sweep, one JSON object per line; with `Accept: image/svg+xml` the bifurcation diagram (Poincaré x against the parameter, coloured by impact state) once every point is computed.",
            content(
                (SweepLine = "application/x-ndjson"),
                (AttractorSweepLine = "application/x-ndjson"),
                (String = "image/svg+xml"),
            )),
        (status = 400, description = "The body is not valid JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is over the size limit.", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The body is not declared as JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field has the wrong type, is unknown or is out of range, or the request is over a limit; `errors` names the fields.", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "All job slots are busy (with Retry-After) or the service is shutting down.", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds after which to retry; sent when all job slots are busy."))),
    )
)]
async fn create_sweep(
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(spec): ApiJson<SweepSpec>,
) -> Result<Response, ApiError> {
    spec.validate(&state.config().limits)?;
    let format = negotiate(&headers, &[Format::Ndjson, Format::Svg]);
    let job = state.admit()?;
    if let Some(options) = spec.attractors.clone() {
        return attractor_sweep(job, spec, options, format).await;
    }
    if format == Format::Svg {
        let _cancel_on_drop = CancelOnDrop(job.cancel().clone());
        let svg = job
            .run(move |ctx| {
                let mut points = Vec::new();
                jobs::sweep(&spec, ctx.limits, ctx.pool, ctx.cancel, ctx.counters, |p| {
                    points.push(p);
                    ControlFlow::Continue(())
                })
                .map(|_| figures::sweep(spec.parameter, &points))
            })
            .await??;
        return Ok(figures::svg_response(svg));
    }
    let (lines, body) = ndjson::channel(job.cancel());
    // Runs on its own; the stream ends when the job drops `lines`.
    drop(job.spawn(move |ctx| {
        let result = jobs::sweep(&spec, ctx.limits, ctx.pool, ctx.cancel, ctx.counters, |p| {
            lines.send("point", &p)
        });
        finish(&lines, result, "done");
    }));
    Ok(body.into_response())
}

/// A sweep with attractors: NDJSON `attractors` lines, or the figure.
async fn attractor_sweep(
    job: super::state::Job,
    spec: SweepSpec,
    options: jobs::AttractorOptions,
    format: Format,
) -> Result<Response, ApiError> {
    if format == Format::Svg {
        let _cancel_on_drop = CancelOnDrop(job.cancel().clone());
        let svg = job
            .run(move |ctx| {
                let mut points = Vec::new();
                jobs::attractor_sweep(
                    &spec,
                    &options,
                    ctx.limits,
                    ctx.pool,
                    ctx.cancel,
                    ctx.counters,
                    |p| {
                        points.push(p);
                        ControlFlow::Continue(())
                    },
                )
                .map(|_| {
                    super::attractors::sweep_figure(
                        &figures::parameter_name(spec.parameter),
                        &points,
                    )
                })
            })
            .await??;
        return Ok(figures::svg_response(svg));
    }
    let (lines, body) = ndjson::channel(job.cancel());
    drop(job.spawn(move |ctx| {
        let result = jobs::attractor_sweep(
            &spec,
            &options,
            ctx.limits,
            ctx.pool,
            ctx.cancel,
            ctx.counters,
            |p| lines.send("attractors", &p),
        );
        finish(&lines, result, "done");
    }));
    Ok(body.into_response())
}

/// The last line of a stream: the summary, or the error (unless the client is gone).
pub(super) fn finish<T: Serialize>(
    lines: &ndjson::LineSender,
    result: Result<T, JobError>,
    done: &str,
) {
    match result {
        Ok(summary) => {
            let _ = lines.send_final(done, &summary);
        }
        Err(_) if lines.is_closed() => {}
        Err(e) => {
            let _ = lines.send_final("error", &StreamError::from(ApiError::from(e).problem()));
        }
    }
}
