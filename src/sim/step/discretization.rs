//! The exact discretization of the linear model (docs/model.md §2).
//!
//! Between samples the rail displacement is linear (first-order hold) and its velocity is the
//! constant slope of the step. Appending η and that slope δ to the state makes the whole
//! system autonomous, `ż = Ā·z` with `Ā = [[A, B_η, B_η̇], [0, 0, I], [0, 0, 0]]`, so one matrix
//! exponential gives the exact step: `x_{k+1} = Φ·x_k + Γ_η·η_k + Γ_δ·δ_k`.

use nalgebra::DMatrix;

use crate::sim::car::model::StateSpace;
use crate::sim::error::SimError;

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
        let (ns, nr) = (ss.n_states(), ss.b_eta.ncols());
        let n = ns + 2 * nr;
        let mut abar = DMatrix::zeros(n, n);
        abar.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
        abar.view_mut((0, ns), (ns, nr)).copy_from(&ss.b_eta);
        abar.view_mut((0, ns + nr), (ns, nr)).copy_from(&ss.b_deta);
        for r in 0..nr {
            abar[(ns + r, ns + nr + r)] = 1.0;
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
            gamma: e.view((0, ns), (ns, 2 * nr)).into_owned(),
        })
    }
}
