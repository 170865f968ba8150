//! Exact time integration of the linear model (docs/model.md §2): the runs of the exact step
//! ([`Discretization`]) on sampled rails, with the outputs formed from the states.

use nalgebra::{DMatrix, DVector};

use crate::sim::cancel::Cancel;
use crate::sim::car::mirror::MirrorSplit;
use crate::sim::car::model::{Model, N_RAIL, StateSpace, StaticSolver};
use crate::sim::control::ControlledStepper;
use crate::sim::error::SimError;
use crate::sim::indicators;
pub use crate::sim::methods::discretization::Discretization;
use crate::sim::methods::nonlinear::{self, ElementRecord, NonlinearStepper};
use crate::sim::methods::step_kernel::StepKernel;
#[cfg(target_arch = "x86_64")]
use crate::sim::methods::step_kernel::has_avx512;

/// Rail inputs sampled on the time grid: `eta[(w, k)]` is rail w (wheel order 1L…4R) at
/// t_k = k·dt, k = 0..=steps.
pub struct RailSamples {
    pub eta: DMatrix<f64>,
}

impl RailSamples {
    pub fn steps(&self) -> usize {
        self.eta.ncols() - 1
    }

    /// The samples of the record `first..first+count`, checked to lie inside the rails.
    fn check_record(&self, first: usize, count: usize) {
        assert!(
            count > 0 && first + count <= self.steps() + 1,
            "record exceeds the rail samples"
        );
    }
}

/// The inputs of step k, [η_k; δ_k] with δ_k = (η_{k+1} − η_k)/dt the slope of the step,
/// formed from the rail samples as each step needs them (a buffer of every step's inputs
/// was 5 MB written and read again per run: 5 % of a run, in memory traffic).
#[derive(Clone, Copy)]
struct Inputs<'a> {
    eta: &'a [f64],
    /// The last step of the rails (steps − 1).
    last_step: usize,
    /// 1/dt: a product, not a quotient per slope (a division was a further 1 %; the slope
    /// differs by at most an ulp).
    per_dt: f64,
}

impl<'a> Inputs<'a> {
    fn new(rails: &'a RailSamples, dt: f64) -> Self {
        Inputs {
            eta: rails.eta.as_slice(),
            last_step: rails.steps() - 1,
            per_dt: 1.0 / dt,
        }
    }

    /// The rail heights η_k at sample k.
    #[inline(always)]
    fn heights(&self, k: usize) -> &'a [f64] {
        &self.eta[k * N_RAIL..(k + 1) * N_RAIL]
    }

    /// The slope of rail w over step k; past the last step, that of the last step (the
    /// slope the outputs of the last sample see).
    #[inline(always)]
    fn slope(&self, k: usize, w: usize) -> f64 {
        let k = k.min(self.last_step);
        (self.eta[(k + 1) * N_RAIL + w] - self.eta[k * N_RAIL + w]) * self.per_dt
    }

    /// [η_k; δ_k] into `u` (16 values).
    #[inline(always)]
    fn step_into(&self, k: usize, u: &mut [f64]) {
        let (heights, slopes) = u.split_at_mut(N_RAIL);
        heights.copy_from_slice(self.heights(k));
        for (w, d) in slopes.iter_mut().enumerate() {
            *d = self.slope(k, w);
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
    rails.check_record(first, count);
    let mut out = DMatrix::zeros(count, ns);
    let record = out.as_mut_slice();
    let kernel = StepKernel::new(&disc.phi, &disc.gamma);
    let inputs = Inputs::new(rails, disc.dt);
    let run = kernel.run(
        x0.as_slice(),
        (first, count),
        Cancel::never(),
        |k, u| inputs.step_into(k, u),
        |k, x, _| {
            for (s, &v) in x.iter().enumerate() {
                record[s * count + k] = v;
            }
        },
    );
    run.expect("a flag that is never set");
    out
}

/// Simulate from static equilibrium on the rails at t = 0 and return the outputs of samples
/// `first..first+count` (warm-up discarded), one contiguous column per output (see
/// [`Simulator::run`]). Compiles a [`Simulator`] for this one run.
pub fn simulate(
    model: &Model,
    dt: f64,
    rails: &RailSamples,
    first: usize,
    count: usize,
) -> Result<DMatrix<f64>, SimError> {
    let simulator = Simulator::new(model, dt)?;
    let mut buffers = RunBuffers::default();
    let run = simulator.run(rails, first, count, &mut buffers, Cancel::never())?;
    Ok(DMatrix::from_column_slice(
        count,
        simulator.n_outputs(),
        run.y,
    ))
}

/// The exact step and the output rows of one variant, compiled once and shared by every run.
#[derive(Debug)]
pub struct Simulator {
    dt: f64,
    stepper: Stepper,
    rows: SparseRows,
    /// The factorized stiffness: each run starts from the static equilibrium on its rails.
    statics: StaticSolver,
}

/// The buffers of a run (a block of states, the outputs and their sums), kept between runs
/// so that a realization allocates nothing: every element is written before it is read.
#[derive(Debug, Default)]
pub struct RunBuffers {
    /// The initial state x_0.
    x0: Vec<f64>,
    /// [x; u] of [`BLOCK`] consecutive samples, one row of `BLOCK` per coordinate.
    block: Vec<f64>,
    y: Vec<f64>,
    /// Per output, [`LANES`] running sums of its samples.
    sums: Vec<f64>,
    /// A controlled run: per absorber, the load resistance held from each sample (Ω), and the
    /// power the held part of the load takes over the step from it (W).
    resistance: Vec<f64>,
    held_w: Vec<f64>,
    /// A nonlinear run: what the record saw of the elements.
    elements: ElementRecord,
}

/// The outputs of a run: column o of `count` samples is output o.
pub struct RunOutputs<'b> {
    pub y: &'b [f64],
    pub count: usize,
    sums: &'b [f64],
    /// A controlled run: absorber j's resistance over the step from sample k at
    /// `[j·count + k]`.
    pub resistance: Option<&'b [f64]>,
    /// A controlled run: the mean power the load's part above r_min takes over the step from
    /// sample k, ΔR_k·i_{k+1}·∫i dt / dt, at `[j·count + k]` (0 after the last sample).
    pub held_w: Option<&'b [f64]>,
    /// A nonlinear run: what the record saw of its elements (docs/nonlinear.md §3).
    pub elements: Option<&'b ElementRecord>,
}

