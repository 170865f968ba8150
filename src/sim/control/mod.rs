//! Semi-active control of the electromechanical absorbers (docs/control.md): a study's
//! `control_laws` ([`spec`]), what each law sets the load resistance to from what it measures
//! ([`law`]), the controller's clock and sensors ([`clock`]), and the steppers of the
//! controlled car: exact for the combination of levels an on-off or a constant law holds
//! ([`switched`]), the collocated-voltage step for a continuous law ([`held`], [`held_step`]), both
//! with their powers integrated exactly over the steps ([`powers`]).

pub mod between;
pub mod clock;
pub mod held;
pub mod held_step;
pub mod law;
pub mod powers;
pub mod spec;
pub mod switched;

pub use law::{Law, LawBounds};
pub use spec::{ControlLawSpec, LawKind};

use crate::sim::car::model::Model;
use crate::sim::error::SimError;
use crate::sim::step::contract::Stepper;
use clock::Controller;
use held::HeldStepper;
use switched::SwitchedStepper;

/// The stepper of the controlled variant `spec` of `model` (the electromechanical car
/// assembled at the law's r_min) for steps of `dt`, the law working in `bounds`.
pub fn stepper_for(
    model: &Model,
    dt: f64,
    spec: &ControlLawSpec,
    bounds: LawBounds,
) -> Result<Box<dyn Stepper>, SimError> {
    let lag_s = spec.sensor_lag_ms * 1e-3;
    let controller = Controller::new(model, spec.law(), bounds, dt, spec.period_s(), lag_s);
    law_stepper(model, dt, controller)
}

/// The stepper of `model` for steps of `dt` with its resistances set by `controller`: exact
/// for the levels of an on-off or a constant law, the collocated-voltage step for a continuous one.
pub fn law_stepper(
    model: &Model,
    dt: f64,
    controller: Controller,
) -> Result<Box<dyn Stepper>, SimError> {
    let bounds = controller.bounds;
    Ok(match controller.law {
        Law::SkyhookOnOff { .. } => {
            let levels = vec![bounds.r_min, bounds.r_max];
            Box::new(SwitchedStepper::new(model, dt, controller, levels)?)
        }
        Law::Constant { r } => Box::new(SwitchedStepper::new(model, dt, controller, vec![r])?),
        Law::Blend { .. } => Box::new(HeldStepper::new(model, dt, controller)?),
    })
}

#[cfg(test)]
mod energy_tests;
#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
