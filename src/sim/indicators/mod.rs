//! Indicators of dynamic quality (docs/model.md §5; the paper's eq. 2–3 and 8–13).
//!
//! Pure functions on time series and spectra: they know nothing of the
//! vehicle. The simulation hands them a recorded process (an acceleration, a
//! force, a displacement) and gets back the statistics the paper reports:
//! the mean absolute maximum H (eq. 11–13), the smoothness coefficient C
//! (eq. 2–3), and, clearly labelled as additions the paper lacks, Sperling's
//! ride index Wz and the ISO 2631-1 Wk-weighted r.m.s. acceleration. The last
//! part checks indicators against their limits and finds the allowable
//! speed [v].
//!
//! Spectra are two-sided periodograms on the grid `f_k = k/(N·Δt)`,
//! k = 0..=N/2, folded so that `2·Σ G_k·Δf` over a band is exactly the mean
//! square in that band (see [`periodogram`]).

pub mod finite;
pub mod measures;
pub mod registry;
pub mod spectra;

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// Proportionality coefficient α of eq. 2.
pub const SMOOTHNESS_ALPHA: f64 = 4.346;

/// Index of the root in eq. 2 and in Sperling's index (docs/model.md §5: the
/// "6,67" printed before the root sign is its index, not a factor).
pub const ROOT_INDEX: f64 = 6.67;

/// Default band (f_n, f_v) of eq. 2, Hz (docs/model.md §5).
pub const SMOOTHNESS_BAND_HZ: (f64, f64) = (0.5, 40.0);

/// Band of Sperling's spectral integral, Hz (the band of the weighting curve
/// B_s, which was fitted to Sperling's correction factor from 0.5 to 30 Hz).
pub const SPERLING_BAND_HZ: (f64, f64) = (0.5, 30.0);

// ---------------------------------------------------------------------------
// Mean absolute maximum, eq. 11–13
// ---------------------------------------------------------------------------

/// Statistics of the mean absolute maximum of a process, eq. 11–13 (docs/model.md §5).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MaxStats {
    /// Standard deviation about the mean, dividing by N (eq. 13).
    pub s_q: f64,
    /// Effective frequency `n0/(2·t_p)` (eq. 12), n0 = zero crossings of q − q̄.
    pub f_e_hz: f64,
    /// H of eq. 11 (the paper's "+1/√(2 ln f_e t_p)" form), or the observed
    /// maximum when the formula is invalid.
    pub expected_max: f64,
    /// max |q − q̄| over the record.
    pub observed_max: f64,
    /// False when `f_e·t_p ≤ e^0.5`; then `expected_max = observed_max`.
    pub formula_valid: bool,
}

/// Mean absolute maximum of the record `q` sampled every `dt` seconds,
/// eq. 11–13 (docs/model.md §5), with `t_p = N·dt`.
///
/// The formula assumes a stationary Gaussian process; for deterministic
/// inputs report `observed_max` beside it. An empty record gives zeros and
/// `formula_valid = false`.
pub fn max_stats(q: &[f64], dt: f64) -> MaxStats {
    max_stats_of_sum(q, lane_sum(q), dt)
}

/// [`max_stats`] of a record whose sum Σq is already known: the run that formed the record
/// kept it (with [`lane_sum`]'s order, hence [`max_stats`]'s bits), so only the pass over the
/// deviations from the mean remains.
pub fn max_stats_of_sum(q: &[f64], sum: f64, dt: f64) -> MaxStats {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 was detected just above.
        return unsafe { max_stats_avx2(q, sum, dt) };
    }
    max_stats_in(q, sum, dt)
}

/// [`max_stats_of_sum`] compiled for AVX2's wider vectors: the same operations on each lane
/// (no multiply-add is fused), so the same bits as the portable build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn max_stats_avx2(q: &[f64], sum: f64, dt: f64) -> MaxStats {
    max_stats_in(q, sum, dt)
}

/// The pass over the deviations from the mean. Like [`lane_sum`] it keeps running figures
/// in lanes, one per sample position modulo their number, combined at the end: independent chains
/// of additions a core's vector adders run side by side (one chain, the plain sum, is bound
/// by the latency of an addition). The sums are so reordered (to rounding); the maximum and
/// the crossing count are exact whatever the order.
#[inline(always)]
fn max_stats_in(q: &[f64], sum: f64, dt: f64) -> MaxStats {
    let n = q.len();
    if n == 0 {
        return MaxStats {
            s_q: 0.0,
            f_e_hz: 0.0,
            expected_max: 0.0,
            observed_max: 0.0,
            formula_valid: false,
        };
    }
    let mean = sum / n as f64;
    let dev = Deviations::of(q, mean);
    let t_p = n as f64 * dt;
    let s_q = (dev.squares / n as f64).sqrt();
    let crossings = if dev.at_mean {
        zero_crossings(q, mean)
    } else {
        dev.changes
    };
    let f_e_hz = crossings as f64 / (2.0 * t_p);
    let (h, formula_valid) = expected_max(s_q, f_e_hz, t_p);
    MaxStats {
        s_q,
        f_e_hz,
        expected_max: if formula_valid { h } else { dev.top },
        observed_max: dev.top,
        formula_valid,
    }
}

