//! The ISO 2631-1 Wk-weighted r.m.s. acceleration, an addition the paper lacks
//! (docs/model.md §5 "further indicators").

use super::psd::weighted_band_mean_square;

/// ISO 2631-1 (1997) Annex A frequency weighting Wk (vertical, whole body,
/// seated, standing and recumbent), |H(f)| including band limiting; docs/model.md
/// §5 "further indicators".
///
/// `Wk = |H_h·H_l·H_t·H_s|` with H_h, H_l second-order Butterworth high- and
/// low-pass at f1 = 0.4 Hz and f2 = 100 Hz (Q = 1/√2), the
/// acceleration–velocity transition `(1 + s/ω3)/(1 + s/(Q4ω4) + s²/ω4²)`,
/// f3 = f4 = 12.5 Hz, Q4 = 0.63, and the upward step
/// `(ω5/ω6)²·(1 + s/(Q5ω5) + s²/ω5²)/(1 + s/(Q6ω6) + s²/ω6²)`, f5 = 2.37 Hz,
/// Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91, gain K = 1. Constants as tabulated
/// from ISO 8041 in the Larson Davis HVM200 reference manual (Table 3.1),
/// which also gives the filter in this form; the result matches ISO 2631-1
/// Table 3 (e.g. 0.482 at 1 Hz, 1.054 at 6.3 Hz) within 1e-3 at the nominal
/// one-third-octave frequencies 0.5–80 Hz.
pub fn iso2631_wk(f_hz: f64) -> f64 {
    use std::f64::consts::{FRAC_1_SQRT_2, TAU};
    let w = TAU * f_hz;
    let [w1, w2, w3, w4, w5, w6] = [0.4, 100.0, 12.5, 12.5, 2.37, 3.35].map(|f| TAU * f);
    let high_pass = (w / w1).powi(2) / second_order(w, w1, FRAC_1_SQRT_2);
    let low_pass = 1.0 / second_order(w, w2, FRAC_1_SQRT_2);
    let transition = (1.0 + (w / w3).powi(2)).sqrt() / second_order(w, w4, 0.63);
    let step = (w5 / w6).powi(2) * second_order(w, w5, 0.91) / second_order(w, w6, 0.91);
    high_pass * low_pass * transition * step
}

/// |1 + s/(q·w0) + s²/w0²| at s = j·w.
fn second_order(w: f64, w0: f64, q: f64) -> f64 {
    let r = w / w0;
    (1.0 - r * r).hypot(r / q)
}

/// ISO 2631-1 Wk-weighted r.m.s. acceleration `√(2∫_0^∞ Wk²(f)·G(f) df)` from
/// a periodogram (docs/model.md §5 "further indicators"). Wk contains its own band
/// limiting, so the whole spectrum is integrated.
pub fn iso2631_weighted_rms(freqs: &[f64], g_two_sided: &[f64]) -> f64 {
    weighted_band_mean_square(freqs, g_two_sided, (0.0, f64::INFINITY), iso2631_wk).sqrt()
}
