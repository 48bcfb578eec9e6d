//! `GET /metrics`: the service's metrics in the Prometheus text format (OpenMetrics 1.0,
//! which Prometheus scrapes natively). One registry per `AppState`, so tests that build
//! several services in one process see their own numbers.

use std::sync::atomic::{AtomicI64, AtomicU64, Ordering};
use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{exponential_buckets, Histogram};
use prometheus_client::registry::Registry;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::state::AppState;
use crate::jobs::CancelReason;

pub const OPENMETRICS: &str = "application/openmetrics-text; version=1.0.0; charset=utf-8";

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct ReasonLabel {
    reason: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct KindLabel {
    kind: String,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq, EncodeLabelSet)]
struct RouteLabels {
    method: String,
    route: String,
    status: String,
}

/// The counters and gauges of one service. Gauges that describe the present (running and
/// queued jobs, paused streams, work totals) are set from the service's state at each scrape.
pub struct Metrics {
    registry: Registry,
    jobs_running: Gauge,
    jobs_queued: Gauge,
    jobs_admitted: Family<KindLabel, Counter>,
    jobs_rejected: Family<ReasonLabel, Counter>,
    jobs_cancelled: Family<ReasonLabel, Counter>,
    jobs_failed: Counter,
    tasks_completed: Counter<u64, AtomicU64>,
    trajectories: Counter<u64, AtomicU64>,
    periods: Counter<u64, AtomicU64>,
    streams_paused: Gauge<i64, AtomicI64>,
    stream_pauses: Counter,
    inflight_work: Gauge,
    inflight_memory: Gauge,
    requests: Family<RouteLabels, Histogram, fn() -> Histogram>,
}

fn latency_histogram() -> Histogram {
    // 1 ms … ~33 s.
    Histogram::new(exponential_buckets(0.001, 2.0, 16))
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics::new()
    }
}

impl Metrics {
    pub fn new() -> Self {
        let mut registry = Registry::with_prefix("geardyn");
        let m = Metrics {
            jobs_running: Gauge::default(),
            jobs_queued: Gauge::default(),
            jobs_admitted: Family::default(),
            jobs_rejected: Family::default(),
            jobs_cancelled: Family::default(),
            jobs_failed: Counter::default(),
            tasks_completed: Counter::default(),
            trajectories: Counter::default(),
            periods: Counter::default(),
            streams_paused: Gauge::default(),
            stream_pauses: Counter::default(),
            inflight_work: Gauge::default(),
            inflight_memory: Gauge::default(),
            requests: Family::new_with_constructor(latency_histogram as fn() -> Histogram),
            registry: Registry::default(),
        };
        registry.register(
            "jobs_running",
            "Jobs whose tasks have started and that have not finished",
            m.jobs_running.clone(),
        );
        registry.register(
            "jobs_queued",
            "Jobs admitted whose first task has not started yet",
            m.jobs_queued.clone(),
        );
        registry.register(
            "jobs_admitted",
            "Jobs admitted, by kind",
            m.jobs_admitted.clone(),
        );
        registry.register(
            "jobs_rejected",
            "Jobs refused with 503, by the bound that was reached (jobs, work, memory, shutdown)",
            m.jobs_rejected.clone(),
        );
        registry.register(
            "jobs_cancelled",
            "Jobs cancelled, by reason (client_gone, stalled, time_limit, shutdown, failed, requested)",
            m.jobs_cancelled.clone(),
        );
        registry.register(
            "jobs_failed",
            "Jobs that ended with an error other than a cancellation",
            m.jobs_failed.clone(),
        );
        registry.register(
            "tasks_completed",
            "Tasks run on the compute pool",
            m.tasks_completed.clone(),
        );
        registry.register(
            "trajectories",
            "Trajectories completed (simulations, sweep points, impact-map nodes, cell images)",
            m.trajectories.clone(),
        );
        registry.register(
            "periods",
            "Mesh periods integrated by completed trajectories",
            m.periods.clone(),
        );
        registry.register(
            "streams_paused",
            "Streams whose client reads slower than the job computes (job paused by backpressure)",
            m.streams_paused.clone(),
        );
        registry.register(
            "stream_pauses",
            "Times a stream's job paused because its output buffer was full",
            m.stream_pauses.clone(),
        );
        registry.register(
            "inflight_work",
            "Work of the admitted jobs, trajectory-periods (bounded by --max-inflight-work)",
            m.inflight_work.clone(),
        );
        registry.register(
            "inflight_memory_bytes",
            "Estimated output memory of the admitted jobs (bounded by --max-inflight-memory-mb)",
            m.inflight_memory.clone(),
        );
        registry.register(
            "http_request_duration_seconds",
            "HTTP request latency to the response head, by method, route and status",
            m.requests.clone(),
        );
        Metrics { registry, ..m }
    }

