//! `POST /v1/parameter-maps`: motion over a grid of two parameters.

use std::ops::ControlFlow;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::error::{ApiError, Problem, StreamError};
use super::figures::{parameter_name, svg_response};
use super::json::ApiJson;
use super::ndjson;
use super::negotiate::{negotiate, Format};
use super::pipeline;
use super::state::{AppState, Estimate};
use crate::analysis::{Motion, CHAOS_THRESHOLD};
use crate::figures::parameter_map::parameter_map_svg;
use crate::figures::IMPACT_STATES;
use crate::jobs::{
    self, MapFigure, ParameterMapResult, ParameterMapRow, ParameterMapSpec, ParameterMapSummary,
};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(create_parameter_map))
}

/// One line of a parameter-map stream (`Accept: application/x-ndjson`).
#[derive(Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
#[allow(dead_code)]
pub enum ParameterMapLine {
    /// One row (all x values at one y value); rows come in index order.
    Row(ParameterMapRow),
    /// The last line of a map that completed.
    Done(Box<ParameterMapSummary>),
    /// The last line of a map that failed midway.
    Error(StreamError),
}

/// Compute a two-parameter regime map.
///
/// Runs one trajectory at every node of a grid over `x_parameter` × `y_parameter` (from
/// `initial`, or along x from the neighbour's final state with `continuation`) and
/// classifies it: motion, period, impact state, largest Lyapunov exponent. Answers one JSON
/// document by default; with `Accept: application/x-ndjson` the rows stream in order as
/// they are done (`row` lines, then `done`, or `error` if it fails midway); with
/// `Accept: image/svg+xml` a heat map of `figure` (period, impact, lyapunov, or with
/// `attractors` the number of coexisting attractors). With `attractors` every node searches
/// a box of initial states (as `POST /v1/attractors`) and counts its attractors. The exact
/// solver is the default where the stiffness allows. Disconnecting stops the computation.
#[utoipa::path(
    post,
    path = "/v1/parameter-maps",
    tag = "parameter-maps",
    request_body(content = ParameterMapSpec, content_type = "application/json"),
    responses(
        (status = 200, description = "The map: one JSON document, NDJSON rows, or an SVG heat map, by Accept.",
            content(
                (ParameterMapResult = "application/json"),
                (ParameterMapLine = "application/x-ndjson"),
                (String = "image/svg+xml"),
            )),
        (status = 400, description = "The body is not valid JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is over the size limit.", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The body is not declared as JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field has the wrong type, is unknown or is out of range, the request is over a limit (nodes, work), or the integration failed; `errors` names the fields.", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "All job slots are busy (with Retry-After), the job ran past the time limit, or the service is shutting down.", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds after which to retry; sent when all job slots are busy."))),
    )
)]
async fn create_parameter_map(
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(spec): ApiJson<ParameterMapSpec>,
) -> Result<Response, ApiError> {
    spec.validate(&state.config().limits)?;
    let format = negotiate(&headers, &[Format::Json, Format::Ndjson, Format::Svg]);
    let [nx, ny] = [spec.x_parameter.points, spec.y_parameter.points];
    let row_bytes = nx.saturating_mul(96).saturating_add(256);
    let per_node = match &spec.attractors {
        Some(a) => a.work(&spec.run_settings()),
        None => spec.run_settings().periods(),
    };
    let whole = Estimate {
        work: nx.saturating_mul(ny).saturating_mul(per_node),
        memory_bytes: row_bytes.saturating_mul(ny),
    };
    if format == Format::Ndjson {
        let estimate = Estimate {
            work: whole.work,
            memory_bytes: row_bytes.saturating_mul(ndjson::BUFFER_LINES as u64),
        };
        return pipeline::stream(
            &state,
            "parameter-map",
            estimate,
            "done",
            |_| Ok(()),
            move |ctx, (), lines| {
                jobs::parameter_map(
                    &spec,
                    ctx.limits,
                    ctx.pool,
                    ctx.cancel,
                    ctx.counters,
                    false,
                    |row| lines.send("row", row),
                )
                .map(|r| r.summary)
            },
        )
        .await;
    }
    let what = spec.figure;
    let caption = map_caption(&spec);
    let result = pipeline::run(&state, "parameter-map", whole, move |ctx| {
        jobs::parameter_map(
            &spec,
            ctx.limits,
            ctx.pool,
            ctx.cancel,
            ctx.counters,
            true,
            |_| ControlFlow::Continue(()),
        )
    })
    .await?;
    if format == Format::Svg {
        return Ok(svg_response(figure(&result, what, &caption)));
    }
    Ok(Json(result).into_response())
}

