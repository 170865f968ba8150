//! Design studies run (issue 10; docs/designs.md): an optimisation or a calibration as a
//! study whose pieces are independent starts, each a search over design points that runs
//! the plain pieces of [`crate::sim::piece`] at every design speed.
//!
//! What a design asks for (its parameters, objective, constraints, targets) is part of the
//! study document, [`crate::sim::study::design`]; the searches themselves (a bounded
//! derivative-free minimiser, bounded Levenberg–Marquardt) are numerics,
//! [`crate::sim::numeric::optimize`] and [`crate::sim::numeric::least_squares`], tested on
//! functions with known optima and reused here unchanged.

pub mod job;
