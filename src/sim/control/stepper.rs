//! The step of the controlled car (docs/control.md §1): the resistances R_n,j held over each
//! step (a digital controller updating at dt), the whole car integrated (a law breaks the
//! left/right and front/rear symmetry). The car at R_ref is symmetric, so its part of the step
//! is the mirror halves' (half the multiply-adds of the whole car's); the held v, which
//! breaks the symmetry, is added to the physical state after it.
//!
//! With A_ref the system matrix at R_ref = r_min, the car is ẋ = A_ref·x + B·u + E·v, where
//! v_j = −(R_n,j − R_ref)·i_j/L_a acts on the rows of the four currents (E their unit
//! columns). Over a step with v held, x_{k+1} = Φ·x_k + Γ·u_k + Γ_E·v, Γ_E = ∫₀^h e^{A_ref·s} ds·E.
//! v is taken implicit in the new currents, v_j = −ΔR_j·i_{j,k+1}/L_a, so that each step
//! solves (I + Γ_E[I,:]·diag(ΔR)/L_a)·i_{k+1} = (Φ·x_k + Γ·u_k)_I and then updates the whole
//! state. ΔR = 0 is the passive recurrence, through the same code; the steady current
//! k_e·ḋ/(R_a + R_n) is exact at any step.

use nalgebra::{DMatrix, Matrix4, Vector4};

use super::law::{Law, LawBounds, Sensed};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, StateSpace};
use crate::sim::error::{InputError, SimError};
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::halves::MirrorSplit;
use crate::sim::step::kernel::StepKernel;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::Record;

/// The whole car's step with the four load resistances set by a law after every step.
#[derive(Debug)]
pub struct ControlledStepper {
    reference: Reference,
    /// Γ_E's columns in the reference's buffer (its coordinates, 0 on its inputs).
    gamma_e_buffer: Vec<f64>,
    ns: usize,
    /// Γ_E: ns × 4, column j the response of the state to a unit v_j held over the step.
    gamma_e: DMatrix<f64>,
    /// Γ_E's rows of the currents, over L_a: the 4 × 4 of the implicit solve.
    coupling: Matrix4<f64>,
    /// ∫ i_j dt over a step as rows over [x_k; u_k] (4 × (ns + 16)) and over the held v
    /// (4 × 4): the exact integral of the step's motion, for the power the held part of the
    /// load takes (the trapezoid over the samples was 5 % off for an on-off law at 1 ms).
    current_integral: CurrentIntegral,
    /// Index of the first current state.
    first_current: usize,
    dt: f64,
    l_a: f64,
    /// Per absorber, the body's and the bogie's velocity at its point as rows over q̇.
    sensors: [(SparseRow, SparseRow); 4],
    law: Law,
    bounds: LawBounds,
    /// 1 − e^{−h/τ} of the sensor lag (1 without one).
    lag_gain: f64,
}

/// A velocity as (state index, coefficient) pairs.
type SparseRow = Vec<(usize, f64)>;

impl ControlledStepper {
    /// The stepper of `model` (assembled with R_n = r_min: its A is A_ref) for steps of `dt`,
    /// a lag of `lag_s` on the measured velocities.
    pub fn new(
        model: &Model,
        dt: f64,
        law: Law,
        bounds: LawBounds,
        lag_s: f64,
    ) -> Result<ControlledStepper, SimError> {
        let ss = &model.ss;
        let ab = model
            .central
            .absorber
            .filter(|_| ss.n_current == 4)
            .ok_or_else(|| {
                InputError::new(
                    "control_laws",
                    "a controlled variant needs absorbers with L_a > 0",
                )
            })?;
        debug_assert_eq!(
            ab.r_n, bounds.r_min,
            "the model is assembled at R_ref = r_min"
        );
        let reference = Reference::new(ss, dt)?;
        let ns = ss.n_states();
        let first_current = 2 * N_DOF;
        let (gamma_e, current_integral) = held_input(ss, dt, first_current)?;
        let coupling = Matrix4::from_fn(|r, c| gamma_e[(first_current + r, c)] / ab.l_a);
        let sensors = std::array::from_fn(|j| sensors(&model.central_rows[j]));
        Ok(ControlledStepper {
            gamma_e_buffer: reference.columns_of(&gamma_e),
            reference,
            ns,
            gamma_e,
            coupling,
            current_integral,
            first_current,
            dt,
            l_a: ab.l_a,
            sensors,
            law,
            bounds,
            lag_gain: if lag_s > 0.0 {
                1.0 - (-dt / lag_s).exp()
            } else {
                1.0
            },
        })
    }

