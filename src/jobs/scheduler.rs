//! Fair task scheduling over the compute pool.
//!
//! A job's code runs on a thread of its own (its *driver*, started by the front end), never
//! on a pool thread. Every computation of a job is a *task* on the shared rayon pool:
//! `for_each_ordered` for parallel work delivered in index order, `run_task` for one
//! sequential step. Tasks enter the pool's global FIFO queue, and each job keeps at most
//! `window` tasks in flight (one per pool thread), in the order they were submitted: the
//! pool's threads go round the jobs (round-robin), and a short job admitted while a long one
//! runs waits for about one running task, not for the long job to finish.
//!
//! The driver delivers results (`emit`) itself. When a job's consumer is slow, `emit` blocks
//! the driver, which then submits no more tasks: the job pauses with at most
//! `reorder_window` results waiting to be delivered, and no pool thread ever waits on a
//! client. A panic in a task is caught on the pool and reported as an error of its job.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::panic::AssertUnwindSafe;
use std::sync::mpsc;

use super::{Cancel, CancelReason, JobError};

/// Tasks of one job in flight (queued or running) at once, per pool thread. One: a job
/// keeps no tasks waiting in the queue, so a task of another job submitted meanwhile is
/// next when a thread frees, and waits at most for one running task. The driver hands out
/// the next task as soon as one ends (a few µs against tasks of milliseconds).
pub const WINDOW_PER_THREAD: usize = 1;

/// Results of one job that may wait for delivery, per pool thread: more than the tasks in
/// flight, so that one slow task (a chaotic point, run twice) does not leave threads idle
/// while its successors wait for it, yet a bounded buffer.
pub const REORDER_PER_THREAD: usize = 8;

/// The most tasks one job has in flight on `pool`.
pub fn window(pool: &rayon::ThreadPool) -> usize {
    WINDOW_PER_THREAD * pool.current_num_threads().max(1)
}

/// The most results of one job computed ahead of its next undelivered index.
pub fn reorder_window(pool: &rayon::ThreadPool) -> usize {
    REORDER_PER_THREAD * pool.current_num_threads().max(1)
}

/// The message of a caught panic.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a computation panicked".to_string()
    }
}

/// Runs `f`, turning a panic into `JobError::Internal` (logged once, here).
fn catching<T>(f: impl FnOnce() -> Result<T, JobError>) -> Result<T, JobError> {
    match std::panic::catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            tracing::error!(panic = %message, "a compute task panicked");
            Err(JobError::Internal(message))
        }
    }
}

/// Computes `compute(i)` for `i in 0..n` as tasks on `pool` and hands each result to `emit`
/// in index order, as soon as it and all before it are done. At most `window(pool)` tasks
/// of this call are in flight, and at most `reorder_window(pool)` results wait for delivery. `emit`
/// returning `Break` (the consumer went away) cancels the rest. The first error, a panic, or
/// cancellation stops the work and is returned. Call it from a job's own thread.
pub fn for_each_ordered<T: Send>(
    pool: &rayon::ThreadPool,
    n: usize,
    cancel: &Cancel,
    compute: impl Fn(usize) -> Result<T, JobError> + Sync,
    emit: impl FnMut(usize, T) -> ControlFlow<()> + Send,
) -> Result<(), JobError> {
    for_each_ordered_in_chunks(pool, n, 1, cancel, compute, emit)
}

