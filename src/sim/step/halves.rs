//! The car split into its two mirror halves (docs/model.md §2, "Symmetric and antisymmetric
//! halves").
//!
//! The car is the same on its left and its right: mirroring it maps bounce and pitch to
//! themselves, roll to minus itself, and swaps the left and right absorber currents and rails.
//! In coordinates that are even or odd under the mirror (bounce, pitch, the sums of left and
//! right currents and rails; roll, their differences) the system falls into two independent
//! halves, and so does its exact step: Φ and Γ are block-diagonal. A step of the halves costs
//! 22·30 + 16·24 multiply-adds where the whole car's costs 38·54 (electromechanical), and
//! the step was about a third of a run. The halves are discretized on their own; the step
//! they give is the whole car's to the rounding of the exponentials, and closer to a fine
//! Runge–Kutta (tested; the golden studies hold to 1e-9).
//!
//! Should a car ever not be symmetric (the check below finds a coupling between the halves),
//! the simulator keeps the whole-car step.

use nalgebra::DMatrix;

use super::contract::{N_INPUT, State, Stepper, Window};
use super::discretization::Discretization;
use super::kernel::StepKernel;
use super::rails::RailSamples;
use super::record::Record;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, N_RAIL, StateSpace, dof};
use crate::sim::error::SimError;

/// One state of a half: a physical state as it is, or the sum or the difference of a
/// mirrored pair (left, right).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Coord {
    Own(usize),
    Sum(usize, usize),
    Diff(usize, usize),
}

/// The halves of a symmetric car, each with its exact step.
#[derive(Debug)]
pub struct MirrorSplit {
    /// The even half (bounce, pitch, sums), then the odd half (roll, differences).
    halves: [Half; 2],
    /// T⁻¹: the physical state of the halves' states [even; odd] (a pair is (sum ± difference)/2).
    t_inv: DMatrix<f64>,
}

#[derive(Debug)]
struct Half {
    coords: Vec<Coord>,
    kernel: StepKernel,
}

/// Rail inputs per half and step: η and δ of the 4 wheelsets' sums (or differences).
const HALF_INPUTS: usize = N_RAIL;

/// Couplings between the halves smaller than this, relative to the largest entry, are the
/// rounding of an exactly symmetric assembly (they are exactly zero for the preset cars).
const COUPLING_TOLERANCE: f64 = 1e-14;

impl MirrorSplit {
    /// The halves of `ss` discretized for `dt`; `None` when the system is not symmetric
    /// (or a half cannot be discretized: the whole car's step is then used).
    pub fn new(ss: &StateSpace, dt: f64) -> Option<MirrorSplit> {
        let ns = ss.n_states();
        let halves = classes(ns, ss.n_current);
        let (t, t_inv) = transforms(ns, &halves);
        let a = &t * &ss.a * &t_inv;
        let (r_inv_even, r_inv_odd) = rail_inverses();
        let b = |m: &DMatrix<f64>, r: &DMatrix<f64>| &t * m * r;
        let inputs = [
            (b(&ss.b_eta, &r_inv_even), b(&ss.b_deta, &r_inv_even)),
            (b(&ss.b_eta, &r_inv_odd), b(&ss.b_deta, &r_inv_odd)),
        ];
        let rows = [0..halves[0].len(), halves[0].len()..ns];
        let coupled = |m: &DMatrix<f64>, r: &std::ops::Range<usize>, c: std::ops::Range<usize>| {
            m.view((r.start, c.start), (r.len(), c.len())).amax() > COUPLING_TOLERANCE * m.amax()
        };
        let crossed = |h: usize| {
            let (other, (eta, deta)) = (&rows[1 - h], &inputs[h]);
            coupled(&a, &rows[h], other.clone())
                || coupled(eta, other, 0..eta.ncols())
                || coupled(deta, other, 0..deta.ncols())
        };
        if crossed(0) || crossed(1) {
            return None;
        }
        let mut built = Vec::with_capacity(2);
        for (h, coords) in halves.into_iter().enumerate() {
            let r = &rows[h];
            let part = StateSpace {
                a: a.view((r.start, r.start), (r.len(), r.len())).into_owned(),
                b_eta: inputs[h].0.rows(r.start, r.len()).into_owned(),
                b_deta: inputs[h].1.rows(r.start, r.len()).into_owned(),
                c: DMatrix::zeros(0, r.len()),
                d_eta: DMatrix::zeros(0, HALF_INPUTS / 2),
                d_deta: DMatrix::zeros(0, HALF_INPUTS / 2),
                n_current: 0,
            };
            let disc = Discretization::new(&part, dt).ok()?;
            built.push(Half {
                coords,
                kernel: StepKernel::new(&disc.phi, &disc.gamma),
            });
        }
        let halves: [Half; 2] = built.try_into().expect("two halves");
        Some(MirrorSplit { halves, t_inv })
    }