    /// The velocities absorber j's sensors read in state x.
    fn sense(&self, j: usize, x: &[f64]) -> Sensed {
        let dot = |row: &[(usize, f64)]| row.iter().map(|&(i, c)| c * x[i]).sum();
        Sensed {
            v_body: dot(&self.sensors[j].0),
            v_bogie: dot(&self.sensors[j].1),
        }
    }

    /// The part of ∫ i_j dt over the coming step that [x_k; u_k] gives.
    fn integral_over_state(&self, x: &[f64], u: &[f64]) -> Vector4<f64> {
        let rows = &self.current_integral.0;
        let mut sum = Vector4::zeros();
        let (over_x, over_u) = rows.as_slice().split_at(4 * x.len());
        for (values, columns) in [(x, over_x), (u, over_u)] {
            for (column, &value) in columns.chunks_exact(4).zip(values) {
                for (s, &g) in sum.iter_mut().zip(column) {
                    *s += g * value;
                }
            }
        }
        sum
    }

    /// x ← the state after one step from x with inputs u and the resistances held (`buffer`
    /// the reference step's, holding x); the v it held.
    fn step(
        &self,
        (x, u): (&mut [f64], &[f64; N_INPUT]),
        buffer: &mut [f64],
        resistance: &[f64; 4],
    ) -> Vector4<f64> {
        self.reference.step(u, buffer, x);
        let extra = Vector4::from_fn(|j, _| resistance[j] - self.bounds.r_min);
        let held = Held {
            gamma_e: &self.gamma_e,
            coupling: &self.coupling,
            first_current: self.first_current,
            l_a: self.l_a,
        };
        let v = held.apply(x, &extra);
        // The same Γ_E·v in the reference's own coordinates (a reload of x cost 7 % of a run).
        add_columns(buffer, &self.gamma_e_buffer, &v);
        v
    }
}

impl Stepper for ControlledStepper {
    fn name(&self) -> &'static str {
        "controlled"
    }

    fn n_states(&self) -> usize {
        self.ns
    }

    fn output_rows(&self, model: &Model) -> DMatrix<f64> {
        model.ss.c.clone()
    }

    fn keeps(&self) -> Keeps {
        Keeps {
            resistances: true,
            ..Keeps::default()
        }
    }

    /// Advances as the passive car's step does, the record told the resistances held over
    /// the step from each sample and the mean power the held part of each load takes over
    /// that step, ΔR_j·i_{j,k+1}·∫i_j dt / dt (none after the last sample).
    fn run(
        &self,
        start: &[f64],
        rails: &RailSamples,
        window: Window,
        cancel: &Cancel,
        record: &mut Record<'_>,
    ) -> Result<(), SimError> {
        let inputs = rails.inputs();
        let mut x = start.to_vec();
        let mut u = [0.0; N_INPUT];
        let mut buffer = vec![0.0; self.reference.buffer_len()];
        self.reference.load(&x, &mut buffer);
        let mut measured = [Sensed::default(); 4];
        let mut resistance = [0.0; 4];
        window.each_step(cancel, |k, last| {
            for (j, m) in measured.iter_mut().enumerate() {
                let now = self.sense(j, &x);
                m.v_body += self.lag_gain * (now.v_body - m.v_body);
                m.v_bogie += self.lag_gain * (now.v_bogie - m.v_bogie);
                resistance[j] = self.law.resistance(m, &self.bounds);
            }
            inputs.step_into(k, &mut u);
            let at = window.index(k);
            if let Some(at) = at {
                record.control.hold(at, &resistance);
                record.sample(at, State::whole(&x), &u);
            }
            if last {
                return;
            }
            // Only the record's steps: the warm-up's powers are not reported.
            let before = at.map(|_| self.integral_over_state(&x, &u));
            let v = self.step((&mut x, &u), &mut buffer, &resistance);
            if let (Some(at), Some(before)) = (at, before) {
                let integral = before + self.current_integral.1 * v;
                for j in 0..4 {
                    let extra = resistance[j] - self.bounds.r_min;
                    let i_next = x[self.first_current + j];
                    record
                        .control
                        .held_power(at, j, extra * i_next * integral[j] / self.dt);
                }
            }
        })
    }
}

