//! Exact time integration of the linear model (docs/model.md §2).
//!
//! Between samples the rail displacement is linear (first-order hold) and its velocity is the
//! constant slope of the step. Appending η and that slope δ to the state makes the whole
//! system autonomous, `ż = Ā·z` with `Ā = [[A, B_η, B_η̇], [0, 0, I], [0, 0, 0]]`, so one matrix
//! exponential gives the exact step: `x_{k+1} = Φ·x_k + Γ_η·η_k + Γ_δ·δ_k`.

use nalgebra::{DMatrix, DVector};

use super::cancel::{Cancel, STEPS_PER_CHECK};
use super::error::SimError;
use super::model::{Model, N_RAIL, StateSpace, StaticSolver};

/// The exact one-step map for a time step `dt`.
#[derive(Clone, Debug)]
pub struct Discretization {
    pub dt: f64,
    /// Φ = e^{A·dt}
    pub phi: DMatrix<f64>,
    /// [Γ_η, Γ_δ]: ns × 16, applied to [η_k; δ_k].
    pub gamma: DMatrix<f64>,
}

impl Discretization {
    pub fn new(ss: &StateSpace, dt: f64) -> Result<Self, SimError> {
        let ns = ss.n_states();
        let n = ns + 2 * N_RAIL;
        let mut abar = DMatrix::zeros(n, n);
        abar.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
        abar.view_mut((0, ns), (ns, N_RAIL)).copy_from(&ss.b_eta);
        abar.view_mut((0, ns + N_RAIL), (ns, N_RAIL))
            .copy_from(&ss.b_deta);
        for r in 0..N_RAIL {
            abar[(ns + r, ns + N_RAIL + r)] = 1.0;
        }
        abar *= dt;
        if abar.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                what: "the discretized system matrix".into(),
            });
        }
        let e = abar.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite {
                what: "the matrix exponential e^{A·dt}".into(),
            });
        }
        Ok(Discretization {
            dt,
            phi: e.view((0, 0), (ns, ns)).into_owned(),
            gamma: e.view((0, ns), (ns, 2 * N_RAIL)).into_owned(),
        })
    }
}

/// Rail inputs sampled on the time grid: `eta[(w, k)]` is rail w (wheel order 1L…4R) at
/// t_k = k·dt, k = 0..=steps.
pub struct RailSamples {
    pub eta: DMatrix<f64>,
}

impl RailSamples {
    pub fn steps(&self) -> usize {
        self.eta.ncols() - 1
    }

    /// [η_k; δ_k] for every step k < steps, δ_k the slope of step k (16 per step), into `u`.
    fn fill_inputs(&self, dt: f64, u: &mut Vec<f64>) {
        let steps = self.steps();
        let eta = self.eta.as_slice();
        // Every element is written below: a kept buffer is only resized, not cleared.
        u.resize(2 * N_RAIL * steps, 0.0);
        for (k, col) in u.chunks_exact_mut(2 * N_RAIL).enumerate() {
            let (now, next) = (&eta[k * N_RAIL..], &eta[(k + 1) * N_RAIL..]);
            for w in 0..N_RAIL {
                col[w] = now[w];
                col[N_RAIL + w] = (next[w] - now[w]) / dt;
            }
        }
    }
}

/// States x_k for k = first..first+count, starting from `x0` at k = 0: a count × ns matrix
/// whose column s is the series of state s.
pub fn states(
    disc: &Discretization,
    x0: &DVector<f64>,
    rails: &RailSamples,
    first: usize,
    count: usize,
) -> DMatrix<f64> {
    let ns = x0.len();
    let mut inputs = Vec::new();
    checked_inputs(rails, disc.dt, first, count, &mut inputs);
    let mut out = DMatrix::zeros(count, ns);
    let record = out.as_mut_slice();
    let kernel = StepKernel::new(&disc.phi, &disc.gamma);
    let run = kernel.run(
        x0.as_slice(),
        &inputs,
        first,
        count,
        Cancel::never(),
        |k, x| {
            for (s, &v) in x.iter().enumerate() {
                record[s * count + k] = v;
            }
        },
    );
    run.expect("a flag that is never set");
    out
}

