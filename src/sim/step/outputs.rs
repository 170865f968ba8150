//! The outputs formed from the states a run records (docs/model.md §2):
//! `y = C·x + D_η·η + D_η̇·η̇`, a block of samples at a time, with each output's running sums
//! kept as it is formed. The rows are sparse: an element force reads only the ≤ 10
//! coordinates its kinematic row touches, a sixth of a dense row.

use nalgebra::DMatrix;

use super::contract::Window;

#[cfg(target_arch = "x86_64")]
use super::kernel::has_avx512;

/// Samples whose states are gathered before the outputs are formed from them: the sparse
/// rows of C then run over contiguous series (vectorized) instead of one sample at a time.
/// A block of [x; u] (54 rows of 64 samples, 27 KB) stays in the L1 cache while a step's
/// state is scattered into it (with 256 samples it did not, and the run was 7 % slower).
pub const BLOCK: usize = 64;

/// The nonzeros of the output rows [C, D_η, D_η̇] in compressed rows: an element force reads
/// only the ≤ 10 coordinates its kinematic row touches, a sixth of a dense row.
#[derive(Debug)]
pub struct SparseRows {
    start: Vec<usize>,
    /// Column in z = [x; η; η̇] and coefficient.
    entries: Vec<(usize, f64)>,
}

impl SparseRows {
    pub fn n_outputs(&self) -> usize {
        self.start.len() - 1
    }

    pub fn new(c: &DMatrix<f64>, d_eta: &DMatrix<f64>, d_deta: &DMatrix<f64>) -> Self {
        let mut out = SparseRows {
            start: vec![0],
            entries: Vec::new(),
        };
        for o in 0..c.nrows() {
            let (c, d_eta, d_deta) = (c.row(o), d_eta.row(o), d_deta.row(o));
            let row = c.iter().chain(d_eta.iter()).chain(d_deta.iter()).copied();
            out.entries
                .extend(row.enumerate().filter(|(_, c)| *c != 0.0));
            out.start.push(out.entries.len());
        }
        out
    }