/// `for_each_ordered` with `chunk` consecutive indices per task, for work items so small
/// (a cell image of a few periods) that one task each would cost more in hand-offs than it
/// computes.
pub fn for_each_ordered_in_chunks<T: Send>(
    pool: &rayon::ThreadPool,
    n: usize,
    chunk: usize,
    cancel: &Cancel,
    compute: impl Fn(usize) -> Result<T, JobError> + Sync,
    mut emit: impl FnMut(usize, T) -> ControlFlow<()> + Send,
) -> Result<(), JobError> {
    let chunk = chunk.max(1);
    let tasks = n.div_ceil(chunk);
    let window = window(pool);
    let reorder = reorder_window(pool).div_ceil(chunk).max(window);
    let compute = &compute;
    let (tx, rx) = mpsc::channel::<(usize, Result<Vec<T>, JobError>)>();
    let mut outcome: Result<(), JobError> = Ok(());
    pool.in_place_scope_fifo(|scope| {
        let mut submitted = 0; // tasks handed to the pool
        let mut in_flight = 0; // of those, results not yet received
        let mut delivered = 0; // tasks whose results have all been emitted
        let mut waiting: BTreeMap<usize, Vec<T>> = BTreeMap::new();
        loop {
            // Keep the window full while the job goes on.
            while outcome.is_ok()
                && submitted < tasks
                && in_flight < window
                && submitted < delivered + reorder
            {
                if cancel.is_cancelled() {
                    outcome = Err(cancel.error());
                    break;
                }
                let tx = tx.clone();
                let task = submitted;
                scope.spawn_fifo(move |_| {
                    let result = catching(|| {
                        let lo = task * chunk;
                        let hi = (lo + chunk).min(n);
                        let mut out = Vec::with_capacity(hi - lo);
                        for i in lo..hi {
                            if cancel.is_cancelled() {
                                return Err(cancel.error());
                            }
                            cancel.start_clock();
                            out.push(compute(i)?);
                        }
                        Ok(out)
                    });
                    cancel.task_done();
                    let _ = tx.send((task, result));
                });
                submitted += 1;
                in_flight += 1;
            }
            if in_flight == 0 {
                break; // done, or stopped with nothing left running
            }
            // The scope holds `tx`, so this only returns once a task has sent.
            let Ok((task, result)) = rx.recv() else { break };
            in_flight -= 1;
            match result {
                Ok(values) if outcome.is_ok() => {
                    waiting.insert(task, values);
                }
                Ok(_) => {} // stopping: results in flight are dropped
                Err(e) => {
                    // The first real error wins over the cancellations it causes.
                    if outcome.is_ok() || matches!(outcome, Err(JobError::Cancelled)) {
                        outcome = Err(e);
                    }
                    cancel.cancel_for(CancelReason::Failed);
                }
            }
            while outcome.is_ok() {
                let Some(values) = waiting.remove(&delivered) else {
                    break;
                };
                let first = delivered * chunk;
                delivered += 1;
                for (k, v) in values.into_iter().enumerate() {
                    if emit(first + k, v).is_break() {
                        cancel.cancel_for(CancelReason::ClientGone);
                        outcome = Err(JobError::Cancelled);
                        break;
                    }
                }
            }
        }
    });
    outcome
}

