//! The 17-degree-of-freedom car (docs/model.md §1–2), assembled from its elements.
//!
//! Every spring-damper element is described once by its kinematic row `r` (the element's
//! extension is `d = r·q`, minus the rail for a wheel), so that K = Σ k·rrᵀ, C = Σ c·rrᵀ and
//! every force output come from the same rows: no matrix entry is typed in by hand. The rows
//! and the matrices they sum to are in `elements`, the outputs in `outputs`, the
//! first-order form in `state_space` and the second-order frequency response in
//! `frequency_response`; this module assembles them into a [`Model`].

mod elements;
mod frequency_response;
mod outputs;
mod state_space;

use nalgebra::{DMatrix, DVector};

pub use outputs::{OutputDef, OutputKind};
pub use state_space::{StateSpace, max_real_eigenvalue};

use crate::sim::car::vehicle::{Central, Variant, VehicleParams};
use crate::sim::error::SimError;
use elements::{ElementRows, assemble_kc, mass_diagonal};
use outputs::output_defs;
use state_space::state_space;

/// Gravity, m/s² (docs/model.md §1).
pub const G: f64 = 9.81;
pub const N_DOF: usize = 17;
/// Rail inputs: wheel (j, σ) for j = 1..4, σ = left, right, in that interleaved order.
pub const N_RAIL: usize = 8;

/// Coordinate indices (docs/model.md §1 table, 0-based).
pub mod dof {
    pub const BODY_Z: usize = 0;
    pub const BODY_PITCH: usize = 1;
    pub const BODY_ROLL: usize = 2;
    /// Bounce of bogie `i` (0 front, 1 rear); pitch and roll follow it.
    pub const fn bogie(i: usize) -> usize {
        3 + 3 * i
    }
    /// Bounce of wheelset `j` (0..4, front to rear); roll follows it.
    pub const fn wheelset(j: usize) -> usize {
        9 + 2 * j
    }
}

/// The assembled car of one variant.
#[derive(Clone, Debug)]
pub struct Model {
    pub variant: Variant,
    pub params: VehicleParams,
    pub central: Central,
    /// Diagonal of the mass matrix.
    pub mass: DVector<f64>,
    pub stiffness: DMatrix<f64>,
    /// Mechanical dampers only (c1, c2, c3); the absorbers enter through their currents.
    pub damping: DMatrix<f64>,
    /// Kinematic rows: central sets 1L, 1R, 2L, 2R; axle-box sets and wheels 1L, 1R, …, 4R.
    pub central_rows: Vec<DVector<f64>>,
    pub axle_rows: Vec<DVector<f64>>,
    pub wheel_rows: Vec<DVector<f64>>,
    /// Wheelset positions x (m), front to rear.
    pub wheelset_x: [f64; 4],
    pub outputs: Vec<OutputDef>,
    pub ss: StateSpace,
}

/// Static loads (N) per central set, axle-box set and wheel (docs/model.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticLoads {
    pub central: f64,
    pub axle_box: f64,
    pub wheel: f64,
}

impl Model {
    pub fn new(params: &VehicleParams, variant: Variant) -> Result<Model, SimError> {
        Model::with_central(params, variant, params.central(variant))
    }

    /// The car of `variant` with the central stage `central` (a controlled variant's, with
    /// the absorbers at the resistance its step is built around).
    pub fn with_central(
        params: &VehicleParams,
        variant: Variant,
        central: Central,
    ) -> Result<Model, SimError> {
        params.validate()?;
        let rows = ElementRows::new(params);
        let mass = mass_diagonal(params);
        let (stiffness, damping) = assemble_kc(&rows, params, &central);
        let outputs = output_defs(&rows, params, &central);
        let ss = state_space(
            &mass, &stiffness, &damping, &rows, params, &central, &outputs,
        )?;
        let g = &params.geometry;
        Ok(Model {
            variant,
            params: params.clone(),
            central,
            mass,
            stiffness,
            damping,
            central_rows: rows.central,
            axle_rows: rows.axle,
            wheel_rows: rows.wheel,
            wheelset_x: [g.l + g.a, g.l - g.a, -g.l + g.a, -g.l - g.a],
            outputs,
            ss,
        })
    }

    pub fn static_loads(&self) -> StaticLoads {
        let p = &self.params;
        let (mb, mt) = (p.body.mass, p.bogie.mass);
        StaticLoads {
            central: mb * G / 4.0,
            axle_box: (mb + 2.0 * mt) * G / 8.0,
            wheel: p.wheel_load(),
        }
    }

    /// Delay τ_j = (x_w1 − x_wj)/v of each wheelset after the leading one (docs/model.md §1).
    pub fn wheel_delays(&self, v: f64) -> [f64; 4] {
        self.wheelset_x.map(|x| (self.wheelset_x[0] - x) / v)
    }

    /// Indices of the outputs of one kind, in element order.
    pub fn outputs_of(&self, kind: OutputKind) -> Vec<usize> {
        self.output_indices(kind).collect()
    }

