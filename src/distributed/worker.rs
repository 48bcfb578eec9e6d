//! `geardyn worker`: pulls tasks from the shared durable consumer, computes them on its own
//! rayon pool, publishes the results on the dispatch's subject and acks.
//!
//! It holds at most `threads` tasks unacked (one fetch per free thread), sends progress
//! acks while a task computes (so only a dead worker's task waits `ack_wait` for
//! redelivery), and listens on `CANCEL_SUBJECT`: a cancelled dispatch's running tasks stop
//! at their next check (between periods, between indices) and its queued ones are acked and
//! skipped. A result is published before its task is acked: a worker killed between the two
//! leads to a duplicate result, which the server drops.
//!
//! Before computing a task it checks that the task's server run is live (its key is in
//! `RUNS_BUCKET`; the answer is cached for `RUN_CHECK_CACHE`): the tasks of a server that
//! died and never came back are acked and dropped, not computed for no one. Then it sends
//! a start notice on the dispatch's result subject (the server keeps only a few tasks of a
//! job queued and not started, see `server`), and computes.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use async_nats::jetstream::{self, kv, AckKind};
use futures_util::StreamExt;

use super::server::ensure_queue;
use super::wire::{decode, encode, PreparedTask, ResultHeader, TaskHeader, TaskWork, WireError};
use super::{CANCEL_SUBJECT, RESULT_SUBJECT_PREFIX, RUNS_BUCKET};
use crate::jobs::{run_task, Cancel, CancelReason, JobError, WorkCounters};

/// How a worker runs.
#[derive(Debug, Clone)]
pub struct WorkerOptions {
    pub url: String,
    /// Compute threads, and so tasks held at once; 0 = one per core.
    pub threads: usize,
    /// The consumer's ack wait, if this worker creates it.
    pub ack_wait: Duration,
    /// Where to answer `GET /healthz` (200 while connected to NATS, else 503), for
    /// `geardyn healthcheck` as a container probe; None = no listener.
    pub health_addr: Option<String>,
    /// On shutdown, how long the tasks in hand may take to finish; those still running
    /// then are handed back (nak: redelivered at once to another worker).
    pub shutdown_grace: Duration,
}

/// `GET /healthz` of a worker: 200 while its NATS connection is up.
async fn serve_health(addr: &str, client: async_nats::Client) -> Result<(), String> {
    use axum::http::StatusCode;
    let listener = tokio::net::TcpListener::bind(addr)
        .await
        .map_err(|e| format!("cannot listen on {addr}: {e}"))?;
    let app = axum::Router::new().route(
        "/healthz",
        axum::routing::get(move || {
            let client = client.clone();
            async move {
                if client.connection_state() == async_nats::connection::State::Connected {
                    (StatusCode::OK, "ok: connected to NATS")
                } else {
                    (StatusCode::SERVICE_UNAVAILABLE, "not connected to NATS")
                }
            }
        }),
    );
    tokio::spawn(async move {
        let _ = axum::serve(listener, app).await;
    });
    Ok(())
}

/// Counters of a worker's tasks (logged as they change).
#[derive(Debug, Default)]
pub struct WorkerCounters {
    pub tasks_done: AtomicU64,
    pub indices_done: AtomicU64,
    pub tasks_cancelled: AtomicU64,
    pub tasks_skipped: AtomicU64,
    /// Tasks handed back (nak) because the worker was stopping.
    pub tasks_returned: AtomicU64,
}

/// A worker's shutdown, in two steps: `stopping` (take no new task, finish those in hand)
/// and `abandon` (the grace is over: hand back the tasks still running).
#[derive(Clone)]
struct Shutdown {
    stopping: tokio::sync::watch::Receiver<bool>,
    abandon: tokio::sync::watch::Receiver<bool>,
}

impl Shutdown {
    fn stopping(&self) -> bool {
        *self.stopping.borrow()
    }
}

/// The cancellation of each dispatch this worker has seen (tasks or a cancel message), and
/// of each server run that was retired (its dispatches are all cancelled).
#[derive(Default)]
struct Dispatches {
    by_id: Mutex<HashMap<String, Seen>>,
}

struct Seen {
    cancel: Cancel,
    /// The server run a dispatch belongs to (None for a run's own entry).
    run: Option<String>,
    at: Instant,
}

