//! The ISO 2631-1 Wk-weighted r.m.s. acceleration, an addition the paper lacks
//! (docs/model.md §5 "further indicators").

use super::psd::weighted_band_mean_square;
use super::weighting::WK;

/// ISO 2631-1 (1997) Annex A frequency weighting Wk (vertical, whole body,
/// seated, standing and recumbent), |H(f)| including band limiting; docs/model.md
/// §5 "further indicators".
///
/// The ISO 8041 product form of [`super::weighting::Weighting`] with f1 = 0.4 Hz and
/// f2 = 100 Hz (Q = 1/√2), f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91,
/// f6 = 3.35 Hz, Q6 = 0.91, gain K = 1 (constants and source at [`WK`]); the result matches
/// ISO 2631-1 Table 3 (e.g. 0.482 at 1 Hz, 1.054 at 6.3 Hz) within 1e-3 at the nominal
/// one-third-octave frequencies 0.5–80 Hz.
pub fn iso2631_wk(f_hz: f64) -> f64 {
    WK.gain(f_hz)
}

/// ISO 2631-1 Wk-weighted r.m.s. acceleration `√(2∫_0^∞ Wk²(f)·G(f) df)` from
/// a periodogram (docs/model.md §5 "further indicators"). Wk contains its own band
/// limiting, so the whole spectrum is integrated.
pub fn iso2631_weighted_rms(freqs: &[f64], g_two_sided: &[f64]) -> f64 {
    weighted_band_mean_square(freqs, g_two_sided, (0.0, f64::INFINITY), iso2631_wk).sqrt()
}
