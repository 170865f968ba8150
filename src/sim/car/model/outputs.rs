//! The model's outputs (docs/model.md §5): what each one measures and its definition as a
//! linear functional of the coordinates, their derivatives, the absorber currents and the
//! rails, written once from the element rows.

use nalgebra::DVector;

use super::elements::ElementRows;
use super::{N_DOF, N_RAIL, dof};
use crate::sim::car::nonlinear::StopSet;
use crate::sim::car::vehicle::{Central, VehicleParams};

/// What an output measures, for labelling and for the indicators that read it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    FloorAcceleration,
    CouplerDisplacement,
    CentralForce,
    AxleBoxForce,
    WheelForce,
    Current,
    CentralVelocity,
    /// The extension d = r·q of a central set, from the static position: with a declared
    /// clearance only (docs/nonlinear.md §5).
    CentralStroke,
    /// The extension of an axle-box set, with a declared clearance only.
    PrimaryStroke,
}

/// One output as a linear functional of displacements, velocities, accelerations, absorber
/// currents and rail inputs. Defined kinematically once; the state-space and the
/// frequency-domain forms are both derived from it.
#[derive(Clone, Debug)]
pub struct OutputDef {
    pub name: String,
    pub kind: OutputKind,
    pub q: DVector<f64>,
    pub v: DVector<f64>,
    pub acc: DVector<f64>,
    pub current: [f64; 4],
    pub eta: [f64; N_RAIL],
    pub deta: [f64; N_RAIL],
}

impl OutputDef {
    fn new(name: String, kind: OutputKind) -> Self {
        Self {
            name,
            kind,
            q: DVector::zeros(N_DOF),
            v: DVector::zeros(N_DOF),
            acc: DVector::zeros(N_DOF),
            current: [0.0; 4],
            eta: [0.0; N_RAIL],
            deta: [0.0; N_RAIL],
        }
    }
}

const SIDE_NAMES: [&str; 2] = ["L", "R"];

/// The outputs the indicators need (docs/model.md §5), in a fixed order.
pub(super) fn output_defs(
    rows: &ElementRows,
    p: &VehicleParams,
    central: &Central,
) -> Vec<OutputDef> {
    let mut out = body_points(p);
    out.extend(set_forces(rows, p, central));
    out.extend(currents_and_velocities(rows, central));
    // Last, so that a declared clearance leaves every other output where it was.
    out.extend(strokes(rows, p));
    out
}

/// The set of element k of a side-by-side list (1L, 1R, 2L, …).
fn label(k: usize) -> String {
    format!("{}{}", k / 2 + 1, SIDE_NAMES[k % 2])
}

/// The floor accelerations above the pivots and the couplers' displacements.
fn body_points(p: &VehicleParams) -> Vec<OutputDef> {
    let g = &p.geometry;
    let mut out = Vec::new();
    for (n, x) in [g.l, -g.l].into_iter().enumerate() {
        let mut o = OutputDef::new(
            format!("floor_acc_{}", n + 1),
            OutputKind::FloorAcceleration,
        );
        o.acc[dof::BODY_Z] = 1.0;
        o.acc[dof::BODY_PITCH] = x;
        out.push(o);
    }
    for (name, x) in [("front", g.l_c), ("rear", -g.l_c)] {
        let mut o = OutputDef::new(format!("coupler_{name}"), OutputKind::CouplerDisplacement);
        o.q[dof::BODY_Z] = 1.0;
        o.q[dof::BODY_PITCH] = x;
        out.push(o);
    }
    out
}

/// The whole force each central set, axle-box set and wheel support transmits.
fn set_forces(rows: &ElementRows, p: &VehicleParams, central: &Central) -> Vec<OutputDef> {
    let mut out = Vec::new();
    for (k, r) in rows.central.iter().enumerate() {
        let mut o = OutputDef::new(
            format!("central_force_{}", label(k)),
            OutputKind::CentralForce,
        );
        o.q = r * central.k2;
        o.v = r * central.c2;
        if let Some(ab) = central.absorber {
            o.current[k] = ab.k_e;
        }
        out.push(o);
    }
    for (k, r) in rows.axle.iter().enumerate() {
        let mut o = OutputDef::new(format!("axle_force_{}", label(k)), OutputKind::AxleBoxForce);
        o.q = r * p.primary.k1;
        o.v = r * p.primary.c1;
        out.push(o);
    }
    for (k, r) in rows.wheel.iter().enumerate() {
        // Dynamic force in the support under the wheel: k3·d3 + c3·ḋ3, d3 = r·q − η.
        let ts = &p.track_support;
        let mut o = OutputDef::new(format!("wheel_force_{}", label(k)), OutputKind::WheelForce);
        o.q = r * ts.k3;
        o.v = r * ts.c3;
        o.eta[k] = -ts.k3;
        o.deta[k] = -ts.c3;
        out.push(o);
    }
    out
}

/// Each absorber's current and its set's rate of extension, side by side.
fn currents_and_velocities(rows: &ElementRows, central: &Central) -> Vec<OutputDef> {
    let mut out = Vec::new();
    for (k, r) in rows.central.iter().enumerate() {
        let mut o = OutputDef::new(format!("current_{}", label(k)), OutputKind::Current);
        if central.absorber.is_some() {
            o.current[k] = 1.0;
        }
        out.push(o);
        let mut w = OutputDef::new(
            format!("central_velocity_{}", label(k)),
            OutputKind::CentralVelocity,
        );
        w.v = r.clone();
        out.push(w);
    }
    out
}

/// The strokes of the sets with a declared clearance (docs/nonlinear.md §5), each set's
/// extension d = r·q from the static position: what the linear study checks against it.
fn strokes(rows: &ElementRows, p: &VehicleParams) -> Vec<OutputDef> {
    let sets = [
        (StopSet::Central, &rows.central, OutputKind::CentralStroke),
        (StopSet::Primary, &rows.axle, OutputKind::PrimaryStroke),
    ];
    let mut out = Vec::new();
    for (set, set_rows, kind) in sets {
        if p.declared_clearance(set).is_none() {
            continue;
        }
        for (k, r) in set_rows.iter().enumerate() {
            let name = format!(
                "{}_{}{}",
                set.stroke_indicator(),
                k / 2 + 1,
                SIDE_NAMES[k % 2]
            );
            let mut o = OutputDef::new(name, kind);
            o.q = r.clone();
            out.push(o);
        }
    }
    out
}
