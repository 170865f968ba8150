//! Rail profiles along the track: measured samples, harmonic, isolated bump (docs/model.md §3).

use std::f64::consts::PI;

use super::TrackError;

/// Which rail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rail {
    /// y > 0 (σ = +1 in docs/model.md §1).
    Left,
    /// y < 0 (σ = −1).
    Right,
}

/// Rail height profile along the track (x in metres, along the direction of
/// travel), docs/model.md §3.
pub trait RailProfile {
    /// Vertical irregularity of `rail` at position x, m.
    fn height(&self, rail: Rail, x_m: f64) -> f64;

    /// Both rails at x, left then right: as [`RailProfile::height`] twice, the same bits.
    fn heights(&self, x_m: f64) -> (f64, f64) {
        (self.height(Rail::Left, x_m), self.height(Rail::Right, x_m))
    }
}

/// Measured (or generated) samples at x0 + i·dx, linearly interpolated
/// (docs/model.md §3). Outside the samples [`RailProfile::height`] holds the end
/// value; whether a profile is long enough is the caller's check, with
/// [`SampledProfile::covers`].
#[derive(Clone, Debug, PartialEq)]
pub struct SampledProfile {
    /// Position of the first sample, m.
    pub x0_m: f64,
    /// Sample spacing, m (> 0).
    pub dx_m: f64,
    /// Left rail samples, m.
    pub left: Vec<f64>,
    /// Right rail samples, m.
    pub right: Vec<f64>,
}

impl SampledProfile {
    /// A validated profile: dx > 0, x0 finite, both rails with the same
    /// number (≥ 2) of finite samples.
    pub fn new(x0_m: f64, dx_m: f64, left: Vec<f64>, right: Vec<f64>) -> Result<Self, TrackError> {
        let fail = |reason: String| Err(TrackError::InvalidProfile { reason });
        if !(dx_m.is_finite() && dx_m > 0.0 && x0_m.is_finite()) {
            return fail(format!(
                "need finite x0 and dx > 0, got x0 = {x0_m} m, dx = {dx_m} m"
            ));
        }
        if left.len() != right.len() || left.len() < 2 {
            let (l, r) = (left.len(), right.len());
            return fail(format!(
                "need equal sample counts >= 2, got left {l}, right {r}"
            ));
        }
        if let Some(i) = left.iter().chain(&right).position(|h| !h.is_finite()) {
            return fail(format!("sample {i} (left then right) is not finite"));
        }
        Ok(Self {
            x0_m,
            dx_m,
            left,
            right,
        })
    }

    /// (first, last) sample position, m; the shorter rail decides.
    pub fn span(&self) -> (f64, f64) {
        let n = self.left.len().min(self.right.len());
        let last = n.saturating_sub(1) as f64;
        (self.x0_m, self.x0_m + last * self.dx_m)
    }

    /// Whether [x_min, x_max] lies within the samples (no clamping needed).
    pub fn covers(&self, x_min: f64, x_max: f64) -> bool {
        let (a, b) = self.span();
        // Positions computed as x0 + i·dx may land a rounding error outside.
        let slack = 1e-9 * self.dx_m;
        x_min >= a - slack && x_max <= b + slack && x_min <= x_max
    }

    fn samples(&self, rail: Rail) -> &[f64] {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }
}

impl RailProfile for SampledProfile {
    /// Linear interpolation, clamped to the end samples; an empty rail is flat.
    fn height(&self, rail: Rail, x_m: f64) -> f64 {
        interpolated(self.x0_m, self.dx_m, self.samples(rail), x_m)
    }
}

/// A [`SampledProfile`] on borrowed samples (e.g. a measured track of a study, read by every
/// realization of a piece without a copy), validated by its owner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledRails<'a> {
    pub x0_m: f64,
    pub dx_m: f64,
    pub left: &'a [f64],
    pub right: &'a [f64],
}

impl RailProfile for SampledRails<'_> {
    /// As [`SampledProfile`]: linear interpolation, clamped to the end samples.
    fn height(&self, rail: Rail, x_m: f64) -> f64 {
        let s = match rail {
            Rail::Left => self.left,
            Rail::Right => self.right,
        };
        interpolated(self.x0_m, self.dx_m, s, x_m)
    }

    /// Both rails from one interval and fraction (a route's rails are read at every step).
    fn heights(&self, x_m: f64) -> (f64, f64) {
        if self.left.len() != self.right.len() || self.left.len() < 2 {
            return (self.height(Rail::Left, x_m), self.height(Rail::Right, x_m));
        }
        let (i, frac) = interval(self.x0_m, self.dx_m, self.left.len(), x_m);
        let at = |s: &[f64]| s[i] + frac * (s[i + 1] - s[i]);
        (at(self.left), at(self.right))
    }
}

/// Samples `s` at x0 + i·dx, linearly interpolated at x, clamped to the end samples; an
/// empty rail is flat.
fn interpolated(x0_m: f64, dx_m: f64, s: &[f64], x_m: f64) -> f64 {
    match s.len() {
        0 => 0.0,
        1 => s[0],
        n => {
            let (i, frac) = interval(x0_m, dx_m, n, x_m);
            s[i] + frac * (s[i + 1] - s[i])
        }
    }
}

