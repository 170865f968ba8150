//! A run of the time method (docs/model.md §2): a [`Stepper`] over sampled rails from the
//! static equilibrium at t = 0, its record's outputs formed from the states it hands over.

use nalgebra::DMatrix;

use super::contract::{Keeps, N_INPUT, Stepper, Window};
use super::discretization::Discretization;
use super::halves::MirrorSplit;
use super::nonlinear::{self, ElementRecord};
use super::outputs::{BLOCK, SparseRows};
use super::rails::RailSamples;
use super::record::{AbsorberPowers, Record, RecordBuffers};
use super::whole::WholeCar;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, OutputKind, StaticSolver};
use crate::sim::error::SimError;
use crate::sim::numeric::lanes::{LANES, lanes};

/// A stepper and the output rows of one variant, compiled once and shared by every run.
#[derive(Debug)]
pub struct Simulator {
    dt: f64,
    stepper: Box<dyn Stepper>,
    rows: SparseRows,
    /// Values per state the stepper hands over (the columns of its output rows).
    width: usize,
    /// The factorized stiffness: each run starts from the static equilibrium on its rails.
    statics: StaticSolver,
    /// The model's floor accelerations, which a controlled run keeps between its samples.
    floor_outputs: usize,
}

/// The buffers of a run (a block of states, the outputs and their sums), kept between runs
/// so that a realization allocates nothing: every element is written before it is read.
#[derive(Debug, Default)]
pub struct RunBuffers {
    /// The initial state x_0.
    x0: Vec<f64>,
    block: Vec<f64>,
    y: Vec<f64>,
    /// Per output, [`LANES`] running sums of its samples.
    sums: Vec<f64>,
    /// A controlled run: per absorber, the load resistance held from each sample (Ω), and the
    /// absorbers' powers over the record.
    resistance: Vec<f64>,
    powers: Option<AbsorberPowers>,
    /// A nonlinear run: what the record saw of the elements.
    elements: ElementRecord,
    /// A controlled run: the floor accelerations between the samples.
    between: Vec<f64>,
    /// Keep nothing between the samples, whatever the stepper could keep.
    samples_only: bool,
}

impl RunBuffers {
    /// The buffers of runs that keep their outputs at the samples only (a warm-up, whose
    /// floor accelerations the Wb weighting hears and no f_e counts).
    pub fn samples_only() -> RunBuffers {
        RunBuffers {
            samples_only: true,
            ..RunBuffers::default()
        }
    }
}

/// The floor accelerations of a run between its samples (see
/// [`super::record::BetweenRecord`]).
#[derive(Clone, Copy, Debug)]
pub struct Between<'b> {
    /// Instants per step, the sample's among them.
    pub per_step: usize,
    /// The floor outputs, in the model's order.
    pub outputs: usize,
    /// After sample k (k + 1 < count), instant j, floor output p at
    /// `(k·(per_step − 1) + j − 1)·outputs + p`.
    pub values: &'b [f64],
}

impl Between<'_> {
    /// Floor output p over the record in time order: each sample, then its step's instants.
    pub fn in_time<'s>(&'s self, p: usize, samples: &'s [f64]) -> impl Iterator<Item = &'s f64> {
        let inside = self.per_step - 1;
        samples.iter().enumerate().flat_map(move |(k, y)| {
            let after = (k + 1 < samples.len()).then(|| {
                let step = inside * self.outputs;
                self.values[k * step..(k + 1) * step]
                    .iter()
                    .skip(p)
                    .step_by(self.outputs)
            });
            std::iter::once(y).chain(after.into_iter().flatten())
        })
    }
}

/// The outputs of a run: column o of `count` samples is output o.
pub struct RunOutputs<'b> {
    y: &'b [f64],
    pub count: usize,
    /// Output o's samples start at `o·stride` of `y`: `count` for a run's outputs, the
    /// record's for a stretch of it.
    stride: usize,
    sums: &'b [f64],
    /// A controlled run: absorber j's resistance over the step from sample k at
    /// `[j·count + k]`.
    pub resistance: Option<&'b [f64]>,
    /// A controlled run: the absorbers' powers, exact over the record.
    pub powers: Option<&'b AbsorberPowers>,
    /// A nonlinear run: what the record saw of its elements (docs/nonlinear.md §3).
    pub elements: Option<&'b ElementRecord>,
    /// A controlled run: its floor accelerations between the samples.
    pub between: Option<Between<'b>>,
}

