//! Indicators of dynamic quality (docs/model.md §5; the paper's eq. 2–3 and 8–13).
//!
//! Pure functions on time series and spectra: they know nothing of the
//! vehicle. The simulation hands them a recorded process (an acceleration, a
//! force, a displacement) and gets back the statistics the paper reports:
//! the mean absolute maximum H (eq. 11–13), the smoothness coefficient C
//! (eq. 2–3), and, clearly labelled as additions the paper lacks, Sperling's
//! ride index Wz, the ISO 2631-1 Wk-weighted r.m.s. acceleration and the vertical ride
//! comfort of EN 12299 (Wb-weighted r.m.s., continuous comfort, the vertical term of N_MV). The last
//! part checks indicators against their limits and finds the allowable
//! speed [v].
//!
//! Spectra are two-sided periodograms on the grid `f_k = k/(N·Δt)`,
//! k = 0..=N/2, folded so that `2·Σ G_k·Δf` over a band is exactly the mean
//! square in that band (see [`periodogram`]).
//!
//! By concept: `maxima` (eq. 11–13), `psd` (periodograms and weighted band mean
//! squares), `smoothness` (C, eq. 2–3), `sperling`, `iso2631` and `en12299` (the additions,
//! the two weightings of ISO 8041 in `weighting`),
//! `limits` (checks against limits and [v]); their items are re-exported here.

pub mod control;
mod en12299;
pub mod in_time;
mod iso2631;
mod limits;
mod maxima;
pub mod measures;
pub mod nonlinear;
pub mod nonlinear_series;
mod psd;
pub mod registry;
mod smoothness;
pub mod spectra;
mod sperling;
mod weighting;

pub use crate::sim::numeric::lanes::{LANES, lane_sum};
pub use en12299::{
    BLOCK_S, ComfortBand, ComfortTerms, NMV_MIN_BLOCKS, SERIES_STEP_S, block_samples,
    comfort_class, comfort_terms, continuous_comfort_bands, en12299_wb, pooled_nmv, series_samples,
};
pub use iso2631::{iso2631_weighted_rms, iso2631_wk};
pub use limits::{
    AllowableSpeed, Checked, Limits, SpeedBound, allowable_speed, check, check_over_realizations,
    mean_min_max,
};
pub use maxima::{
    MaxStats, expected_max, max_stats, max_stats_of_sum, with_crossings, zero_crossings,
};
pub(crate) use psd::unpaired_bin_factor;
pub use psd::{band_weights, periodogram, weighted_band_mean_square, weighted_mean_square};
pub use smoothness::{
    ROOT_INDEX, SMOOTHNESS_ALPHA, SMOOTHNESS_BAND_HZ, smoothness_coefficient, smoothness_filter,
};
pub use sperling::{SPERLING_BAND_HZ, sperling_weight, sperling_wz};
pub use weighting::{WB, WK, Weighting};

/// Mean of a record (NaN when empty).
fn mean(q: &[f64]) -> f64 {
    q.iter().sum::<f64>() / q.len() as f64
}

#[cfg(test)]
mod tests {
    use super::maxima::{max_stats_in, zero_crossings};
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
