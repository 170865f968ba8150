//! Design studies (issue 10): sweeps of vehicle and control-law parameters, optimisation and
//! calibration.
//!
//! - [`point`]: a design point, the car and the control laws with values set by path.
//! - [`sweep`]: the sweep specification → the Cartesian product of cases.
//! - [`optimize`]: a bounded derivative-free minimiser with constraints (1–4 parameters).
//! - [`least_squares`]: bounded Levenberg–Marquardt for calibration on relative deviations.
//! - [`spec`]: what an optimisation or a calibration asks for, checked into a design.
//! - [`job`]: optimisation and calibration as studies whose pieces are independent starts.
//!
//! All of it is pure: the simulator is passed in as a closure, so the numerics are tested on
//! functions with known optima and the studies reuse them unchanged.

pub mod job;
pub mod least_squares;
pub mod optimize;
pub mod point;
pub mod spec;
pub mod sweep;
