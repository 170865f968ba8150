//! A sum in a fixed order of lanes: the records' means are added this way as the outputs are
//! formed (while they are in the cache) and by the statistics afterwards, so both give the
//! same bits, and the compiler vectorizes the lanes.

/// Running sums kept side by side: two AVX-512 or four AVX2 vectors.
pub const LANES: usize = 16;

/// Σ q in [`LANES`] running sums: lane i adds the samples k ≡ i (mod `LANES`) in order,
/// from −0.0; then the lanes in order, then the samples past the last whole run of `LANES`.
#[inline(always)]
pub fn lane_sum(q: &[f64]) -> f64 {
    let acc = lanes(q);
    acc.iter().chain(q.chunks_exact(LANES).remainder()).sum()
}

/// The [`LANES`] running sums of [`lane_sum`] over the whole runs of `q` (the samples past the
/// last whole run left out).
#[inline(always)]
pub fn lanes(q: &[f64]) -> [f64; LANES] {
    // −0.0 is the identity of addition (a record of −0.0 sums to −0.0, as `Iterator::sum`).
    let mut acc = [-0.0; LANES];
    for c in q.chunks_exact(LANES) {
        for (a, &x) in acc.iter_mut().zip(c) {
            *a += x;
        }
    }
    acc
}