    /// The halves' step kernels, the even half's first (a benchmark steps them alone).
    pub fn kernels(&self) -> [&StepKernel; 2] {
        [&self.halves[0].kernel, &self.halves[1].kernel]
    }

    /// The length of the buffer [`MirrorSplit::step`] works in: each half's states and
    /// rails, the even half first.
    pub fn buffer_len(&self) -> usize {
        self.halves.iter().map(|h| h.kernel.ns + HALF_INPUTS).sum()
    }

    /// `buffer` ← the halves' states of the physical state `x`, for a stepper that changes
    /// the physical state between steps (the controlled car, docs/control.md §1).
    pub fn load(&self, x: &[f64], buffer: &mut [f64]) {
        let (even, odd) = buffer.split_at_mut(self.halves[0].kernel.ns + HALF_INPUTS);
        self.split(x, even, odd);
    }

    /// One step of both halves in `buffer` with the physical inputs `u`, and the physical
    /// state it reaches into `x`.
    pub fn step(&self, u: &[f64; N_INPUT], buffer: &mut [f64], x: &mut [f64]) {
        let (ne, no) = (self.halves[0].kernel.ns, self.halves[1].kernel.ns);
        let (even, odd) = buffer.split_at_mut(ne + HALF_INPUTS);
        split_rails(u, &mut even[ne..], &mut odd[no..]);
        self.halves[0].kernel.step(even);
        self.halves[1].kernel.step(odd);
        // The odd half first: a pair's difference waits in x[l] for its sum.
        for (c, &v) in self.halves[1].coords.iter().zip(&odd[..no]) {
            match *c {
                Coord::Own(i) | Coord::Diff(i, _) | Coord::Sum(i, _) => x[i] = v,
            }
        }
        for (c, &v) in self.halves[0].coords.iter().zip(&even[..ne]) {
            match *c {
                Coord::Own(i) => x[i] = v,
                Coord::Sum(l, r) | Coord::Diff(l, r) => {
                    let difference = x[l];
                    x[l] = 0.5 * (v + difference);
                    x[r] = 0.5 * (v - difference);
                }
            }
        }
    }

    /// The halves' states of the physical state `x`.
    fn split(&self, x: &[f64], even: &mut [f64], odd: &mut [f64]) {
        for (half, z) in self.halves.iter().zip([even, odd]) {
            for (zi, c) in z.iter_mut().zip(&half.coords) {
                *zi = match *c {
                    Coord::Own(i) => x[i],
                    Coord::Sum(l, r) => x[l] + x[r],
                    Coord::Diff(l, r) => x[l] - x[r],
                };
            }
        }
    }
}

impl Stepper for MirrorSplit {
    fn name(&self) -> &'static str {
        "halves"
    }

    fn n_states(&self) -> usize {
        self.t_inv.nrows()
    }

    /// The rows as rows of the halves' states [even; odd].
    fn output_rows(&self, model: &Model) -> DMatrix<f64> {
        &model.ss.c * &self.t_inv
    }

    /// As the whole car's step: the halves' states handed over as [even, odd] with the
    /// physical inputs (16: η and δ of the 8 rails).
    fn run(
        &self,
        start: &[f64],
        rails: &RailSamples,
        window: Window,
        cancel: &Cancel,
        record: &mut Record<'_>,
    ) -> Result<(), SimError> {
        let (ne, no) = (self.halves[0].kernel.ns, self.halves[1].kernel.ns);
        let mut z = [[0.0; MAX_HALF]; 2];
        let [even, odd] = &mut z;
        let (even, odd) = (&mut even[..ne + HALF_INPUTS], &mut odd[..no + HALF_INPUTS]);
        self.split(start, even, odd);
        let inputs = rails.inputs();
        let mut u = [0.0; N_INPUT];
        window.each_step(cancel, |k, last| {
            inputs.step_into(k, &mut u);
            split_rails(&u, &mut even[ne..], &mut odd[no..]);
            if let Some(at) = window.index(k) {
                record.sample(at, State::parts(&even[..ne], &odd[..no]), &u);
            }
            if !last {
                self.halves[0].kernel.step(even);
                self.halves[1].kernel.step(odd);
            }
        })
    }
}

