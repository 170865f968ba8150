//! Numerical building blocks, free of the car and the track: FFT plans, Gauss–Legendre and
//! adaptive quadrature, erf, a dense linear solve and Newton's method on a few unknowns (the
//! nonlinear step's), a bounded derivative-free minimiser and bounded Levenberg–Marquardt
//! (the design studies'), the lane-wise sum the records' means are added in, and, for the
//! tests' references, the adaptive Dormand–Prince method.

pub mod dense;
#[cfg(test)]
pub mod dormand_prince;
pub mod fft;
pub mod lanes;
pub mod least_squares;
pub mod newton;
pub mod optimize;
pub mod quadrature;
pub mod special;
