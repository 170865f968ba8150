//! Sliding-summation weights c_j of eq. 7 for a PSD given as a function: the standard spectra
//! of `sim::track::catalogue`, whose rational forms are not the Gaussians of eq. 5.
//!
//! c_j = ω_c^{-1/2} ∫_0^{ω_c} s(ω)·cos(jΔtω) dω with s = sqrt(G), for all j at once by the
//! trapezoid rule on ω_k = k·ω_c/K (a DCT-I, one real FFT) and its first Euler–Maclaurin
//! corrections at both ends. Why that suffices: the rational spectra are smooth on (0, ω_c]
//! and vary on the scales Ω_i·v of their poles, so a step h of a sixteenth of the smallest
//! scale resolves them; cos(jΔtω) has a zero derivative at both ends (jΔt·ω_c = jπ), so the
//! h² end error is −h²/12·(s′(ω_c)·(−1)^j − s′(0⁺)) whatever j is, and it is corrected. s′(0⁺)
//! matters: where G ∝ ω² at 0 (FRA vertical with its low cut-off, ORE cross level), s has a
//! kink there. The next term, h⁴/720·F‴ (F‴ = s‴ − 3(jΔt)²·s′ at the ends), is corrected too;
//! the derivatives come from one-sided differences. What is left is below 1e-8 of c_0 for
//! spectra of that kind (tested against adaptive quadrature).

use std::f64::consts::PI;

use crate::sim::numeric::fft::FftPlans;

use super::weights::{dct1, smooth_at_least};
use super::{assert_speed, assert_step};

/// Grid points per smallest scale of the spectrum.
const POINTS_PER_SCALE: f64 = 16.0;
/// Largest DCT grid.
const MAX_GRID: usize = 1 << 22;

/// Weights c_0..=c_m of eq. 7 for the one-sided PSD `g` (m²·s/rad at ω in rad/s), which
/// varies on no scale finer than `scale` rad/s; ω_c = π/Δt.
pub(super) fn shaped_weights(
    plans: &mut FftPlans,
    g: &dyn Fn(f64) -> f64,
    scale: f64,
    dt: f64,
    m: usize,
) -> Vec<f64> {
    assert_step(dt);
    assert_speed(scale);
    let omega_c = PI / dt;
    let wanted = (POINTS_PER_SCALE * omega_c / scale)
        .ceil()
        .min(MAX_GRID as f64) as usize;
    let k = smooth_at_least(wanted.max(4 * m).max(64));
    let h = omega_c / k as f64;
    let s = |w: f64| g(w).max(0.0).sqrt();
    let samples: Vec<f64> = (0..=k).map(|i| s(i as f64 * h)).collect();
    let dct = dct1(plans, &samples, k, m);
    // One-sided differences a tenth of a step long: s′ to second order, s‴ to first.
    let d = 0.1 * h;
    let at = |x0: f64, dir: f64| -> [f64; 4] { [0.0, 1.0, 2.0, 3.0].map(|k| s(x0 + dir * k * d)) };
    let (a, b) = (at(0.0, 1.0), at(omega_c, -1.0));
    let first = |p: &[f64; 4]| (-3.0 * p[0] + 4.0 * p[1] - p[2]) / (2.0 * d);
    let third = |p: &[f64; 4]| (-p[0] + 3.0 * p[1] - 3.0 * p[2] + p[3]) / d.powi(3);
    // Derivatives along +ω: the backward differences at ω_c change the sign of odd orders.
    let (s1a, s1b) = (first(&a), -first(&b));
    let (s3a, s3b) = (third(&a), -third(&b));
    let norm = omega_c.sqrt().recip();
    dct.iter()
        .enumerate()
        .map(|(j, &x)| {
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            let lag2 = (j as f64 * dt).powi(2);
            // F′ and F‴ of F = s·cos(jΔtω) at both ends, where sin(jΔtω) = 0.
            let f1 = sign * s1b - s1a;
            let f3 = sign * (s3b - 3.0 * lag2 * s1b) - (s3a - 3.0 * lag2 * s1a);
            let correction = h * h / 12.0 * f1 - h.powi(4) / 720.0 * f3;
            norm * (0.5 * h * x - correction)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::numeric::quadrature::adaptive_gk15;

    /// A Lorentzian-like shape with a kink at 0 (G ∝ ω² there), as the FRA vertical profile.
    fn kinked(w: f64) -> f64 {
        let (a, b) = (0.3, 12.0);
        1e-6 * w * w / ((w * w + a * a) * (w * w + b * b) * (w * w + a * a))
    }

    fn smooth(w: f64) -> f64 {
        1e-6 / ((w * w + 0.25) * (w * w + 100.0))
    }

    #[test]
    fn weights_equal_adaptive_quadrature_for_kinked_and_smooth_spectra() {
        let (dt, m) = (1e-3, 4800);
        let omega_c = PI / dt;
        for (g, scale) in [
            (&kinked as &dyn Fn(f64) -> f64, 0.3),
            (&smooth as &dyn Fn(f64) -> f64, 0.5),
        ] {
            let c = shaped_weights(&mut FftPlans::default(), g, scale, dt, m);
            assert_eq!(c.len(), m + 1);
            let c0 = c[0].abs();
            for j in [0usize, 1, 7, 100, 1000, 4800] {
                let f = |w: f64| g(w).sqrt() * (j as f64 * dt * w).cos();
                let mut breaks: Vec<f64> = (0..=4000).map(|i| i as f64 * 0.01).collect();
                let panels = (j as f64 * dt * (omega_c - 40.0) / PI).ceil().max(100.0) as usize;
                breaks.extend(
                    (1..=panels).map(|i| 40.0 + (omega_c - 40.0) * i as f64 / panels as f64),
                );
                let want = adaptive_gk15(&f, &breaks, 1e-18, 1 << 20) / omega_c.sqrt();
                assert!(
                    (c[j] - want).abs() <= 1e-8 * c0,
                    "j = {j}: {} vs {want}",
                    c[j]
                );
            }
        }
    }
}
