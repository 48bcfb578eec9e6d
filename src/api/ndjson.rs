//! A small NDJSON responder: the compute side sends lines into a bounded channel, the
//! response body is a stream of those lines, and each is written as soon as it is ready.
//! Dropping the body (the client went away) cancels the job.

use std::convert::Infallible;
use std::ops::ControlFlow;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::body::Body;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use bytes::Bytes;
use futures_util::Stream;
use serde::Serialize;
use tokio::sync::mpsc;

use super::state::{AppState, CancelOnDrop, Job};
use crate::jobs::{Cancel, CancelReason};

pub const NDJSON: &str = "application/x-ndjson";

/// Lines buffered between a job and the socket: the job's bounded output buffer. When the
/// client reads slower than the job computes, the job's driver waits on it and submits no
/// more tasks (the job pauses); pool threads never wait on a client.
pub const BUFFER_LINES: usize = 64;

/// A line `{"type": kind, ...fields of value}` with its newline. `value` must serialize to a
/// JSON object.
pub fn line(kind: &str, value: &impl Serialize) -> Bytes {
    let body = serde_json::to_vec(value).unwrap_or_else(|_| b"{}".to_vec());
    let mut out = Vec::with_capacity(body.len() + kind.len() + 12);
    out.extend_from_slice(b"{\"type\":");
    serde_json::to_writer(&mut out, kind).unwrap_or_default();
    match body.as_slice() {
        [b'{', b'}'] | [] => out.push(b'}'),
        [b'{', rest @ ..] => {
            out.push(b',');
            out.extend_from_slice(rest);
        }
        _ => out.push(b'}'),
    }
    out.push(b'\n');
    Bytes::from(out)
}

/// The job side of a stream; used on the job's driver thread, never on the runtime.
pub struct LineSender {
    tx: mpsc::Sender<Bytes>,
    cancel: Cancel,
    stall_timeout: Duration,
    runtime: tokio::runtime::Handle,
    state: AppState,
}

/// How often a job waiting on a full buffer checks whether it was cancelled meanwhile.
const CANCEL_CHECK: Duration = Duration::from_millis(50);

impl LineSender {
    /// Sends one line; `Break` when the client has gone, the job was cancelled, or the
    /// client read nothing for the stall timeout (the job is then cancelled as stalled).
    pub fn send(&self, kind: &str, value: &impl Serialize) -> ControlFlow<()> {
        self.send_line(line(kind, value))
    }

    /// Sends one line already serialized.
    pub fn send_line(&self, bytes: Bytes) -> ControlFlow<()> {
        let bytes = match self.tx.try_send(bytes) {
            Ok(()) => return ControlFlow::Continue(()),
            Err(mpsc::error::TrySendError::Closed(_)) => return ControlFlow::Break(()),
            Err(mpsc::error::TrySendError::Full(b)) => b,
        };
        // The buffer is full: the job pauses here until the client reads.
        let metrics = self.state.metrics();
        metrics.stream_paused();
        let waited = Instant::now();
        let flow = self.runtime.block_on(async {
            let mut bytes = Some(bytes);
            loop {
                let permit = tokio::time::timeout(CANCEL_CHECK, self.tx.reserve()).await;
                match permit {
                    Ok(Ok(permit)) => {
                        permit.send(bytes.take().unwrap_or_default());
                        return ControlFlow::Continue(());
                    }
                    Ok(Err(_)) => return ControlFlow::Break(()),
                    Err(_) if self.cancel.is_cancelled() => return ControlFlow::Break(()),
                    Err(_) if waited.elapsed() >= self.stall_timeout => {
                        self.cancel.cancel_for(CancelReason::Stalled);
                        tracing::warn!(
                            stall_timeout_s = self.stall_timeout.as_secs(),
                            "the client read nothing for the stall timeout; its job is cancelled"
                        );
                        return ControlFlow::Break(());
                    }
                    Err(_) => {}
                }
            }
        });
        metrics.stream_resumed();
        flow
    }

    /// Sends the last line of a stream, even when the job was cancelled (so that the
    /// client learns why it ended); gives up after a second if the client does not read.
    pub fn send_final(&self, kind: &str, value: &impl Serialize) -> ControlFlow<()> {
        let bytes = line(kind, value);
        self.runtime.block_on(async {
            match tokio::time::timeout(Duration::from_secs(1), self.tx.send(bytes)).await {
                Ok(Ok(())) => ControlFlow::Continue(()),
                _ => ControlFlow::Break(()),
            }
        })
    }

    /// Whether the reading side (the response body) is gone.
    pub fn is_closed(&self) -> bool {
        self.tx.is_closed()
    }

    /// The job's control block.
    pub fn cancel(&self) -> &Cancel {
        &self.cancel
    }
}

/// The response side of a stream: an `application/x-ndjson` body.
pub struct NdjsonStream {
    rx: mpsc::Receiver<Bytes>,
    _cancel: CancelOnDrop,
}

/// A connected pair for one job. Called on the runtime (by a handler).
pub(crate) fn channel(job: &Job) -> (LineSender, NdjsonStream) {
    let (tx, rx) = mpsc::channel(BUFFER_LINES);
    let cancel = job.cancel().clone();
    (
        LineSender {
            tx,
            cancel: cancel.clone(),
            stall_timeout: job.stall_timeout(),
            runtime: tokio::runtime::Handle::current(),
            state: job.state().clone(),
        },
        NdjsonStream {
            rx,
            _cancel: CancelOnDrop(cancel),
        },
    )
}

impl Stream for NdjsonStream {
    type Item = Result<Bytes, Infallible>;
    fn poll_next(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<Self::Item>> {
        self.rx.poll_recv(cx).map(|line| line.map(Ok))
    }
}

impl IntoResponse for NdjsonStream {
    fn into_response(self) -> Response {
        let mut res = Body::from_stream(self).into_response();
        let h = res.headers_mut();
        h.insert(header::CONTENT_TYPE, HeaderValue::from_static(NDJSON));
        h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
        // Tells buffering reverse proxies (nginx) to pass lines through as they come.
        h.insert("x-accel-buffering", HeaderValue::from_static("no"));
        res
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_tagged_objects() {
        #[derive(Serialize)]
        struct P {
            a: u32,
        }
        #[derive(Serialize)]
        struct E {}
        assert_eq!(
            &line("point", &P { a: 1 })[..],
            b"{\"type\":\"point\",\"a\":1}\n"
        );
        assert_eq!(&line("done", &E {})[..], b"{\"type\":\"done\"}\n");
    }
}