impl RunOutputs<'_> {
    pub fn outputs(&self) -> usize {
        self.y.len() / self.count
    }

    pub fn row(&self, o: usize) -> &[f64] {
        &self.y[o * self.count..(o + 1) * self.count]
    }

    /// Σ of output o's samples, added in the order of [`indicators::lane_sum`], so its very
    /// bits: the sums were kept as the outputs were formed, while they were in the cache
    /// (a pass over the 8 MB of a record for its mean was 6 % of a piece).
    pub fn sum(&self, o: usize) -> f64 {
        let tail = &self.row(o)[self.count / LANES * LANES..];
        self.sums[o * LANES..(o + 1) * LANES]
            .iter()
            .chain(tail)
            .sum()
    }
}

/// Inputs of a step of the whole car: η and δ of each rail.
const N_INPUT: usize = 2 * N_RAIL;

/// Samples whose states are gathered before the outputs are formed from them: the sparse
/// rows of C then run over contiguous series (vectorized) instead of one sample at a time.
/// A block of [x; u] (54 rows of 64 samples, 27 KB) stays in the L1 cache while a step's
/// state is scattered into it (with 256 samples it did not, and the run was 7 % slower).
const BLOCK: usize = 64;

/// The step of a run: the two mirror halves of a symmetric car, the whole car, the whole
/// car with its load resistances set by a control law, or with its nonlinear elements.
#[derive(Debug)]
enum Stepper {
    Halves(MirrorSplit),
    Whole(StepKernel),
    Controlled(Box<ControlledStepper>),
    Nonlinear(Box<NonlinearStepper>),
}

impl Stepper {
    /// Step from x0 through the record, handing each sample's state (in one or two parts) and
    /// inputs to `sink`; a controlled run's resistances go to `resistance` (absorber-major), a
    /// nonlinear run's element forces to the sink as the second part, what it saw to `seen`.
    fn run(
        &self,
        (x0, record, cancel): (&[f64], (usize, usize), &Cancel),
        inputs: impl FnMut(usize, &mut [f64]),
        mut sink: impl FnMut(usize, [&[f64]; 2], &[f64]),
        (resistance, held_w, seen): (&mut [f64], &mut [f64], &mut ElementRecord),
    ) -> Result<(), SimError> {
        match self {
            Stepper::Halves(split) => split.run(x0, record, cancel, inputs, sink),
            Stepper::Whole(kernel) => {
                let whole = |k: usize, x: &[f64], u: &[f64]| sink(k, [x, &[]], u);
                kernel.run(x0, record, cancel, inputs, whole)
            }
            Stepper::Controlled(stepper) => {
                let count = record.1;
                let keep = |k: usize, x: &[f64], u: &[f64], r: &[f64; 4]| {
                    for (j, &r) in r.iter().enumerate() {
                        resistance[j * count + k] = r;
                    }
                    sink(k, [x, &[]], u)
                };
                stepper.run(x0, record, cancel, (inputs, keep), held_w)
            }
            Stepper::Nonlinear(stepper) => {
                let with_forces = |k: usize, x: &[f64], w: &[f64], u: &[f64]| sink(k, [x, w], u);
                let x0 = &x0[..stepper.n_states()];
                stepper.run(x0, record, cancel, inputs, with_forces, seen)
            }
        }
    }

