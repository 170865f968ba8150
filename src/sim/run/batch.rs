//! Run a [`Plan`] on N threads: the command line, the validation report and the benchmarks
//! use it (the service's workers claim pieces one at a time instead).

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::sim::error::SimError;
use crate::sim::piece::plan::Plan;
use crate::sim::piece::result::PieceResult;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::study::Study;

    /// The pieces of `study` run in `order` one after another on a new thread (so with
    /// thread-local FFT plans and buffers of its own) from a new plan, as JSON by piece index.
    fn run_in_order(study: &Study, order: Vec<usize>) -> Vec<String> {
        let study = study.clone();
        std::thread::spawn(move || {
            let plan = Plan::new(study);
            let mut out: Vec<(usize, String)> = order
                .into_iter()
                .map(|k| {
                    (
                        k,
                        serde_json::to_string(&plan.run_piece(k).unwrap()).unwrap(),
                    )
                })
                .collect();
            out.sort();
            out.into_iter().map(|(_, json)| json).collect()
        })
        .join()
        .unwrap()
    }

    #[test]
    fn a_piece_gives_the_same_bits_whatever_its_thread_ran_before() {
        // A standard spectrum: the FFT lengths of its weights change with the speed, so a
        // thread that ran other speeds first has planned other lengths (`numeric::fft`).
        let request = serde_json::from_value(serde_json::json!({
            "track": {"kind": "random", "spectrum": "fra-4"},
            "speeds_kmh": [40, 60, 80],
            "realizations": 1,
            "samples": 4096,
            "warmup_s": 1.0,
        }))
        .unwrap();
        let study = Study::new(request).unwrap();
        let n = study.pieces().len();
        let forward = run_in_order(&study, (0..n).collect());
        let backward = run_in_order(&study, (0..n).rev().collect());
        for (k, (f, b)) in forward.iter().zip(&backward).enumerate() {
            assert!(f == b, "piece {k} differs with the order the pieces ran in");
        }
    }
}
