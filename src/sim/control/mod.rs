//! Semi-active control of the electromechanical absorbers (docs/control.md): a study's
//! `control_laws` ([`spec`]), what each law sets the load resistance to from what it measures
//! ([`law`]), and the step of the whole car with the resistances held over each step
//! ([`stepper`]).

pub mod law;
pub mod spec;
pub mod stepper;

pub use law::{Law, LawBounds};
pub use spec::{ControlLawSpec, LawKind};
pub use stepper::ControlledStepper;

#[cfg(test)]
mod energy_tests;
#[cfg(test)]
mod tests;