    fn ns(&self) -> usize {
        match self {
            Stepper::Halves(split) => split.n_states(),
            Stepper::Whole(kernel) => kernel.ns,
            Stepper::Controlled(stepper) => stepper.n_states(),
            // The element forces are read by the outputs as states past the car's.
            Stepper::Nonlinear(stepper) => stepper.n_states() + stepper.elements().len(),
        }
    }
}

impl Simulator {
    /// The simulator of `model` for steps of `dt`, stepping its mirror halves where it is
    /// symmetric (every car the parameters can describe is; see [`MirrorSplit`]): only what it
    /// steps is discretized, the whole car (a 54 × 54 exponential) only where it cannot split.
    pub fn new(model: &Model, dt: f64) -> Result<Simulator, SimError> {
        if let Some(stepper) = nonlinear::stepper_of(model, dt)? {
            return Ok(Simulator::with(
                model,
                dt,
                Stepper::Nonlinear(Box::new(stepper)),
            ));
        }
        let stepper = match MirrorSplit::new(&model.ss, dt) {
            Some(split) => Stepper::Halves(split),
            None => {
                let disc = Discretization::new(&model.ss, dt)?;
                Stepper::Whole(StepKernel::new(&disc.phi, &disc.gamma))
            }
        };
        Ok(Simulator::with(model, dt, stepper))
    }

    /// The simulator that steps the whole car: the baseline of the halves' benchmark.
    pub fn whole(model: &Model, disc: &Discretization) -> Simulator {
        let stepper = Stepper::Whole(StepKernel::new(&disc.phi, &disc.gamma));
        Simulator::with(model, disc.dt, stepper)
    }

    /// The simulator of a controlled variant: `model` assembled at the law's r_min.
    pub fn controlled(model: &Model, dt: f64, stepper: ControlledStepper) -> Simulator {
        Simulator::with(model, dt, Stepper::Controlled(Box::new(stepper)))
    }

    fn with(model: &Model, dt: f64, stepper: Stepper) -> Simulator {
        let ss = &model.ss;
        // The outputs read the states the run steps: the halves' where it steps halves.
        let c = match &stepper {
            Stepper::Halves(split) => split.rows_of_halves(&ss.c),
            Stepper::Whole(_) | Stepper::Controlled(_) => ss.c.clone(),
            Stepper::Nonlinear(stepper) => {
                let forces = nonlinear::output_rows(model, stepper.elements());
                let mut c =
                    ss.c.clone()
                        .resize_horizontally(ss.n_states() + forces.ncols(), 0.0);
                c.columns_mut(ss.n_states(), forces.ncols())
                    .copy_from(&forces);
                c
            }
        };
        Simulator {
            dt,
            stepper,
            rows: SparseRows::new(&c, &ss.d_eta, &ss.d_deta),
            statics: StaticSolver::new(model),
        }
    }

    /// Whether the run holds nonlinear elements (docs/nonlinear.md).
    pub fn is_nonlinear(&self) -> bool {
        matches!(self.stepper, Stepper::Nonlinear(_))
    }

