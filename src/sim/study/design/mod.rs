//! What a design study asks for, as the study document gives it (docs/designs.md): a design
//! point ([`point`]: the car and the control laws with values set by path), a sweep
//! ([`sweep`]: its parameters → the Cartesian product of cases), an optimisation or a
//! calibration ([`spec`]: parameters, objective, constraints, targets → a checked design).
//! The runs of an optimisation or calibration are in [`crate::sim::design`].

pub mod point;
pub mod spec;
pub mod sweep;
