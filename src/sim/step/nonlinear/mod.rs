//! The nonlinear car in the time method (docs/nonlinear.md): the elements' laws as deviations
//! from the linear car ([`laws`]), the implicit step that holds them ([`stepper`]), and here
//! the elements of a car built from its parameters, with the rows by which the outputs read
//! their forces.

pub mod contact;
pub mod laws;
pub mod series;
pub mod stepper;

#[cfg(test)]
mod contact_tests;
#[cfg(test)]
mod limit_tests;
#[cfg(test)]
mod tests;

use nalgebra::{DMatrix, DVector};

pub use contact::{SeriesContact, Spacing};
pub use laws::ElementLaw;
pub use series::ElementSeries;
pub use stepper::{CurrentLimit, Element, ElementRecord, Group, NonlinearStepper};

use crate::sim::car::model::{Model, N_DOF, OutputKind};
use crate::sim::car::nonlinear::{ContactLaw, Stop, StopSet, track_in_series};
use crate::sim::error::SimError;

/// The nonlinear step of `model` for steps of `dt`, or `None` for a linear car (none of its
/// elements is on, docs/nonlinear.md §1).
pub fn stepper_of(model: &Model, dt: f64) -> Result<Option<NonlinearStepper>, SimError> {
    let elements = elements_of(model)?;
    let limit = current_limit(model);
    if elements.is_empty() && limit.is_none() {
        return Ok(None);
    }
    NonlinearStepper::new(&model.ss, &model.mass, dt, elements, limit).map(Some)
}

fn sparse(row: &DVector<f64>) -> Vec<(usize, f64)> {
    (0..N_DOF)
        .filter(|&i| row[i] != 0.0)
        .map(|i| (i, row[i]))
        .collect()
}

/// The group of a stop by its set's index.
type GroupOf = fn(usize) -> Group;

/// The car's nonlinear elements: the wheels' contacts, then the central and the primary stops.
fn elements_of(model: &Model) -> Result<Vec<Element>, SimError> {
    let p = &model.params;
    let mut out = Vec::new();
    if let Some(contact) = &p.contact {
        let load = model.static_loads().wheel;
        let (k3, c3) = (p.track_support.k3, p.track_support.c3);
        let law = match contact.law {
            ContactLaw::Linear => ElementLaw::contact(load, k3, c3),
            ContactLaw::Hertz => {
                let c_h = p.hertz_constant().expect("a hertz contact");
                let track = track_in_series(c_h, load, k3, c3)?;
                ElementLaw::Series(SeriesContact::new(c_h, load, track, (k3, c3)))
            }
        };
        for (w, row) in model.wheel_rows.iter().enumerate() {
            out.push(Element {
                row: sparse(row),
                rail: Some(w),
                law,
                group: Group::Wheel(w),
            });
        }
    }
    let groups: [(_, _, GroupOf); 2] = [
        (StopSet::Central, &model.central_rows, Group::CentralStop),
        (StopSet::Primary, &model.axle_rows, Group::PrimaryStop),
    ];
    for (set, rows, group) in groups {
        // A declared clearance (no stiffness) is not integrated: only checked against.
        let Some(stop) = p.stop(set) else { continue };
        let law = stop_law(stop, set.field())?;
        for (j, row) in rows.iter().enumerate() {
            out.push(Element {
                row: sparse(row),
                rail: None,
                law,
                group: group(j),
            });
        }
    }
    Ok(out)
}

fn stop_law(stop: &Stop, field: &str) -> Result<ElementLaw, SimError> {
    let s = stop.law(field)?;
    Ok(ElementLaw::Stop {
        up: s.clearance_up,
        down: s.clearance_down,
        k: s.k,
        k3: s.k3,
    })
}

fn current_limit(model: &Model) -> Option<CurrentLimit> {
    let i_max = model.params.variants.electromechanical.i_max_a?;
    let absorber = model.central.absorber.as_ref()?;
    (model.ss.n_current == 4).then_some(CurrentLimit {
        i_max,
        first_current: 2 * N_DOF,
        l_a: absorber.l_a,
    })
}

/// D_W: how each output reads the elements' deviation forces w (n_out × n_e). An element
/// force enters the accelerations as M⁻¹·r_e·w_e; the force of its own set (or wheel) is the
/// linear one less w_e (the outputs count the force the set transmits, positive in
/// compression of the rail or pushing the bodies apart: −(force along the row)).
pub fn output_rows(model: &Model, elements: &[Element]) -> DMatrix<f64> {
    let mut d = DMatrix::zeros(model.outputs.len(), elements.len());
    for (e, el) in elements.iter().enumerate() {
        let own = match el.group {
            Group::Wheel(w) => model.output_of(OutputKind::WheelForce, w),
            Group::CentralStop(j) => model.output_of(OutputKind::CentralForce, j),
            Group::PrimaryStop(j) => model.output_of(OutputKind::AxleBoxForce, j),
        };
        for (o, def) in model.outputs.iter().enumerate() {
            let acc: f64 = el
                .row
                .iter()
                .map(|&(i, c)| def.acc[i] * c / model.mass[i])
                .sum();
            d[(o, e)] = acc - if own == Some(o) { 1.0 } else { 0.0 };
        }
    }
    d
}
