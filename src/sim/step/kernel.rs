//! The recurrence x_{k+1} = [Φ, Γ]·[x_k; u_k] of the exact discretization (docs/model.md §2):
//! the one inherently sequential part of a run, in kernels chosen at run time for the
//! processor (AVX-512, AVX2 and FMA, or a portable loop), the binary itself portable.

use nalgebra::DMatrix;

use super::contract::Window;
use crate::sim::cancel::Cancel;
use crate::sim::error::SimError;

/// The recurrence x_{k+1} = Φ·x_k + Γ·u_k, the one inherently sequential part of a run.
///
/// [Φ, Γ] is stored column-major with its rows padded to a multiple of 4 or 8 (`stride`), so
/// that `x_{k+1} += column_j·z_j` (z = [x_k; u_k]) runs over whole SIMD vectors. On
/// processors with AVX2 and FMA a kernel that keeps the whole new state in vector registers
/// is chosen at run time (the binary itself stays portable); elsewhere a plain loop the
/// compiler vectorizes.
#[derive(Debug)]
pub struct StepKernel {
    pub ns: usize,
    /// Inputs per step (16 for the whole car: η and δ of 8 rails; 8 for a half).
    pub n_in: usize,
    stride: usize,
    /// Columns of Φ, then of Γ (ns + n_in columns of `stride` rows), from `storage[start..]`.
    storage: Vec<f64>,
    /// Where the columns start in `storage`: on a 64-byte boundary, so that with a stride of
    /// 8·C rows no load of an 8-row vector straddles two cache lines (each did, at the
    /// allocator's 16-byte alignment) and with 4·C rows none of a 4-row vector.
    start: usize,
}

/// Bytes in a cache line, and values.
const LINE_BYTES: usize = 64;
const LINE: usize = LINE_BYTES / std::mem::size_of::<f64>();

/// Inputs a kernel takes per step, at most.
const MAX_INPUT: usize = 16;

/// Whether the 8-row kernel may run: AVX-512F beside the AVX2 and FMA of the 4-row one.
/// `METRODYN_NO_AVX512=1` turns it off, so that a benchmark can put both side by side.
#[cfg(target_arch = "x86_64")]
pub fn has_avx512() -> bool {
    static ALLOWED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ALLOWED.get_or_init(|| {
        std::env::var_os("METRODYN_NO_AVX512").is_none_or(|v| v != "1")
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
    })
}

/// The rows of a column of [Φ, Γ]: `ns` padded to whole 4-row vectors, or to whole 8-row
/// vectors where the 8-row kernel runs and that pads at most 4 rows (the `spring` car's even
/// half: 20 rows as three 8-row vectors instead of five 4-row ones). The padding rows are
/// zeros, so each row's chain of multiply-adds and its bits are the same either way.
fn stride_for(ns: usize, n_in: usize) -> usize {
    #[cfg(target_arch = "x86_64")]
    let wide = has_avx512();
    #[cfg(not(target_arch = "x86_64"))]
    let wide = false;
    let eight = ns.div_ceil(8) * 8;
    if wide && eight - ns <= 4 && eight <= ns + n_in {
        eight
    } else {
        ns.div_ceil(4) * 4
    }
}

/// Rows the step kernel holds on the stack (38 states for `electromechanical`, 34 for `spring`).
const MAX_STRIDE: usize = 64;

impl StepKernel {
    pub fn new(phi: &DMatrix<f64>, gamma: &DMatrix<f64>) -> Self {
        StepKernel::with_stride(phi, gamma, stride_for(phi.nrows(), gamma.ncols()))
    }

    /// The kernel with columns of `stride` rows.
    fn with_stride(phi: &DMatrix<f64>, gamma: &DMatrix<f64>, stride: usize) -> Self {
        let (ns, n_in) = (phi.nrows(), gamma.ncols());
        assert!(stride <= MAX_STRIDE, "{ns} states: at most {MAX_STRIDE}");
        assert!(n_in <= MAX_INPUT && stride <= ns + n_in, "{n_in} inputs");
        let len = stride * (ns + n_in);
        let mut storage = vec![0.0; len + LINE - 1];
        // The heap buffer does not move with the Vec, so the boundary found here stays one.
        let start = storage.as_ptr().align_offset(LINE_BYTES).min(LINE - 1);
        let columns = &mut storage[start..start + len];
        let all = phi.column_iter().chain(gamma.column_iter());
        for (j, col) in all.enumerate() {
            columns[j * stride..j * stride + ns].copy_from_slice(col.as_slice());
        }
        StepKernel {
            ns,
            n_in,
            stride,
            storage,
            start,
        }
    }