/// Running figures [`max_stats`] keeps side by side: two AVX-512 or four AVX2 vectors.
pub const LANES: usize = 16;

/// Σ q in [`LANES`] running sums: lane i adds the samples k ≡ i (mod `LANES`) in order,
/// from −0.0; then the lanes in order, then the samples past the last whole run of `LANES`.
#[inline(always)]
pub fn lane_sum(q: &[f64]) -> f64 {
    // −0.0 is the identity of addition (a record of −0.0 sums to −0.0, as `Iterator::sum`).
    let mut acc = [-0.0; LANES];
    let mut chunks = q.chunks_exact(LANES);
    for c in &mut chunks {
        for (a, &x) in acc.iter_mut().zip(c) {
            *a += x;
        }
    }
    acc.iter().chain(chunks.remainder()).sum()
}

/// Running figures of each kind [`Deviations::of`] keeps: four kinds of 8 lanes fill the
/// 16 AVX2 registers (with 16 lanes they spilled to the stack).
const DEVIATION_LANES: usize = 8;

/// What the second pass finds: Σ (q − q̄)², the largest |q − q̄|, the sign changes of
/// q − q̄ between neighbouring samples, and whether a sample lies exactly at the mean (then
/// the crossings are counted the careful way, by [`zero_crossings`]).
struct Deviations {
    squares: f64,
    top: f64,
    changes: usize,
    at_mean: bool,
}

impl Deviations {
    /// Over the pairs (q_k, q_{k+1}): the square and maximum of the first, the change of sign
    /// between them, whether the second is at the mean; the first sample's own check and the
    /// last's square and maximum after. Branch-free, so that it vectorizes.
    #[inline(always)]
    fn of(q: &[f64], mean: f64) -> Deviations {
        let n = q.len();
        let (now, next) = (&q[..n - 1], &q[1..]);
        let mut lanes = Lanes::default();
        let mut chunks = now
            .chunks_exact(DEVIATION_LANES)
            .zip(next.chunks_exact(DEVIATION_LANES));
        for (a, b) in &mut chunks {
            for i in 0..DEVIATION_LANES {
                lanes.add(i, a[i] - mean, b[i] - mean);
            }
        }
        let done = (n - 1) / DEVIATION_LANES * DEVIATION_LANES;
        for (&a, &b) in now[done..].iter().zip(&next[done..]) {
            lanes.add(0, a - mean, b - mean);
        }
        let last = q[n - 1] - mean;
        lanes.squares[0] += last * last;
        lanes.top[0] = lanes.top[0].max(last.abs());
        Deviations {
            squares: lanes.squares.iter().sum(),
            // NaN is passed over, as by `f64::max`.
            top: lanes.top.into_iter().fold(0.0, f64::max),
            changes: lanes.changes.iter().sum::<u64>() as usize,
            at_mean: lanes.at_mean.iter().any(|&z| z != 0) || q[0] - mean == 0.0,
        }
    }
}

/// The running figures of [`Deviations::of`], one of each per lane.
struct Lanes {
    squares: [f64; DEVIATION_LANES],
    top: [f64; DEVIATION_LANES],
    changes: [u64; DEVIATION_LANES],
    at_mean: [u64; DEVIATION_LANES],
}

impl Default for Lanes {
    fn default() -> Self {
        Lanes {
            squares: [-0.0; DEVIATION_LANES],
            top: [0.0; DEVIATION_LANES],
            changes: [0; DEVIATION_LANES],
            at_mean: [0; DEVIATION_LANES],
        }
    }
}

impl Lanes {
    /// Deviations `d` = q_k − q̄ and `e` = q_{k+1} − q̄ into lane `i`.
    #[inline(always)]
    fn add(&mut self, i: usize, d: f64, e: f64) {
        self.squares[i] += d * d;
        self.top[i] = self.top[i].max(d.abs());
        self.changes[i] += u64::from((d > 0.0) != (e > 0.0));
        self.at_mean[i] |= u64::from(e == 0.0);
    }
}

/// Sign changes of q − level; samples exactly at the level are skipped so a
/// record that touches the level and turns back is not counted twice.
fn zero_crossings(q: &[f64], level: f64) -> usize {
    let mut last_positive: Option<bool> = None;
    let mut count = 0;
    for &x in q {
        let d = x - level;
        if d == 0.0 {
            continue;
        }
        let positive = d > 0.0;
        if last_positive.is_some_and(|p| p != positive) {
            count += 1;
        }
        last_positive = Some(positive);
    }
    count
}

