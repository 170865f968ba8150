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
    /// ∫ i_j dt over a step as rows over [x_k; u_k] (4 × (ns + 16)) and over the held v
    /// (4 × 4): the exact integral of the step's motion, for the power the held part of the
    /// load takes (the trapezoid over the samples was 5 % off for an on-off law at 1 ms).
    current_integral: (DMatrix<f64>, Matrix4<f64>),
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
        let current_integral = current_integral(ss, dt, first_current)?;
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
    /// the resistances held over the step from sample k, and writing to
    /// `held_w[j·count + k − first]` the mean power the held part of absorber j's load takes
    /// over that step, ΔR_j·i_{j,k+1}·∫i_j dt / dt (none after the last sample).
    pub fn run(
        &self,
        x0: &[f64],
        (first, count): (usize, usize),
        cancel: &Cancel,
        (mut inputs, mut sink): (
            impl FnMut(usize, &mut [f64]),
            impl FnMut(usize, &[f64], &[f64], &[f64; 4]),
        ),
        held_w: &mut [f64],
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
            if last {
                return;
            }
            // Only the record's steps: the warm-up's powers are not reported.
            let before = (k >= first).then(|| self.integral_over_state(&z));
            let v = self.step(&mut z, &resistance);
            if let Some(before) = before {
                let integral = before + self.current_integral.1 * v;
                for j in 0..4 {
                    let extra = resistance[j] - self.bounds.r_min;
                    let i_next = z[self.first_current + j];
                    held_w[j * count + k - first] = extra * i_next * integral[j] / self.dt;
                }
            }
        })
    }

    /// The part of ∫ i_j dt over the coming step that [x_k; u_k] (= z) gives.
    fn integral_over_state(&self, z: &[f64]) -> Vector4<f64> {
        let rows = &self.current_integral.0;
        let mut sum = Vector4::zeros();
        for (column, &zc) in rows.as_slice().chunks_exact(4).zip(z) {
            for (s, &g) in sum.iter_mut().zip(column) {
                *s += g * zc;
            }
        }
        sum
    }

    /// z[..ns] ← the state after one step with the resistances held; the v it held.
    fn step(&self, z: &mut [f64], resistance: &[f64; 4]) -> Vector4<f64> {
        self.kernel.step(z);
        let extra = Vector4::from_fn(|j, _| resistance[j] - self.bounds.r_min);
        let held = Held {
            gamma_e: &self.gamma_e,
            coupling: &self.coupling,
            first_current: self.first_current,
            l_a: self.l_a,
        };
        held.apply(&mut z[..self.kernel.ns], &extra)
    }
}

/// ∫₀^h i_j dt over a step, as rows over [x_k; η_k; δ_k] and over the held v: the current
/// rows of ∫₀^h e^{M·s} ds, M the step's matrix with v as four held inputs, read off the
/// exponential of M with four integrator states q̇_j = i_j appended.
fn current_integral(
    ss: &StateSpace,
    dt: f64,
    first_current: usize,
) -> Result<(DMatrix<f64>, Matrix4<f64>), SimError> {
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
            what: "the integral of the currents over a step".into(),
        });
    }
    let over_state = e.view((n, 0), (4, ns + 2 * nr)).into_owned();
    let over_v = Matrix4::from_fn(|r, c| e[(n + r, ns + 2 * nr + c)]);
    Ok((over_state, over_v))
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
        v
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