/// Runs one piece of sequential work (a continuation step, one trajectory) as a task on
/// `pool` and waits for it. Job code calls this (and `for_each_ordered`) from its own
/// thread, never from a pool thread: every computation of a job is then a pool task, which
/// is what lets the pool share its threads fairly between jobs.
pub fn run_task<T: Send>(
    pool: &rayon::ThreadPool,
    cancel: &Cancel,
    task: impl FnOnce() -> Result<T, JobError> + Send,
) -> Result<T, JobError> {
    if cancel.is_cancelled() {
        return Err(cancel.error());
    }
    let mut out = None;
    // In place: the calling thread waits, and the task joins the pool's FIFO queue behind
    // the tasks of other jobs.
    pool.in_place_scope_fifo(|s| {
        s.spawn_fifo(|_| {
            out = Some(catching(|| {
                cancel.start_clock();
                task()
            }));
            cancel.task_done();
        })
    });
    out.unwrap_or_else(|| Err(cancel.error()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    fn pool(threads: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
    }

    #[test]
    fn delivers_in_order_whatever_the_threads_and_chunks() {
        for threads in [1, 2, 4] {
            for chunk in [1, 3, 50] {
                let pool = pool(threads);
                let mut seen = Vec::new();
                for_each_ordered_in_chunks(
                    &pool,
                    50,
                    chunk,
                    &Cancel::new(),
                    |i| {
                        // Uneven work so that results finish out of order.
                        std::thread::sleep(std::time::Duration::from_micros(
                            ((i * 37) % 11) as u64 * 50,
                        ));
                        Ok(i * i)
                    },
                    |i, v| {
                        seen.push((i, v));
                        ControlFlow::Continue(())
                    },
                )
                .unwrap();
                assert_eq!(seen, (0..50).map(|i| (i, i * i)).collect::<Vec<_>>());
            }
        }
    }

    #[test]
    fn a_consumer_that_goes_away_stops_the_work() {
        let pool = pool(2);
        let computed = AtomicUsize::new(0);
        let cancel = Cancel::new();
        let r = for_each_ordered(
            &pool,
            1000,
            &cancel,
            |i| {
                computed.fetch_add(1, Ordering::Relaxed);
                Ok(i)
            },
            |i, _| {
                if i == 5 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        );
        assert_eq!(r, Err(JobError::Cancelled));
        assert_eq!(cancel.reason(), Some(CancelReason::ClientGone));
        // At most the reorder window beyond the last delivered index was computed.
        assert!(computed.load(Ordering::Relaxed) <= 6 + reorder_window(&pool));
    }

    #[test]
    fn the_reorder_window_is_bounded_when_an_early_index_is_slow() {
        // Index 0 takes long; the others are instant. Without a window every other index
        // would be computed and buffered while 0 runs.
        let pool = pool(2);
        let started = AtomicUsize::new(0);
        let max_ahead = AtomicUsize::new(0);
        let release = Arc::new(std::sync::Barrier::new(2));
        let gate = release.clone();
        let watcher = std::thread::spawn(move || {
            // Index 0 waits until the others had every chance to run ahead.
            std::thread::sleep(std::time::Duration::from_millis(200));
            gate.wait();
        });
        for_each_ordered(
            &pool,
            200,
            &Cancel::new(),
            |i| {
                let s = started.fetch_add(1, Ordering::SeqCst) + 1;
                if i == 0 {
                    release.wait();
                    max_ahead.store(s, Ordering::SeqCst);
                }
                Ok(i)
            },
            |_, _| ControlFlow::Continue(()),
        )
        .unwrap();
        watcher.join().unwrap();
        // While index 0 was held, no more than the reorder window had been started.
        assert!(max_ahead.load(Ordering::SeqCst) <= reorder_window(&pool));
    }

    #[test]
    fn a_panic_in_a_task_is_an_error_of_its_job() {
        let pool = pool(2);
        let r = for_each_ordered(
            &pool,
            20,
            &Cancel::new(),
            |i| {
                if i == 7 {
                    panic!("injected");
                }
                Ok(i)
            },
            |_, _| ControlFlow::Continue(()),
        );
        assert_eq!(r, Err(JobError::Internal("injected".into())));
        let r: Result<(), _> = run_task(&pool, &Cancel::new(), || panic!("again"));
        assert_eq!(r, Err(JobError::Internal("again".into())));
        // The pool still works.
        assert_eq!(run_task(&pool, &Cancel::new(), || Ok(3)), Ok(3));
    }

    #[test]
    fn tasks_of_two_jobs_interleave_on_one_thread() {
        // A long job (many tasks) is running on a one-thread pool; a second job submitted
        // meanwhile finishes after at most a window of the long job's further tasks.
        let pool = Arc::new(pool(1));
        let long_done = Arc::new(AtomicUsize::new(0));
        let (p, d) = (pool.clone(), long_done.clone());
        let long = std::thread::spawn(move || {
            for_each_ordered(
                &p,
                400,
                &Cancel::new(),
                |_| {
                    std::thread::sleep(std::time::Duration::from_millis(2));
                    d.fetch_add(1, Ordering::SeqCst);
                    Ok(())
                },
                |_, _| ControlFlow::Continue(()),
            )
        });
        while long_done.load(Ordering::SeqCst) < 10 {
            std::thread::yield_now();
        }
        let before = long_done.load(Ordering::SeqCst);
        run_task(&pool, &Cancel::new(), || Ok(())).unwrap();
        let after = long_done.load(Ordering::SeqCst);
        long.join().unwrap().unwrap();
        assert!(
            after - before <= window(&pool) + 1,
            "the short job waited for {} tasks of the long one",
            after - before
        );
    }
}
