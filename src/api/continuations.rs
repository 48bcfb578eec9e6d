//! `POST /v1/continuations`: numerical continuation of periodic orbits, streamed as NDJSON.

use std::ops::ControlFlow;

use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::error::{ApiError, Problem, StreamError};
use super::json::ApiJson;
use super::ndjson;
use super::negotiate::{negotiate, Format};
use super::pipeline;
use super::state::{AppState, Estimate};
use crate::continuation::{
    parameter_name, Bifurcation, BranchEnd, BranchPoint, CurveKind, CurvePoint, Line,
};
use crate::figures::continuation::{
    continuation_svg, curves_svg, FigureBranch, FigureCurve, FigureMarker,
};
use crate::jobs::{self, ContinuationSpec, ContinuationSummary};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(create_continuation))
}

/// One line of a continuation stream (the schema of each line; the stream is NDJSON).
#[derive(Serialize, ToSchema)]
#[serde(tag = "type", rename_all = "kebab-case")]
#[allow(dead_code)]
pub enum ContinuationLine {
    /// One point of a branch.
    Point(BranchPoint),
    /// A located bifurcation.
    Bifurcation(Bifurcation),
    /// The end of a branch or a curve, with the reason.
    BranchEnd(BranchEnd),
    /// One point of a two-parameter curve.
    CurvePoint(CurvePoint),
    /// The last line of a continuation that completed.
    Done(Box<ContinuationSummary>),
    /// The last line of a continuation that failed midway.
    Error(StreamError),
}

/// Follow a periodic orbit (and its bifurcations) in one or two parameters.
///
/// Pseudo-arclength continuation of the fixed points of the p-th iterate of the Poincaré
/// map, with the exact monodromy matrix; stable and unstable orbits alike. Streams
/// `application/x-ndjson`: `point` lines, a `bifurcation` line where a period doubling,
/// fold or grazing is located, `branch-end` lines, `curve-point` lines with `curve`, and a
/// final `done` line (or `error`). Invalid requests are answered before streaming starts.
/// Disconnecting stops the computation.
#[utoipa::path(
    post,
    path = "/v1/continuations",
    tag = "continuations",
    request_body(content = ContinuationSpec, content_type = "application/json"),
    responses(
        (status = 200, description = "The continuation, one JSON object per line; with `Accept: image/svg+xml` the branches (Poincaré x against the parameter, stable solid, unstable dashed, bifurcations marked) or, with `curve`, the curves in the plane of both parameters.",
            content(
                (ContinuationLine = "application/x-ndjson"),
                (String = "image/svg+xml"),
            )),
        (status = 400, description = "The body is not valid JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "The body is over the size limit.", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "The body is not declared as JSON.", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A field has the wrong type, is unknown or is out of range, the request is over a limit, or no orbit was found at `start`; `errors` names the fields.", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "All job slots are busy (with Retry-After), the job ran past the time limit, or the service is shutting down.", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds after which to retry; sent when all job slots are busy."))),
    )
)]
async fn create_continuation(
    State(state): State<AppState>,
    headers: HeaderMap,
    ApiJson(spec): ApiJson<ContinuationSpec>,
) -> Result<Response, ApiError> {
    spec.validate(&state.config().limits)?;
    let format = negotiate(&headers, &[Format::Ndjson, Format::Svg]);
    if format == Format::Svg {
        // The figure is drawn from every line, kept until the end (~1 kB a point).
        let estimate = Estimate {
            work: spec.work(),
            memory_bytes: spec.max_points.saturating_mul(1024),
        };
        return pipeline::svg(&state, "continuation", estimate, move |ctx| {
            let mut lines = Vec::new();
            jobs::continuation(&spec, ctx.limits, ctx.pool, ctx.cancel, ctx.counters, |l| {
                lines.push(l);
                ControlFlow::Continue(())
            })?;
            Ok(figure(&spec, &lines))
        })
        .await;
    }
    let estimate = Estimate {
        work: spec.work(),
        memory_bytes: (ndjson::BUFFER_LINES as u64) * 4096,
    };
    // The start orbit is found before the stream begins: a start that is not a periodic
    // orbit is a 422 problem, not an error line in a 200 stream.
    let start_spec = spec.clone();
    pipeline::stream(
        &state,
        "continuation",
        estimate,
        "done",
        move |ctx| {
            jobs::continuation_start(&start_spec, ctx.limits, ctx.pool, ctx.cancel, ctx.counters)
        },
        move |ctx, (initial, period), lines| {
            let start = jobs::ContinuationStart::Orbit(initial, period);
            jobs::continuation_from(
                &spec,
                ctx.limits,
                start,
                ctx.pool,
                ctx.cancel,
                ctx.counters,
                |l, _| send(lines, &l),
            )
        },
    )
    .await
}