impl Dispatches {
    /// Dispatches not heard of for this long are forgotten.
    const KEEP: Duration = Duration::from_secs(3600);

    fn entry<'a>(map: &'a mut HashMap<String, Seen>, id: &str, run: Option<&str>) -> &'a mut Seen {
        let seen = map.entry(id.to_string()).or_insert_with(|| Seen {
            cancel: Cancel::new(),
            run: run.map(String::from),
            at: Instant::now(),
        });
        seen.at = Instant::now();
        seen
    }

    /// The cancellation of `dispatch` of server run `run` (cancelled already when the run
    /// was retired).
    fn cancel_of(&self, dispatch: &str, run: &str) -> Cancel {
        let mut map = self.by_id.lock().unwrap_or_else(|e| e.into_inner());
        if map.len() > 1024 {
            map.retain(|_, seen| seen.at.elapsed() < Self::KEEP);
        }
        let run_retired = !run.is_empty()
            && map
                .get(run)
                .is_some_and(|r| r.run.is_none() && r.cancel.is_cancelled());
        let cancel = Self::entry(&mut map, dispatch, Some(run)).cancel.clone();
        if run_retired {
            cancel.cancel_for(CancelReason::Requested);
        }
        cancel
    }

    /// Cancels the dispatch or server run `id` (a run: all its dispatches, now and later).
    fn cancel(&self, id: &str) {
        let mut map = self.by_id.lock().unwrap_or_else(|e| e.into_inner());
        match map.get(id) {
            Some(seen) => seen.cancel.cancel_for(CancelReason::Requested),
            // Not seen as a dispatch: taken as a run id (a dispatch heard of later is
            // cancelled by its `cancel_of` only if it names this run).
            None => Self::entry(&mut map, id, None)
                .cancel
                .cancel_for(CancelReason::Requested),
        }
        for seen in map.values() {
            if seen.run.as_deref() == Some(id) {
                seen.cancel.cancel_for(CancelReason::Requested);
            }
        }
    }
}

/// How long a worker trusts its last look at whether a server run is live (one lookup a
/// run this often, however many tasks): the tasks of a run that has expired are computed
/// for at most this long after its key is gone.
pub const RUN_CHECK_CACHE: Duration = Duration::from_secs(2);

/// Whether server runs are live (their key in `RUNS_BUCKET`), looked up and cached.
struct LiveRuns {
    js: jetstream::Context,
    bucket: tokio::sync::Mutex<Option<kv::Store>>,
    seen: Mutex<HashMap<String, (bool, Instant)>>,
}

impl LiveRuns {
    fn new(js: jetstream::Context) -> LiveRuns {
        LiveRuns {
            js,
            bucket: tokio::sync::Mutex::new(None),
            seen: Mutex::new(HashMap::new()),
        }
    }

    /// False only when the run's key is known to be gone: a task without a run (an older
    /// server), a bucket that does not exist yet, or a lookup that fails count as live
    /// (computing for no one is the lesser harm than dropping a task that is wanted).
    async fn is_live(&self, run: &str) -> bool {
        if run.is_empty() {
            return true;
        }
        if let Some((live, at)) = self.seen.lock().unwrap_or_else(|e| e.into_inner()).get(run) {
            if at.elapsed() < RUN_CHECK_CACHE {
                return *live;
            }
        }
        let live = match tokio::time::timeout(Duration::from_secs(2), self.lookup(run)).await {
            Ok(Ok(live)) => live,
            Ok(Err(e)) => {
                tracing::debug!(%run, "cannot tell whether the run is live: {e}");
                true
            }
            Err(_) => true,
        };
        let mut seen = self.seen.lock().unwrap_or_else(|e| e.into_inner());
        if seen.len() > 1024 {
            seen.retain(|_, (_, at)| at.elapsed() < RUN_CHECK_CACHE);
        }
        seen.insert(run.to_string(), (live, Instant::now()));
        live
    }

    async fn lookup(&self, run: &str) -> Result<bool, String> {
        let mut bucket = self.bucket.lock().await;
        if bucket.is_none() {
            match self.js.get_key_value(RUNS_BUCKET).await {
                Ok(store) => *bucket = Some(store),
                // No server has created it: nothing to tell by.
                Err(e) => return Err(e.to_string()),
            }
        }
        let store = bucket.as_ref().expect("set above").clone();
        drop(bucket);
        store
            .get(run)
            .await
            .map(|value| value.is_some())
            .map_err(|e| e.to_string())
    }
}