/// Absorber j's sensors from its kinematic row: the body's and the bogie's velocity at its
/// point as rows over q̇.
fn sensors(row: &nalgebra::DVector<f64>) -> (SparseRow, SparseRow) {
    let part = |range: std::ops::Range<usize>, sign: f64| {
        range
            .filter(|&i| row[i] != 0.0)
            .map(|i| (N_DOF + i, sign * row[i]))
            .collect()
    };
    // d = r·q is body minus bogie: the body's part of the row, and minus the bogie's.
    (part(0..3, 1.0), part(3..9, -1.0))
}

/// The step of the car at R_ref: its mirror halves, or the whole car should it not be
/// symmetric. Each steps a buffer of its own and hands back the physical state.
#[derive(Debug)]
enum Reference {
    Whole(StepKernel),
    Halves(MirrorSplit),
}

impl Reference {
    fn new(ss: &StateSpace, dt: f64) -> Result<Reference, SimError> {
        Ok(match MirrorSplit::new(ss, dt) {
            Some(split) => Reference::Halves(split),
            None => {
                let disc = Discretization::new(ss, dt)?;
                Reference::Whole(StepKernel::new(&disc.phi, &disc.gamma))
            }
        })
    }

    /// The columns of `m` (physical, ns rows) in the buffer's coordinates, one after the
    /// other, 0 on its inputs.
    fn columns_of(&self, m: &DMatrix<f64>) -> Vec<f64> {
        let len = self.buffer_len();
        let mut columns = vec![0.0; m.ncols() * len];
        for (column, physical) in columns
            .chunks_exact_mut(len)
            .zip(m.as_slice().chunks_exact(m.nrows()))
        {
            self.load(physical, column);
        }
        columns
    }

    fn buffer_len(&self) -> usize {
        match self {
            Reference::Whole(kernel) => kernel.ns + N_INPUT,
            Reference::Halves(split) => split.buffer_len(),
        }
    }

    /// `buffer` ← the physical state `x`.
    fn load(&self, x: &[f64], buffer: &mut [f64]) {
        match self {
            Reference::Whole(_) => buffer[..x.len()].copy_from_slice(x),
            Reference::Halves(split) => split.load(x, buffer),
        }
    }

    /// One step of `buffer` with inputs `u`; the physical state it reaches into `x`.
    fn step(&self, u: &[f64; N_INPUT], buffer: &mut [f64], x: &mut [f64]) {
        match self {
            Reference::Whole(kernel) => {
                buffer[kernel.ns..].copy_from_slice(u);
                kernel.step(buffer);
                x.copy_from_slice(&buffer[..kernel.ns]);
            }
            Reference::Halves(split) => split.step(u, buffer, x),
        }
    }
}

/// ∫ i_j dt over a step as rows over [x_k; η_k; δ_k] and over the held v.
type CurrentIntegral = (DMatrix<f64>, Matrix4<f64>);

/// What one exponential gives of the held v (docs/control.md §1): M is the step's matrix
/// (the rails a line, v four held inputs on the rows of the currents) with four integrator
/// states q̇_j = i_j appended, and e^{M·h} holds both Γ_E = ∫₀^h e^{A_ref·s} ds·E (the states'
/// rows, v's columns) and ∫₀^h i_j dt over a step as rows over [x_k; η_k; δ_k] and over v
/// (the integrators' rows).
fn held_input(
    ss: &StateSpace,
    dt: f64,
    first_current: usize,
) -> Result<(DMatrix<f64>, CurrentIntegral), SimError> {
    let ns = ss.n_states();
    let nr = ss.b_eta.ncols();
    let n = ns + 2 * nr + 4;
    let mut m = DMatrix::zeros(n + 4, n + 4);
    m.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
    m.view_mut((0, ns), (ns, nr)).copy_from(&ss.b_eta);
    m.view_mut((0, ns + nr), (ns, nr)).copy_from(&ss.b_deta);
    for r in 0..nr {
        m[(ns + r, ns + nr + r)] = 1.0;
    }
    for j in 0..4 {
        m[(first_current + j, ns + 2 * nr + j)] = 1.0;
        m[(n + j, first_current + j)] = 1.0;
    }
    let e = (m * dt).exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NonFinite {
            what: "the exponential of the step with the held v".into(),
        });
    }
    let gamma_e = e.view((0, ns + 2 * nr), (ns, 4)).into_owned();
    let over_state = e.view((n, 0), (4, ns + 2 * nr)).into_owned();
    let over_v = Matrix4::from_fn(|r, c| e[(n + r, ns + 2 * nr + c)]);
    Ok((gamma_e, (over_state, over_v)))
}