    /// The columns of [Φ, Γ], `stride` values each.
    #[inline(always)]
    fn columns(&self) -> &[f64] {
        &self.storage[self.start..self.start + self.stride * (self.ns + self.n_in)]
    }

    /// Advance from `x0` through the inputs u_k that `inputs(k, u)` writes, handing each state
    /// x_k of `window` with its inputs to `sink(k − first, x_k, u_k)`; looks at `cancel` as
    /// [`Window::each_step`] does.
    pub fn run(
        &self,
        x0: &[f64],
        window: Window,
        cancel: &Cancel,
        mut inputs: impl FnMut(usize, &mut [f64]),
        mut sink: impl FnMut(usize, &[f64], &[f64]),
    ) -> Result<(), SimError> {
        let mut z = [0.0; MAX_STRIDE + MAX_INPUT];
        let z = &mut z[..self.ns + self.n_in];
        z[..self.ns].copy_from_slice(x0);
        window.each_step(cancel, |k, last| {
            inputs(k, &mut z[self.ns..]);
            if let Some(at) = window.index(k) {
                let (x, u) = z.split_at(self.ns);
                sink(at, x, u);
            }
            if !last {
                self.step(z);
            }
        })
    }

    /// z[..ns] ← [Φ, Γ]·z. The inputs z[ns..] are consumed: the caller writes the next ones.
    #[inline]
    pub fn step(&self, z: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx512() {
            // SAFETY (every arm): AVX-512F, AVX2 and FMA were detected; `step_avx512` asserts
            // (in debug builds) the sizes its loads and stores rely on. The 36 rows of the
            // whole `spring` car stay with the 4-row kernel: four 8-row vectors and a 4-row
            // tail measured slower than nine 4-row vectors.
            match self.stride {
                16 => return unsafe { self.step_avx512::<2>(z) },
                24 => return unsafe { self.step_avx512::<3>(z) },
                40 => return unsafe { self.step_avx512::<5>(z) },
                _ => {}
            }
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY (every arm): AVX2 and FMA were detected just above; `step_avx` asserts
            // (in debug builds) the sizes its loads and stores rely on.
            match self.stride {
                16 => return unsafe { self.step_avx::<4>(z) },
                20 => return unsafe { self.step_avx::<5>(z) },
                24 => return unsafe { self.step_avx::<6>(z) },
                36 => return unsafe { self.step_avx::<9>(z) },
                40 => return unsafe { self.step_avx::<10>(z) },
                _ => {}
            }
        }
        self.step_portable(z);
    }

    /// `C` vectors of 4 rows: the accumulators stay in registers across all columns, two
    /// chains of multiply-adds per row (even and odd columns, added at the end: one chain
    /// waited on the latency of each multiply-add before the next, and a half's step has too
    /// few rows to hide it), and are stored straight into z (its first 4·C ≤ ns + n_in entries): the rows past ns are the
    /// zero padding of [Φ, Γ], written over the inputs u_k, which the next step replaces.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    // The two chains of each vector are indexed side by side on purpose.
    #[allow(clippy::needless_range_loop)]
    unsafe fn step_avx<const C: usize>(&self, z: &mut [f64]) {
        use std::arch::x86_64::*;
        debug_assert_eq!(self.stride, 4 * C);
        debug_assert_eq!(z.len(), self.ns + self.n_in);
        debug_assert!(self.columns().len() >= z.len() * self.stride && 4 * C <= z.len());
        // SAFETY: every load is inside `columns` ((ns + n_in)·stride values, column j of
        // `stride` = 4·C values for j < z.len()); the stores write z[..4·C], inside z
        // (4·C = stride ≤ ns + n_in = z.len(), asserted in `new`), after the last load from z.
        unsafe {
            let mut acc = [[_mm256_setzero_pd(); C]; 2];
            let base = self.columns().as_ptr();
            let column = |j: usize| base.add(j * self.stride);
            let mut pairs = z.chunks_exact(2);
            for (p, pair) in (&mut pairs).enumerate() {
                let (col0, col1) = (column(2 * p), column(2 * p + 1));
                let (z0, z1) = (_mm256_set1_pd(pair[0]), _mm256_set1_pd(pair[1]));
                for c in 0..C {
                    acc[0][c] = _mm256_fmadd_pd(_mm256_loadu_pd(col0.add(4 * c)), z0, acc[0][c]);
                    acc[1][c] = _mm256_fmadd_pd(_mm256_loadu_pd(col1.add(4 * c)), z1, acc[1][c]);
                }
            }
            if let [last] = pairs.remainder() {
                let (col, zl) = (column(z.len() - 1), _mm256_set1_pd(*last));
                for c in 0..C {
                    acc[0][c] = _mm256_fmadd_pd(_mm256_loadu_pd(col.add(4 * c)), zl, acc[0][c]);
                }
            }
            for c in 0..C {
                let sum = _mm256_add_pd(acc[0][c], acc[1][c]);
                _mm256_storeu_pd(z.as_mut_ptr().add(4 * c), sum);
            }
        }
    }