/// The interval i of `n ≥ 2` samples at x0 + i·dx that holds x, and x's fraction of it
/// (clamped to the end samples).
fn interval(x0_m: f64, dx_m: f64, n: usize, x_m: f64) -> (usize, f64) {
    let t = ((x_m - x0_m) / dx_m).clamp(0.0, (n - 1) as f64);
    // t ≥ 0 (or NaN, which both read as 0): the cast truncates, which is its floor, without
    // the call to libm's floor a target without SSE4.1 makes.
    let i = (t as usize).min(n - 2);
    (i, t - i as f64)
}

/// Harmonic irregularity (docs/model.md §3): left = A·sin(2πx/λ),
/// right = A·sin(2πx/λ + phase); in phase unless a phase is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HarmonicProfile {
    /// A, m.
    pub amplitude_m: f64,
    /// λ, m.
    pub wavelength_m: f64,
    /// Phase of the right rail ahead of the left one, rad.
    pub right_phase_rad: f64,
}

impl RailProfile for HarmonicProfile {
    fn height(&self, rail: Rail, x_m: f64) -> f64 {
        let phase = match rail {
            Rail::Left => 0.0,
            Rail::Right => self.right_phase_rad,
        };
        self.amplitude_m * (2.0 * PI * x_m / self.wavelength_m + phase).sin()
    }
}

/// Isolated bump on both rails (docs/model.md §3): h/2·(1 − cos(2π(x − x_start)/L))
/// on [x_start, x_start + L], 0 elsewhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BumpProfile {
    /// h, m.
    pub height_m: f64,
    /// L, m.
    pub length_m: f64,
    /// x_start, m.
    pub start_m: f64,
}

impl RailProfile for BumpProfile {
    fn height(&self, _rail: Rail, x_m: f64) -> f64 {
        let u = (x_m - self.start_m) / self.length_m;
        if (0.0..=1.0).contains(&u) {
            0.5 * self.height_m * (1.0 - (2.0 * PI * u).cos())
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::*;

    #[test]
    fn sampled_profile_interpolates_and_clamps() {
        let p = SampledProfile::new(10.0, 0.5, vec![0.0, 1.0, 3.0], vec![2.0, 2.0, -2.0]).unwrap();
        assert_eq!(p.span(), (10.0, 11.0));
        assert_eq!(p.height(Rail::Left, 10.25), 0.5);
        assert_eq!(p.height(Rail::Left, 10.75), 2.0);
        assert_eq!(p.height(Rail::Right, 10.5), 2.0);
        assert_eq!(p.height(Rail::Right, 10.875), -1.0);
        assert_eq!(p.height(Rail::Left, 11.0), 3.0);
        assert_eq!(p.height(Rail::Left, 9.0), 0.0);
        assert_eq!(p.height(Rail::Left, 12.0), 3.0);
        assert!(p.covers(10.0, 11.0));
        assert!(p.covers(10.2, 10.3));
        assert!(!p.covers(9.99, 10.5));
        assert!(!p.covers(10.5, 11.01));
        assert!(SampledProfile::new(0.0, 0.0, vec![0.0; 2], vec![0.0; 2]).is_err());
        assert!(SampledProfile::new(0.0, 1.0, vec![0.0; 2], vec![0.0; 3]).is_err());
        assert!(SampledProfile::new(0.0, 1.0, vec![0.0], vec![0.0]).is_err());
        assert!(SampledProfile::new(0.0, 1.0, vec![0.0, f64::NAN], vec![0.0; 2]).is_err());
    }

    #[test]
    fn generated_rails_become_a_profile() {
        let rails = RailPair {
            left: vec![1.0, 2.0],
            right: vec![3.0, 5.0],
        };
        let p = rails.into_profile(0.0, 0.25);
        assert_eq!(p.height(Rail::Right, 0.125), 4.0);
    }

    #[test]
    fn harmonic_profile_values() {
        let p = HarmonicProfile {
            amplitude_m: 0.002,
            wavelength_m: 8.0,
            right_phase_rad: PI / 2.0,
        };
        assert!((p.height(Rail::Left, 2.0) - 0.002).abs() < 1e-18);
        assert!(p.height(Rail::Left, 4.0).abs() < 1e-18);
        assert!((p.height(Rail::Right, 0.0) - 0.002).abs() < 1e-18);
        assert!((p.height(Rail::Right, 2.0)).abs() < 1e-18);
        assert!((p.height(Rail::Left, 1.0) - 0.002 * (PI / 4.0).sin()).abs() < 1e-18);
    }

    #[test]
    fn bump_profile_values() {
        let b = BumpProfile {
            height_m: 0.01,
            length_m: 2.0,
            start_m: 5.0,
        };
        for rail in [Rail::Left, Rail::Right] {
            assert_eq!(b.height(rail, 4.99), 0.0);
            assert_eq!(b.height(rail, 5.0), 0.0);
            assert!((b.height(rail, 6.0) - 0.01).abs() < 1e-18);
            assert!((b.height(rail, 5.5) - 0.005).abs() < 1e-17);
            assert!(b.height(rail, 7.0).abs() < 1e-18);
            assert_eq!(b.height(rail, 7.01), 0.0);
        }
    }
}
