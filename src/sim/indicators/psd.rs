//! Periodograms of a record and the weighted band mean squares the indicators integrate
//! from them (docs/model.md §5): two-sided, on the grid `f_k = k/(N·Δt)`, folded so that
//! Parseval holds exactly over any band.

use super::mean;
use crate::sim::numeric::fft::FftPlans;

/// Two-sided periodogram of the whole record, mean removed, no window
/// (docs/model.md §5, the G_j of eq. 2); returns (f_k, G_k) for k = 0..=N/2 with
/// `f_k = k/(N·dt)`.
///
/// `G_k = |X_k|²·dt/N` is the two-sided density, so that
/// `2·Σ_{f_k in band} G_k·Δf` is exactly the band mean square (Parseval). The
/// DC and (for even N) Nyquist bins have no mirror image at negative
/// frequency, so they hold half of `|X_k|²·dt/N`: then `2·Σ_k G_k·Δf` over all
/// returned bins is exactly the variance. An empty record gives empty vectors.
pub fn periodogram(q: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = q.len();
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let spectrum = real_spectrum(q);
    let df = 1.0 / (n as f64 * dt);
    let scale = dt / n as f64;
    let freqs = (0..spectrum.len()).map(|k| k as f64 * df).collect();
    let g = spectrum
        .iter()
        .enumerate()
        .map(|(k, x)| x.norm_sqr() * scale * unpaired_bin_factor(k, n))
        .collect();
    (freqs, g)
}

/// Forward real FFT of q − q̄: bins k = 0..=N/2.
fn real_spectrum(q: &[f64]) -> Vec<realfft::num_complex::Complex<f64>> {
    let mean = mean(q);
    let mut input: Vec<f64> = q.iter().map(|x| x - mean).collect();
    // Plans are cached per thread: planning costs more than the transform at these sizes.
    // Per length (`FftPlans`), so that the bits do not depend on the records seen before.
    thread_local! {
        static PLANS: std::cell::RefCell<FftPlans> = std::cell::RefCell::new(FftPlans::default());
    }
    let fft = PLANS.with(|p| p.borrow_mut().forward(q.len()));
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut input, &mut spectrum)
        .expect("buffers come from the plan, so their lengths match");
    spectrum
}

pub(crate) fn unpaired_bin_factor(k: usize, n: usize) -> f64 {
    let is_nyquist = n.is_multiple_of(2) && k == n / 2;
    if k == 0 || is_nyquist { 0.5 } else { 1.0 }
}

/// `2∫_{f_n}^{f_v} w²(f)·G(f) df` from a periodogram: the weighted band mean
/// square under the root of eq. 2 (and of Sperling's index, and the square of
/// the ISO 2631 weighted r.m.s.).
///
/// `freqs` must be the uniform grid of [`periodogram`]; the integral is its
/// rectangle sum, which is what makes Parseval exact. Band edges are
/// inclusive (with a tolerance of 1e-9 of a bin, so an edge placed on a bin by
/// arithmetic keeps it).
pub fn weighted_band_mean_square(
    freqs: &[f64],
    g_two_sided: &[f64],
    band_hz: (f64, f64),
    weight: impl Fn(f64) -> f64,
) -> f64 {
    weighted_mean_square(&band_weights(freqs, band_hz, weight), g_two_sided, freqs)
}

/// The squared weights w²(f_k) of [`weighted_band_mean_square`] on a periodogram grid, zero
/// outside the band: computed once, they serve every record of the same length.
pub fn band_weights(freqs: &[f64], band_hz: (f64, f64), weight: impl Fn(f64) -> f64) -> Vec<f64> {
    let df = if freqs.len() < 2 {
        0.0
    } else {
        freqs[1] - freqs[0]
    };
    let slack = 1e-9 * df;
    let (lo, hi) = (band_hz.0 - slack, band_hz.1 + slack);
    freqs
        .iter()
        .map(|&f| {
            if f >= lo && f <= hi {
                weight(f).powi(2)
            } else {
                0.0
            }
        })
        .collect()
}

/// `2·Σ w²_k·G_k·Δf` with squared weights from [`band_weights`].
pub fn weighted_mean_square(w2: &[f64], g_two_sided: &[f64], freqs: &[f64]) -> f64 {
    if freqs.len() < 2 {
        return 0.0;
    }
    let df = freqs[1] - freqs[0];
    2.0 * df * w2.iter().zip(g_two_sided).map(|(w, g)| w * g).sum::<f64>()
}