/// Runs a worker until `shutdown` resolves; then it takes no new task, lets the tasks in
/// hand finish (their results published and acked) for up to `shutdown_grace`, hands back
/// (nak, redelivered at once) those still running, and returns.
pub async fn run_worker(
    options: WorkerOptions,
    shutdown: impl std::future::Future<Output = ()>,
) -> Result<(), String> {
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(options.threads)
            .thread_name(|i| format!("geardyn-worker-{i}"))
            .build()
            .map_err(|e| format!("cannot build the compute pool: {e}"))?,
    );
    let threads = pool.current_num_threads();
    // A worker may start before NATS (compose, Kubernetes): it waits for it.
    let client = async_nats::ConnectOptions::new()
        .retry_on_initial_connect()
        .connect(&options.url)
        .await
        .map_err(|e| format!("cannot connect to NATS at {}: {e}", options.url))?;
    if let Some(addr) = &options.health_addr {
        serve_health(addr, client.clone()).await?;
    }
    let js = jetstream::new(client.clone());
    let consumer = loop {
        match ensure_queue(&js, options.ack_wait).await {
            Ok(c) => break c,
            Err(e) => {
                tracing::warn!("{e}; retrying");
                tokio::time::sleep(Duration::from_secs(1)).await;
            }
        }
    };
    let dispatches = Arc::new(Dispatches::default());
    let live_runs = Arc::new(LiveRuns::new(js.clone()));
    let counters = Arc::new(WorkerCounters::default());
    let work_counters = Arc::new(WorkCounters::default());
    let mut cancels = client
        .subscribe(CANCEL_SUBJECT)
        .await
        .map_err(|e| format!("cannot subscribe to {CANCEL_SUBJECT}: {e}"))?;
    {
        let dispatches = dispatches.clone();
        tokio::spawn(async move {
            while let Some(msg) = cancels.next().await {
                let dispatch = String::from_utf8_lossy(&msg.payload).to_string();
                // A dispatch's id, or a retired server run's.
                tracing::info!(%dispatch, "dispatch cancelled");
                dispatches.cancel(&dispatch);
            }
        });
    }
    tracing::info!(url = %options.url, threads, "geardyn worker pulling tasks");
    let ack_wait = options.ack_wait;
    let (stop_tx, stopping) = tokio::sync::watch::channel(false);
    let (abandon_tx, abandon) = tokio::sync::watch::channel(false);
    let stop = Shutdown { stopping, abandon };
    let mut slots = tokio::task::JoinSet::new();
    for _ in 0..threads {
        let (consumer, client, pool) = (consumer.clone(), client.clone(), pool.clone());
        let (dispatches, counters, work_counters) =
            (dispatches.clone(), counters.clone(), work_counters.clone());
        let live_runs = live_runs.clone();
        let stop = stop.clone();
        slots.spawn(async move {
            while !stop.stopping() {
                // One task at a time per slot: at most `threads` unacked per worker. A
                // pull request is never abandoned (a task it brings would wait for the
                // ack wait): it runs to its expiry, and a task it brings while stopping
                // is handed back.
                let batch = consumer
                    .fetch()
                    .max_messages(1)
                    .expires(FETCH_EXPIRES)
                    .messages()
                    .await;
                let mut batch = match batch {
                    Ok(b) => b,
                    Err(e) => {
                        tracing::debug!("fetch failed: {e}");
                        tokio::time::sleep(Duration::from_millis(500)).await;
                        continue;
                    }
                };
                while let Some(msg) = batch.next().await {
                    let Ok(msg) = msg else { break };
                    if stop.stopping() {
                        return_task(&msg, &counters, "the worker is stopping").await;
                        continue;
                    }
                    handle(
                        msg,
                        &client,
                        &pool,
                        &dispatches,
                        &live_runs,
                        &counters,
                        &work_counters,
                        ack_wait,
                        &stop,
                    )
                    .await;
                }
            }
        });
    }
    let grace = options.shutdown_grace;
    tokio::select! {
        _ = shutdown => {}
        _ = slots.join_next() => {}
    }
    tracing::info!(
        grace_s = grace.as_secs_f64(),
        "worker stopping: no new tasks; finishing the tasks in hand"
    );
    let _ = stop_tx.send(true);
    let all_done = async { while slots.join_next().await.is_some() {} };
    if tokio::time::timeout(grace, all_done).await.is_err() {
        // Tasks still running are handed back, then the slots end.
        let _ = abandon_tx.send(true);
        let rest = async { while slots.join_next().await.is_some() {} };
        if tokio::time::timeout(FETCH_EXPIRES + Duration::from_secs(2), rest)
            .await
            .is_err()
        {
            slots.abort_all();
        }
    }
    let _ = client.flush().await;
    tracing::info!(
        tasks_done = counters.tasks_done.load(Ordering::Relaxed),
        tasks_returned = counters.tasks_returned.load(Ordering::Relaxed),
        "worker stopped"
    );
    Ok(())
}