/// H of eq. 11 from S_q, f_e and t_p; returns (H, valid).
///
/// Shared with the spectral method, where S_q = √m0 and f_e = √(m2/m0)/2π
/// (Rice). Keeps the paper's `+1/√(2 ln f_e t_p)` rather than Davenport's
/// 0.5772/√(…) (docs/model.md §5). When `f_e·t_p ≤ e^0.5` (or is NaN)
/// the result is `(NaN, false)`: the caller chooses the fallback, since the
/// spectral method has no observed maximum to fall back on.
pub fn expected_max(s_q: f64, f_e_hz: f64, t_p: f64) -> (f64, bool) {
    let crossings = f_e_hz * t_p;
    // At f_e·t_p = e^0.5 the bracket x + 1/x has its minimum (x = 1); below it
    // H would grow again as the record gets shorter, which is meaningless.
    if crossings.is_nan() || crossings <= 0.5_f64.exp() {
        return (f64::NAN, false);
    }
    let x = (2.0 * crossings.ln()).sqrt();
    (s_q * (x + 1.0 / x), true)
}

fn mean(q: &[f64]) -> f64 {
    q.iter().sum::<f64>() / q.len() as f64
}

// ---------------------------------------------------------------------------
// Spectra and the smoothness coefficient, eq. 2–3
// ---------------------------------------------------------------------------

/// Correcting filter q_n(f) of eq. 3, with the last bracket squared as
/// docs/model.md §5 says: `1.15·√((1 + 0.1f²)/((1 + 4.04f²)·((1 − 0.0364f²)² + 0.045f²)))`.
pub fn smoothness_filter(f_hz: f64) -> f64 {
    let f2 = f_hz * f_hz;
    let resonance = (1.0 - 0.0364 * f2).powi(2) + 0.045 * f2;
    1.15 * ((1.0 + 0.1 * f2) / ((1.0 + 4.04 * f2) * resonance)).sqrt()
}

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
    thread_local! {
        static PLANNER: std::cell::RefCell<RealFftPlanner<f64>> = std::cell::RefCell::new(RealFftPlanner::new());
    }
    let fft = PLANNER.with(|p| p.borrow_mut().plan_fft_forward(q.len()));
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

/// Eq. 2: `C = α·(Σ_j (t_j/t_p)·ms_j)^(1/6.67)`, α = 4.346, t_p = Σ t_j, from
/// the per-realization weighted mean squares `ms_j = 2∫ q_n²·G_j df` (m²/s⁴,
/// see [`weighted_band_mean_square`] with [`smoothness_filter`]) and their
/// durations.
///
/// Realizations are pooled under the root, weighted by duration, rather
/// than averaged as C values: that is what eq. 2 prescribes. No realization,
/// or a zero total duration, gives NaN.
///
/// # Panics
///
/// When the two slices differ in length.
pub fn smoothness_coefficient(weighted_ms: &[f64], durations_s: &[f64]) -> f64 {
    assert_eq!(
        weighted_ms.len(),
        durations_s.len(),
        "one duration per realization"
    );
    let t_p: f64 = durations_s.iter().sum();
    let pooled: f64 = weighted_ms
        .iter()
        .zip(durations_s)
        .map(|(ms, t)| t / t_p * ms)
        .sum();
    SMOOTHNESS_ALPHA * pooled.powf(1.0 / ROOT_INDEX)
}

// ---------------------------------------------------------------------------
// Additions the paper lacks (docs/model.md §5): Sperling's Wz and ISO 2631-1 Wk
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// Limits, realizations and the allowable speed (docs/model.md §5)
// ---------------------------------------------------------------------------

/// A reported indicator checked against its limit (docs/model.md §5: every result
/// says which limit it was checked against, the margin, and pass/fail).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checked {
    pub value: f64,
    pub unit: String,
    pub limit: Option<f64>,
    /// `limit − value`: positive means room to spare.
    pub margin: Option<f64>,
    pub pass: Option<bool>,
    /// Smallest value over realizations, when the value is their mean.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Largest value over realizations, when the value is their mean.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl Checked {
    /// The same check with the spread over realizations attached.
    pub fn with_range(self, min: f64, max: f64) -> Self {
        Self {
            min: Some(min),
            max: Some(max),
            ..self
        }
    }

    /// `value/limit`, the input of [`allowable_speed`]; None without a limit.
    pub fn ratio(&self) -> Option<f64> {
        self.limit.map(|limit| self.value / limit)
    }
}

/// Checks `value` against an optional upper `limit` (docs/model.md §5):
/// margin = limit − value, pass = value ≤ limit. A NaN value or limit fails.
pub fn check(value: f64, unit: &str, limit: Option<f64>) -> Checked {
    Checked {
        value,
        unit: unit.to_owned(),
        limit,
        margin: limit.map(|l| l - value),
        pass: limit.map(|l| value <= l),
        min: None,
        max: None,
    }
}

