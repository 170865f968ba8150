//! The smoothness coefficient C of eq. 2–3 (docs/model.md §5): the correcting filter q_n
//! and the pooling of realizations under the root.

/// Proportionality coefficient α of eq. 2.
pub const SMOOTHNESS_ALPHA: f64 = 4.346;

/// Index of the root in eq. 2 and in Sperling's index (docs/model.md §5: the
/// "6,67" printed before the root sign is its index, not a factor).
pub const ROOT_INDEX: f64 = 6.67;

/// Default band (f_n, f_v) of eq. 2, Hz (docs/model.md §5).
pub const SMOOTHNESS_BAND_HZ: (f64, f64) = (0.5, 40.0);

/// Correcting filter q_n(f) of eq. 3, with the last bracket squared as
/// docs/model.md §5 says: `1.15·√((1 + 0.1f²)/((1 + 4.04f²)·((1 − 0.0364f²)² + 0.045f²)))`.
pub fn smoothness_filter(f_hz: f64) -> f64 {
    let f2 = f_hz * f_hz;
    let resonance = (1.0 - 0.0364 * f2).powi(2) + 0.045 * f2;
    1.15 * ((1.0 + 0.1 * f2) / ((1.0 + 4.04 * f2) * resonance)).sqrt()
}

/// Eq. 2: `C = α·(Σ_j (t_j/t_p)·ms_j)^(1/6.67)`, α = 4.346, t_p = Σ t_j, from
/// the per-realization weighted mean squares `ms_j = 2∫ q_n²·G_j df` (m²/s⁴,
/// see [`weighted_band_mean_square`](super::weighted_band_mean_square) with
/// [`smoothness_filter`]) and their durations.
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
