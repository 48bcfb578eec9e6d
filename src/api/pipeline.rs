//! The one request pipeline every job kind goes through:
//!
//! 1. **parse** — `ApiJson<Spec>` (bad JSON → 400, wrong fields → 422);
//! 2. **check** — `Spec::validate`, cheap and on the async side, no physics (a bad request
//!    is a 422 even when the service is busy);
//! 3. **admit** — by capacity (`AppState::admit` with the job's `Estimate`), or 503;
//! 4. **prepare** and **run** — on the job's driver thread, its computations as tasks on
//!    the shared pool (e.g. a `gear_geometry` stiffness resolved once, then the points);
//! 5. **deliver** — one JSON document, one SVG figure, or an NDJSON stream whose job pauses
//!    when the client reads slowly.
//!
//! A panic anywhere in a job ends its response with a 500 problem, or its stream with an
//! `error` line, is logged, and leaves the service up. A new job kind is a spec type, its
//! job function in `jobs`, and a handler of a few lines calling the functions below.

use std::panic::AssertUnwindSafe;

use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Serialize;

use super::error::{ApiError, StreamError};
use super::figures;
use super::ndjson::{self, LineSender};
use super::state::{AppState, CancelOnDrop, Estimate, JobContext};
use crate::jobs::{Cancel, CancelReason, JobError};

/// The error a client sees for a job that ended with `e`.
pub(crate) fn job_error(e: JobError, cancel: &Cancel, stall_timeout_s: u64) -> ApiError {
    match (e, cancel.reason()) {
        (JobError::Cancelled, Some(CancelReason::Stalled)) => ApiError::Cancelled {
            detail: format!(
                "the client read nothing of its stream for {stall_timeout_s} s (the stall timeout); the job was cancelled"
            ),
        },
        (JobError::Cancelled, Some(CancelReason::Requested)) => ApiError::Cancelled {
            detail: "the job was cancelled on request".into(),
        },
        (e, _) => ApiError::from(e),
    }
}

/// Runs a job to its JSON document.
pub(crate) async fn json<T, F>(
    state: &AppState,
    kind: &'static str,
    estimate: Estimate,
    work: F,
) -> Result<Response, ApiError>
where
    T: Serialize + Send + 'static,
    F: FnOnce(&JobContext<'_>) -> Result<T, JobError> + Send + 'static,
{
    let value = run(state, kind, estimate, work).await?;
    Ok(Json(value).into_response())
}

/// Runs a job to its SVG figure.
pub(crate) async fn svg<F>(
    state: &AppState,
    kind: &'static str,
    estimate: Estimate,
    work: F,
) -> Result<Response, ApiError>
where
    F: FnOnce(&JobContext<'_>) -> Result<String, JobError> + Send + 'static,
{
    let svg = run(state, kind, estimate, work).await?;
    Ok(figures::svg_response(svg))
}

/// Runs a job to its value, cancelling it if the client goes away first.
pub(crate) async fn run<T, F>(
    state: &AppState,
    kind: &'static str,
    estimate: Estimate,
    work: F,
) -> Result<T, ApiError>
where
    T: Send + 'static,
    F: FnOnce(&JobContext<'_>) -> Result<T, JobError> + Send + 'static,
{
    let job = state.admit(kind, estimate)?;
    let cancel = job.cancel().clone();
    // Dropped with this future when the client goes away before the answer.
    let _cancel_on_drop = CancelOnDrop(cancel.clone());
    let result = job.run(work).await?;
    result.map_err(|e| job_error(e, &cancel, state.config().stall_timeout_s))
}

/// Starts a job whose output is an NDJSON stream. `prepare` runs first (on the pool, e.g.
/// resolving a geometry-derived stiffness) and is awaited, so that a request it rejects is
/// answered with a problem document instead of a stream; then `work` sends its lines
/// through the `LineSender` and returns its summary, sent as the last line (named
/// `done_tag`). An error or a panic ends the stream with an `error` line instead.
pub(crate) async fn stream<P, S, Prep, F>(
    state: &AppState,
    kind: &'static str,
    estimate: Estimate,
    done_tag: &'static str,
    prepare: Prep,
    work: F,
) -> Result<Response, ApiError>
where
    P: Send + 'static,
    S: Serialize,
    Prep: FnOnce(&JobContext<'_>) -> Result<P, JobError> + Send + 'static,
    F: FnOnce(&JobContext<'_>, P, &LineSender) -> Result<S, JobError> + Send + 'static,
{
    let job = state.admit(kind, estimate)?;
    let cancel = job.cancel().clone();
    let stall_timeout_s = state.config().stall_timeout_s;
    let (lines, body) = ndjson::channel(&job);
    let (ready_tx, ready_rx) = tokio::sync::oneshot::channel::<Result<(), JobError>>();
    // Runs on its own; the stream ends when the job drops `lines`.
    drop(job.spawn(move |ctx| {
        let prepared = std::panic::catch_unwind(AssertUnwindSafe(|| prepare(ctx)))
            .unwrap_or_else(|_| Err(JobError::Internal("the job failed unexpectedly".into())));
        let prepared = match prepared {
            Ok(p) => {
                let _ = ready_tx.send(Ok(()));
                p
            }
            Err(e) => {
                let _ = ready_tx.send(Err(e));
                return;
            }
        };
        let result = std::panic::catch_unwind(AssertUnwindSafe(|| work(ctx, prepared, &lines)))
            .unwrap_or_else(|_| {
                tracing::error!(kind, "a streaming job panicked");
                Err(JobError::Internal("the job failed unexpectedly".into()))
            });
        finish(&lines, result, done_tag, stall_timeout_s);
    }));
    // Until the stream is returned, a client that goes away drops `body`, cancelling the job.
    match ready_rx.await {
        Ok(Ok(())) => Ok(body.into_response()),
        Ok(Err(e)) => Err(job_error(e, &cancel, stall_timeout_s)),
        Err(_) => Err(ApiError::Internal("the job failed unexpectedly".into())),
    }
}

/// The last line of a stream: the summary, or the error (unless the client is gone).
fn finish<T: Serialize>(
    lines: &LineSender,
    result: Result<T, JobError>,
    done: &str,
    stall_timeout_s: u64,
) {
    match result {
        Ok(summary) => {
            let _ = lines.send_final(done, &summary);
        }
        Err(_) if lines.is_closed() => {}
        Err(e) => {
            if matches!(e, JobError::Internal(_)) {
                tracing::error!(error = %e, "a streaming job failed");
            }
            let problem = job_error(e, lines.cancel(), stall_timeout_s).problem();
            let _ = lines.send_final("error", &StreamError::from(problem));
        }
    }
}