    /// [`Model::outputs_of`] without a vector: what the loops over realizations use.
    pub fn output_indices(&self, kind: OutputKind) -> impl Iterator<Item = usize> + '_ {
        (0..self.outputs.len()).filter(move |&k| self.outputs[k].kind == kind)
    }

    /// The `n`-th output of a kind, in element order.
    pub fn output_of(&self, kind: OutputKind, n: usize) -> Option<usize> {
        self.output_indices(kind).nth(n)
    }

    /// Static equilibrium on rails standing at `eta` (docs/model.md §2: the run starts there).
    pub fn static_state(&self, eta: &[f64; N_RAIL]) -> Result<DVector<f64>, SimError> {
        let mut x = DVector::zeros(self.ss.n_states());
        StaticSolver::new(self).solve(eta, x.as_mut_slice())?;
        Ok(x)
    }
}

/// The static equilibrium of [`Model::static_state`] with the stiffness factorized once: every
/// realization of a piece starts from the equilibrium on its own rails at t = 0.
#[derive(Clone, Debug)]
pub struct StaticSolver {
    k3: f64,
    wheel_rows: Vec<DVector<f64>>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl StaticSolver {
    pub fn new(model: &Model) -> StaticSolver {
        StaticSolver {
            k3: model.params.track_support.k3,
            wheel_rows: model.wheel_rows.clone(),
            lu: model.stiffness.clone().lu(),
        }
    }

    /// The state of static equilibrium on rails at `eta` into `x` (a whole state: the
    /// displacements, then zero velocities and currents). The load vector is formed and
    /// solved in place, in `x`'s first N_DOF entries.
    pub fn solve(&self, eta: &[f64; N_RAIL], x: &mut [f64]) -> Result<(), SimError> {
        x.fill(0.0);
        let mut q = nalgebra::DVectorViewMut::from_slice(&mut x[..N_DOF], N_DOF);
        for (w, row) in self.wheel_rows.iter().enumerate() {
            q.axpy(self.k3 * eta[w], row, 1.0);
        }
        if !self.lu.solve_mut(&mut q) {
            return Err(SimError::Singular {
                what: "the stiffness matrix".into(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Complex;

    use super::*;

    fn preset() -> VehicleParams {
        VehicleParams::preset("metro-81-717").unwrap()
    }

    #[test]
    fn stiffness_is_symmetric_and_carries_the_static_load() {
        let m = Model::new(&preset(), Variant::Spring).unwrap();
        assert!((&m.stiffness - m.stiffness.transpose()).abs().max() < 1e-6);
        // Raising both rails under every wheel by 1 mm lifts the whole car rigidly by 1 mm.
        let x = m.static_state(&[1e-3; N_RAIL]).unwrap();
        for i in [dof::BODY_Z, dof::bogie(0), dof::bogie(1), dof::wheelset(3)] {
            assert!((x[i] - 1e-3).abs() < 1e-12, "coordinate {i}: {}", x[i]);
        }
        assert!(x[dof::BODY_PITCH].abs() < 1e-12);
    }

    #[test]
    fn state_space_sizes_follow_the_absorber_inductance() {
        let p = preset();
        assert_eq!(Model::new(&p, Variant::Spring).unwrap().ss.n_states(), 34);
        assert_eq!(
            Model::new(&p, Variant::Electromechanical)
                .unwrap()
                .ss
                .n_states(),
            38
        );
        let mut p0 = p.clone();
        p0.variants.electromechanical.l_a = 0.0;
        assert_eq!(
            Model::new(&p0, Variant::Electromechanical)
                .unwrap()
                .ss
                .n_states(),
            34
        );
    }

    #[test]
    fn both_variants_are_stable() {
        for v in Variant::ALL {
            let m = Model::new(&preset(), v).unwrap();
            let re = max_real_eigenvalue(&m.ss.a).unwrap();
            assert!(re < -0.1, "{v:?}: {re}");
        }
    }

    #[test]
    fn state_space_outputs_match_the_second_order_response() {
        // Harmonic input on one rail: C(iω − A)⁻¹B + D against the independent 17-DOF solve.
        for v in Variant::ALL {
            let m = Model::new(&preset(), v).unwrap();
            let omega = 2.0 * std::f64::consts::PI * 3.0;
            let mut u = [Complex::from(0.0); N_RAIL];
            u[2] = Complex::from(1e-3);
            let direct = m.frequency_response(omega, &u).unwrap();
            let ns = m.ss.n_states();
            let jw = Complex::new(0.0, omega);
            let a = m.ss.a.map(Complex::from);
            let lhs = DMatrix::<Complex<f64>>::identity(ns, ns) * jw - a;
            let b = (m.ss.b_eta.map(Complex::from) + m.ss.b_deta.map(Complex::from) * jw)
                * DVector::from_row_slice(&u);
            let x = lhs.lu().solve(&b).unwrap();
            let y = m.ss.c.map(Complex::from) * x
                + (m.ss.d_eta.map(Complex::from) + m.ss.d_deta.map(Complex::from) * jw)
                    * DVector::from_row_slice(&u);
            for (k, o) in m.outputs.iter().enumerate() {
                let err = (y[k] - direct[k]).norm();
                assert!(
                    err <= 1e-8 * direct[k].norm() + 1e-15,
                    "{v:?} {}: {} vs {}",
                    o.name,
                    y[k],
                    direct[k]
                );
            }
        }
    }
}
