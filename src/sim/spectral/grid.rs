//! The ω grid of the spectral method: the panels of its composite Gauss–Legendre quadrature.
//!
//! Composite Gauss–Legendre quadrature ([`GL_NODES`] nodes per panel) from 0 to ω_max. The
//! panel breakpoints are marched from 0, each panel as wide as the narrowest of these limits
//! that applies where it lies:
//!
//! - log spacing: [`LOG_PANEL`]·max(ω, |λ|_min) (|λ|_min the lowest mechanical eigenvalue of
//!   A), and [`TAIL_PANEL`]·ω beyond ω_cut;
//! - the wheelset delays: the phases e^{−iω(τ_j − τ_k)} make |H_σ|² oscillate with periods
//!   down to 2π/τ_max in ω (τ_max = 2(l + a)/v), so up to ω_cut a panel spans at most one
//!   such period;
//! - each rail-PSD feature (c, w), taken as exp(−((ω − c)/w)²)-like: panels 2w wide over
//!   c ± 8w, with c itself a breakpoint (so that a step in G at c is integrated exactly too);
//! - each resonance, a pole of the response at ω = Im λ at the distance |Re λ| from the
//!   real axis (λ an eigenvalue of A with Im λ > 0): nested zones Im λ ± 4·2^k·|Re λ| with
//!   panels 2^k·|Re λ| wide, so that every panel is at least twice its half-width away from
//!   the pole (a Bernstein-ellipse parameter ≥ 4.2, an 8-point error below 1e-10). The pole's
//!   real-axis position is Im λ rather than |λ|; they differ by ≈ ζ²|λ|/2.
//!
//! ω_cut is where the rail PSD, weighted by (1 + (ω/|λ|_min)²)³ to allow for outputs whose
//! |H|² grows with ω (accelerations, forces through dampers) and for the ω² of m2, has a
//! tail integral below 1e-13 of its total; it also covers every declared feature. Beyond it
//! the integrand is negligible and the panels grow geometrically to ω_max.
//!
//! Error: the 8-point rule errs by ≈ 1e-10 relative on a full period of e^{iτω}, by
//! ≈ 1e-9 on a Gaussian two widths per panel, by < 1e-10 on a pole as above. Measured for
//! the preset on the paper's track (40–100 km/h, both variants): splitting every panel in
//! four changes m0 and m2 of every output by at most 1.1e-10 relative, with 80–90 panels
//! (≈ 700 nodes, two 17×17 complex solves each). The psd must be smooth on the scale of the
//! log spacing except at the declared features.

use std::f64::consts::PI;

use nalgebra::Complex;

use super::{RailSpectrum, check_psd};
use crate::sim::error::SimError;

/// Gauss–Legendre nodes per panel.
pub const GL_NODES: usize = 8;
/// Panel width relative to ω where no other limit applies.
pub const LOG_PANEL: f64 = 0.2;
/// Panel width relative to ω beyond ω_cut (integrand negligible there).
pub const TAIL_PANEL: f64 = 1.0;
/// Panels beyond this count mean a feature or a speed the grid cannot resolve sensibly.
const MAX_PANELS: usize = 200_000;
/// Relative weighted tail of the rail PSD left to the coarse tail panels.
const TAIL_FRACTION: f64 = 1e-13;
/// Half-width of a feature's refined zone, in feature widths.
const FEATURE_HALF_WIDTHS: f64 = 8.0;
/// Panel width in a feature's zone, in feature widths.
const FEATURE_PANEL: f64 = 2.0;
/// Panel width below ω_cut, in periods 2π/τ_max of the fastest delay phase.
const DELAY_PANEL: f64 = 1.0;

/// A stretch of ω where panels may be at most `h` wide.
#[derive(Clone, Copy, Debug)]
struct Zone {
    lo: f64,
    hi: f64,
    h: f64,
}

/// Panel breakpoints from 0 to ω_max (module docs: "The ω grid").
pub(super) fn breakpoints(
    rails: &RailSpectrum,
    eigenvalues: &[Complex<f64>],
    tau_max: f64,
) -> Result<Vec<f64>, SimError> {
    let omega_max = rails.omega_max;
    let lowest = eigenvalues
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| l.norm())
        .fold(f64::INFINITY, f64::min);
    let omega_low = if lowest.is_finite() { lowest } else { 1.0 };
    let omega_cut = tail_cut(rails, omega_low, tau_max)?;
    let mut zones = Vec::new();
    if tau_max > 0.0 {
        zones.push(Zone {
            lo: 0.0,
            hi: omega_cut,
            h: DELAY_PANEL * 2.0 * PI / tau_max,
        });
    }
    let mut pins = Vec::new();
    for &(c, w) in &rails.features {
        let half = FEATURE_HALF_WIDTHS * w;
        zones.push(Zone {
            lo: c - half,
            hi: c + half,
            h: FEATURE_PANEL * w,
        });
        pins.push(c);
    }
    for l in eigenvalues.iter().filter(|l| l.im > 0.0 && l.re < 0.0) {
        resonance_zones(l.im, -l.re, &mut zones);
    }
    let base = |omega: f64| {
        let rel = if omega < omega_cut {
            LOG_PANEL
        } else {
            TAIL_PANEL
        };
        rel * omega.max(omega_low)
    };
    march(omega_max, &zones, &pins, base)
}