/// The part of a step the held v adds: Γ_E and its rows of the currents over L_a.
struct Held<'a> {
    gamma_e: &'a DMatrix<f64>,
    coupling: &'a Matrix4<f64>,
    first_current: usize,
    l_a: f64,
}

impl Held<'_> {
    /// x (= Φ·x_k + Γ·u_k on entry) ← x + Γ_E·v, v_j = −ΔR_j·i_{j,k+1}/L_a with the new
    /// currents solved for: (I + Γ_E[I,:]·diag(ΔR)/L_a)·i_{k+1} = x_I.
    fn apply(&self, x: &mut [f64], extra: &Vector4<f64>) -> Vector4<f64> {
        let lhs = Matrix4::identity() + self.coupling * Matrix4::from_diagonal(extra);
        let free = Vector4::from_fn(|j, _| x[self.first_current + j]);
        // The closed-form inverse of a 4 × 4, without the pivoting of an LU: the matrix is the
        // identity plus a diagonally dominant part (each current's own resistance).
        let currents = lhs
            .try_inverse()
            .expect("I + Γ_E·diag(ΔR ≥ 0)/L_a is regular")
            * free;
        let v = -extra.component_mul(&currents) / self.l_a;
        add_columns(x, self.gamma_e.as_slice(), &v);
        v
    }
}

/// target ← target + Σ_j column_j·v_j, `columns` the four columns one after the other: one
/// pass over the target, which the compiler vectorizes along it (four passes, one a column,
/// each read back what the last had just written).
fn add_columns(target: &mut [f64], columns: &[f64], v: &Vector4<f64>) {
    let n = target.len();
    let (c0, rest) = columns.split_at(n);
    let (c1, rest) = rest.split_at(n);
    let (c2, c3) = rest.split_at(n);
    let (v0, v1, v2, v3) = (v[0], v[1], v[2], v[3]);
    for ((((t, &a), &b), &c), &d) in target.iter_mut().zip(c0).zip(c1).zip(c2).zip(&c3[..n]) {
        *t += a * v0 + b * v1 + c * v2 + d * v3;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four RL circuits driven by constant e.m.f.s, L·di/dt = e − R_ref·i + L·v, stepped
    /// exactly (Φ = e^{−R_ref·h/L}) with v held implicit: the fixed point is e/(R_ref + ΔR)
    /// to rounding, for a step short or long beside L/R.
    #[test]
    fn the_steady_current_is_exact_at_any_step() {
        let (l_a, r_ref, e): (f64, f64, _) = (0.09, 91.0, [120.0, -40.0, 7.0, 0.0]);
        for h in [1e-4, 1e-3, 5e-2] {
            let phi = (-r_ref * h / l_a).exp();
            let gamma_e = DMatrix::from_diagonal_element(4, 4, l_a * (1.0 - phi) / r_ref);
            let coupling = Matrix4::from_fn(|r, c| gamma_e[(r, c)] / l_a);
            let held = Held {
                gamma_e: &gamma_e,
                coupling: &coupling,
                first_current: 0,
                l_a,
            };
            let extra = Vector4::new(0.0, 5.0, 900.0, 1e4);
            let mut i = [0.0; 4];
            for _ in 0..200_000 {
                for (x, e) in i.iter_mut().zip(e) {
                    *x = phi * *x + (1.0 - phi) / r_ref * e;
                }
                held.apply(&mut i, &extra);
            }
            for j in 0..4 {
                let want = e[j] / (r_ref + extra[j]);
                assert!(
                    (i[j] - want).abs() <= 1e-12 * e[0] / r_ref,
                    "h {h}, {j}: {} vs {want}",
                    i[j]
                );
            }
        }
    }
}
