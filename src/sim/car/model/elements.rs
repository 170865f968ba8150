//! The car's spring-damper elements by their kinematic rows (docs/model.md §1): each
//! element's extension is `d = r·q` (minus the rail for a wheel), so the mass, stiffness and
//! damping matrices are sums over the rows.

use nalgebra::{DMatrix, DVector};

use super::{N_DOF, dof};
use crate::sim::car::vehicle::{Central, VehicleParams};

const SIDES: [f64; 2] = [1.0, -1.0];

/// The kinematic rows of all elements (docs/model.md §1).
pub(super) struct ElementRows {
    pub(super) central: Vec<DVector<f64>>,
    pub(super) axle: Vec<DVector<f64>>,
    pub(super) wheel: Vec<DVector<f64>>,
}

impl ElementRows {
    pub(super) fn new(p: &VehicleParams) -> Self {
        let g = &p.geometry;
        let mut central = Vec::new();
        for (i, x_i) in [g.l, -g.l].into_iter().enumerate() {
            for sigma in SIDES {
                let mut r = DVector::zeros(N_DOF);
                r[dof::BODY_Z] = 1.0;
                r[dof::BODY_PITCH] = x_i;
                r[dof::BODY_ROLL] = sigma * g.b2;
                r[dof::bogie(i)] = -1.0;
                r[dof::bogie(i) + 2] = -sigma * g.b2;
                central.push(r);
            }
        }
        let mut axle = Vec::new();
        let mut wheel = Vec::new();
        for j in 0..4 {
            let (i, xi) = (j / 2, if j % 2 == 0 { g.a } else { -g.a });
            for sigma in SIDES {
                let mut r = DVector::zeros(N_DOF);
                r[dof::bogie(i)] = 1.0;
                r[dof::bogie(i) + 1] = xi;
                r[dof::bogie(i) + 2] = sigma * g.b1;
                r[dof::wheelset(j)] = -1.0;
                r[dof::wheelset(j) + 1] = -sigma * g.b1;
                axle.push(r);
                let mut w = DVector::zeros(N_DOF);
                w[dof::wheelset(j)] = 1.0;
                w[dof::wheelset(j) + 1] = sigma * g.s;
                wheel.push(w);
            }
        }
        Self {
            central,
            axle,
            wheel,
        }
    }
}

pub(super) fn mass_diagonal(p: &VehicleParams) -> DVector<f64> {
    let mut m = DVector::zeros(N_DOF);
    m[dof::BODY_Z] = p.body.mass;
    m[dof::BODY_PITCH] = p.body.pitch_inertia;
    m[dof::BODY_ROLL] = p.body.roll_inertia;
    for i in 0..2 {
        m[dof::bogie(i)] = p.bogie.mass;
        m[dof::bogie(i) + 1] = p.bogie.pitch_inertia;
        m[dof::bogie(i) + 2] = p.bogie.roll_inertia;
    }
    for j in 0..4 {
        m[dof::wheelset(j)] = p.wheelset.mass;
        m[dof::wheelset(j) + 1] = p.wheelset.roll_inertia;
    }
    m
}

pub(super) fn add_element(matrix: &mut DMatrix<f64>, row: &DVector<f64>, coefficient: f64) {
    matrix.ger(coefficient, row, row, 1.0);
}

pub(super) fn assemble_kc(
    rows: &ElementRows,
    p: &VehicleParams,
    central: &Central,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut k = DMatrix::zeros(N_DOF, N_DOF);
    let mut c = DMatrix::zeros(N_DOF, N_DOF);
    let groups = [
        (&rows.central, central.k2, central.c2),
        (&rows.axle, p.primary.k1, p.primary.c1),
        (&rows.wheel, p.track_support.k3, p.track_support.c3),
    ];
    for (group, kk, cc) in groups {
        for r in group {
            add_element(&mut k, r, kk);
            add_element(&mut c, r, cc);
        }
    }
    (k, c)
}