/// How long one pull request waits for a task (also how long a stopping worker may wait
/// for its pending pull requests to end).
const FETCH_EXPIRES: Duration = Duration::from_secs(2);

/// True once the shutdown grace is over (the guard of the watch is not held across an
/// await, so the future stays `Send`).
async fn abandoned(abandon: &mut tokio::sync::watch::Receiver<bool>) -> bool {
    abandon.wait_for(|a| *a).await.is_ok()
}

/// Hands a task back to the queue for immediate redelivery (to another worker).
async fn return_task(msg: &jetstream::Message, counters: &WorkerCounters, why: &str) {
    let (dispatch, task) = match decode::<TaskHeader>(&msg.payload) {
        Ok((h, _)) => (h.dispatch, h.task),
        Err(_) => (String::new(), u64::MAX),
    };
    let _ = msg.ack_with(AckKind::Nak(None)).await;
    counters.tasks_returned.fetch_add(1, Ordering::Relaxed);
    tracing::info!(%dispatch, task, outcome = "returned", why, "task handed back to the queue");
}

#[allow(clippy::too_many_arguments)]
async fn handle(
    msg: jetstream::Message,
    client: &async_nats::Client,
    pool: &Arc<rayon::ThreadPool>,
    dispatches: &Dispatches,
    live_runs: &LiveRuns,
    counters: &WorkerCounters,
    work_counters: &Arc<WorkCounters>,
    ack_wait: Duration,
    stop: &Shutdown,
) {
    let Ok((header, spec)) = decode::<TaskHeader>(&msg.payload) else {
        tracing::warn!("an unreadable task was dropped");
        let _ = msg.ack_with(AckKind::Term).await;
        return;
    };
    // How many times JetStream has delivered this task (more than 1: redelivered).
    let deliveries = msg.info().map(|i| i.delivered).unwrap_or(1);
    let cancel = dispatches.cancel_of(&header.dispatch, &header.run);
    let (dispatch, run, task) = (header.dispatch.clone(), header.run.clone(), header.task);
    if cancel.is_cancelled() {
        counters.tasks_skipped.fetch_add(1, Ordering::Relaxed);
        tracing::info!(%dispatch, run = %header.run, task, outcome = "skipped", "task of a cancelled dispatch or a retired server run");
        let _ = msg.ack().await;
        return;
    }
    if !live_runs.is_live(&header.run).await {
        // Its server died and did not come back (its key expired): no one wants it.
        counters.tasks_skipped.fetch_add(1, Ordering::Relaxed);
        tracing::info!(%dispatch, %run, task, outcome = "skipped", why = "its server run is not live", "task of a server run that is not live dropped");
        let _ = msg.ack().await;
        return;
    }
    let subject = format!("{RESULT_SUBJECT_PREFIX}.{dispatch}");
    // The server lets one more task of this job into the queue.
    let notice = ResultHeader {
        dispatch: dispatch.clone(),
        task,
        started: true,
        ..Default::default()
    };
    if let Err(e) = client
        .publish(subject.clone(), encode(&notice, b"").into())
        .await
    {
        tracing::debug!(%dispatch, task, "cannot send a start notice: {e}");
    }
    tracing::info!(%dispatch, %run, task, deliveries, "task started");
    let spec = spec.to_vec();
    // This task's own counters: sent back with its result, for the server's /metrics.
    let task_counters = Arc::new(WorkCounters::default());
    let (pool2, cancel2, wc) = (pool.clone(), cancel.clone(), task_counters.clone());
    let kind = header.kind;
    let (first, last) = (header.first, header.last);
    let mut work = tokio::task::spawn_blocking(move || {
        let prepared = PreparedTask::parse(kind, &spec)
            .map_err(|e| JobError::Internal(format!("an unreadable task spec: {e}")))?;
        let mut lines = Vec::new();
        for i in first..last {
            let value = run_task(&pool2, &cancel2, || prepared.compute(i, &cancel2, &wc))?;
            // One pool task per index, as the local job runs them.
            wc.tasks.fetch_add(1, Ordering::Relaxed);
            if !lines.is_empty() {
                lines.push(b'\n');
            }
            lines.extend_from_slice(&value);
        }
        Ok::<_, JobError>(lines)
    });
    // Progress acks keep a long task from being redelivered while it computes.
    // Its first tick a period from now. Not `tick().await` for the immediate first tick:
    // the timer rounds deadlines up to its next millisecond, so awaiting that cost every
    // task up to 1 ms (most of the per-task overhead measured before).
    let period = (ack_wait / 3).max(Duration::from_millis(100));
    let mut progress = tokio::time::interval_at(tokio::time::Instant::now() + period, period);
    let mut abandon = stop.abandon.clone();
    let result = loop {
        tokio::select! {
            r = &mut work => break r.unwrap_or_else(|e| Err(JobError::Internal(e.to_string()))),
            _ = progress.tick() => { let _ = msg.ack_with(AckKind::Progress).await; }
            true = abandoned(&mut abandon) => {
                // The computation is left to die with the process.
                return_task(&msg, counters, "the shutdown grace is over").await;
                return;
            }
        }
    };
    if cancel.is_cancelled() {
        counters.tasks_cancelled.fetch_add(1, Ordering::Relaxed);
        tracing::info!(%dispatch, task, outcome = "cancelled", "task stopped: its dispatch was cancelled");
        let _ = msg.ack().await;
        return;
    }
    let max_payload = client.server_info().max_payload;
    let (error, body) = match result {
        // One index's result alone can be over NATS's max_payload (a huge record_periods):
        // the job fails with a clear error instead of the task being redelivered forever.
        Ok(lines) if max_payload > 0 && lines.len() + 1024 > max_payload => {
            let e = JobError::Internal(format!(
                "a task's result is {} bytes, over the NATS server's max_payload of {max_payload}: use fewer record_periods, or raise max_payload",
                lines.len()
            ));
            (Some(WireError::from(&e)), Vec::new())
        }
        Ok(lines) => (None, lines),
        Err(e) => (Some(WireError::from(&e)), Vec::new()),
    };
    let failed = error.is_some();
    let work = TaskWork::of(&task_counters);
    work.add_to(work_counters);
    let reply = encode(
        &ResultHeader {
            dispatch: dispatch.clone(),
            task,
            error,
            work: Some(work),
            ..Default::default()
        },
        &body,
    );
    if let Err(e) = client.publish(subject, reply.into()).await {
        // Not acked: redelivered after the ack wait.
        tracing::warn!(%dispatch, task, "cannot publish a result: {e}");
        return;
    }
    let _ = msg.ack().await;
    if failed {
        tracing::info!(%dispatch, task, outcome = "failed", "task failed");
    } else {
        let done = counters.tasks_done.fetch_add(1, Ordering::Relaxed) + 1;
        let indices = counters
            .indices_done
            .fetch_add(last - first, Ordering::Relaxed)
            + (last - first);
        tracing::info!(%dispatch, %run, task, first, last, outcome = "done", deliveries, tasks_done = done, indices_done = indices, "task done");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_retired_run_cancels_its_dispatches_seen_before_and_after_and_no_others() {
        let d = Dispatches::default();
        let old_a = d.cancel_of("a", "old");
        let new_b = d.cancel_of("b", "new");
        d.cancel("old");
        assert!(old_a.is_cancelled(), "a dispatch of the run, seen before");
        assert!(!new_b.is_cancelled(), "another run's dispatch");
        assert!(
            d.cancel_of("c", "old").is_cancelled(),
            "a dispatch of the run, first seen after its retirement"
        );
        assert!(!d.cancel_of("d", "new").is_cancelled());
        // A dispatch cancelled by its own id leaves its run's other dispatches alone.
        d.cancel("b");
        assert!(new_b.is_cancelled());
        assert!(!d.cancel_of("d", "new").is_cancelled());
    }
}