/// Mean with min and max over realizations (docs/model.md §5), for every
/// indicator except C, which pools under its root by eq. 2 (see
/// [`smoothness_coefficient`]). No values, or any NaN, gives NaN for all three,
/// so a failed realization cannot hide behind the others.
pub fn mean_min_max(values: &[f64]) -> (f64, f64, f64) {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean(values), min, max)
}

/// Allowable speed [v] (docs/model.md §5) and how it was bounded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllowableSpeed {
    /// None when even the lowest studied speed fails.
    pub speed_kmh: Option<f64>,
    pub bound: SpeedBound,
    /// The indicator that sets [v]; None when every studied speed passes.
    pub limited_by: Option<String>,
}

/// Where [v] lies relative to the studied speeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedBound {
    /// Between two studied speeds, by linear interpolation of the ratio.
    Interpolated,
    /// Every studied speed passes: [v] is at least the highest of them.
    AtLeastHighestStudied,
    /// The lowest studied speed already fails.
    BelowLowestStudied,
}

/// Allowable speed [v] (docs/model.md §5): the highest speed up to which every
/// ratio value/limit is ≤ 1.
///
/// `speeds_kmh` ascending; `ratios[i]` holds (indicator name, value/limit)
/// for every limited indicator at `speeds_kmh[i]`. Between the last
/// all-passing speed and the first failing one, each failing indicator's
/// ratio is interpolated linearly and [v] is the first crossing of 1; the
/// indicator with that crossing is `limited_by`. A NaN ratio fails. An
/// indicator that fails but was not reported at the previous speed is taken to
/// cross at that speed (nothing is known to pass beyond it). When the lowest
/// speed fails, `limited_by` names the indicator with the largest ratio
/// there. An empty study has no passing speed.
///
/// # Panics
///
/// When the two slices differ in length.
pub fn allowable_speed(speeds_kmh: &[f64], ratios: &[Vec<(String, f64)>]) -> AllowableSpeed {
    assert_eq!(speeds_kmh.len(), ratios.len(), "one ratio list per speed");
    let Some(first_fail) = ratios.iter().position(|r| r.iter().any(|(_, x)| fails(*x))) else {
        return match speeds_kmh.last() {
            Some(&highest) => AllowableSpeed {
                speed_kmh: Some(highest),
                bound: SpeedBound::AtLeastHighestStudied,
                limited_by: None,
            },
            None => below_lowest(None),
        };
    };
    if first_fail == 0 {
        return below_lowest(worst_indicator(&ratios[0]));
    }
    let (lo, hi) = (first_fail - 1, first_fail);
    let (speed, name) = ratios[hi]
        .iter()
        .filter(|(_, r)| fails(*r))
        .map(|(name, r_hi)| {
            let r_lo = ratio_of(&ratios[lo], name);
            let v = crossing_speed(speeds_kmh[lo], speeds_kmh[hi], r_lo, *r_hi);
            (v, name)
        })
        .fold((f64::INFINITY, None), |best, (v, name)| {
            if v < best.0 { (v, Some(name)) } else { best }
        });
    AllowableSpeed {
        speed_kmh: Some(speed),
        bound: SpeedBound::Interpolated,
        limited_by: name.cloned(),
    }
}

fn fails(ratio: f64) -> bool {
    ratio.is_nan() || ratio > 1.0
}

fn below_lowest(limited_by: Option<String>) -> AllowableSpeed {
    AllowableSpeed {
        speed_kmh: None,
        bound: SpeedBound::BelowLowestStudied,
        limited_by,
    }
}

fn worst_indicator(ratios: &[(String, f64)]) -> Option<String> {
    // NaN counts as the worst: it is a failure nobody can quantify.
    let key = |r: f64| if r.is_nan() { f64::INFINITY } else { r };
    ratios
        .iter()
        .max_by(|a, b| key(a.1).total_cmp(&key(b.1)))
        .map(|(name, _)| name.clone())
}

fn ratio_of(ratios: &[(String, f64)], name: &str) -> Option<f64> {
    ratios.iter().find(|(n, _)| n == name).map(|(_, r)| *r)
}