    pub(crate) fn admitted(&self, kind: &str) {
        self.jobs_admitted
            .get_or_create(&KindLabel { kind: kind.into() })
            .inc();
    }

    pub(crate) fn rejected(&self, reason: &str) {
        self.jobs_rejected
            .get_or_create(&ReasonLabel {
                reason: reason.into(),
            })
            .inc();
    }

    pub(crate) fn cancelled(&self, reason: CancelReason) {
        self.jobs_cancelled
            .get_or_create(&ReasonLabel {
                reason: reason.label().into(),
            })
            .inc();
    }

    pub(crate) fn failed(&self) {
        self.jobs_failed.inc();
    }

    pub(crate) fn stream_paused(&self) {
        self.streams_paused.inc();
        self.stream_pauses.inc();
    }

    pub(crate) fn stream_resumed(&self) {
        self.streams_paused.dec();
    }

    fn observe_request(&self, method: &str, route: &str, status: u16, seconds: f64) {
        self.requests
            .get_or_create(&RouteLabels {
                method: method.into(),
                route: route.into(),
                status: status.to_string(),
            })
            .observe(seconds);
    }

    /// The text exposition, with the present-state gauges refreshed from `state`.
    fn render(&self, state: &AppState) -> String {
        let usage = state.usage();
        self.jobs_running.set(usage.running as i64);
        self.jobs_queued.set(usage.queued as i64);
        self.inflight_work.set(usage.work as i64);
        self.inflight_memory.set(usage.memory_bytes as i64);
        let c = state.counters();
        let sync = |counter: &Counter<u64, AtomicU64>, total: u64| {
            let now = counter.get();
            if total > now {
                counter.inc_by(total - now);
            }
        };
        sync(&self.trajectories, c.trajectories.load(Ordering::Relaxed));
        sync(&self.periods, c.periods.load(Ordering::Relaxed));
        sync(&self.tasks_completed, c.tasks.load(Ordering::Relaxed));
        let mut out = String::new();
        let _ = prometheus_client::encoding::text::encode(&mut out, &self.registry);
        out
    }
}

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(metrics))
}

/// The service's metrics.
///
/// Prometheus text exposition (OpenMetrics 1.0): jobs running, queued, admitted (by kind),
/// rejected (by the bound reached), cancelled (by reason: `client_gone`, `stalled`,
/// `time_limit`, `shutdown`, `failed`, `requested`) and failed; tasks completed on the pool;
/// trajectories and mesh periods computed; streams paused by backpressure; in-flight work and
/// memory; HTTP request latency histograms by method, route and status. All names start with
/// `geardyn_`.
#[utoipa::path(
    get,
    path = "/metrics",
    tag = "service",
    responses((status = 200, description = "The metrics in the Prometheus / OpenMetrics text format.",
        content_type = "application/openmetrics-text", body = String))
)]
async fn metrics(State(state): State<AppState>) -> Response {
    let text = state.metrics().render(&state);
    let mut res = text.into_response();
    res.headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(OPENMETRICS));
    res
}

/// Middleware: observes the latency of every request (to its response head) by route
/// template (`/v1/sweeps`, not the raw path, so that unknown paths do not grow the label set).
pub async fn track_latency(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let started = Instant::now();
    let method = req.method().to_string();
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map(|p| p.as_str().to_string())
        .unwrap_or_else(|| "unmatched".to_string());
    let res = next.run(req).await;
    state.metrics().observe_request(
        &method,
        &route,
        res.status().as_u16(),
        started.elapsed().as_secs_f64(),
    );
    res
}
