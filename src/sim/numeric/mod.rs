//! Numerical building blocks shared by the track synthesis and the spectral method.

pub mod fft;
pub mod quadrature;
pub mod special;