    /// Outputs of the samples `at` of the record gathered in `block` (row j of [`BLOCK`]
    /// values is coordinate j of z = [x; η; η̇], from the block's start) into `y`,
    /// each run of [`LANES`] samples also added to the output's running sums in `sums`. Each
    /// output is summed over its entries in the same order, from −0.0, for every sample. On
    /// processors with AVX-512 or AVX2 and FMA the same loops are compiled for their wider
    /// vectors with each product and sum fused (half the instructions; the figures differ
    /// from the portable build's by rounding).
    pub fn block_outputs(&self, block: &[f64], at: Window, y: Columns, sums: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx512() {
            // SAFETY: AVX-512F, AVX2 and FMA were detected.
            return unsafe { self.block_outputs_avx512(block, at, y, sums) };
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: AVX2 and FMA were detected just above.
            return unsafe { self.block_outputs_avx2(block, at, y, sums) };
        }
        self.block_outputs_in::<false>(block, at, y, sums);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn block_outputs_avx2(&self, block: &[f64], at: Window, y: Columns, sums: &mut [f64]) {
        self.block_outputs_in::<true>(block, at, y, sums);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn block_outputs_avx512(&self, block: &[f64], at: Window, y: Columns, sums: &mut [f64]) {
        self.block_outputs_in::<true>(block, at, y, sums);
    }

    /// [`Self::block_outputs`] in runs of [`WIDE`] (then [`LANES`]) samples, by [`run_of`].
    #[inline(always)]
    fn block_outputs_in<const FUSED: bool>(
        &self,
        block: &[f64],
        at: Window,
        Columns { y, count }: Columns,
        sums: &mut [f64],
    ) {
        let (k0, len) = (at.first, at.count);
        debug_assert_eq!(
            k0 % LANES,
            0,
            "runs of LANES line up with the record's lanes"
        );
        for (o, span) in self.start.windows(2).enumerate() {
            let entries = &self.entries[span[0]..span[1]];
            let out = &mut y[o * count + k0..o * count + k0 + len];
            let lanes = &mut sums[o * LANES..(o + 1) * LANES];
            let mut done = 0;
            while done + WIDE <= len {
                let acc = run_of::<WIDE, FUSED>(entries, block, done);
                keep_run(&acc, &mut out[done..done + WIDE], lanes);
                done += WIDE;
            }
            if done + LANES <= len {
                let acc = run_of::<LANES, FUSED>(entries, block, done);
                keep_run(&acc, &mut out[done..done + LANES], lanes);
                done += LANES;
            }
            let rest = &mut out[done..];
            rest.fill(-0.0);
            for &(j, c) in entries {
                for (yk, &zk) in rest
                    .iter_mut()
                    .zip(&block[j * BLOCK + done..j * BLOCK + len])
                {
                    *yk = term::<FUSED>(*yk, c, zk);
                }
            }
        }
    }
}

/// a + c·z, fused where the processor has a fused multiply-add (without one `mul_add` is a
/// slow call).
#[inline(always)]
fn term<const FUSED: bool>(a: f64, c: f64, z: f64) -> f64 {
    if FUSED { c.mul_add(z, a) } else { a + c * z }
}

/// An output's samples `from..from + N` of the block, summed over its entries in `N`
/// registers' lanes (the output is stored once, not once per entry).
#[inline(always)]
fn run_of<const N: usize, const FUSED: bool>(
    entries: &[(usize, f64)],
    block: &[f64],
    from: usize,
) -> [f64; N] {
    let mut acc = [-0.0f64; N];
    for &(j, c) in entries {
        let series = &block[j * BLOCK + from..j * BLOCK + from + N];
        for (a, &z) in acc.iter_mut().zip(series) {
            *a = term::<FUSED>(*a, c, z);
        }
    }
    acc
}

/// A run's samples into the output, and into its running sums [`LANES`] at a time, in order.
#[inline(always)]
fn keep_run(acc: &[f64], out: &mut [f64], lanes: &mut [f64]) {
    out.copy_from_slice(acc);
    for part in acc.chunks_exact(LANES) {
        for (l, a) in lanes.iter_mut().zip(part) {
            *l += a;
        }
    }
}

/// Samples summed side by side by [`run_of`] in a block's whole runs: four AVX-512 (eight
/// AVX2) registers, so that four chains of multiply-adds overlap (with two, each entry
/// waited for the latency of the last: the output rows ran at half the adder's rate).
const WIDE: usize = 2 * LANES;

/// The outputs a block is formed into: column o of `count` samples is output o.
pub struct Columns<'a> {
    pub y: &'a mut [f64],
    pub count: usize,
}

/// The lanes of [`lane_sum`](crate::sim::numeric::lanes::lane_sum): each lane's running sum is kept as the outputs are
/// formed, in the order that function adds them.
const LANES: usize = crate::sim::numeric::lanes::LANES;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::car::model::Model;
    use crate::sim::car::vehicle::{Variant, VehicleParams};
    use crate::sim::step::contract::N_INPUT;

    /// The outputs formed by the dispatched code (fused, on AVX-512 or AVX2 where there is
    /// one) and by the portable build of the same loops agree to rounding, for a whole block
    /// and for a last block shorter than a run of `LANES`.
    #[test]
    fn dispatched_block_outputs_equal_the_portable_ones() {
        let params = VehicleParams::preset("metro-81-717").unwrap();
        let m = Model::new(&params, Variant::Electromechanical).unwrap();
        let rows = SparseRows::new(&m.ss.c, &m.ss.d_eta, &m.ss.d_deta);
        let n_out = rows.start.len() - 1;
        let n_z = m.ss.n_states() + N_INPUT;
        let block: Vec<f64> = (0..n_z * BLOCK)
            .map(|k| ((k * 7919) % 101) as f64 * 1.3e-3 - 0.07)
            .collect();
        for len in [BLOCK, 37] {
            let count = 2 * BLOCK;
            let (mut a, mut b) = (vec![0.0; n_out * count], vec![0.0; n_out * count]);
            let mut sums = vec![-0.0; n_out * LANES];
            let at = Window::new(16, len);
            let columns = |y| Columns { y, count };
            rows.block_outputs(&block, at, columns(&mut a), &mut sums);
            rows.block_outputs_in::<false>(&block, at, columns(&mut b), &mut sums);
            for (o, span) in rows.start.windows(2).enumerate() {
                // Each of an output's terms rounds once in either build.
                let bound: f64 = rows.entries[span[0]..span[1]]
                    .iter()
                    .map(|&(_, c)| c.abs() * 0.07)
                    .sum::<f64>()
                    * 4.0
                    * f64::EPSILON
                    * (span[1] - span[0]) as f64;
                for k in 0..count {
                    let (x, y) = (a[o * count + k], b[o * count + k]);
                    assert!((x - y).abs() <= bound, "len {len}, output {o}: {x} vs {y}");
                }
            }
            assert!(a.iter().any(|&x| x != 0.0));
        }
    }
}