    /// The 4-row kernel on AVX-512's 8-row vectors, `C` of them (the stride is 8·C). Each row
    /// is the same chain of fused multiply-adds over the columns, in the same order, as in
    /// [`Self::step_avx`]: the same bits, in half the instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    // The two chains of each vector are indexed side by side on purpose.
    #[allow(clippy::needless_range_loop)]
    unsafe fn step_avx512<const C: usize>(&self, z: &mut [f64]) {
        use std::arch::x86_64::*;
        debug_assert_eq!(self.stride, 8 * C);
        debug_assert_eq!(z.len(), self.ns + self.n_in);
        debug_assert!(self.columns().len() >= z.len() * self.stride && self.stride <= z.len());
        // SAFETY: every load is inside `columns` (column j of `stride` = 8·C values for
        // j < z.len()); the stores write z[..stride], inside z (stride ≤ z.len(), asserted in
        // `new`), after the last load from z, as in `step_avx`.
        unsafe {
            let mut acc = [[_mm512_setzero_pd(); C]; 2];
            let base = self.columns().as_ptr();
            let column = |j: usize| base.add(j * self.stride);
            let mut pairs = z.chunks_exact(2);
            for (p, pair) in (&mut pairs).enumerate() {
                let (col0, col1) = (column(2 * p), column(2 * p + 1));
                let (z0, z1) = (_mm512_set1_pd(pair[0]), _mm512_set1_pd(pair[1]));
                for c in 0..C {
                    acc[0][c] = _mm512_fmadd_pd(_mm512_loadu_pd(col0.add(8 * c)), z0, acc[0][c]);
                    acc[1][c] = _mm512_fmadd_pd(_mm512_loadu_pd(col1.add(8 * c)), z1, acc[1][c]);
                }
            }
            if let [last] = pairs.remainder() {
                let (col, zl) = (column(z.len() - 1), _mm512_set1_pd(*last));
                for c in 0..C {
                    acc[0][c] = _mm512_fmadd_pd(_mm512_loadu_pd(col.add(8 * c)), zl, acc[0][c]);
                }
            }
            for c in 0..C {
                let sum = _mm512_add_pd(acc[0][c], acc[1][c]);
                _mm512_storeu_pd(z.as_mut_ptr().add(8 * c), sum);
            }
        }
    }