pub(super) fn split_panels(breaks: &[f64], split: usize) -> Vec<f64> {
    let mut out = vec![breaks[0]];
    for p in breaks.windows(2) {
        out.extend((1..split).map(|s| p[0] + (p[1] - p[0]) * s as f64 / split as f64));
        out.push(p[1]);
    }
    out
}

/// Nested zones around a pole at ω0 − iσ: within ω0 ± 4·2^k·σ, panels at most 2^k·σ wide.
fn resonance_zones(omega0: f64, sigma: f64, zones: &mut Vec<Zone>) {
    let floor = LOG_PANEL * omega0;
    let mut h = sigma;
    while h < floor {
        zones.push(Zone {
            lo: omega0 - 4.0 * h,
            hi: omega0 + 4.0 * h,
            h,
        });
        h *= 2.0;
    }
}

/// Where the rail PSD, weighted by (1 + (ω/ω_low)²)³, has a tail integral below
/// [`TAIL_FRACTION`] of its total; never before the end of a declared feature's zone.
fn tail_cut(rails: &RailSpectrum, omega_low: f64, tau_max: f64) -> Result<f64, SimError> {
    let omega_max = rails.omega_max;
    // Log-spaced probe down to 1e-6·ω_max (1.4 % steps), trapezoid rule: the cut needs only
    // a rough location, and the declared features are covered separately below.
    let n_probe = 1024;
    let ratio = 1e-6_f64.powf(1.0 / n_probe as f64);
    let mut probe = Vec::with_capacity(n_probe + 1);
    for k in 0..=n_probe {
        let omega = omega_max * ratio.powi((n_probe - k) as i32);
        let g = (rails.psd)(omega);
        check_psd(omega, g)?;
        probe.push((omega, g * (1.0 + (omega / omega_low).powi(2)).powi(3)));
    }
    let pieces: Vec<f64> = probe
        .windows(2)
        .map(|p| 0.5 * (p[1].0 - p[0].0) * (p[0].1 + p[1].1))
        .collect();
    let total: f64 = pieces.iter().sum();
    let mut tail = 0.0;
    let mut cut = omega_max;
    for (k, piece) in pieces.iter().enumerate().rev() {
        tail += piece;
        if tail > TAIL_FRACTION * total {
            cut = probe[k + 1].0;
            break;
        }
    }
    let features_end = rails
        .features
        .iter()
        .map(|&(c, w)| c + FEATURE_HALF_WIDTHS * w)
        .fold(0.0, f64::max);
    // Half a delay period of margin: the last oscillations before the cut stay resolved.
    let margin = if tau_max > 0.0 { PI / tau_max } else { 0.0 };
    Ok((cut + margin).max(features_end).min(omega_max))
}

/// March from 0 to ω_max, each panel as wide as `base` allows, narrowed by every zone it
/// would enter and stopped at every pin.
fn march(
    omega_max: f64,
    zones: &[Zone],
    pins: &[f64],
    base: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, SimError> {
    let mut breaks = vec![0.0];
    let mut at = 0.0;
    while at < omega_max {
        let mut end = (at + base(at)).min(omega_max);
        loop {
            let mut narrowed = false;
            for z in zones {
                if z.lo < end && z.hi > at && at + z.h < end {
                    end = if z.lo > at { z.lo } else { at + z.h };
                    narrowed = true;
                }
            }
            for &p in pins {
                if p > at && p < end {
                    end = p;
                    narrowed = true;
                }
            }
            if !narrowed {
                break;
            }
        }
        breaks.push(end);
        at = end;
        if breaks.len() > MAX_PANELS {
            return Err(SimError::NonFinite {
                what: format!(
                    "the spectral grid (more than {MAX_PANELS} panels below {at} rad/s: \
                     a feature or a delay too fine to resolve)"
                ),
            });
        }
    }
    Ok(breaks)
}