impl<'b> RunOutputs<'b> {
    /// The outputs of a run made otherwise (an independent integration, in a test): `y`
    /// output-major with `count` samples each, `sums` their [`lanes`](crate::sim::numeric::lanes::lanes)
    /// one output after the other.
    #[cfg(test)]
    pub fn of(
        (y, count, sums): (&'b [f64], usize, &'b [f64]),
        (resistance, powers): (Option<&'b [f64]>, Option<&'b AbsorberPowers>),
        between: Option<Between<'b>>,
    ) -> RunOutputs<'b> {
        RunOutputs {
            y,
            count,
            stride: count,
            sums,
            resistance,
            powers,
            elements: None,
            between,
        }
    }

    pub fn outputs(&self) -> usize {
        self.y.len().div_ceil(self.stride)
    }

    /// Samples `from..from + count` of every output, read in place, with their lane sums
    /// into `sums` (as a run keeps them): the outputs of a stretch of the record, to measure
    /// on its own. What a controlled or nonlinear run keeps beside its outputs is not carried.
    pub fn stretch<'s>(
        &'s self,
        (from, count): (usize, usize),
        sums: &'s mut Vec<f64>,
    ) -> RunOutputs<'s> {
        sums.clear();
        for o in 0..self.outputs() {
            sums.extend_from_slice(&lanes(&self.row(o)[from..from + count]));
        }
        let sums: &'s Vec<f64> = sums;
        // Output o of the stretch starts at o·stride + from of the record's samples.
        let end = (self.outputs() - 1) * self.stride + from + count;
        RunOutputs {
            y: &self.y[from..end],
            count,
            stride: self.stride,
            sums,
            resistance: None,
            powers: None,
            elements: None,
            between: None,
        }
    }

    pub fn row(&self, o: usize) -> &[f64] {
        &self.y[o * self.stride..o * self.stride + self.count]
    }

    /// Σ of output o's samples, added in the order of
    /// [`lane_sum`](crate::sim::numeric::lanes::lane_sum), so its very bits: the sums were
    /// kept as the outputs were formed, while they were in the cache (a pass over the 8 MB of
    /// a record for its mean was 6 % of a piece).
    pub fn sum(&self, o: usize) -> f64 {
        let tail = &self.row(o)[self.count / LANES * LANES..];
        self.sums[o * LANES..(o + 1) * LANES]
            .iter()
            .chain(tail)
            .sum()
    }
}

impl Simulator {
    /// The simulator of `model` for steps of `dt`: the nonlinear car's step where it has
    /// nonlinear elements, else its mirror halves where it is symmetric (every car the
    /// parameters can describe is; see [`MirrorSplit`]): only what it steps is discretized,
    /// the whole car (a 54 × 54 exponential) only where it cannot split.
    pub fn new(model: &Model, dt: f64) -> Result<Simulator, SimError> {
        if let Some(stepper) = nonlinear::stepper_of(model, dt)? {
            return Ok(Simulator::with(model, dt, Box::new(stepper)));
        }
        let stepper: Box<dyn Stepper> = match MirrorSplit::new(&model.ss, dt) {
            Some(split) => Box::new(split),
            None => Box::new(WholeCar::new(&Discretization::new(&model.ss, dt)?)),
        };
        Ok(Simulator::with(model, dt, stepper))
    }

    /// The simulator that steps the whole car: the baseline of the halves' benchmark.
    pub fn whole(model: &Model, disc: &Discretization) -> Simulator {
        Simulator::with(model, disc.dt, Box::new(WholeCar::new(disc)))
    }

    /// The simulator of `model` stepped by `stepper` (a controlled car's, say).
    pub fn with(model: &Model, dt: f64, stepper: Box<dyn Stepper>) -> Simulator {
        let ss = &model.ss;
        let c = stepper.output_rows(model);
        debug_assert_eq!(c.nrows(), ss.c.nrows());
        Simulator {
            dt,
            width: c.ncols(),
            rows: SparseRows::new(&c, &ss.d_eta, &ss.d_deta),
            stepper,
            statics: StaticSolver::new(model),
            floor_outputs: model.output_indices(OutputKind::FloorAcceleration).count(),
        }
    }

