//! The first-order form of the car (docs/model.md §2): `ẋ = A·x + B·u`, `y = C·x + D·u`,
//! built from the second-order matrices, the absorbers and the output definitions.

use nalgebra::{DMatrix, DVector};

use super::elements::{ElementRows, add_element};
use super::outputs::OutputDef;
use super::{N_DOF, N_RAIL};
use crate::sim::car::vehicle::{Absorber, Central, VehicleParams};
use crate::sim::error::SimError;

/// `ẋ = A·x + B_η·η + B_η̇·η̇`, `y = C·x + D_η·η + D_η̇·η̇`, x = [q, q̇, i] (docs/model.md §2).
#[derive(Clone, Debug)]
pub struct StateSpace {
    pub a: DMatrix<f64>,
    pub b_eta: DMatrix<f64>,
    pub b_deta: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub d_eta: DMatrix<f64>,
    pub d_deta: DMatrix<f64>,
    /// Number of current states (4 with an inductive absorber, else 0).
    pub n_current: usize,
}

impl StateSpace {
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }
}

/// Build the state-space form, with currents as states when L_a > 0 and as algebraic
/// functions of the velocity (a damper k_e²/R) when L_a = 0.
pub(super) fn state_space(
    mass: &DVector<f64>,
    k: &DMatrix<f64>,
    c: &DMatrix<f64>,
    rows: &ElementRows,
    p: &VehicleParams,
    central: &Central,
    outputs: &[OutputDef],
) -> Result<StateSpace, SimError> {
    let n = N_DOF;
    let dynamic = central.absorber.filter(|ab| ab.l_a > 0.0);
    let n_cur = if dynamic.is_some() { 4 } else { 0 };
    let ns = 2 * n + n_cur;
    let minv = mass.map(|m| 1.0 / m);
    let mut a = system_matrix(&minv, k, &damping(c, rows, central), ns);
    if let Some(ab) = dynamic {
        fill_current_states(&mut a, &minv, rows, &ab);
    }
    let (b_eta, b_deta) = rail_inputs(&minv, rows, p, ns);
    let mut ss = StateSpace {
        a,
        b_eta,
        b_deta,
        c: DMatrix::zeros(outputs.len(), ns),
        d_eta: DMatrix::zeros(outputs.len(), N_RAIL),
        d_deta: DMatrix::zeros(outputs.len(), N_RAIL),
        n_current: n_cur,
    };
    let algebraic_gain = central
        .absorber
        .filter(|ab| ab.l_a == 0.0)
        .map(|ab| ab.k_e / ab.resistance());
    for (y, o) in outputs.iter().enumerate() {
        output_row(&mut ss, y, o, rows, algebraic_gain);
    }
    if ss.a.iter().any(|x| !x.is_finite()) {
        return Err(SimError::NonFinite {
            what: "the system matrix".into(),
        });
    }
    Ok(ss)
}

/// The damping matrix with an absorber of L_a = 0 as the damper k_e²/R it is.
fn damping(c: &DMatrix<f64>, rows: &ElementRows, central: &Central) -> DMatrix<f64> {
    let mut c_tot = c.clone();
    if let Some(ab) = central.absorber.filter(|ab| ab.l_a == 0.0) {
        for r in &rows.central {
            add_element(&mut c_tot, r, ab.damping());
        }
    }
    c_tot
}

/// A of ẋ = A·x over [q; q̇] (ns × ns, the currents' rows and columns left to fill).
fn system_matrix(
    minv: &DVector<f64>,
    k: &DMatrix<f64>,
    c: &DMatrix<f64>,
    ns: usize,
) -> DMatrix<f64> {
    let n = N_DOF;
    let mut a = DMatrix::zeros(ns, ns);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -minv[i] * k[(i, j)];
            a[(n + i, n + j)] = -minv[i] * c[(i, j)];
        }
    }
    a
}

/// B_η and B_η̇: the rails push the wheelsets through the track's k3 and c3.
fn rail_inputs(
    minv: &DVector<f64>,
    rows: &ElementRows,
    p: &VehicleParams,
    ns: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = N_DOF;
    let mut b_eta = DMatrix::zeros(ns, N_RAIL);
    let mut b_deta = DMatrix::zeros(ns, N_RAIL);
    let ts = &p.track_support;
    for (w, r) in rows.wheel.iter().enumerate() {
        for i in 0..n {
            b_eta[(n + i, w)] = minv[i] * ts.k3 * r[i];
            b_deta[(n + i, w)] = minv[i] * ts.c3 * r[i];
        }
    }
    (b_eta, b_deta)
}

fn fill_current_states(
    a: &mut DMatrix<f64>,
    minv: &DVector<f64>,
    rows: &ElementRows,
    ab: &Absorber,
) {
    let n = N_DOF;
    for (k, r) in rows.central.iter().enumerate() {
        let ik = 2 * n + k;
        // Force k_e·i acts like the spring: −rᵀ·k_e·i on the coordinates.
        for i in 0..n {
            a[(n + i, ik)] = -minv[i] * ab.k_e * r[i];
            // L·di/dt = k_e·ḋ − R·i
            a[(ik, n + i)] = ab.k_e / ab.l_a * r[i];
        }
        a[(ik, ik)] = -ab.resistance() / ab.l_a;
    }
}

/// Row `y` of C, D_η, D_η̇: accelerations are replaced by the equation of motion.
fn output_row(
    ss: &mut StateSpace,
    y: usize,
    o: &OutputDef,
    rows: &ElementRows,
    algebraic_gain: Option<f64>,
) {
    let n = N_DOF;
    let ns = ss.n_states();
    let mut row = DVector::<f64>::zeros(ns);
    row.rows_mut(0, n).axpy(1.0, &o.q, 1.0);
    row.rows_mut(n, n).axpy(1.0, &o.v, 1.0);
    for (k, ck) in o.current.iter().enumerate() {
        if *ck == 0.0 {
            continue;
        }
        match algebraic_gain {
            Some(gain) => row.rows_mut(n, n).axpy(ck * gain, &rows.central[k], 1.0),
            None if ss.n_current > 0 => row[2 * n + k] += ck,
            None => {}
        }
    }
    // acc·q̈ = acc·(rows n..2n of A)·x + acc·(rows n..2n of B)·u
    for i in 0..n {
        if o.acc[i] != 0.0 {
            for s in 0..ns {
                row[s] += o.acc[i] * ss.a[(n + i, s)];
            }
            for w in 0..N_RAIL {
                ss.d_eta[(y, w)] += o.acc[i] * ss.b_eta[(n + i, w)];
                ss.d_deta[(y, w)] += o.acc[i] * ss.b_deta[(n + i, w)];
            }
        }
    }
    for w in 0..N_RAIL {
        ss.d_eta[(y, w)] += o.eta[w];
        ss.d_deta[(y, w)] += o.deta[w];
    }
    ss.c.row_mut(y).copy_from(&row.transpose());
}

/// Largest real part of the eigenvalues of A; > 0 means a growing mode.
pub fn max_real_eigenvalue(a: &DMatrix<f64>) -> Result<f64, SimError> {
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), 1e-14, 10_000).ok_or_else(|| {
        SimError::NonFinite {
            what: "the eigenvalues of the system matrix (Schur iteration did not converge)".into(),
        }
    })?;
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max))
}
