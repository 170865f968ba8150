//! The step of the car whose load resistances are set by a continuous law (docs/control.md
//! §1): the car at R_ref = r_min stepped by its mirror halves (or whole, should it not be
//! symmetric), and the voltage of the resistances' excess, which breaks the symmetry, added
//! to the physical state after it.
//!
//! With A_ref the system matrix at R_ref, the car is ẋ = A_ref·x + B·u + E·v, where
//! v_j = −(R_n,j − R_ref)·i_j/L_a acts on the rows of the four currents (E their unit
//! columns). Over a step v is taken as a line, v(s) = v₀ + g·s, collocated at s = h/3 and
//! s = h (the two points of Radau IIA): v(c·h) = −ΔR·i(c·h)/L_a at both, the currents there
//! by the exact motion of the line. The step is then exact for the line,
//! x_{k+1} = Φ·x_k + Γ·u_k + Γ_v·[v₀; g], and solves an 8 × 8 system for [v₀; g]. It is
//! L-stable in ΔR (the circuit's L_a/(R_a + r_max) can be far below the step), of order 3
//! where that part is smooth and not stiff beside the step, and ΔR = 0 is the passive
//! recurrence through the same code.

use nalgebra::{DMatrix, SMatrix, SVector, Vector4};

use super::powers::step_matrix;
use crate::sim::car::model::StateSpace;
use crate::sim::error::SimError;
use crate::sim::numeric::dense::{SmallLu, dots_side_by_side};
use crate::sim::step::contract::N_INPUT;
use crate::sim::step::discretization::Discretization;
use crate::sim::step::halves::MirrorSplit;
use crate::sim::step::kernel::StepKernel;

/// Where the interior collocation point sits in a step: Radau IIA's first node.
pub const NODE: f64 = 1.0 / 3.0;

/// The line of v over a step: v₀ (its value at the step's start) and g (its slope), four each.
pub type Line = SVector<f64, 8>;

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

/// M of the step over z = [x; η; δ; v; g]: the car at A_ref, the rails a line and v a line
/// (v̇ = g, ġ = 0) on the rows of the currents.
pub fn line_matrix(ss: &StateSpace, first_current: usize) -> DMatrix<f64> {
    let rails = step_matrix(ss);
    let v = rails.nrows();
    let mut m = rails.resize(v + 8, v + 8, 0.0);
    for j in 0..4 {
        m[(first_current + j, v + j)] = 1.0;
        m[(v + j, v + 4 + j)] = 1.0;
    }
    m
}

/// e^{m}, refused where it is not finite.
fn finite(m: DMatrix<f64>) -> Result<DMatrix<f64>, SimError> {
    let e = m.exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NonFinite {
            what: "the exponential of the step with the voltage's line".into(),
        });
    }
    Ok(e)
}

/// What the exponentials of the line's motion give a step of h: Γ_v (the states' rows of
/// e^{M·h} over [v₀; g]) and the currents at the node, rows of e^{M·h/3} over the whole z,
/// laid out for the collocation's solve.
#[derive(Debug)]
pub struct Collocation {
    pub gamma_v: DMatrix<f64>,
    /// The four currents at s = h/3 over [x_k; u_k]: per entry of [x_k; u_k] its four
    /// coefficients, side by side, so that the four sums are one pass.
    node: Vec<f64>,
    /// The collocation's matrix without the resistances: v(c·h) = v₀ + c·h·g at the node's
    /// four rows and the end's.
    base: SMatrix<f64, 8, 8>,
    /// The currents over [v₀; g]: at the node (rows 0–3, of e^{M·h/3}) and at the end
    /// (rows 4–7, Γ_v's rows of the currents).
    through: SMatrix<f64, 8, 8>,
    first_current: usize,
    l_a: f64,
}

impl Collocation {
    pub fn new(
        ss: &StateSpace,
        h: f64,
        (first_current, l_a): (usize, f64),
    ) -> Result<Collocation, SimError> {
        let m = line_matrix(ss, first_current);
        Collocation::of(&m, (ss.n_states(), first_current), h, l_a)
    }

    /// The collocation of the motion `m` over z = [x (ns); u; v; g] for a step of h, the
    /// currents from `first_current` on.
    fn of(
        m: &DMatrix<f64>,
        (ns, first_current): (usize, usize),
        h: f64,
        l_a: f64,
    ) -> Result<Collocation, SimError> {
        let v = m.nrows() - 8;
        let gamma_v = finite(m * h)?.view((0, v), (ns, 8)).into_owned();
        let node = finite(m * (NODE * h))?.rows(first_current, 4).into_owned();
        let base = SMatrix::from_fn(|r, c| {
            let at = if r < 4 { NODE * h } else { h };
            match (c == r % 4, c == 4 + r % 4) {
                (true, _) => 1.0,
                (_, true) => at,
                _ => 0.0,
            }
        });
        let through = SMatrix::from_fn(|r, c| match r {
            0..4 => node[(r, v + c)],
            _ => gamma_v[(first_current + r - 4, c)],
        });
        Ok(Collocation {
            // Column-major, the 4 × v block is the four coefficients of each entry in turn.
            node: node.columns(0, v).iter().copied().collect(),
            base,
            through,
            gamma_v,
            first_current,
            l_a,
        })
    }

    /// The four currents at the node from [x_k; u_k] alone (the line 0), in two chains of
    /// multiply-adds (one chain of a dot product a current was most of the solve).
    fn currents_at_node(&self, z: &[f64]) -> [f64; 4] {
        dots_side_by_side(&self.node, z)
    }