    /// The stepper's name (`halves`, `whole`, `controlled`, `nonlinear`).
    pub fn stepper(&self) -> &'static str {
        self.stepper.name()
    }

    /// Whether the run holds nonlinear elements (docs/nonlinear.md).
    pub fn is_nonlinear(&self) -> bool {
        self.stepper.keeps().elements
    }

    pub fn n_outputs(&self) -> usize {
        self.rows.n_outputs()
    }

    /// The outputs of the samples of `window` from static equilibrium on the rails at t = 0,
    /// one contiguous column of `window.count` per output: `y = C·x + D_η·η + D_η̇·η̇`, η̇ the
    /// mean of the slopes either side of the sample (the input is only known as a
    /// piecewise-linear function). Stops with [`SimError::Cancelled`] once `cancel` is set.
    pub fn run<'b>(
        &self,
        rails: &RailSamples,
        window: Window,
        buffers: &'b mut RunBuffers,
        cancel: &Cancel,
    ) -> Result<RunOutputs<'b>, SimError> {
        rails.check_window(window);
        assert_eq!(rails.dt, self.dt, "rails sampled at the simulator's step");
        let keeps = self.keeps_into(buffers);
        self.size(buffers, window.count, keeps);
        let RunBuffers {
            x0,
            block,
            y,
            sums,
            resistance,
            powers,
            elements,
            between,
            ..
        } = buffers;
        self.statics.solve(&rails.at_start(), x0)?;
        let (n_out, count) = (self.n_outputs(), window.count);
        let (per_step, floor) = (keeps.between.max(1), self.floor_outputs);
        let inputs = rails.inputs();
        // The slopes of the step before the sample: at t = 0 there is none, and the slope
        // after stands alone (the mean of it with itself is itself, exactly).
        let before = std::array::from_fn(|w| inputs.slope(window.first.saturating_sub(1), w));
        let buffers = RecordBuffers {
            block,
            y,
            sums,
            resistance,
            powers,
            elements,
            between: (per_step, floor, between),
        };
        let mut record = Record::new(&self.rows, self.width, window, before, buffers);
        self.stepper.run(x0, rails, window, cancel, &mut record)?;
        finite(y, (n_out, count))?;
        Ok(RunOutputs {
            y: &y[..count * n_out],
            count,
            stride: count,
            sums,
            resistance: keeps.resistances.then_some(&resistance[..]),
            powers: powers.as_ref(),
            elements: keeps.elements.then_some(&*elements),
            between: (per_step > 1).then_some(Between {
                per_step,
                outputs: floor,
                values: between,
            }),
        })
    }
}

/// A NaN or overflow anywhere propagates to the last sample of the outputs it reaches: the
/// outputs `y` (`n_out` of `count` samples) are finite if their last samples are.
fn finite(y: &[f64], (n_out, count): (usize, usize)) -> Result<(), SimError> {
    match (0..n_out).all(|o| y[o * count + count - 1].is_finite()) {
        true => Ok(()),
        false => Err(SimError::NonFinite {
            what: "the simulated response".into(),
        }),
    }
}

impl Simulator {
    /// What a run into `buffers` keeps: the stepper's, without the instants between the
    /// samples where the buffers keep the samples only.
    fn keeps_into(&self, buffers: &RunBuffers) -> Keeps {
        let mut keeps = self.stepper.keeps();
        if buffers.samples_only {
            keeps.between = 0;
        }
        keeps
    }

    /// `buffers` sized for a run of `count` samples whose stepper keeps `keeps`, their sums
    /// and powers cleared.
    fn size(&self, buffers: &mut RunBuffers, count: usize, keeps: Keeps) {
        let n_out = self.n_outputs();
        buffers.x0.resize(self.stepper.n_states(), 0.0);
        buffers.y.resize(count * n_out, 0.0);
        buffers.sums.clear();
        buffers.sums.resize(n_out * LANES, -0.0);
        buffers.block.resize((self.width + N_INPUT) * BLOCK, 0.0);
        let resistances = if keeps.resistances { 4 * count } else { 0 };
        buffers.resistance.resize(resistances, 0.0);
        buffers.powers = None;
        let inside = keeps.between.max(1) - 1;
        let between = count.saturating_sub(1) * inside * self.floor_outputs;
        buffers.between.resize(between, 0.0);
    }
}

/// Simulate from static equilibrium on the rails at t = 0 and return the outputs of the
/// samples of `window` (warm-up discarded), one contiguous column per output (see
/// [`Simulator::run`]). Compiles a [`Simulator`] for this one run.
pub fn simulate(
    model: &Model,
    rails: &RailSamples,
    window: Window,
) -> Result<DMatrix<f64>, SimError> {
    let simulator = Simulator::new(model, rails.dt)?;
    let mut buffers = RunBuffers::default();
    let run = simulator.run(rails, window, &mut buffers, Cancel::never())?;
    Ok(DMatrix::from_column_slice(
        window.count,
        simulator.n_outputs(),
        run.y,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stretch_reads_the_records_samples_in_place() {
        let (outputs, count) = (3, 37);
        let y: Vec<f64> = (0..outputs * count)
            .map(|k| (k as f64 * 0.37).sin())
            .collect();
        let sums: Vec<f64> = (0..outputs)
            .flat_map(|o| lanes(&y[o * count..(o + 1) * count]))
            .collect();
        let record = RunOutputs::of((&y, count, &sums), (None, None), None);
        let mut kept = Vec::new();
        for (from, n) in [(0, 37), (5, 19), (20, 17), (36, 1)] {
            let part = record.stretch((from, n), &mut kept);
            assert_eq!((part.outputs(), part.count), (outputs, n));
            for o in 0..outputs {
                let by_hand = &y[o * count + from..o * count + from + n];
                assert_eq!(part.row(o), by_hand);
                // The lanes, then the samples past the last whole lane, as a run adds them.
                let tail = &by_hand[n / LANES * LANES..];
                let lane_sum: f64 = lanes(by_hand).iter().chain(tail).sum();
                assert_eq!(part.sum(o), lane_sum);
            }
        }
    }
}