    /// The same product on any processor, with no allocation: the state has at most
    /// [`MAX_STRIDE`] rows.
    fn step_portable(&self, z: &mut [f64]) {
        let mut next = [0.0; MAX_STRIDE];
        let next = &mut next[..self.stride];
        for (col, &zj) in self.columns().chunks_exact(self.stride).zip(z.iter()) {
            for (n, &p) in next.iter_mut().zip(col) {
                *n += p * zj;
            }
        }
        z[..self.ns].copy_from_slice(&next[..self.ns]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kernel of `ns` states and `n_in` inputs (a contraction, so that 200 steps stay
    /// bounded) and a state with inputs to start from.
    fn kernel_and_start(ns: usize, n_in: usize) -> (StepKernel, usize, Vec<f64>) {
        let (phi, gamma, start) = matrices_and_start(ns, n_in);
        (StepKernel::new(&phi, &gamma), ns, start)
    }

    /// The Φ, Γ and start of [`kernel_and_start`].
    fn matrices_and_start(ns: usize, n_in: usize) -> (DMatrix<f64>, DMatrix<f64>, Vec<f64>) {
        let entry = |i: usize, j: usize| (((i * 31 + j * 17) % 23) as f64 - 11.0) / 11.0;
        let phi = DMatrix::from_fn(ns, ns, |i, j| 0.9 * entry(i, j) / ns as f64);
        let gamma = DMatrix::from_fn(ns, n_in, |i, j| entry(i + 5, j) * 1e-2);
        let start = (0..ns + n_in)
            .map(|k| ((k * 7919) % 13) as f64 * 1e-3 - 6e-3)
            .collect();
        (phi, gamma, start)
    }

    /// The sizes the runs step: the electromechanical car's halves (22, 16) and whole (38),
    /// the spring car's (20, 14; 34).
    const SIZES: [(usize, usize); 6] = [(22, 8), (16, 8), (38, 16), (20, 8), (14, 8), (34, 16)];

    /// Two kernels from the same state through 200 steps, the inputs written before every
    /// step as in a run: the states they end in.
    fn stepped_apart(
        (kernel, ns, start): &(StepKernel, usize, Vec<f64>),
        mut one: impl FnMut(&StepKernel, &mut [f64]),
        mut other: impl FnMut(&StepKernel, &mut [f64]),
    ) -> (Vec<f64>, Vec<f64>) {
        let (mut a, mut b) = (start.clone(), start.clone());
        for _ in 0..200 {
            a[*ns..].copy_from_slice(&start[*ns..]);
            b[*ns..].copy_from_slice(&start[*ns..]);
            one(kernel, &mut a);
            other(kernel, &mut b);
        }
        a.truncate(*ns);
        b.truncate(*ns);
        (a, b)
    }

    /// A kernel's step, as the tests hand it around.
    type Step = fn(&StepKernel, &mut [f64]);

    /// The 8-row kernel gives the 4-row kernel's bits (same FMA chains, same order) on each
    /// stride it runs on: 16 and 24 (the halves), 40 (the whole electromechanical car).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx512_step_gives_the_bits_of_the_avx2_step() {
        use std::arch::is_x86_feature_detected as has;
        if !(has!("avx512f") && has!("avx2") && has!("fma")) {
            eprintln!("no AVX-512F here: the 8-row kernel is not run on this machine");
            return;
        }
        // SAFETY (each pair): the features were detected above; the stride is the 8·C of
        // the 8-row kernel and the 4·C' of the 4-row one, as asserted.
        let pairs: [(usize, usize, Step, Step); 3] = [
            (
                16,
                8,
                |k, z| unsafe { k.step_avx512::<2>(z) },
                |k, z| unsafe { k.step_avx::<4>(z) },
            ),
            (
                22,
                8,
                |k, z| unsafe { k.step_avx512::<3>(z) },
                |k, z| unsafe { k.step_avx::<6>(z) },
            ),
            (
                38,
                16,
                |k, z| unsafe { k.step_avx512::<5>(z) },
                |k, z| unsafe { k.step_avx::<10>(z) },
            ),
        ];
        for (ns, n_in, wide, narrow) in pairs {
            let setup = kernel_and_start(ns, n_in);
            assert_eq!(setup.0.stride, ns.div_ceil(8) * 8);
            let (a, b) = stepped_apart(&setup, wide, narrow);
            assert_eq!(a, b, "{ns} states");
        }
    }

    /// The spring car's even half, 20 rows, is padded to 24 for the 8-row kernel (what a run
    /// on an AVX-512 processor gets): the same bits as its 20 rows by the 4-row kernel.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn a_half_padded_for_the_avx512_step_keeps_the_bits_of_the_avx2_step() {
        use std::arch::is_x86_feature_detected as has;
        if !(has!("avx512f") && has!("avx2") && has!("fma") && has_avx512()) {
            eprintln!("no AVX-512F here: the 8-row kernel is not run on this machine");
            return;
        }
        let (phi, gamma, start) = matrices_and_start(20, 8);
        let (wide, narrow, ns) = (
            StepKernel::new(&phi, &gamma),
            StepKernel::with_stride(&phi, &gamma, 20),
            20,
        );
        assert_eq!(wide.stride, 24);
        let (mut a, mut b) = (start.clone(), start.clone());
        for _ in 0..200 {
            a[ns..].copy_from_slice(&start[ns..]);
            b[ns..].copy_from_slice(&start[ns..]);
            // SAFETY: the features were detected above; the strides are 24 = 8·3 and 20 = 4·5.
            unsafe {
                wide.step_avx512::<3>(&mut a);
                narrow.step_avx::<5>(&mut b);
            }
        }
        assert!(a[..ns].iter().any(|v| v.abs() > 1e-6), "the state vanished");
        assert_eq!(a[..ns], b[..ns], "the spring car's even half");
    }

    /// The portable path, which runs on processors without AVX2/FMA, gives the state the
    /// dispatched (possibly SIMD) path gives, to rounding, for every size a run steps.
    #[test]
    fn portable_step_equals_the_dispatched_step() {
        for (ns, n_in) in SIZES {
            let (a, b) = stepped_apart(
                &kernel_and_start(ns, n_in),
                StepKernel::step,
                StepKernel::step_portable,
            );
            let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            assert!(scale > 1e-6, "{ns} states: the test state vanished");
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12 * scale, "{ns} states: {x} vs {y}");
            }
        }
    }
}