/// [η_k; δ_k] of every step into `inputs`, checked to cover the record.
fn checked_inputs(rails: &RailSamples, dt: f64, first: usize, count: usize, inputs: &mut Vec<f64>) {
    assert!(
        count > 0 && first + count <= rails.steps() + 1,
        "record exceeds the rail samples"
    );
    rails.fill_inputs(dt, inputs);
}

/// Simulate from static equilibrium on the rails at t = 0 and return the outputs of samples
/// `first..first+count` (warm-up discarded), one contiguous column per output (see
/// [`Simulator::run`]). Compiles a [`Simulator`] for this one run.
pub fn simulate(
    model: &Model,
    disc: &Discretization,
    rails: &RailSamples,
    first: usize,
    count: usize,
) -> Result<DMatrix<f64>, SimError> {
    let simulator = Simulator::new(model, disc);
    let mut buffers = RunBuffers::default();
    let y = simulator.run(rails, first, count, &mut buffers, Cancel::never())?;
    Ok(DMatrix::from_column_slice(count, simulator.n_outputs(), y))
}

/// The exact step and the output rows of one variant, compiled once and shared by every run.
#[derive(Debug)]
pub struct Simulator {
    dt: f64,
    kernel: StepKernel,
    rows: SparseRows,
    /// The factorized stiffness: each run starts from the static equilibrium on its rails.
    statics: StaticSolver,
}

/// The buffers of a run (inputs, a block of states, the outputs), kept between runs so that
/// a realization allocates nothing: every element is written before it is read.
#[derive(Debug, Default)]
pub struct RunBuffers {
    /// The initial state x_0.
    x0: Vec<f64>,
    inputs: Vec<f64>,
    /// [x; u] of [`BLOCK`] consecutive samples, one row of `BLOCK` per coordinate.
    block: Vec<f64>,
    y: Vec<f64>,
}

/// Samples whose states are gathered before the outputs are formed from them: the sparse
/// rows of C then run over contiguous series (vectorized) instead of one sample at a time.
/// A block of [x; u] (54 rows of 64 samples, 27 KB) stays in the L1 cache while a step's
/// state is scattered into it (with 256 samples it did not, and the run was 7 % slower).
const BLOCK: usize = 64;

impl Simulator {
    pub fn new(model: &Model, disc: &Discretization) -> Simulator {
        Simulator {
            dt: disc.dt,
            kernel: StepKernel::new(&disc.phi, &disc.gamma),
            rows: SparseRows::new(&model.ss),
            statics: StaticSolver::new(model),
        }
    }

    pub fn n_outputs(&self) -> usize {
        self.rows.start.len() - 1
    }

    /// The outputs of samples `first..first+count` from static equilibrium on the rails at
    /// t = 0, one contiguous column of `count` per output: `y = C·x + D_η·η + D_η̇·η̇`, η̇ the
    /// mean of the slopes either side of the sample (the input is only known as a
    /// piecewise-linear function). Stops with [`SimError::Cancelled`] once `cancel` is set.
    pub fn run<'b>(
        &self,
        rails: &RailSamples,
        first: usize,
        count: usize,
        buffers: &'b mut RunBuffers,
        cancel: &Cancel,
    ) -> Result<&'b [f64], SimError> {
        let eta0: [f64; N_RAIL] = std::array::from_fn(|w| rails.eta[(w, 0)]);
        let RunBuffers {
            x0,
            inputs,
            block,
            y,
        } = buffers;
        let ns = self.kernel.ns;
        x0.resize(ns, 0.0);
        self.statics.solve(&eta0, x0)?;
        checked_inputs(rails, self.dt, first, count, inputs);
        let n_out = self.n_outputs();
        y.resize(count * n_out, 0.0);
        block.resize((ns + N_INPUT) * BLOCK, 0.0);
        let last_step = rails.steps() - 1;
        let eta = rails.eta.as_slice();
        self.kernel.run(x0, inputs, first, count, cancel, |k, x| {
            let (now, b) = (first + k, k % BLOCK);
            let (states, rails_part) = block.split_at_mut(ns * BLOCK);
            for (row, &v) in states.chunks_exact_mut(BLOCK).zip(x) {
                row[b] = v;
            }
            let (a, c) = (now.saturating_sub(1).min(last_step), now.min(last_step));
            let before = &inputs[a * N_INPUT + N_RAIL..(a + 1) * N_INPUT];
            let after = &inputs[c * N_INPUT + N_RAIL..(c + 1) * N_INPUT];
            let (heights, slopes) = rails_part.split_at_mut(N_RAIL * BLOCK);
            let here = &eta[now * N_RAIL..(now + 1) * N_RAIL];
            for (row, &h) in heights.chunks_exact_mut(BLOCK).zip(here) {
                row[b] = h;
            }
            for ((row, &p), &q) in slopes.chunks_exact_mut(BLOCK).zip(before).zip(after) {
                row[b] = if a == c { q } else { 0.5 * (p + q) };
            }
            if b + 1 == BLOCK || k + 1 == count {
                self.rows
                    .block_outputs(block, k + 1 - (b + 1), b + 1, y, count);
            }
        })?;
        // A NaN or overflow anywhere propagates to the last sample of the outputs it reaches.
        if (0..n_out).any(|o| !y[o * count + count - 1].is_finite()) {
            return Err(SimError::NonFinite {
                what: "the simulated response".into(),
            });
        }
        Ok(&y[..count * n_out])
    }
}