    /// The line of v for the step from z_k = [x_k; u_k] (its first ns + [`N_INPUT`] values)
    /// to `x` (= Φ·x_k + Γ·u_k, without the voltage), the resistances' excess over R_ref
    /// `extra` held: the 8 × 8 collocation, v(c·h) + ΔR·i(c·h)/L_a = 0 at c = 1/3 and 1.
    /// `factored` holds the factors of the last resistances it was given, refactored when
    /// they change. The matrix is regular for every finite ΔR ≥ 0 (the collocation of the
    /// identity plus the circuits' own resistances); a singular one, from a non-finite ΔR,
    /// gives a non-finite line, so a non-finite state, which the run refuses at its end.
    pub fn line(
        &self,
        (z, x): (&[f64], &[f64]),
        extra: &Vector4<f64>,
        factored: &mut Factored,
    ) -> Line {
        let d = extra / self.l_a;
        if factored.extra != *extra {
            let lhs = std::array::from_fn(|r| {
                std::array::from_fn(|c| self.base[(r, c)] + d[r % 4] * self.through[(r, c)])
            });
            *factored = Factored {
                extra: *extra,
                lu: SmallLu::new(lhs),
            };
        }
        let at_node = self.currents_at_node(z);
        let rhs = std::array::from_fn(|r| match r {
            0..4 => -d[r] * at_node[r],
            _ => -d[r - 4] * x[self.first_current + r - 4],
        });
        Line::from(factored.lu.solve(rhs))
    }
}

/// The collocation's matrix factored for the resistances it was last built with: they change
/// only at the control instants, so most steps solve with the factors of the step before.
#[derive(Clone, Copy, Debug)]
pub struct Factored {
    extra: Vector4<f64>,
    lu: SmallLu<8>,
}

impl Default for Factored {
    /// Factors for no resistances yet (NaN equals none).
    fn default() -> Factored {
        Factored {
            extra: Vector4::from_element(f64::NAN),
            lu: SmallLu::new([[0.0; 8]; 8]),
        }
    }
}

/// target ← target + Σ_c column_c·y_c over the 8 columns of the line, one after the other:
/// one pass over the target, which the compiler vectorizes along it (a pass a column, each
/// would read back what the last had just written).
pub(super) fn add_columns(target: &mut [f64], columns: &[f64], y: &Line) {
    let n = target.len();
    let mut c = columns.chunks_exact(n);
    let mut next = || c.next().expect("eight columns");
    let (c0, c1, c2, c3) = (next(), next(), next(), next());
    let (c4, c5, c6, c7) = (next(), next(), next(), next());
    let lanes = c0
        .iter()
        .zip(c1)
        .zip(c2)
        .zip(c3)
        .zip(c4)
        .zip(c5)
        .zip(c6)
        .zip(c7);
    for (t, (((((((a0, a1), a2), a3), a4), a5), a6), a7)) in target.iter_mut().zip(lanes) {
        *t += a0 * y[0]
            + a1 * y[1]
            + a2 * y[2]
            + a3 * y[3]
            + (a4 * y[4] + a5 * y[5] + a6 * y[6] + a7 * y[7]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four RL circuits driven by constant e.m.f.s, L·di/dt = e − R_ref·i + L·v, the e.m.f.s
    /// the first four of eight inputs, stepped exactly with the line of v collocated: the
    /// fixed point is e/(R_ref + ΔR) to rounding, for a step short or long beside L/R, and
    /// ΔR = 0 adds exactly nothing.
    #[test]
    fn the_steady_current_is_exact_at_any_step() {
        let (l_a, r_ref, e): (f64, f64, _) = (0.09, 91.0, [120.0, -40.0, 7.0, 0.0]);
        let n = 4 + N_INPUT + 8;
        let mut m = DMatrix::zeros(n, n);
        for j in 0..4 {
            m[(j, j)] = -r_ref / l_a;
            m[(j, 4 + j)] = 1.0 / l_a;
            m[(j, 4 + N_INPUT + j)] = 1.0;
            m[(4 + N_INPUT + j, 8 + N_INPUT + j)] = 1.0;
        }
        for h in [1e-4, 1e-3, 5e-2] {
            let step = Collocation::of(&m, (4, 0), h, l_a).unwrap();
            let free = (&m * h).exp();
            for extra in [Vector4::new(0.0, 5.0, 900.0, 1e4), Vector4::zeros()] {
                let mut z = vec![0.0; n];
                z[4..8].copy_from_slice(&e);
                let mut factored = Factored::default();
                for _ in 0..20_000 {
                    let x: Vec<f64> = (0..4)
                        .map(|r| (0..4 + N_INPUT).map(|c| free[(r, c)] * z[c]).sum())
                        .collect();
                    let y = step.line((&z, &x), &extra, &mut factored);
                    for r in 0..4 {
                        z[r] = x[r] + (0..8).map(|c| step.gamma_v[(r, c)] * y[c]).sum::<f64>();
                    }
                    if extra == Vector4::zeros() {
                        assert_eq!(y, Line::zeros());
                    }
                }
                for j in 0..4 {
                    let want = e[j] / (r_ref + extra[j]);
                    assert!(
                        (z[j] - want).abs() <= 1e-12 * e[0] / r_ref,
                        "h {h}, {j}: {} vs {want}",
                        z[j]
                    );
                }
            }
        }
    }
}
