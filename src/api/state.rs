//! The service's state: its settings, the compute pool, the admission limit, the registry
//! of running jobs (for cancellation at shutdown) and the work counters.

use std::collections::HashMap;
use std::future::Future;
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use bytes::Bytes;
use tokio::sync::{oneshot, OwnedSemaphorePermit, Semaphore};

use super::error::ApiError;
use crate::jobs::{Cancel, Limits, WorkCounters};

/// The service's settings. `main` fills them from flags and environment; tests build them
/// directly. The README lists the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Threads of the compute pool; 0 = one per core.
    pub threads: usize,
    /// Jobs (simulations, sweeps, impact maps) computed at once; more get 503 + Retry-After.
    pub max_concurrent_jobs: usize,
    /// Largest request body, bytes; larger gets 413.
    pub max_body_bytes: usize,
    /// Wall-time limit of one job, milliseconds; past it the job stops (503).
    pub time_limit_ms: u64,
    /// The Retry-After (seconds) sent with a 503 from the admission limit.
    pub retry_after_s: u64,
    /// Limits on the size of one request (periods, points, grid, work, samples).
    pub limits: Limits,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            threads: 0,
            max_concurrent_jobs: 4,
            max_body_bytes: 1 << 20,
            time_limit_ms: 600_000,
            retry_after_s: 1,
            limits: Limits::default(),
        }
    }
}

/// Shared by every handler; cheap to clone.
#[derive(Clone)]
pub struct AppState {
    inner: Arc<Inner>,
}

struct Inner {
    config: Config,
    pool: rayon::ThreadPool,
    admission: Arc<Semaphore>,
    counters: WorkCounters,
    jobs: Mutex<HashMap<u64, Cancel>>,
    next_job: AtomicU64,
    shutting_down: AtomicBool,
    started: Instant,
    openapi_json: OnceLock<Bytes>,
    /// The job store and its dispatcher once attached, or why the store could not be opened.
    job_service: OnceLock<Result<Arc<super::jobs::JobService>, String>>,
}

impl AppState {
    /// Builds the compute pool (`config.threads`, 0 = cores) and the admission limit.
    pub fn new(config: Config) -> Result<AppState, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(config.threads)
            .thread_name(|i| format!("geardyn-compute-{i}"))
            // Jobs catch their own panics (see `Job::run`); this only keeps a panic that
            // escapes them from aborting the process.
            .panic_handler(|_| tracing::error!("a compute job panicked"))
            .build()?;
        Ok(AppState {
            inner: Arc::new(Inner {
                admission: Arc::new(Semaphore::new(config.max_concurrent_jobs.max(1))),
                config,
                pool,
                counters: WorkCounters::default(),
                jobs: Mutex::new(HashMap::new()),
                next_job: AtomicU64::new(0),
                shutting_down: AtomicBool::new(false),
                started: Instant::now(),
                openapi_json: OnceLock::new(),
                job_service: OnceLock::new(),
            }),
        })
    }

    pub fn config(&self) -> &Config {
        &self.inner.config
    }

    /// Work done since the service started.
    pub fn counters(&self) -> &WorkCounters {
        &self.inner.counters
    }

    /// Threads of the compute pool.
    pub fn threads(&self) -> usize {
        self.inner.pool.current_num_threads()
    }

    /// Jobs admitted and not yet finished.
    pub fn running_jobs(&self) -> usize {
        self.inner
            .jobs
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .len()
    }

    /// Attaches the job store: asynchronous jobs (`/v1/jobs`) and the result cache are
    /// served from it, and the jobs a previous run left queued or running are queued again
    /// (their number is returned). Call once, on the async runtime.
    pub fn attach_store(
        &self,
        store: crate::store::Store,
    ) -> Result<usize, crate::store::StoreError> {
        let service = super::jobs::JobService::new(store);
        let resumed = super::jobs::start(self, &service)?;
        let _ = self.inner.job_service.set(Ok(service));
        Ok(resumed)
    }

    /// Records that the store could not be opened: `/v1/jobs` then answers 503 with `why`.
    pub fn store_unavailable(&self, why: String) {
        let _ = self.inner.job_service.set(Err(why));
    }

    pub(crate) fn job_service(&self) -> Option<&Arc<super::jobs::JobService>> {
        self.inner.job_service.get().and_then(|r| r.as_ref().ok())
    }

    /// Why there is no job store, if one was tried and failed.
    pub(crate) fn store_error(&self) -> Option<&str> {
        self.inner
            .job_service
            .get()
            .and_then(|r| r.as_ref().err().map(String::as_str))
    }

    /// Waits (up to `limit`) until no admitted job is left, then until the store has
    /// committed everything: after a shutdown, so that stopped jobs are stored as queued.
    pub async fn drain_jobs(&self, limit: std::time::Duration) {
        let until = Instant::now() + limit;
        while self.running_jobs() > 0 && Instant::now() < until {
            tokio::time::sleep(std::time::Duration::from_millis(20)).await;
        }
        if let Some(service) = self.job_service() {
            let _ = service.store().flush().done().await;
        }
    }

    pub fn uptime_s(&self) -> f64 {
        self.inner.started.elapsed().as_secs_f64()
    }

    pub fn is_shutting_down(&self) -> bool {
        self.inner.shutting_down.load(Ordering::SeqCst)
    }

    /// Refuses new jobs (503) and cancels every running one; their streams end with an
    /// error line. Called by `main` on SIGTERM / Ctrl-C before the server drains.
    pub fn shutdown(&self) {
        self.inner.shutting_down.store(true, Ordering::SeqCst);
        let jobs = self.inner.jobs.lock().unwrap_or_else(|e| e.into_inner());
        for cancel in jobs.values() {
            cancel.cancel();
        }
    }

    /// The OpenAPI document, rendered once.
    pub(crate) fn openapi_json(&self) -> Bytes {
        self.inner
            .openapi_json
            .get_or_init(|| Bytes::from(super::openapi_json_text()))
            .clone()
    }

    /// Admits one job or refuses it: 503 + Retry-After when `max_concurrent_jobs` are
    /// running, 503 when shutting down. Never queues.
    pub(crate) fn admit(&self) -> Result<Job, ApiError> {
        if self.is_shutting_down() {
            return Err(ApiError::ShuttingDown);
        }
        let permit = self
            .inner
            .admission
            .clone()
            .try_acquire_owned()
            .map_err(|_| ApiError::Overloaded {
                limit: self.inner.config.max_concurrent_jobs,
                retry_after_s: self.inner.config.retry_after_s,
            })?;
        let cancel = Cancel::new().with_time_limit(self.inner.config.time_limit_ms);
        let id = self.inner.next_job.fetch_add(1, Ordering::Relaxed);
        {
            let mut jobs = self.inner.jobs.lock().unwrap_or_else(|e| e.into_inner());
            jobs.insert(id, cancel.clone());
        }
        // A shutdown that began between the check above and the registration.
        if self.is_shutting_down() {
            cancel.cancel();
        }
        Ok(Job {
            state: self.clone(),
            cancel,
            id,
            _permit: permit,
        })
    }
}

