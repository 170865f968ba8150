//! The time method's step (docs/model.md §2): the exact discretization of the linear car,
//! the kernels that step it, the steppers that advance a run behind one contract
//! ([`contract::Stepper`]: the car's mirror halves, the whole car, the nonlinear car; the
//! controlled car's is in [`crate::sim::control`]), the record a run writes, and the
//! simulator that runs a stepper over the rails and forms the outputs.
//!
//! - [`contract`]: the [`Stepper`](contract::Stepper) trait and what it speaks of: the
//!   record's [`Window`](contract::Window), the [`State`](contract::State) a stepper hands
//!   over, the step's inputs;
//! - [`rails`]: the rails sampled on the time grid, and the inputs of each step;
//! - [`record`]: what a run writes; [`outputs`]: the outputs formed from the states;
//! - [`discretization`], [`kernel`]: the exact step and the kernels of its recurrence;
//! - [`halves`], [`whole`], [`nonlinear`]: the steppers;
//! - [`simulator`]: a run of a stepper; [`reference`]: what the steppers are checked against;
//! - [`grid`]: the time grid of a run at one speed.

pub mod contract;
pub mod discretization;
pub mod grid;
pub mod halves;
pub mod kernel;
pub mod nonlinear;
pub mod outputs;
pub mod rails;
pub mod record;
pub mod reference;
pub mod simulator;
pub mod whole;
