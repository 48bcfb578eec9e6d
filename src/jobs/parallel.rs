//! Parallel map over indices with in-order delivery.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use super::{Cancel, JobError};

/// Computes `compute(i)` for `i in 0..n` on `pool` and hands each result to `emit` in index
/// order, as soon as it and all before it are done. Workers take the next index from a
/// shared counter, so results finish roughly in order and the stream starts at once.
/// `emit` returning `Break` (the consumer went away) cancels the rest. The first error, or
/// cancellation, stops all workers and is returned.
pub fn for_each_ordered<T: Send>(
    pool: &rayon::ThreadPool,
    n: usize,
    cancel: &Cancel,
    compute: impl Fn(usize) -> Result<T, JobError> + Sync,
    emit: impl FnMut(usize, T) -> ControlFlow<()> + Send,
) -> Result<(), JobError> {
    struct Delivery<T, E> {
        next: usize,
        waiting: BTreeMap<usize, T>,
        emit: E,
        failed: Option<JobError>,
    }
    let next_index = AtomicUsize::new(0);
    let delivery = Mutex::new(Delivery {
        next: 0,
        waiting: BTreeMap::new(),
        emit,
        failed: None,
    });
    let workers = pool.current_num_threads().max(1).min(n.max(1));
    pool.scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| loop {
                if cancel.is_cancelled() {
                    return;
                }
                let i = next_index.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    return;
                }
                let result = compute(i);
                let mut d = delivery.lock().unwrap_or_else(|e| e.into_inner());
                match result {
                    Ok(v) => {
                        d.waiting.insert(i, v);
                        loop {
                            let k = d.next;
                            let Some(v) = d.waiting.remove(&k) else { break };
                            d.next += 1;
                            if (d.emit)(k, v).is_break() {
                                cancel.cancel();
                                return;
                            }
                        }
                    }
                    Err(e) => {
                        if d.failed.is_none() || matches!(d.failed, Some(JobError::Cancelled)) {
                            d.failed = Some(e);
                        }
                        cancel.cancel();
                        return;
                    }
                }
            });
        }
    });
    let d = delivery.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = d.failed {
        return Err(e);
    }
    if d.next < n {
        return Err(cancel.error());
    }
    Ok(())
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
    pool.in_place_scope_fifo(|s| s.spawn_fifo(|_| out = Some(task())));
    out.unwrap_or_else(|| Err(cancel.error()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delivers_in_order_whatever_the_threads() {
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut seen = Vec::new();
            for_each_ordered(
                &pool,
                50,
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

    #[test]
    fn a_consumer_that_goes_away_stops_the_work() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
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
        assert!(computed.load(Ordering::Relaxed) < 100);
    }
}
