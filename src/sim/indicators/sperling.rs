//! Sperling's ride index Wz, an addition the paper lacks (docs/model.md §5 "further
//! indicators"): the weighting B_s and the index from the weighted mean square.

use super::smoothness::ROOT_INDEX;

/// Band of Sperling's spectral integral, Hz (the band of the weighting curve
/// B_s, which was fitted to Sperling's correction factor from 0.5 to 30 Hz).
pub const SPERLING_BAND_HZ: (f64, f64) = (0.5, 30.0);

/// Sperling's frequency weighting B_s(f) for vertical vibration (ride
/// comfort), docs/model.md §5 "further indicators":
/// `B_s = 0.588·√((1.911f² + (0.25f²)²)/((1 − 0.277f²)² + (1.563f − 0.0368f³)²))`.
///
/// This is the spectral fit of Sperling's correction factor F(f) (0.325f²
/// below 5.9 Hz, 400/f² to 20 Hz, 1 above) used in railway practice; the
/// lateral weighting is 1.25 times it. Sources (read through public code,
/// not the papers themselves): a Python Sperling module that takes B_s from
/// Gangadharan et al., "Experimental and analytical ride comfort evaluation
/// of a railway coach" (eq. 7–8) and Wz from Forstberg, "Ride comfort in
/// tilting trains" (eq. 3.1); and a MATLAB `sperling.m` (janiex/SimulinkMatlab)
/// with 0.737 lateral and 0.737/1.25 vertical, integrated 0.5–30 Hz. The
/// Python copy prints 0.2777 for 0.277; 0.277 is kept. Between 1 and 10 Hz it
/// reproduces the harmonic form 0.896·(b³F(f)/f)^0.1 within 1.5 % in Wz; it
/// departs at the band ends (−3.5 % at 0.5 Hz, −5 % at 20 Hz).
pub fn sperling_weight(f_hz: f64) -> f64 {
    let f2 = f_hz * f_hz;
    let num = 1.911 * f2 + (0.25 * f2).powi(2);
    let den = (1.0 - 0.277 * f2).powi(2) + (1.563 * f_hz - 0.0368 * f2 * f_hz).powi(2);
    0.588 * (num / den).sqrt()
}

/// Sperling's ride index `Wz = (∫_{0.5}^{30} a²(f)·B_s²(f) df)^(1/6.67)` from
/// the B_s-weighted mean square of the acceleration in SI units (m²/s⁴, i.e.
/// `weighted_band_mean_square(…, SPERLING_BAND_HZ, sperling_weight)`).
///
/// Convention: Sperling's law is stated for harmonic vibration of *peak*
/// amplitude b in cm/s², so a²(f) in the integral is the density of squared
/// amplitude in (cm/s²)²: twice the one-sided mean-square PSD, times 10⁴. Hence
/// `Wz = (2·10⁴·ms)^(1/6.67) ≈ 4.42·ms^0.15`, the form of the sources named
/// at [`sperling_weight`] (one multiplies the one-sided Welch PSD by 2 and
/// 10⁴, the other writes 4.42·a_rms^0.3). With it a sine of peak b at 1–10 Hz
/// gives Sperling's 0.896·(b³F(f)/f)^0.1, which the tests check; a
/// mean-square reading without the factor 2 would be 10 % lower. Scale: 1 just
/// noticeable, 2.5 pronounced but not unpleasant, 3.25 very irregular,
/// 4 extremely unpleasant.
pub fn sperling_wz(weighted_ms_m2s4: f64) -> f64 {
    const AMPLITUDE_SQUARED_CM2_PER_MS_SI: f64 = 2.0e4;
    (AMPLITUDE_SQUARED_CM2_PER_MS_SI * weighted_ms_m2s4).powf(1.0 / ROOT_INDEX)
}