fn send(lines: &ndjson::LineSender, l: &Line) -> ControlFlow<()> {
    match l {
        Line::Point(p) => lines.send(l.kind(), p),
        Line::Bifurcation(b) => lines.send(l.kind(), b),
        Line::BranchEnd(e) => lines.send(l.kind(), e),
        Line::CurvePoint(c) => lines.send(l.kind(), c),
    }
}

/// The figure of a finished continuation (adapts the lines to `crate::figures`).
pub(crate) fn figure(spec: &ContinuationSpec, lines: &[Line]) -> String {
    let short = |kind: &str| {
        kind.split('+')
            .map(|k| match k {
                "period-doubling" => "PD",
                "fold" => "F",
                "grazing" => "G",
                "neimark-sacker" => "NS",
                other => other,
            })
            .collect::<Vec<_>>()
            .join("+")
    };
    let caption = super::figures::model_caption(
        &spec.model,
        &spec.solver,
        Some((
            parameter_name(spec.parameter).as_str(),
            spec.start,
            spec.stop,
        )),
    );
    if let Some(curve) = spec.curve {
        let mut curves: Vec<(&str, Vec<[f64; 2]>)> = Vec::new();
        let mut labels = Vec::new();
        let (p1, p2) = (
            parameter_name(spec.parameter),
            parameter_name(curve.parameter),
        );
        for l in lines {
            match l {
                Line::CurvePoint(c) => {
                    let id = c.curve as usize;
                    if curves.len() <= id {
                        curves.resize(id + 1, ("", Vec::new()));
                    }
                    curves[id].0 = match c.kind {
                        CurveKind::PeriodDoubling => "period doubling",
                        CurveKind::Fold => "fold",
                        CurveKind::Grazing => "grazing",
                    };
                    curves[id].1.push([c.values[&p1], c.values[&p2]]);
                }
                Line::Bifurcation(b) => {
                    if let Some(v) = &b.values {
                        labels.push(([v[&p1], v[&p2]], short(&b.kind)));
                    }
                }
                _ => {}
            }
        }
        let markers: Vec<FigureMarker> = labels
            .iter()
            .map(|(at, label)| FigureMarker { at: *at, label })
            .collect();
        let curves: Vec<FigureCurve> = curves
            .iter()
            .map(|(name, points)| FigureCurve { name, points })
            .collect();
        return curves_svg(
            &axis_name(spec.parameter),
            &axis_name(curve.parameter),
            &curves,
            &markers,
            &caption,
        );
    }
    struct Acc {
        period: u32,
        values: Vec<f64>,
        x: Vec<Vec<f64>>,
        stable: Vec<bool>,
    }
    let mut branches: Vec<Acc> = Vec::new();
    let mut labels = Vec::new();
    for l in lines {
        match l {
            Line::Point(p) => {
                let id = p.branch as usize;
                while branches.len() <= id {
                    branches.push(Acc {
                        period: p.period,
                        values: Vec::new(),
                        x: Vec::new(),
                        stable: Vec::new(),
                    });
                }
                let b = &mut branches[id];
                b.period = p.period;
                b.values.push(p.value);
                b.x.push(p.poincare.iter().map(|q| q[0]).collect());
                b.stable.push(p.stable);
            }
            Line::Bifurcation(b) => {
                if let Some(q) = b.poincare.first() {
                    labels.push(([b.value, q[0]], short(&b.kind)));
                }
            }
            _ => {}
        }
    }
    let fb: Vec<FigureBranch> = branches
        .iter()
        .map(|b| FigureBranch {
            period: b.period,
            values: &b.values,
            x: &b.x,
            stable: &b.stable,
        })
        .collect();
    let markers: Vec<FigureMarker> = labels
        .iter()
        .map(|(at, label)| FigureMarker { at: *at, label })
        .collect();
    continuation_svg(&axis_name(spec.parameter), &fb, &markers, &caption)
}

/// The figure's name of a continued parameter: a physical one (speed, torque) with its
/// quantity and unit.
fn axis_name(p: crate::jobs::SweepParameter) -> String {
    if p.is_physical_parameter() {
        crate::jobs::physical::axis_label(p).to_owned()
    } else {
        parameter_name(p)
    }
}