/// States a half holds with its inputs, at most (22 + 8 for the electromechanical car).
const MAX_HALF: usize = 40;

/// The physical inputs [η; δ] of the 8 rails (wheel order 1L, 1R, …) as the even half's
/// sums and the odd half's differences of each wheelset's left and right rail.
#[inline(always)]
fn split_rails(u: &[f64; N_INPUT], even: &mut [f64], odd: &mut [f64]) {
    for (part, at) in [(0, 0), (N_RAIL, N_RAIL / 2)] {
        for j in 0..N_RAIL / 2 {
            let (left, right) = (u[part + 2 * j], u[part + 2 * j + 1]);
            even[at + j] = left + right;
            odd[at + j] = left - right;
        }
    }
}

/// The states of each half: displacements and velocities of the coordinates even (bounce,
/// pitch) or odd (roll) under the mirror, then the sums or differences of the left and
/// right currents of each bogie's central sets (in the order 1L, 1R, 2L, 2R).
fn classes(ns: usize, n_current: usize) -> [Vec<Coord>; 2] {
    let rolls = [
        dof::BODY_ROLL,
        dof::bogie(0) + 2,
        dof::bogie(1) + 2,
        dof::wheelset(0) + 1,
        dof::wheelset(1) + 1,
        dof::wheelset(2) + 1,
        dof::wheelset(3) + 1,
    ];
    let (mut even, mut odd) = (Vec::new(), Vec::new());
    for i in 0..2 * N_DOF {
        let half = if rolls.contains(&(i % N_DOF)) {
            &mut odd
        } else {
            &mut even
        };
        half.push(Coord::Own(i));
    }
    for pair in 0..n_current / 2 {
        let (l, r) = (2 * N_DOF + 2 * pair, 2 * N_DOF + 2 * pair + 1);
        even.push(Coord::Sum(l, r));
        odd.push(Coord::Diff(l, r));
    }
    debug_assert_eq!(even.len() + odd.len(), ns);
    [even, odd]
}

/// T (physical → halves, the even half's states first) and its inverse.
fn transforms(ns: usize, halves: &[Vec<Coord>; 2]) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut t = DMatrix::zeros(ns, ns);
    let mut t_inv = DMatrix::zeros(ns, ns);
    for (row, c) in halves.iter().flatten().enumerate() {
        match *c {
            Coord::Own(i) => {
                t[(row, i)] = 1.0;
                t_inv[(i, row)] = 1.0;
            }
            Coord::Sum(l, r) | Coord::Diff(l, r) => {
                let sign = if matches!(c, Coord::Sum(..)) {
                    1.0
                } else {
                    -1.0
                };
                t[(row, l)] = 1.0;
                t[(row, r)] = sign;
                t_inv[(l, row)] = 0.5;
                t_inv[(r, row)] = 0.5 * sign;
            }
        }
    }
    (t, t_inv)
}

