//! The step of the controlled car (docs/control.md §1): the resistances R_n,j held over each
//! step (a digital controller updating at dt), the whole car integrated (a law breaks the
//! left/right and front/rear symmetry the mirror halves rely on).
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
use crate::sim::methods::discretization::Discretization;
use crate::sim::methods::step_kernel::{StepKernel, each_step};

/// The whole car's step with the four load resistances set by a law after every step.
#[derive(Debug)]
pub struct ControlledStepper {
    kernel: StepKernel,
    /// Γ_E: ns × 4, column j the response of the state to a unit v_j held over the step.
    gamma_e: DMatrix<f64>,
    /// Γ_E's rows of the currents, over L_a: the 4 × 4 of the implicit solve.
    coupling: Matrix4<f64>,
    /// Index of the first current state.
    first_current: usize,
    l_a: f64,
    /// Per absorber, the body's and the bogie's velocity at its point as rows over q̇.
    sensors: [(SparseRow, SparseRow); 4],
    law: Law,
    bounds: LawBounds,
    /// 1 − e^{−h/τ} of the sensor lag (1 without one).
    lag_gain: f64,
}

/// Inputs of a step of the whole car: η and δ of each rail.
const N_INPUT: usize = 16;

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
        let disc = Discretization::new(ss, dt)?;
        let ns = ss.n_states();
        let first_current = 2 * N_DOF;
        // Γ_E by the same augmented exponential: v enters as a rail input held over the step.
        let mut unit = DMatrix::zeros(ns, 4);
        for j in 0..4 {
            unit[(first_current + j, j)] = 1.0;
        }
        let held = StateSpace {
            b_eta: unit,
            b_deta: DMatrix::zeros(ns, 4),
            ..ss.clone()
        };
        let gamma_e = Discretization::new(&held, dt)?
            .gamma
            .columns(0, 4)
            .into_owned();
        let coupling = Matrix4::from_fn(|r, c| gamma_e[(first_current + r, c)] / ab.l_a);
        let sensors = std::array::from_fn(|j| {
            let row = &model.central_rows[j];
            let part = |range: std::ops::Range<usize>, sign: f64| {
                range
                    .filter(|&i| row[i] != 0.0)
                    .map(|i| (N_DOF + i, sign * row[i]))
                    .collect()
            };
            // d = r·q is body minus bogie: the body's part of the row, and minus the bogie's.
            (part(0..3, 1.0), part(3..9, -1.0))
        });
        Ok(ControlledStepper {
            kernel: StepKernel::new(&disc.phi, &disc.gamma),
            gamma_e,
            coupling,
            first_current,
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

    pub fn n_states(&self) -> usize {
        self.kernel.ns
    }

    /// The velocities absorber j's sensors read in state x.
    fn sense(&self, j: usize, x: &[f64]) -> Sensed {
        let dot = |row: &[(usize, f64)]| row.iter().map(|&(i, c)| c * x[i]).sum();
        Sensed {
            v_body: dot(&self.sensors[j].0),
            v_bogie: dot(&self.sensors[j].1),
        }
    }

    /// Advance from `x0` as [`StepKernel::run`] does, handing `sink(k − first, x_k, u_k, R_n)`
    /// the resistances held over the step from sample k.
    pub fn run(
        &self,
        x0: &[f64],
        (first, count): (usize, usize),
        cancel: &Cancel,
        mut inputs: impl FnMut(usize, &mut [f64]),
        mut sink: impl FnMut(usize, &[f64], &[f64], &[f64; 4]),
    ) -> Result<(), SimError> {
        let ns = self.kernel.ns;
        let mut z = vec![0.0; ns + N_INPUT];
        z[..ns].copy_from_slice(x0);
        let mut measured = [Sensed::default(); 4];
        let mut resistance = [0.0; 4];
        each_step(first + count, cancel, |k, last| {
            for (j, m) in measured.iter_mut().enumerate() {
                let now = self.sense(j, &z);
                m.v_body += self.lag_gain * (now.v_body - m.v_body);
                m.v_bogie += self.lag_gain * (now.v_bogie - m.v_bogie);
                resistance[j] = self.law.resistance(m, &self.bounds);
            }
            inputs(k, &mut z[ns..]);
            if k >= first {
                let (x, u) = z.split_at(ns);
                sink(k - first, x, u, &resistance);
            }
            if !last {
                self.step(&mut z, &resistance);
            }
        })
    }

    /// z[..ns] ← the state after one step with the resistances held.
    fn step(&self, z: &mut [f64], resistance: &[f64; 4]) {
        self.kernel.step(z);
        let extra = Vector4::from_fn(|j, _| resistance[j] - self.bounds.r_min);
        let held = Held {
            gamma_e: &self.gamma_e,
            coupling: &self.coupling,
            first_current: self.first_current,
            l_a: self.l_a,
        };
        held.apply(&mut z[..self.kernel.ns], &extra);
    }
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
    fn apply(&self, x: &mut [f64], extra: &Vector4<f64>) {
        let lhs = Matrix4::identity() + self.coupling * Matrix4::from_diagonal(extra);
        let free = Vector4::from_fn(|j, _| x[self.first_current + j]);
        let currents = lhs
            .lu()
            .solve(&free)
            .expect("I + Γ_E·diag(ΔR ≥ 0)/L_a is regular");
        let v = -extra.component_mul(&currents) / self.l_a;
        // Column by column over contiguous slices: the compiler vectorizes each.
        for (column, &vj) in self.gamma_e.as_slice().chunks_exact(x.len()).zip(v.iter()) {
            for (row, &g) in x.iter_mut().zip(column) {
                *row += g * vj;
            }
        }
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