/// Speed where the ratio, linear between (v_lo, r_lo ≤ 1) and (v_hi, r_hi > 1),
/// reaches 1. Without a finite r_hi or a known r_lo the crossing is put at
/// v_lo, the last speed known to pass.
fn crossing_speed(v_lo: f64, v_hi: f64, r_lo: Option<f64>, r_hi: f64) -> f64 {
    match r_lo {
        Some(r_lo) if r_hi.is_finite() => v_lo + (1.0 - r_lo) / (r_hi - r_lo) * (v_hi - v_lo),
        _ => v_lo,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, SQRT_2, TAU};

    fn sine(n: usize, dt: f64, f_hz: f64, amplitude: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| amplitude * (TAU * f_hz * i as f64 * dt + phase).sin())
            .collect()
    }

    /// Knuth's MMIX LCG and Box–Muller: deterministic standard normals
    /// without a random-number crate.
    struct Gaussian(u64);

    impl Gaussian {
        fn uniform(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            // Top 53 bits, shifted into (0, 1] so the logarithm is finite.
            ((self.0 >> 11) as f64 + 1.0) / (1u64 << 53) as f64
        }

        fn next(&mut self) -> f64 {
            let (u1, u2) = (self.uniform(), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
        }
    }

    fn white_noise(seed: u64, n: usize) -> Vec<f64> {
        let mut g = Gaussian(seed);
        (0..n).map(|_| g.next()).collect()
    }

    fn assert_close(actual: f64, expected: f64, rel: f64) {
        assert!(
            (actual - expected).abs() <= rel * expected.abs(),
            "{actual} differs from {expected} by more than {rel} relative"
        );
    }

    // --- max_stats ---------------------------------------------------------

    /// The statistics of eq. 11–13 the plain way, one pass each (the stateful crossing count
    /// throughout): the reference of the side-by-side passes of `max_stats`.
    fn reference_max_stats(q: &[f64], dt: f64) -> MaxStats {
        let mean = mean(q);
        let s_q = std_dev_about(q, mean);
        let t_p = q.len() as f64 * dt;
        let f_e_hz = zero_crossings(q, mean) as f64 / (2.0 * t_p);
        let observed_max = q.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
        let (h, formula_valid) = expected_max(s_q, f_e_hz, t_p);
        MaxStats {
            s_q,
            f_e_hz,
            expected_max: if formula_valid { h } else { observed_max },
            observed_max,
            formula_valid,
        }
    }

    fn std_dev_about(q: &[f64], mean: f64) -> f64 {
        let ss: f64 = q.iter().map(|x| (x - mean) * (x - mean)).sum();
        (ss / q.len() as f64).sqrt()
    }

    fn bits(m: &MaxStats) -> [u64; 4] {
        [m.s_q, m.f_e_hz, m.expected_max, m.observed_max].map(f64::to_bits)
    }

    /// `max_stats` against the plain passes: the crossings exact, the mean and the sums
    /// (reordered into lanes) to rounding; the dispatched (AVX2) build gives the portable
    /// build's bits.
    #[test]
    fn max_stats_agrees_with_the_plain_passes() {
        let (len, dt) = (1500, 0.002);
        let mut records: Vec<Vec<f64>> = (0..8)
            .map(|seed| {
                white_noise(seed + 40, len)
                    .iter()
                    .map(|x| x * 0.1 + 3.0)
                    .collect()
            })
            .collect();
        // Samples exactly at the mean, a constant record, a signed zero, a NaN and a record
        // shorter than the lanes.
        records[1] = (0..len).map(|k| [0.0, 1.0, 0.0, -1.0][k % 4]).collect();
        records[2] = vec![-0.0; len];
        records[3] = vec![2.5; len];
        records[5][700] = f64::NAN;
        records[6].truncate(LANES - 3);
        for (k, q) in records.iter().enumerate() {
            let (m, want) = (max_stats(q, dt), reference_max_stats(q, dt));
            assert_eq!(
                bits(&m),
                bits(&max_stats_in(q, lane_sum(q), dt)),
                "record {k}"
            );
            // The crossings are counted exactly; the mean (so every deviation from it) and
            // the sums are the same to rounding.
            assert_eq!(m.f_e_hz.to_bits(), want.f_e_hz.to_bits(), "record {k}");
            assert_eq!(m.formula_valid, want.formula_valid, "record {k}");
            let figures = [
                (m.s_q, want.s_q),
                (m.expected_max, want.expected_max),
                (m.observed_max, want.observed_max),
            ];
            for (a, b) in figures {
                let close = (a - b).abs() <= 1e-13 * b.abs();
                assert!(a.is_nan() && b.is_nan() || close, "record {k}: {a} vs {b}");
            }
        }
        assert!(max_stats(&records[4], dt).formula_valid);
    }

    #[test]
    fn max_stats_of_a_sine() {
        // 40 whole periods of 2 Hz in t_p = 20 s; the phase keeps samples off
        // the zero crossings, so there are exactly 80 of them. The offset
        // checks that crossings, S_q and the maximum are taken about the mean.
        let (n, dt, amplitude) = (4000, 0.005, 3.0);
        let q: Vec<f64> = sine(n, dt, 2.0, amplitude, 0.3)
            .iter()
            .map(|x| x + 10.0)
            .collect();
        let stats = max_stats(&q, dt);
        assert_close(stats.s_q, amplitude / SQRT_2, 1e-12);
        assert_close(stats.f_e_hz, 2.0, 1e-12);
        assert!(stats.formula_valid);
        // By hand: f_e·t_p = 40, x = √(2 ln 40) = 2.716196, x + 1/x = 3.084358,
        // times 1/√2 = 2.180975 per unit amplitude.
        assert_close(stats.expected_max, 2.180_974_716 * amplitude, 1e-9);
        // 100 samples a period: the sampled peak is within cos(π/100) of A.
        assert!(stats.observed_max <= amplitude);
        assert!(stats.observed_max >= amplitude * (PI / 100.0).cos());
    }

    #[test]
    fn expected_max_is_close_to_the_maximum_of_white_noise() {
        // Discrete white noise crosses its mean at every other step, so
        // f_e·t_p ≈ N/4 = 8192 and H = 4.48. The expected largest |x| of N
        // standard normals is ≈ 4.31 with a spread of ≈ 0.27 (Gumbel limit
        // for 2N tails), so H sits 0.17 above it: allow 1.1 (4σ) per record
        // and 0.4 for the mean of eight records (σ ≈ 0.1).
        let (n, dt) = (32_768, 0.001);
        let mut observed = Vec::new();
        for seed in 1..=8 {
            let stats = max_stats(&white_noise(seed, n), dt);
            assert_close(stats.s_q, 1.0, 0.03);
            assert_close(stats.f_e_hz, 0.25 / dt, 0.03);
            assert!(stats.formula_valid);
            assert_close(stats.expected_max, 4.48, 0.02);
            assert!((stats.observed_max - stats.expected_max).abs() < 1.1);
            observed.push(stats.observed_max);
        }
        let mean_observed = mean(&observed);
        assert!((mean_observed - 4.48).abs() < 0.4, "{mean_observed}");
    }

    #[test]
    fn short_slow_record_falls_back_to_the_observed_maximum() {
        // A quarter period of 0.05 Hz in 5 s: one crossing at most, so
        // f_e·t_p ≤ 0.5 < e^0.5.
        let (n, dt) = (500, 0.01);
        let stats = max_stats(&sine(n, dt, 0.05, 1.0, -0.5), dt);
        assert!(!stats.formula_valid);
        assert_eq!(stats.expected_max, stats.observed_max);
        assert!(stats.observed_max > 0.0);
        let constant = max_stats(&[2.0; 100], dt);
        assert!(!constant.formula_valid);
        assert_eq!((constant.s_q, constant.f_e_hz), (0.0, 0.0));
    }

    #[test]
    fn expected_max_validity_threshold() {
        let e_half = 0.5_f64.exp();
        assert!(!expected_max(1.0, e_half, 1.0).1);
        let (h, valid) = expected_max(1.0, e_half * 1.000_001, 1.0);
        assert!(valid);
        assert_close(h, 2.0, 1e-3); // x = 1 at the threshold: H = 2·S_q
        assert!(!expected_max(1.0, f64::NAN, 1.0).1);
    }

    // --- periodogram and band mean squares ---------------------------------

    fn parseval_holds(n: usize) {
        let dt = 0.002;
        let q: Vec<f64> = white_noise(7, n).iter().map(|x| 0.3 * x + 5.0).collect();
        let (freqs, g) = periodogram(&q, dt);
        assert_eq!(freqs.len(), n / 2 + 1);
        let variance = std_dev_about(&q, mean(&q)).powi(2);
        let all = weighted_band_mean_square(&freqs, &g, (0.0, f64::INFINITY), |_| 1.0);
        assert_close(all, variance, 1e-12);
    }

    #[test]
    fn periodogram_parseval_even_length() {
        parseval_holds(4096);
    }

    #[test]
    fn periodogram_parseval_odd_length() {
        parseval_holds(3001);
    }

    #[test]
    fn sine_at_a_bin_puts_its_mean_square_in_that_bin() {
        let (n, dt, bin) = (2048, 0.01, 37);
        let f = bin as f64 / (n as f64 * dt);
        let (freqs, g) = periodogram(&sine(n, dt, f, 2.0, 0.7), dt);
        let df = freqs[1];
        assert_close(2.0 * g[bin] * df, 2.0, 1e-12);
        let elsewhere: f64 = g
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != bin)
            .map(|(_, x)| x)
            .sum();
        assert!(2.0 * elsewhere * df < 1e-20);
    }

    #[test]
    fn nyquist_bin_counts_once() {
        // (−1)^i has all its mean square (1) at the Nyquist frequency.
        let q: Vec<f64> = (0..64)
            .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let (freqs, g) = periodogram(&q, 0.01);
        let nyquist = weighted_band_mean_square(&freqs, &g, (49.0, 50.0), |_| 1.0);
        assert_close(nyquist, 1.0, 1e-12);
    }

    #[test]
    fn band_mean_square_picks_the_in_band_sine() {
        let (n, dt) = (8192, 0.001);
        let df = 1.0 / (n as f64 * dt);
        let (f_in, f_out) = (200.0 * df, 600.0 * df); // 24.4 Hz and 73.2 Hz
        let q: Vec<f64> = sine(n, dt, f_in, 1.5, 0.2)
            .iter()
            .zip(sine(n, dt, f_out, 4.0, 1.1))
            .map(|(a, b)| a + b)
            .collect();
        let (freqs, g) = periodogram(&q, dt);
        let ms = weighted_band_mean_square(&freqs, &g, SMOOTHNESS_BAND_HZ, |_| 1.0);
        assert_close(ms, 1.5 * 1.5 / 2.0, 1e-12);
        // The weight enters squared.
        let weighted = weighted_band_mean_square(&freqs, &g, SMOOTHNESS_BAND_HZ, |_| 3.0);
        assert_close(weighted, 9.0 * ms, 1e-12);
    }

    // --- smoothness coefficient --------------------------------------------

    #[test]
    fn smoothness_filter_values() {
        assert_eq!(smoothness_filter(0.0), 1.15);
        // f = 1: 1.15·√(1.1/(5.04·(0.9636² + 0.045))) = 1.15·√(1.1/4.906588).
        assert_close(smoothness_filter(1.0), 0.544_509_384_7, 1e-9);
        // f = 5: 1.15·√(3.5/(102·(0.09² + 1.125))) = 1.15·√(3.5/115.5762).
        assert_close(smoothness_filter(5.0), 0.200_123_300_5, 1e-9);
    }

    #[test]
    fn smoothness_coefficient_of_one_realization() {
        let c = smoothness_coefficient(&[0.5], &[32.768]);
        assert_close(c, 4.346 * 0.5_f64.powf(1.0 / 6.67), 1e-14);
        // By hand: 0.5^(1/6.67) = exp(−0.693147/6.67) = 0.901297.
        assert_close(c, 3.917_038_035, 1e-9);
    }

    #[test]
    fn smoothness_coefficient_pools_by_duration() {
        // t_p = 40 s: (10/40)·1 + (30/40)·2 = 1.75 under the root, not the
        // mean of the two C values. 1.75^(1/6.67) = exp(0.559616/6.67) = 1.087520.
        let c = smoothness_coefficient(&[1.0, 2.0], &[10.0, 30.0]);
        assert_close(c, 4.726_364_488, 1e-9);
        let mean_of_c =
            (smoothness_coefficient(&[1.0], &[1.0]) + smoothness_coefficient(&[2.0], &[1.0])) / 2.0;
        assert!((c - mean_of_c).abs() > 0.1);
    }

    // --- Sperling and ISO 2631 ---------------------------------------------

    /// Sperling's harmonic law for vertical vibration: peak amplitude b in
    /// cm/s², correction factor F(f) of the original method.
    fn sperling_harmonic(b_cm_s2: f64, f_hz: f64) -> f64 {
        let factor = if f_hz < 5.9 {
            0.325 * f_hz * f_hz
        } else if f_hz < 20.0 {
            400.0 / (f_hz * f_hz)
        } else {
            1.0
        };
        0.896 * (b_cm_s2.powi(3) * factor / f_hz).powf(0.1)
    }

    #[test]
    fn sperling_spectral_form_matches_the_harmonic_law() {
        let (n, dt) = (16_384, 0.002);
        let df = 1.0 / (n as f64 * dt);
        for f_target in [1.0, 2.0, 4.0, 8.0, 10.0] {
            let f = (f_target / df).round() * df;
            let (freqs, g) = periodogram(&sine(n, dt, f, 0.5, 0.0), dt);
            let ms = weighted_band_mean_square(&freqs, &g, SPERLING_BAND_HZ, sperling_weight);
            assert_close(sperling_wz(ms), sperling_harmonic(50.0, f), 0.015);
        }
    }

    #[test]
    fn sperling_weight_values() {
        // By hand at 2 Hz: 0.588·√((7.644 + 1)/((1 − 1.108)² + (3.126 − 0.2944)²)).
        assert_close(
            sperling_weight(2.0),
            0.588 * (8.644_f64 / 8.029_622_56).sqrt(),
            1e-6,
        );
        assert_eq!(sperling_weight(0.0), 0.0);
    }

    #[test]
    fn wk_matches_iso_2631_table_3() {
        // ISO 2631-1:1997 Table 3, Wk ×1000 at the nominal one-third-octave
        // frequencies 0.5–80 Hz.
        let table = [
            (0.5, 418),
            (0.63, 459),
            (0.8, 477),
            (1.0, 482),
            (1.25, 484),
            (1.6, 494),
            (2.0, 531),
            (2.5, 631),
            (3.15, 804),
            (4.0, 967),
            (5.0, 1039),
            (6.3, 1054),
            (8.0, 1036),
            (10.0, 988),
            (12.5, 902),
            (16.0, 768),
            (20.0, 636),
            (25.0, 513),
            (31.5, 405),
            (40.0, 314),
            (50.0, 246),
            (63.0, 186),
            (80.0, 132),
        ];
        for (f, wk_milli) in table {
            let wk = iso2631_wk(f);
            let expected = f64::from(wk_milli) / 1000.0;
            assert!(
                (wk - expected).abs() <= 1e-3,
                "Wk({f}) = {wk}, table {expected}"
            );
        }
    }

    #[test]
    fn wk_weighted_rms_of_a_sine() {
        let (n, dt) = (8192, 0.001);
        let f = 50.0 / (n as f64 * dt); // 6.1 Hz, on a bin
        let (freqs, g) = periodogram(&sine(n, dt, f, 0.8, 0.4), dt);
        assert_close(
            iso2631_weighted_rms(&freqs, &g),
            iso2631_wk(f) * 0.8 / SQRT_2,
            1e-12,
        );
    }

    // --- checks and realizations -------------------------------------------

    #[test]
    fn check_margin_and_pass() {
        let ok = check(2.9, "-", Some(3.25));
        assert_eq!(ok.pass, Some(true));
        assert_close(ok.margin.unwrap(), 0.35, 1e-12);
        let bad = check(0.4, "-", Some(0.35));
        assert_eq!(bad.pass, Some(false));
        assert!(bad.margin.unwrap() < 0.0);
        assert_eq!(check(0.35, "-", Some(0.35)).pass, Some(true));
        assert_eq!(check(f64::NAN, "-", Some(1.0)).pass, Some(false));
        let unlimited = check(120.0, "W", None);
        assert_eq!(
            (unlimited.margin, unlimited.pass, unlimited.ratio()),
            (None, None, None)
        );
        let ranged = check(1.0, "m/s2", Some(2.0)).with_range(0.5, 1.5);
        assert_eq!(
            (ranged.min, ranged.max, ranged.ratio()),
            (Some(0.5), Some(1.5), Some(0.5))
        );
    }

    #[test]
    fn mean_min_max_over_realizations() {
        assert_eq!(mean_min_max(&[1.0, 4.0, 2.5]), (2.5, 1.0, 4.0));
        assert!(mean_min_max(&[]).0.is_nan());
        assert!(mean_min_max(&[1.0, f64::NAN]).1.is_nan());
    }

    // --- allowable speed ---------------------------------------------------

    fn named(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
        pairs.iter().map(|&(n, r)| (n.to_owned(), r)).collect()
    }

    #[test]
    fn allowable_speed_when_everything_passes() {
        let speeds = [40.0, 50.0, 60.0];
        let ratios = vec![named(&[("C1", 0.5), ("k_db1", 0.9)]); 3];
        let v = allowable_speed(&speeds, &ratios);
        assert_eq!(v.speed_kmh, Some(60.0));
        assert_eq!(v.bound, SpeedBound::AtLeastHighestStudied);
        assert_eq!(v.limited_by, None);
    }

    #[test]
    fn allowable_speed_when_the_lowest_speed_fails() {
        let speeds = [40.0, 50.0];
        let ratios = vec![
            named(&[("C1", 1.2), ("k_db1", 1.7), ("z_k1", 0.3)]),
            named(&[("C1", 1.3), ("k_db1", 1.9), ("z_k1", 0.4)]),
        ];
        let v = allowable_speed(&speeds, &ratios);
        assert_eq!(v.speed_kmh, None);
        assert_eq!(v.bound, SpeedBound::BelowLowestStudied);
        assert_eq!(v.limited_by.as_deref(), Some("k_db1"));
    }

    #[test]
    fn allowable_speed_interpolates_the_first_crossing() {
        // At 60 km/h both C1 and k_db1 fail. C1: 0.9 → 1.1 crosses 1 at
        // 50 + (0.1/0.2)·10 = 55 km/h; k_db1: 0.2 → 1.3 crosses at
        // 50 + (0.8/1.1)·10 = 57.27 km/h, although its ratio is the larger.
        // The failure at 70 km/h comes after and does not matter.
        let speeds = [40.0, 50.0, 60.0, 70.0];
        let ratios = vec![
            named(&[("C1", 0.7), ("k_db1", 0.1), ("z_k1", 0.3)]),
            named(&[("C1", 0.9), ("k_db1", 0.2), ("z_k1", 0.4)]),
            named(&[("C1", 1.1), ("k_db1", 1.3), ("z_k1", 0.5)]),
            named(&[("C1", 1.4), ("k_db1", 2.0), ("z_k1", 1.5)]),
        ];
        let v = allowable_speed(&speeds, &ratios);
        assert_eq!(v.bound, SpeedBound::Interpolated);
        assert_eq!(v.limited_by.as_deref(), Some("C1"));
        assert_close(v.speed_kmh.unwrap(), 55.0, 1e-12);
    }

    #[test]
    fn allowable_speed_treats_nan_as_failure_at_the_last_passing_speed() {
        let speeds = [40.0, 50.0];
        let ratios = vec![named(&[("C1", 0.5)]), named(&[("C1", f64::NAN)])];
        let v = allowable_speed(&speeds, &ratios);
        assert_eq!(
            (v.speed_kmh, v.bound),
            (Some(40.0), SpeedBound::Interpolated)
        );
    }
}
