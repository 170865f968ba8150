//! Run a [`Plan`] on N threads: the command line, the validation report and the benchmarks
//! use it (the service's workers claim pieces one at a time instead).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::sim::error::SimError;
use crate::sim::indicators::measures::PieceResult;
use crate::sim::run::plan::Plan;
use crate::sim::study::PieceSpec;

/// Run every piece on `threads` threads, calling `progress(pieces done, piece, ok)` after
/// each. Pieces are independent and deterministic, so the result does not depend on the
/// thread count or the order; it is sorted by piece index.
pub fn run_all(
    plan: &Plan,
    threads: usize,
    progress: &(dyn Fn(usize, &PieceSpec, bool) + Sync),
) -> Result<Vec<PieceResult>, SimError> {
    let specs = plan.pieces();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Result<PieceResult, SimError>>> = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads.clamp(1, specs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(spec) = specs.get(k) else { break };
                    let r = plan.run_piece(k);
                    let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                    progress(n, spec, r.is_ok());
                    results.lock().expect("no panic holds the lock").push(r);
                }
            });
        }
    });
    let mut out = results
        .into_inner()
        .expect("no panic holds the lock")
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    out.sort_by_key(|p| p.index);
    Ok(out)
}

/// The number of threads to use when none is asked for: all cores.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