/// What a job's closure gets on the compute pool.
pub(crate) struct JobContext<'a> {
    pub pool: &'a rayon::ThreadPool,
    pub cancel: &'a Cancel,
    pub counters: &'a WorkCounters,
    pub limits: &'a Limits,
}

/// One admitted job: holds its admission permit and its registry entry until it is dropped,
/// which happens on the compute pool when the work has stopped.
pub(crate) struct Job {
    state: AppState,
    cancel: Cancel,
    id: u64,
    _permit: OwnedSemaphorePermit,
}

impl Drop for Job {
    fn drop(&mut self) {
        let mut jobs = self
            .state
            .inner
            .jobs
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        jobs.remove(&self.id);
    }
}

impl Job {
    pub fn cancel(&self) -> &Cancel {
        &self.cancel
    }

    /// Starts `work` on the compute pool (never on the async runtime); its result, or the
    /// panic it raised, comes back through the receiver.
    pub fn spawn<T, F>(self, work: F) -> oneshot::Receiver<std::thread::Result<T>>
    where
        T: Send + 'static,
        F: FnOnce(&JobContext<'_>) -> T + Send + 'static,
    {
        let (tx, rx) = oneshot::channel();
        let state = self.state.clone();
        state.inner.pool.spawn(move || {
            let job = self;
            let inner = &job.state.inner;
            let ctx = JobContext {
                pool: &inner.pool,
                cancel: &job.cancel,
                counters: &inner.counters,
                limits: &inner.config.limits,
            };
            let out = std::panic::catch_unwind(AssertUnwindSafe(|| work(&ctx)));
            if out.is_err() {
                tracing::error!("a compute job panicked");
            }
            // The slot is released here, once the work has stopped and before the result
            // is handed back: the client that got it can start its next job at once.
            drop(job);
            let _ = tx.send(out);
        });
        rx
    }

    /// Runs `work` on the compute pool and waits for its result. A panic in `work` becomes
    /// a 500 problem rather than taking the service down.
    pub fn run<T, F>(self, work: F) -> impl Future<Output = Result<T, ApiError>> + Send
    where
        T: Send + 'static,
        F: FnOnce(&JobContext<'_>) -> T + Send + 'static,
    {
        let rx = self.spawn(work);
        async move {
            match rx.await {
                Ok(Ok(v)) => Ok(v),
                _ => Err(ApiError::Internal(
                    "the computation failed unexpectedly".into(),
                )),
            }
        }
    }
}

/// Cancels a job when dropped: held by a handler future (dropped when the client goes away
/// before the response) or by a response stream (dropped when the client disconnects).
pub(crate) struct CancelOnDrop(pub Cancel);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.cancel();
    }
}
