//! Track irregularity (docs/model.md §3; paper eq. 5–7, Table 2).
//!
//! - [`TrackPsd`]: the one-sided PSD in time of the equivalent geometric
//!   irregularity at speed v, eq. 5, and its closed-form integral.
//! - [`sliding_weights`]: the weights c_j of eq. 7, fast and accurate;
//!   [`sliding_weights_direct`] is the slow reference quadrature.
//! - [`GaussianNoise`], [`convolve_fft`], [`random_rails`]: the sliding
//!   summation of eq. 6 for the left and right rails.
//! - [`RailProfile`] and its implementations: deterministic inputs
//!   (measured samples, harmonic, isolated bump).
//! - [`spec::TrackSpec`]: the track input as a study document gives it.
//! - [`random::TrackWeights`]: the random track's weights at one speed, with its target and
//!   filter PSDs.
//!
//! Units are SI: metres, seconds, rad/s for ω in time, rad/m along the track.
//!
//! How the weights are computed is told in [`weights`].

pub mod catalogue;
mod convolve;
mod direct;
mod filter;
mod noise;
mod peaks;
mod profile;
mod psd;
pub mod random;
mod shaped;
pub mod spec;
mod synth;
mod weights;

pub use convolve::{convolve_direct, convolve_fft};
pub use direct::sliding_weights_direct;
pub use filter::{filter_psd, filter_variance};
pub use noise::GaussianNoise;
pub use profile::{BumpProfile, HarmonicProfile, Rail, RailProfile, SampledProfile, SampledRails};
pub use psd::{PsdComponent, TrackPsd};
pub use synth::{RailDraw, RailPair, TrackSynthesizer, random_rails};
pub use weights::sliding_weights;

/// The paper's number of weights is 2M = 9600 (eq. 6–7), so M = 4800.
pub const PAPER_HALF_WINDOW: usize = 4800;

/// Errors from validating track inputs (docs/model.md §3).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// A parameter of eq. 5 is out of its domain.
    #[error("track PSD: {field} = {value} is invalid: {reason}")]
    InvalidPsd {
        /// Which field, e.g. `components[1].alpha_rad_m`.
        field: String,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A measured profile cannot be used.
    #[error("sampled profile: {reason}")]
    InvalidProfile {
        /// Why it is rejected.
        reason: String,
    },
}

pub(super) fn assert_speed(v: f64) {
    assert!(v.is_finite() && v > 0.0, "speed v = {v} m/s must be > 0");
}

pub(super) fn assert_step(dt: f64) {
    assert!(
        dt.is_finite() && dt > 0.0,
        "time step dt = {dt} s must be > 0"
    );
}

#[cfg(test)]
mod test_support {
    use super::GaussianNoise;

    pub(super) const KMH: f64 = 1.0 / 3.6;
    pub(super) const DT: f64 = 1e-3;

    pub(super) fn max_abs(x: &[f64]) -> f64 {
        x.iter().fold(0.0, |a, &b| a.max(b.abs()))
    }

    pub(super) fn white_noise(seed: u64, n: usize) -> Vec<f64> {
        let mut x = vec![0.0; n];
        GaussianNoise::new(seed, 0).fill(&mut x);
        x
    }

    pub(super) fn assert_close_rel(a: &[f64], b: &[f64], rel: f64) {
        assert_eq!(a.len(), b.len());
        let scale = max_abs(b);
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            assert!((x - y).abs() <= rel * scale, "sample {i}: {x} vs {y}");
        }
    }
}