/// Bands of the Lyapunov figure (upper ends; the last is open).
const LYAPUNOV_BANDS: [(f64, &str); 4] = [
    (-0.05, "λ < −0.05"),
    (-0.01, "−0.05 ≤ λ < −0.01"),
    (CHAOS_THRESHOLD, "−0.01 ≤ λ ≤ 0.005"),
    (f64::INFINITY, "λ > 0.005 (chaos)"),
];

/// The model's parameters with both axes' ranges, for the figure's caption.
pub(crate) fn map_caption(spec: &ParameterMapSpec) -> String {
    let (x, y) = (&spec.x_parameter, &spec.y_parameter);
    let (xn, yn) = (parameter_name(x.parameter), parameter_name(y.parameter));
    super::figures::model_caption_swept(
        &spec.model,
        &spec.solver,
        &[
            (xn.as_str(), x.start, x.stop),
            (yn.as_str(), y.start, y.stop),
        ],
    )
}

/// The heat map of a parameter map.
pub fn figure(r: &ParameterMapResult, what: MapFigure, caption: &str) -> String {
    let nodes = r.rows.iter().flat_map(|row| {
        (0..row.motion.len()).map(move |i| (row.motion[i], row.impact[i], row.lyapunov_exponent[i]))
    });
    let counts = r.rows.iter().flat_map(|row| {
        let n = row.motion.len();
        (0..n).map(move |i| row.attractor_count.as_ref().and_then(|c| c.get(i).copied()))
    });
    let (cells, legend, title): (Vec<usize>, Vec<String>, &str) = match what {
        MapFigure::Period => {
            // period 1 … 8, longer periods, chaotic, aperiodic, unbounded.
            let mut legend: Vec<String> = (1..=8).map(|p| format!("period {p}")).collect();
            legend.extend(["period > 8", "chaotic", "aperiodic", "unbounded"].map(String::from));
            let cells = nodes
                .map(|(m, _, _)| match m {
                    Motion::Periodic { period } => (period as usize).clamp(1, 9) - 1,
                    Motion::Chaotic => 9,
                    Motion::Aperiodic => 10,
                    Motion::Unbounded => 11,
                })
                .collect();
            (cells, legend, "period")
        }
        MapFigure::Impact => {
            let mut legend: Vec<String> = IMPACT_STATES.iter().map(|s| s.to_string()).collect();
            legend.push("unbounded".into());
            let cells = nodes
                .map(|(_, s, _)| {
                    s.and_then(|s| IMPACT_STATES.iter().position(|n| *n == s.as_str()))
                        .unwrap_or(IMPACT_STATES.len())
                })
                .collect();
            (cells, legend, "impact state")
        }
        MapFigure::Lyapunov => {
            let mut legend: Vec<String> = LYAPUNOV_BANDS.iter().map(|b| b.1.to_string()).collect();
            legend.push("unbounded".into());
            let cells = nodes
                .map(|(_, _, l)| match l {
                    Some(l) if l.is_finite() => LYAPUNOV_BANDS
                        .iter()
                        .position(|b| l < b.0 || (b.0 == CHAOS_THRESHOLD && l <= b.0))
                        .unwrap_or(LYAPUNOV_BANDS.len() - 1),
                    _ => LYAPUNOV_BANDS.len(),
                })
                .collect();
            (cells, legend, "largest Lyapunov exponent")
        }
        MapFigure::Attractors => {
            // 0 (every run escaped), 1, 2, …, 5, more than 5.
            let mut legend: Vec<String> = (0..=5)
                .map(|n| match n {
                    1 => "1 attractor".to_string(),
                    n => format!("{n} attractors"),
                })
                .collect();
            legend.push("more than 5".into());
            let cells = counts
                .map(|c| c.map_or(legend.len(), |c| (c as usize).min(6)))
                .collect();
            (cells, legend, "coexisting attractors")
        }
    };
    let legend: Vec<&str> = legend.iter().map(String::as_str).collect();
    // A physical axis (speed, torque) is labelled with its quantity and unit.
    let axis = |p: crate::jobs::SweepParameter| {
        if p.is_physical_parameter() {
            crate::jobs::physical::axis_label(p).to_owned()
        } else {
            parameter_name(p)
        }
    };
    parameter_map_svg(
        &axis(r.x_parameter),
        &axis(r.y_parameter),
        &r.summary.x_values,
        &r.summary.y_values,
        &cells,
        &legend,
        title,
        caption,
    )
}