/// The columns of the inverse rail transform that give each half's inputs: a wheelset's rails
/// are (sum ± difference)/2, so a half's input matrix is B·R⁻¹ restricted to its columns.
fn rail_inverses() -> (DMatrix<f64>, DMatrix<f64>) {
    let mut even = DMatrix::zeros(N_RAIL, N_RAIL / 2);
    let mut odd = DMatrix::zeros(N_RAIL, N_RAIL / 2);
    for j in 0..N_RAIL / 2 {
        even[(2 * j, j)] = 0.5;
        even[(2 * j + 1, j)] = 0.5;
        odd[(2 * j, j)] = 0.5;
        odd[(2 * j + 1, j)] = -0.5;
    }
    (even, odd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::car::vehicle::{Variant, VehicleParams};
    use crate::sim::step::reference::{recorded_states, states_rk4};
    use crate::sim::step::whole::WholeCar;

    fn model(variant: Variant) -> Model {
        Model::new(&VehicleParams::preset("metro-81-717").unwrap(), variant).unwrap()
    }

    /// Both cars split, into halves of the sizes the kernels are dispatched for.
    #[test]
    fn both_preset_cars_split_into_their_halves() {
        for (variant, sizes) in [
            (Variant::Spring, [20, 14]),
            (Variant::Electromechanical, [22, 16]),
        ] {
            let split = MirrorSplit::new(&model(variant).ss, 1e-3).expect("symmetric");
            assert_eq!(split.halves.each_ref().map(|h| h.kernel.ns), sizes);
        }
    }

    /// A car made asymmetric (a stiffness that couples bounce to roll) keeps the whole step.
    #[test]
    fn an_asymmetric_car_is_not_split() {
        let mut ss = model(Variant::Electromechanical).ss;
        ss.a[(N_DOF + dof::BODY_Z, dof::BODY_ROLL)] += 1.0;
        assert!(MirrorSplit::new(&ss, 1e-3).is_none());
    }

    /// Synthetic rails (smooth, different on every rail) and a start that is not symmetric.
    fn rail(k: usize, w: usize) -> f64 {
        ((k * 7 + w * 3) as f64 * 0.37).sin() * 1e-3
    }

    /// The physical states x_k, k = first..first+count (row-major, one state vector per
    /// step) of the whole car's step (`halves` false) or of the halves', joined through T⁻¹.
    fn stepped(ss: &StateSpace, halves: bool, window: Window) -> Vec<f64> {
        let (ns, dt) = (ss.n_states(), 1e-3);
        let x0: Vec<f64> = (0..ns).map(|i| ((i * 37) % 11) as f64 * 1e-3).collect();
        let rails = rails(window.end());
        let stepper: Box<dyn Stepper> = if halves {
            Box::new(MirrorSplit::new(ss, dt).unwrap())
        } else {
            Box::new(WholeCar::new(&Discretization::new(ss, dt).unwrap()))
        };
        let recorded = recorded_states(stepper.as_ref(), &x0, &rails, window, ns)
            .unwrap()
            .states;
        // One state vector per step, physical: the halves' [even; odd] joined through T⁻¹.
        let physical = if halves {
            MirrorSplit::new(ss, dt).unwrap().t_inv * recorded.transpose()
        } else {
            recorded.transpose()
        };
        physical.as_slice().to_vec()
    }

    /// The synthetic rails of `samples` samples at 1 ms.
    fn rails(samples: usize) -> RailSamples {
        RailSamples::new(DMatrix::from_fn(N_RAIL, samples, |w, k| rail(k, w)), 1e-3)
    }

    /// The largest |a − b| of each state over the steps, relative to that state's largest
    /// |b|, the largest over the states.
    fn worst_relative(a: &[f64], b: &[f64], ns: usize) -> f64 {
        (0..ns)
            .map(|s| {
                let column = |v: &[f64]| v.iter().skip(s).step_by(ns).copied().collect::<Vec<_>>();
                let (x, y) = (column(a), column(b));
                let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                x.iter()
                    .zip(&y)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).abs() / scale))
            })
            .fold(0.0, f64::max)
    }

    /// The halves' steps follow the whole car's through 3000 steps of rails, for both
    /// variants, within 1e-9 of each state's range: 2e-14 for `spring`, 4e-10 for
    /// `electromechanical`, which is the error of the whole car's exponential (next test).
    #[test]
    fn the_halves_step_as_the_whole_car() {
        for variant in Variant::ALL {
            let ss = model(variant).ss;
            let (a, b) = (
                stepped(&ss, false, Window::new(100, 2900)),
                stepped(&ss, true, Window::new(100, 2900)),
            );
            let worst = worst_relative(&b, &a, ss.n_states());
            assert!(worst < 1e-9, "{variant:?}: {worst:e}");
        }
    }

    /// Against Runge–Kutta with 400 substeps a sample over 200 steps, the halves are as close
    /// as the whole car's step (both 9e-13 for `spring`, Runge–Kutta's own error), and for
    /// `electromechanical` closer: 4e-11 of a state's range where the whole car's exponential
    /// is 2e-10 off (the body's bounce). The smaller matrices are the better conditioned.
    #[test]
    fn the_halves_are_closer_to_a_fine_runge_kutta_than_the_whole_car() {
        for variant in Variant::ALL {
            let ss = model(variant).ss;
            let ns = ss.n_states();
            let x0 = nalgebra::DVector::from_fn(ns, |i, _| ((i * 37) % 11) as f64 * 1e-3);
            let reference = states_rk4(&ss, &x0, &rails(201), 400).transpose();
            let reference: Vec<f64> = reference.rows(0, 200).transpose().as_slice().to_vec();
            let window = Window::new(0, 200);
            let (whole, halves) = (stepped(&ss, false, window), stepped(&ss, true, window));
            let whole = worst_relative(&whole, &reference, ns);
            let halves = worst_relative(&halves, &reference, ns);
            let as_close = halves <= whole * 1.01 && halves < 1e-10;
            assert!(as_close, "{variant:?}: {halves:e} vs {whole:e}");
        }
    }
}