    /// Whether the run steps the car's mirror halves.
    pub fn splits(&self) -> bool {
        matches!(self.stepper, Stepper::Halves(_))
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
    ) -> Result<RunOutputs<'b>, SimError> {
        rails.check_record(first, count);
        let eta0: [f64; N_RAIL] = std::array::from_fn(|w| rails.eta[(w, 0)]);
        let RunBuffers {
            x0,
            block,
            y,
            sums,
            resistance,
            held_w,
            elements,
        } = buffers;
        let ns = self.stepper.ns();
        x0.resize(ns, 0.0);
        self.statics.solve(&eta0, x0)?;
        let n_out = self.n_outputs();
        y.resize(count * n_out, 0.0);
        sums.clear();
        sums.resize(n_out * LANES, -0.0);
        block.resize((ns + N_INPUT) * BLOCK, 0.0);
        let inputs = Inputs::new(rails, self.dt);
        // The slopes of the step before the sample: at t = 0 there is none, and the slope
        // after stands alone (the mean of it with itself is itself, exactly).
        let mut before: [f64; N_RAIL] =
            std::array::from_fn(|w| inputs.slope(first.saturating_sub(1), w));
        let write_inputs = |k: usize, u: &mut [f64]| inputs.step_into(k, u);
        let sink = |k: usize, parts: [&[f64]; 2], u: &[f64]| {
            let b = k % BLOCK;
            let (states, rails_part) = block.split_at_mut(ns * BLOCK);
            let mut rows = states.chunks_exact_mut(BLOCK);
            for part in parts {
                // The part first: a zip stops on its first side's end without taking a row.
                for (&v, row) in part.iter().zip(&mut rows) {
                    row[b] = v;
                }
            }
            let (heights, slopes) = rails_part.split_at_mut(N_RAIL * BLOCK);
            let (here, after) = u.split_at(N_RAIL);
            for (row, &h) in heights.chunks_exact_mut(BLOCK).zip(here) {
                row[b] = h;
            }
            for ((row, p), &q) in slopes.chunks_exact_mut(BLOCK).zip(&mut before).zip(after) {
                row[b] = 0.5 * (*p + q);
                *p = q;
            }
            if b + 1 == BLOCK || k + 1 == count {
                let at = (k + 1 - (b + 1), b + 1);
                self.rows.block_outputs(block, at, (y, count), sums);
            }
        };
        let record = (first, count);
        let controlled = matches!(self.stepper, Stepper::Controlled(_));
        resistance.resize(if controlled { 4 * count } else { 0 }, 0.0);
        held_w.clear();
        held_w.resize(resistance.len(), 0.0);
        let run = (x0.as_slice(), record, cancel);
        self.stepper
            .run(run, write_inputs, sink, (resistance, held_w, elements))?;
        // A NaN or overflow anywhere propagates to the last sample of the outputs it reaches.
        if (0..n_out).any(|o| !y[o * count + count - 1].is_finite()) {
            return Err(SimError::NonFinite {
                what: "the simulated response".into(),
            });
        }
        Ok(RunOutputs {
            y: &y[..count * n_out],
            count,
            sums,
            resistance: controlled.then_some(&resistance[..]),
            held_w: controlled.then_some(&held_w[..]),
            elements: self.is_nonlinear().then_some(&*elements),
        })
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
    fn new(c: &DMatrix<f64>, d_eta: &DMatrix<f64>, d_deta: &DMatrix<f64>) -> Self {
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

    /// Outputs of the `len` samples from `k0` (`at`) gathered in `block` (row j of [`BLOCK`]
    /// values is coordinate j of z = [x; η; η̇]) into `y` (column o of `count` is output o),
    /// each run of [`LANES`] samples also added to the output's running sums in `sums`. Each
    /// output is summed over its entries in the same order, from −0.0, for every sample. On
    /// processors with AVX-512 or AVX2 and FMA the same loops are compiled for their wider
    /// vectors with each product and sum fused (half the instructions; the figures differ
    /// from the portable build's by rounding).
    fn block_outputs(&self, block: &[f64], at: (usize, usize), y: Out, sums: &mut [f64]) {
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
    unsafe fn block_outputs_avx2(
        &self,
        block: &[f64],
        at: (usize, usize),
        y: Out,
        sums: &mut [f64],
    ) {
        self.block_outputs_in::<true>(block, at, y, sums);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn block_outputs_avx512(
        &self,
        block: &[f64],
        at: (usize, usize),
        y: Out,
        sums: &mut [f64],
    ) {
        self.block_outputs_in::<true>(block, at, y, sums);
    }

    /// [`Self::block_outputs`] in runs of [`WIDE`] (then [`LANES`]) samples, by [`run_of`].
    #[inline(always)]
    fn block_outputs_in<const FUSED: bool>(
        &self,
        block: &[f64],
        (k0, len): (usize, usize),
        (y, count): Out,
        sums: &mut [f64],
    ) {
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

/// The outputs a block is formed into: all of them, and the samples of each (`count`).
type Out<'a> = (&'a mut [f64], usize);

/// The lanes of [`indicators::lane_sum`]: each lane's running sum is kept as the outputs are
/// formed, in the order that function adds them.
const LANES: usize = indicators::LANES;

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
    use crate::sim::car::vehicle::{Variant, VehicleParams};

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
            rows.block_outputs(&block, (16, len), (&mut a, count), &mut sums);
            rows.block_outputs_in::<false>(&block, (16, len), (&mut b, count), &mut sums);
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
