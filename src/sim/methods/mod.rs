//! The two methods of docs/model.md: the time method (the exact discretization of the linear
//! model, stepped on a time grid over synthesized rails) and the spectral method (expected
//! statistics from the transfer function); each gives a piece's measures.

pub mod discretization;
pub mod grid;
pub mod integrate;
pub mod nonlinear;
pub mod spectral;
pub(crate) mod spectral_piece;
pub mod step_kernel;
pub(crate) mod time_piece;