/// The nonzeros of the output rows [C, D_η, D_η̇] in compressed rows: an element force reads
/// only the ≤ 10 coordinates its kinematic row touches, a sixth of a dense row.
#[derive(Debug)]
struct SparseRows {
    start: Vec<usize>,
    /// Column in z = [x; η; η̇] and coefficient.
    entries: Vec<(usize, f64)>,
}

impl SparseRows {
    fn new(ss: &StateSpace) -> Self {
        let mut out = SparseRows {
            start: vec![0],
            entries: Vec::new(),
        };
        for o in 0..ss.c.nrows() {
            let (c, d_eta, d_deta) = (ss.c.row(o), ss.d_eta.row(o), ss.d_deta.row(o));
            let row = c.iter().chain(d_eta.iter()).chain(d_deta.iter()).copied();
            out.entries
                .extend(row.enumerate().filter(|(_, c)| *c != 0.0));
            out.start.push(out.entries.len());
        }
        out
    }

    /// Outputs of the `len` samples from `k0` gathered in `block` (row j of [`BLOCK`] values
    /// is coordinate j of z = [x; η; η̇]) into `y` (column o of `count` is output o). Each
    /// output is summed over its entries in the same order, from the same −0.0, as a dot
    /// product sample by sample would: the figures do not change by a bit. On processors
    /// with AVX2 the same code is compiled for its wider vectors (a multiply and an add per
    /// term, never fused, so the bits are those of the portable build).
    fn block_outputs(&self, block: &[f64], k0: usize, len: usize, y: &mut [f64], count: usize) {
        #[cfg(target_arch = "x86_64")]
        if has_avx512() {
            // SAFETY: AVX-512F was detected.
            return unsafe { self.block_outputs_avx512(block, (k0, len), y, count) };
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: AVX2 was detected just above.
            return unsafe { self.block_outputs_avx2(block, (k0, len), y, count) };
        }
        self.block_outputs_in(block, (k0, len), y, count);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn block_outputs_avx2(
        &self,
        block: &[f64],
        at: (usize, usize),
        y: &mut [f64],
        count: usize,
    ) {
        self.block_outputs_in(block, at, y, count);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2")]
    unsafe fn block_outputs_avx512(
        &self,
        block: &[f64],
        at: (usize, usize),
        y: &mut [f64],
        count: usize,
    ) {
        self.block_outputs_in(block, at, y, count);
    }

    /// [`Self::block_outputs`] in runs of [`LANES`] samples whose sums stay in registers over
    /// all of an output's entries (the output is stored once, not once per entry).
    #[inline(always)]
    fn block_outputs_in(
        &self,
        block: &[f64],
        (k0, len): (usize, usize),
        y: &mut [f64],
        count: usize,
    ) {
        for (o, span) in self.start.windows(2).enumerate() {
            let entries = &self.entries[span[0]..span[1]];
            let out = &mut y[o * count + k0..o * count + k0 + len];
            let mut runs = out.chunks_exact_mut(LANES);
            for (r, run) in (&mut runs).enumerate() {
                let mut acc = [-0.0f64; LANES];
                for &(j, c) in entries {
                    let series = &block[j * BLOCK + r * LANES..j * BLOCK + (r + 1) * LANES];
                    for (a, &z) in acc.iter_mut().zip(series) {
                        *a += c * z;
                    }
                }
                run.copy_from_slice(&acc);
            }
            let rest = runs.into_remainder();
            let from = len - rest.len();
            rest.fill(-0.0);
            for &(j, c) in entries {
                for (yk, &zk) in rest
                    .iter_mut()
                    .zip(&block[j * BLOCK + from..j * BLOCK + len])
                {
                    *yk += c * zk;
                }
            }
        }
    }
}

/// Samples of one output summed together in registers by [`SparseRows::block_outputs`].
const LANES: usize = 16;

/// The recurrence x_{k+1} = Φ·x_k + Γ·u_k, the one inherently sequential part of a run.
///
/// [Φ, Γ] is stored column-major with its rows padded to a multiple of 4 (`stride`), so that
/// `x_{k+1} += column_j·z_j` (z = [x_k; u_k]) runs over whole SIMD vectors. On processors with
/// AVX2 and FMA a kernel that keeps the whole new state in vector registers is chosen at run
/// time (the binary itself stays portable); elsewhere a plain loop the compiler vectorizes.
#[derive(Debug)]
struct StepKernel {
    ns: usize,
    stride: usize,
    /// Columns of Φ, then of Γ (ns + 16 columns of `stride` rows).
    columns: Vec<f64>,
}

const N_INPUT: usize = 2 * N_RAIL;

/// Whether the 8-row kernel may run: AVX-512F beside the AVX2 and FMA of the 4-row one.
/// `METRODYN_NO_AVX512=1` turns it off, so that a benchmark can put both side by side.
#[cfg(target_arch = "x86_64")]
fn has_avx512() -> bool {
    static ALLOWED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ALLOWED.get_or_init(|| {
        std::env::var_os("METRODYN_NO_AVX512").is_none_or(|v| v != "1")
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
    })
}

/// Rows the step kernel holds on the stack (38 states for `electromechanical`, 34 for `spring`).
const MAX_STRIDE: usize = 64;

impl StepKernel {
    fn new(phi: &DMatrix<f64>, gamma: &DMatrix<f64>) -> Self {
        let ns = phi.nrows();
        let stride = ns.div_ceil(4) * 4;
        assert!(stride <= MAX_STRIDE, "{ns} states: at most {MAX_STRIDE}");
        let mut columns = vec![0.0; stride * (ns + N_INPUT)];
        let all = phi.column_iter().chain(gamma.column_iter());
        for (j, col) in all.enumerate() {
            columns[j * stride..j * stride + ns].copy_from_slice(col.as_slice());
        }
        StepKernel {
            ns,
            stride,
            columns,
        }
    }

    /// Advance from `x0` through the inputs u_k ([η_k; δ_k], 16 each), handing each state
    /// x_k, k = first..first+count, to `sink(k − first, x_k)`; looks at `cancel` every
    /// [`STEPS_PER_CHECK`] steps.
    fn run(
        &self,
        x0: &[f64],
        inputs: &[f64],
        first: usize,
        count: usize,
        cancel: &Cancel,
        mut sink: impl FnMut(usize, &[f64]),
    ) -> Result<(), SimError> {
        assert!(inputs.len() >= (first + count - 1) * N_INPUT);
        let mut z = [0.0; MAX_STRIDE + N_INPUT];
        let z = &mut z[..self.ns + N_INPUT];
        z[..self.ns].copy_from_slice(x0);
        for k in 0..first + count {
            if k % STEPS_PER_CHECK == 0 {
                cancel.check()?;
            }
            if k >= first {
                sink(k - first, &z[..self.ns]);
            }
            if k + 1 == first + count {
                break;
            }
            z[self.ns..].copy_from_slice(&inputs[k * N_INPUT..(k + 1) * N_INPUT]);
            self.step(z);
        }
        Ok(())
    }

    /// z[..ns] ← [Φ, Γ]·z. The inputs z[ns..] are consumed: the caller writes the next ones.
    #[inline]
    fn step(&self, z: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if has_avx512() {
            // The 36 rows of `spring` stay with the 4-row kernel: four 8-row vectors and a
            // 4-row tail measured slower than nine 4-row vectors.
            if self.stride == 40 {
                // SAFETY: AVX-512F, AVX2 and FMA were detected; `step_avx512` asserts (in
                // debug builds) the sizes its loads and stores rely on.
                return unsafe { self.step_avx512::<5>(z) };
            }
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: AVX2 and FMA were detected just above; `step_avx` asserts (in debug
            // builds) the sizes its loads and stores rely on.
            match self.stride {
                36 => return unsafe { self.step_avx::<9>(z) },
                40 => return unsafe { self.step_avx::<10>(z) },
                _ => {}
            }
        }
        self.step_portable(z);
    }

    /// `C` vectors of 4 rows: the accumulators stay in registers across all columns, and are
    /// stored straight into z (its first 4·C ≤ ns + 16 entries): the rows past ns are the
    /// zero padding of [Φ, Γ], written over the inputs u_k, which the next step replaces.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn step_avx<const C: usize>(&self, z: &mut [f64]) {
        use std::arch::x86_64::*;
        debug_assert_eq!(self.stride, 4 * C);
        debug_assert_eq!(z.len(), self.ns + N_INPUT);
        debug_assert!(self.columns.len() >= z.len() * self.stride && 4 * C <= z.len());
        // SAFETY: every load is inside `columns` ((ns + 16)·stride values, column j of
        // `stride` = 4·C values for j < z.len()); the stores write z[..4·C], inside z
        // (4·C = stride < ns + 4 ≤ z.len()), after the last load from z.
        unsafe {
            let mut acc = [_mm256_setzero_pd(); C];
            for (j, &zj) in z.iter().enumerate() {
                let zj = _mm256_set1_pd(zj);
                let col = self.columns.as_ptr().add(j * self.stride);
                for (c, a) in acc.iter_mut().enumerate() {
                    *a = _mm256_fmadd_pd(_mm256_loadu_pd(col.add(4 * c)), zj, *a);
                }
            }
            for (c, a) in acc.iter().enumerate() {
                _mm256_storeu_pd(z.as_mut_ptr().add(4 * c), *a);
            }
        }
    }

    /// The 4-row kernel on AVX-512's 8-row vectors, `C` of them (the stride is 8·C). Each row
    /// is the same chain of fused multiply-adds over the columns, in the same order, as in
    /// [`Self::step_avx`]: the same bits, in half the instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn step_avx512<const C: usize>(&self, z: &mut [f64]) {
        use std::arch::x86_64::*;
        debug_assert_eq!(self.stride, 8 * C);
        debug_assert_eq!(z.len(), self.ns + N_INPUT);
        debug_assert!(self.columns.len() >= z.len() * self.stride && self.stride <= z.len());
        // SAFETY: every load is inside `columns` (column j of `stride` = 8·C values for
        // j < z.len()); the stores write z[..stride], inside z (stride < ns + 8 ≤ z.len()),
        // after the last load from z, as in `step_avx`.
        unsafe {
            let mut acc = [_mm512_setzero_pd(); C];
            for (j, &zj) in z.iter().enumerate() {
                let col = self.columns.as_ptr().add(j * self.stride);
                let z8 = _mm512_set1_pd(zj);
                for (c, a) in acc.iter_mut().enumerate() {
                    *a = _mm512_fmadd_pd(_mm512_loadu_pd(col.add(8 * c)), z8, *a);
                }
            }
            for (c, a) in acc.iter().enumerate() {
                _mm512_storeu_pd(z.as_mut_ptr().add(8 * c), *a);
            }
        }
    }

    /// The same product on any processor, with no allocation: the state has at most
    /// [`MAX_STRIDE`] rows.
    fn step_portable(&self, z: &mut [f64]) {
        let mut next = [0.0; MAX_STRIDE];
        let next = &mut next[..self.stride];
        for (col, &zj) in self.columns.chunks_exact(self.stride).zip(z.iter()) {
            for (n, &p) in next.iter_mut().zip(col) {
                *n += p * zj;
            }
        }
        z[..self.ns].copy_from_slice(&next[..self.ns]);
    }
}

/// Classical fourth-order Runge–Kutta on the same piecewise-linear input, `substeps` per
/// sample: the independent reference of docs/model.md §8.2 and the benchmark baseline.
pub fn states_rk4(
    ss: &StateSpace,
    x0: &DVector<f64>,
    rails: &RailSamples,
    dt: f64,
    substeps: usize,
) -> DMatrix<f64> {
    let steps = rails.steps();
    let mut out = DMatrix::zeros(x0.len(), steps + 1);
    out.set_column(0, x0);
    let mut x = x0.clone();
    let h = dt / substeps as f64;
    for k in 0..steps {
        let eta0 = rails.eta.column(k).into_owned();
        let slope = (rails.eta.column(k + 1) - &eta0) / dt;
        let force = |s: f64| &ss.b_eta * (&eta0 + &slope * s) + &ss.b_deta * &slope;
        for m in 0..substeps {
            let s = m as f64 * h;
            let k1 = &ss.a * &x + force(s);
            let k2 = &ss.a * (&x + &k1 * (h / 2.0)) + force(s + h / 2.0);
            let k3 = &ss.a * (&x + &k2 * (h / 2.0)) + force(s + h / 2.0);
            let k4 = &ss.a * (&x + &k3 * h) + force(s + h);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        out.set_column(k + 1, &x);
    }
    out
}

// The accuracy of this module is checked against independent computations in `checks`
// (harmonic response against the transfer function, agreement with Runge–Kutta).

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::vehicle::{Variant, VehicleParams};

    /// The portable path, which runs on processors without AVX2/FMA, gives the state the
    /// dispatched (possibly SIMD) path gives, to rounding, for both variants.
    /// The outputs formed by the dispatched code (AVX-512 or AVX2 where there is one) and by
    /// the portable build of the same loops are the same bits, for a whole block and for a
    /// last block shorter than a run of `LANES`.
    #[test]
    fn dispatched_block_outputs_equal_the_portable_ones() {
        let params = VehicleParams::preset("metro-81-717").unwrap();
        let m = Model::new(&params, Variant::Electromechanical).unwrap();
        let rows = SparseRows::new(&m.ss);
        let n_out = rows.start.len() - 1;
        let n_z = m.ss.n_states() + N_INPUT;
        let block: Vec<f64> = (0..n_z * BLOCK)
            .map(|k| ((k * 7919) % 101) as f64 * 1.3e-3 - 0.07)
            .collect();
        for len in [BLOCK, 37] {
            let count = 2 * BLOCK;
            let (mut a, mut b) = (vec![0.0; n_out * count], vec![0.0; n_out * count]);
            rows.block_outputs(&block, 5, len, &mut a, count);
            rows.block_outputs_in(&block, (5, len), &mut b, count);
            assert!(
                a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "len {len}"
            );
            assert!(a.iter().any(|&x| x != 0.0));
        }
    }

    /// The step kernel of `variant` and a state with inputs to start from.
    fn kernel_and_start(variant: Variant) -> (StepKernel, usize, Vec<f64>) {
        let params = VehicleParams::preset("metro-81-717").unwrap();
        let m = Model::new(&params, variant).unwrap();
        let disc = Discretization::new(&m.ss, 1e-3).unwrap();
        let (ns, n) = (m.ss.n_states(), m.ss.n_states() + N_INPUT);
        let start = (0..n)
            .map(|k| ((k * 7919) % 13) as f64 * 1e-3 - 6e-3)
            .collect();
        (StepKernel::new(&disc.phi, &disc.gamma), ns, start)
    }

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

    /// The 8-row kernel gives the 4-row kernel's bits (same FMA chains, same order) for the
    /// electromechanical variant's 40 rows, the stride it runs on.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx512_step_gives_the_bits_of_the_avx2_step() {
        use std::arch::is_x86_feature_detected as has;
        if !(has!("avx512f") && has!("avx2") && has!("fma")) {
            eprintln!("no AVX-512F here: the 8-row kernel is not run on this machine");
            return;
        }
        let setup = kernel_and_start(Variant::Electromechanical);
        assert_eq!(setup.0.stride, 40);
        // SAFETY: the features were detected above; the stride is 40 = 8·5 = 4·10.
        let (a, b) = stepped_apart(
            &setup,
            |k, z| unsafe { k.step_avx512::<5>(z) },
            |k, z| unsafe { k.step_avx::<10>(z) },
        );
        assert_eq!(a, b);
    }

    #[test]
    fn portable_step_equals_the_dispatched_step() {
        for variant in Variant::ALL {
            let (a, b) = stepped_apart(
                &kernel_and_start(variant),
                StepKernel::step,
                StepKernel::step_portable,
            );
            let scale = a.iter().fold(0.0f64, |s, x| s.max(x.abs()));
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-12 * scale, "{variant:?}: {x} vs {y}");
            }
        }
    }
}
