//! Many runs at once. Workers take the next config from a shared counter, so the work spreads over
//! the cores, while each run stays a pure function of its own config: results do not depend on the
//! number of threads or on which thread ran what.

use crate::config::{ConfigError, RunConfig};
use crate::engine::run_until;
use crate::metrics::Summary;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Run every config (traces off) on `threads` threads (0: one per core); results in config order.
pub fn run_many(configs: &[RunConfig], threads: usize) -> Vec<Result<Summary, ConfigError>> {
    run_many_until(configs, threads, &AtomicBool::new(false)).expect("never asked to stop")
}

/// [`run_many`], until `stop` is set (by another thread): then the runs under way stop within a few
/// hundredths of a second, no more start, and the answer is `None`.
pub fn run_many_until(
    configs: &[RunConfig],
    threads: usize,
    stop: &AtomicBool,
) -> Option<Vec<Result<Summary, ConfigError>>> {
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Summary, ConfigError>>>> =
        Mutex::new((0..configs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads.min(configs.len().max(1)) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= configs.len() || stop.load(Ordering::Relaxed) {
                    break;
                }
                let mut cfg = configs[k].clone();
                cfg.record_trace = false;
                // the runs share the cores out; each runs on its own thread
                cfg.threads = 1;
                let r = match run_until(&cfg, &mut || !stop.load(Ordering::Relaxed)) {
                    Ok(Some(r)) => Ok(r.summary),
                    Ok(None) => break,
                    Err(e) => Err(e),
                };
                results
                    .lock()
                    .expect("no worker panics while holding the lock")[k] = Some(r);
            });
        }
    });
    if stop.load(Ordering::Relaxed) {
        return None;
    }
    Some(
        results
            .into_inner()
            .expect("workers are done")
            .into_iter()
            .map(|r| r.expect("every config ran"))
            .collect(),
    )
}
