//! The step of the car whose load resistances are set by a continuous law (docs/control.md
//! §1): the car at R_ref = r_min stepped by its mirror halves (or whole, should it not be
//! symmetric), and the held v, which breaks the symmetry, added to the physical state after it.
//!
//! With A_ref the system matrix at R_ref, the car is ẋ = A_ref·x + B·u + E·v, where
//! v_j = −(R_n,j − R_ref)·i_j/L_a acts on the rows of the four currents (E their unit
//! columns). Over a step with v held, x_{k+1} = Φ·x_k + Γ·u_k + Γ_E·v, Γ_E = ∫₀^h e^{A_ref·s} ds·E.
//! v is taken implicit in the new currents, v_j = −ΔR_j·i_{j,k+1}/L_a, so that each step
//! solves (I + Γ_E[I,:]·diag(ΔR)/L_a)·i_{k+1} = (Φ·x_k + Γ·u_k)_I and then updates the whole
//! state. ΔR = 0 is the passive recurrence, through the same code; the steady current
//! k_e·ḋ/(R_a + R_n) is exact at any step.

use nalgebra::{DMatrix, Matrix4, Vector4};

use crate::sim::car::model::StateSpace;
use crate::sim::error::SimError;
use crate::sim::step::contract::N_INPUT;
use crate::sim::step::discretization::Discretization;
use crate::sim::step::halves::MirrorSplit;
use crate::sim::step::kernel::StepKernel;

/// The step of the car at R_ref: its mirror halves, or the whole car should it not be
/// symmetric. Each steps a buffer of its own and hands back the physical state.
#[derive(Debug)]
pub(super) enum Reference {
    Whole(StepKernel),
    Halves(MirrorSplit),
}

impl Reference {
    pub(super) fn new(ss: &StateSpace, dt: f64) -> Result<Reference, SimError> {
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
    pub(super) fn columns_of(&self, m: &DMatrix<f64>) -> Vec<f64> {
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

    pub(super) fn buffer_len(&self) -> usize {
        match self {
            Reference::Whole(kernel) => kernel.ns + N_INPUT,
            Reference::Halves(split) => split.buffer_len(),
        }
    }

    /// `buffer` ← the physical state `x`.
    pub(super) fn load(&self, x: &[f64], buffer: &mut [f64]) {
        match self {
            Reference::Whole(_) => buffer[..x.len()].copy_from_slice(x),
            Reference::Halves(split) => split.load(x, buffer),
        }
    }

    /// One step of `buffer` with inputs `u`; the physical state it reaches into `x`.
    pub(super) fn step(&self, u: &[f64; N_INPUT], buffer: &mut [f64], x: &mut [f64]) {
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
pub(super) type CurrentIntegral = (DMatrix<f64>, Matrix4<f64>);

/// What one exponential gives of the held v (docs/control.md §1): M is the step's matrix
/// (the rails a line, v four held inputs on the rows of the currents) with four integrator
/// states q̇_j = i_j appended, and e^{M·h} holds both Γ_E = ∫₀^h e^{A_ref·s} ds·E (the states'
/// rows, v's columns) and ∫₀^h i_j dt over a step as rows over [x_k; η_k; δ_k] and over v
/// (the integrators' rows).
pub(super) fn held_input(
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
pub(super) struct Held<'a> {
    pub gamma_e: &'a DMatrix<f64>,
    pub coupling: &'a Matrix4<f64>,
    pub first_current: usize,
    pub l_a: f64,
}

impl Held<'_> {
    /// x (= Φ·x_k + Γ·u_k on entry) ← x + Γ_E·v, v_j = −ΔR_j·i_{j,k+1}/L_a with the new
    /// currents solved for: (I + Γ_E[I,:]·diag(ΔR)/L_a)·i_{k+1} = x_I.
    pub(super) fn apply(&self, x: &mut [f64], extra: &Vector4<f64>) -> Vector4<f64> {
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
pub(super) fn add_columns(target: &mut [f64], columns: &[f64], v: &Vector4<f64>) {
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
