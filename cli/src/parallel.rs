//! Running independent jobs on a fixed number of threads.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The threads to use: `requested`, or every core when `None` (at least 1).
pub fn thread_count(requested: Option<usize>) -> usize {
    requested
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
        .max(1)
}

/// `work` applied to every job on `threads` scoped threads, each taking the next job not yet
/// taken; the results in the order of `jobs`. `done` is called (from the worker) after each job.
///
/// Stops handing out jobs after the first `Err` and returns the error of the earliest failed
/// job.
pub fn map_jobs<J, R, E>(
    jobs: &[J],
    threads: usize,
    work: impl Fn(&J) -> Result<R, E> + Sync,
    done: impl Fn() + Sync,
) -> Result<Vec<R>, E>
where
    J: Sync,
    R: Send,
    E: Send,
{
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<R, E>>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads.min(jobs.len()).max(1) {
            scope.spawn(|| {
                while !failed.load(Ordering::Relaxed) {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(index) else { break };
                    let result = work(job);
                    if result.is_err() {
                        failed.store(true, Ordering::Relaxed);
                    }
                    results.lock().expect("no worker panics holding the lock")[index] = Some(result);
                    done();
                }
            });
        }
    });
    // Jobs are left untaken only after a failure, and that failure is among the results.
    results
        .into_inner()
        .expect("no worker panics holding the lock")
        .into_iter()
        .flatten()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_order_of_the_jobs_on_any_thread_count() {
        let jobs: Vec<u64> = (0..50).collect();
        for threads in [1, 2, 7] {
            let squares = map_jobs(&jobs, threads, |j| Ok::<_, ()>(j * j), || {}).unwrap();
            assert_eq!(squares, jobs.iter().map(|j| j * j).collect::<Vec<_>>());
        }
    }

    #[test]
    fn the_earliest_failure_is_returned() {
        let jobs: Vec<u64> = (0..20).collect();
        let result = map_jobs(&jobs, 1, |&j| if j >= 5 { Err(j) } else { Ok(j) }, || {});
        assert_eq!(result, Err(5));
    }
}
