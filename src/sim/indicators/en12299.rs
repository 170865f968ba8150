//! Ride comfort by EN 12299, vertical (docs/model.md §5 "further indicators"): from the
//! Wb-weighted floor acceleration, its r.m.s., the continuous comfort (the r.m.s. over a
//! running 5 s window) and the vertical term of the mean comfort N_MV (6 × the 95th
//! percentile of the r.m.s. of consecutive 5 s blocks, pooled over a speed's realizations),
//! with the class of that term once it rests on the standard's 60 blocks.

use super::weighting::WB;

/// The window of the continuous comfort and the blocks of the mean comfort, s.
pub const BLOCK_S: f64 = 5.0;

/// Percentile of the block r.m.s. values the mean comfort takes.
pub const PERCENTILE: f64 = 0.95;

/// Factor of the mean comfort: N_MV = 6·√(Σ a²_P95); its vertical term is 6·a_ZP95.
pub const NMV_FACTOR: f64 = 6.0;

/// The 5 s blocks the standard method of the mean comfort takes (5 min of running): the 95th
/// percentile of fewer is biased low (of 6 normal values ≈ 1.11σ against 1.645σ), so a term
/// resting on fewer gets no comfort class.
pub const NMV_MIN_BLOCKS: usize = 60;

/// |Wb(f)| of EN 12299 as ISO 8041 tabulates it (constants at [`WB`]).
pub fn en12299_wb(f_hz: f64) -> f64 {
    WB.gain(f_hz)
}

/// What one Wb-weighted record gives.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ComfortTerms {
    /// r.m.s. of the whole weighted record, m/s².
    pub awz: f64,
    /// The largest r.m.s. over a running 5 s window (None: the record is shorter than 5 s).
    pub cc_max: Option<f64>,
    /// The r.m.s. of each consecutive whole 5 s block, in record order (empty: none); the
    /// vertical term of N_MV pools them over realizations ([`pooled_nmv`]).
    pub block_rms: Vec<f64>,
}

/// Spacing of the continuous comfort C_Cz(t) a piece keeps (the windows ending every 0.5 s:
/// a curve a reader can follow, a hundredth of the samples of a 1 ms record at most).
pub const SERIES_STEP_S: f64 = 0.5;

/// Samples in a 5 s window at step `dt` (rounded: 5 s to within dt/2).
pub fn block_samples(dt: f64) -> usize {
    (BLOCK_S / dt).round().max(1.0) as usize
}

/// Samples between two values of the kept C_Cz(t) at step `dt` (0.5 s to within dt/2).
pub fn series_samples(dt: f64) -> usize {
    (SERIES_STEP_S / dt).round().max(1.0) as usize
}

/// The EN 12299 terms of a weighted record `y` sampled every `dt`. With `series`, it is
/// cleared and receives C_Cz(t), the r.m.s. of the window ending at every
/// [`series_samples`]-th sample from the first whole window on; the same pass over the
/// record gives the largest one.
pub fn comfort_terms(y: &[f64], dt: f64, series: Option<&mut Vec<f64>>) -> ComfortTerms {
    let window = block_samples(dt);
    let every = series_samples(dt);
    ComfortTerms {
        awz: rms(y),
        cc_max: running_windows(y, window, every, series),
        block_rms: y.chunks_exact(window).map(rms).collect(),
    }
}

/// The vertical term of N_MV, 6·a_ZP95, from the 5 s blocks of all the realizations of a
/// speed: the 95th percentile ([`percentile_of_sorted`]) of their union, not the mean of each
/// realization's. None without a block; NaN when a block is.
pub fn pooled_nmv<'a>(realizations: impl Iterator<Item = &'a [f64]> + Clone) -> Option<f64> {
    let total: usize = realizations.clone().map(<[f64]>::len).sum();
    if total == 0 {
        return None;
    }
    let mut all = Vec::with_capacity(total);
    for blocks in realizations {
        all.extend_from_slice(blocks);
    }
    if all.iter().any(|b| b.is_nan()) {
        return Some(f64::NAN);
    }
    all.sort_by(f64::total_cmp);
    Some(NMV_FACTOR * percentile_of_sorted(&all, PERCENTILE))
}

fn rms(y: &[f64]) -> f64 {
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

/// The r.m.s. of a window from its sum of squares (a sliding sum can round below zero).
fn window_rms(sum: f64, window: usize) -> f64 {
    (sum.max(0.0) / window as f64).sqrt()
}

/// The largest r.m.s. of `window` consecutive samples over every window inside `y` (None
/// when `y` is shorter than one window); with `series`, which it clears, also the r.m.s. of
/// the window ending at every `every`-th sample from the first whole window on. The sum of
/// squares slides by one sample; it is summed afresh every window length so that rounding
/// cannot accumulate over a long record. One loop for both, written out rather than through
/// a callback: it runs over every sample of every realization.
fn running_windows(
    y: &[f64],
    window: usize,
    every: usize,
    mut series: Option<&mut Vec<f64>>,
) -> Option<f64> {
    if let Some(s) = series.as_deref_mut() {
        s.clear();
    }
    if window == 0 || y.len() < window {
        return None;
    }
    let mut sum: f64 = y[..window].iter().map(|v| v * v).sum();
    let mut largest = sum;
    if let Some(s) = series.as_deref_mut() {
        s.push(window_rms(sum, window));
    }
    // Samples slid since the last value kept (a count, not a division per sample).
    let mut since = 0;
    for end in window..y.len() {
        let start = end + 1 - window;
        sum = if start.is_multiple_of(window) {
            y[start..=end].iter().map(|v| v * v).sum()
        } else {
            sum + y[end] * y[end] - y[start - 1] * y[start - 1]
        };
        largest = largest.max(sum);
        since += 1;
        if since == every
            && let Some(s) = series.as_deref_mut()
        {
            s.push(window_rms(sum, window));
            since = 0;
        }
    }
    Some(window_rms(largest, window))
}

/// The p-quantile of ascending `sorted` (not empty) by Hyndman and Fan's definition 8, the
/// one they recommend, median-unbiased whatever the distribution: the order statistics
/// (from 1) either side of rank h = (n + 1/3)·p + 1/3, linearly between them, the smallest or
/// largest beyond them. Of 60 normal values the 95th percentile so averages 1.659σ, +0.9 % (the
/// interpolation at rank p·(n − 1) from 0, definition 7, used before, 1.563σ: 5 % low). The
/// standard asks for the 95th percentile of the 5 s values and no interpolation is
/// prescribed by anything this code follows (docs/model.md §5).
pub fn percentile_of_sorted(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len() as f64;
    let h = ((n + 1.0 / 3.0) * p + 1.0 / 3.0).clamp(1.0, n);
    let (below, frac) = (h.floor() as usize, h.fract());
    match sorted.get(below) {
        Some(&above) => sorted[below - 1] + frac * (above - sorted[below - 1]),
        None => sorted[below - 1],
    }
}

/// The comfort classes of the mean comfort N_MV (EN 12299), each with the value of N_MV it
/// runs up to: < 1 very comfortable, 1–2 comfortable, 2–4 medium, 4–5 uncomfortable, ≥ 5 very
/// uncomfortable. The continuous comfort has no class scale of its own in what we follow of
/// the standard; its chart's bands are these ([`continuous_comfort_bands`]).
pub const COMFORT_CLASSES: [(&str, f64); 5] = [
    ("very comfortable", 1.0),
    ("comfortable", 2.0),
    ("medium", 4.0),
    ("uncomfortable", 5.0),
    ("very uncomfortable", f64::INFINITY),
];

/// The comfort class of the mean comfort N_MV ([`COMFORT_CLASSES`]).
pub fn comfort_class(n_mv: f64) -> &'static str {
    let (class, _) = COMFORT_CLASSES
        .iter()
        .find(|(_, up_to)| n_mv < *up_to)
        .unwrap_or(&COMFORT_CLASSES[4]);
    class
}

/// A band of the continuous comfort C_Cz: the 5 s r.m.s. values from `from_m_s2` up to
/// `to_m_s2` (m/s², infinite for the last) whose vertical term of N_MV, 6·C_Cz, falls in the
/// class. EN 12299 classes N_MV alone; a block of C_Cz in a band is a block that, were it the
/// 95th percentile of a run's blocks (and the car's lateral and longitudinal terms zero),
/// would give the run that class (docs/routes.md, "Its charts").
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ComfortBand {
    pub class: &'static str,
    pub from_m_s2: f64,
    pub to_m_s2: f64,
}

/// The bands of the continuous comfort, N_MV's classes over [`NMV_FACTOR`].
pub fn continuous_comfort_bands() -> Vec<ComfortBand> {
    let mut from = 0.0;
    COMFORT_CLASSES
        .iter()
        .map(|&(class, up_to)| {
            let to = up_to / NMV_FACTOR;
            let band = ComfortBand {
                class,
                from_m_s2: from,
                to_m_s2: to,
            };
            from = to;
            band
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn running_rms_max(y: &[f64], window: usize) -> Option<f64> {
        running_windows(y, window, 1, None)
    }

    #[test]
    fn running_rms_finds_the_loudest_window() {
        // 2 s of 1, 5 s of 3, 3 s of 1 at dt = 0.01: the largest 5 s window is the loud one.
        let dt = 0.01;
        let y: Vec<f64> = (0..1000)
            .map(|k| if (200..700).contains(&k) { 3.0 } else { 1.0 })
            .collect();
        let w = block_samples(dt);
        assert_eq!(w, 500);
        assert!((running_rms_max(&y, w).unwrap() - 3.0).abs() < 1e-12);
        assert_eq!(running_rms_max(&y[..499], w), None);
    }

    #[test]
    fn the_mean_comfort_term_is_six_times_the_95th_percentile_of_the_blocks() {
        // Blocks of 5 samples at dt = 1 s: r.m.s. 1, 2, …, 6 in scrambled order.
        let dt = 1.0;
        let levels = [4.0, 1.0, 6.0, 2.0, 5.0, 3.0];
        let mut y = Vec::new();
        for l in levels {
            y.extend([l, -l, l, -l, l]);
        }
        y.extend([9.0, 9.0]); // a partial block: not a block
        let t = comfort_terms(&y, dt, None);
        assert_eq!(t.block_rms.len(), 6);
        for (got, want) in t.block_rms.iter().zip(levels) {
            assert!((got - want).abs() < 1e-12);
        }
        // Rank (6 + 1/3)·0.95 + 1/3 = 6.35: past the largest, so the largest.
        let nmv = pooled_nmv([t.block_rms.as_slice()].into_iter()).unwrap();
        assert_eq!(nmv, 6.0 * 6.0);
        // Pooled with realizations of blocks 7 … 60: rank 60.333·0.95 + 0.333 = 57.65.
        let more: Vec<f64> = (7..=60).map(f64::from).collect();
        let (a, b) = more.split_at(20);
        let pooled = pooled_nmv([t.block_rms.as_slice(), a, b].into_iter()).unwrap();
        assert!((pooled - 6.0 * 57.65).abs() < 1e-9, "{pooled}");
        let short = comfort_terms(&y[..4], dt, None);
        assert_eq!((short.block_rms.len(), short.cc_max), (0, None));
        assert_eq!(pooled_nmv([short.block_rms.as_slice()].into_iter()), None);
        assert!(
            pooled_nmv([[1.0, f64::NAN].as_slice()].into_iter())
                .unwrap()
                .is_nan()
        );
    }

    /// Issue 27, item 5: the 95th percentile of blocks whose r.m.s. is normal (σ = 1) over a
    /// Monte Carlo of 4000 pieces (its own spread ≈ 0.3σ, so the mean of 4000 to 0.005σ).
    /// Pooled over 10 realizations of 6 blocks (60, the standard's count) its mean is within
    /// 1 % of 1.645σ (measured 1.659σ, +0.9 %); the mean of each realization's own 95th percentile, as before (which
    /// interpolated at rank 4.75 from 0 between the order statistics 5 and 6 of 6 normals,
    /// 0.642σ and 1.267σ), sits near 1.11σ, a third low.
    #[test]
    fn pooling_sixty_normal_blocks_finds_the_95th_percentile() {
        let mut noise = crate::sim::track::GaussianNoise::new(11, 0);
        let trials = 4000;
        let (mut pooled, mut averaged) = (0.0, 0.0);
        for _ in 0..trials {
            let blocks: Vec<Vec<f64>> = (0..10)
                .map(|_| (0..6).map(|_| noise.next()).collect())
                .collect();
            let slices = blocks.iter().map(Vec::as_slice);
            pooled += pooled_nmv(slices).unwrap() / NMV_FACTOR / trials as f64;
            let each = blocks.iter().map(|b| {
                let mut sorted = b.clone();
                sorted.sort_by(f64::total_cmp);
                sorted[4] + 0.75 * (sorted[5] - sorted[4])
            });
            averaged += each.sum::<f64>() / 10.0 / trials as f64;
        }
        eprintln!("pooled {pooled:.4}σ, averaged {averaged:.4}σ");
        assert!((pooled / 1.645 - 1.0).abs() < 0.01, "pooled {pooled}");
        assert!((averaged - 1.11).abs() < 0.02, "averaged {averaged}");
    }

    /// The kept series is the r.m.s. of the window ending at every 0.5 s, from the first whole
    /// window on, each summed directly; its largest value is at most the largest of all.
    #[test]
    fn the_series_is_the_running_rms_every_half_second() {
        let dt = 0.01;
        let y: Vec<f64> = (0..1234)
            .map(|k| (k as f64 * 0.37).sin() * (1.0 + k as f64 / 500.0))
            .collect();
        let (window, every) = (block_samples(dt), series_samples(dt));
        assert_eq!((window, every), (500, 50));
        let mut series = vec![7.0];
        let t = comfort_terms(&y, dt, Some(&mut series));
        assert_eq!(series.len(), (y.len() - window) / every + 1);
        for (k, &c) in series.iter().enumerate() {
            let start = k * every;
            let direct = rms(&y[start..start + window]);
            assert!(
                (c / direct - 1.0).abs() < 1e-12,
                "window {k}: {c} against {direct}"
            );
        }
        let top = series.iter().copied().fold(0.0, f64::max);
        assert!(top <= t.cc_max.unwrap());
        assert_eq!(t.cc_max, running_rms_max(&y, window));
        comfort_terms(&y[..window - 1], dt, Some(&mut series));
        assert!(series.is_empty(), "no whole window, no value");
    }

    #[test]
    fn the_continuous_comfort_bands_are_the_classes_over_six() {
        let bands = continuous_comfort_bands();
        let bounds: Vec<(f64, f64)> = bands.iter().map(|b| (b.from_m_s2, b.to_m_s2)).collect();
        let sixth = 1.0 / 6.0;
        let expected = [
            (0.0, sixth),
            (sixth, 2.0 * sixth),
            (2.0 * sixth, 4.0 * sixth),
            (4.0 * sixth, 5.0 * sixth),
            (5.0 * sixth, f64::INFINITY),
        ];
        let near = |a: f64, b: f64| a == b || (a - b).abs() < 1e-15;
        for (got, want) in bounds.iter().zip(expected) {
            assert!(
                near(got.0, want.0) && near(got.1, want.1),
                "{got:?}, not {want:?}"
            );
        }
        // Inside each band, 6·C_Cz has the band's class.
        for band in &bands {
            let inside = band.from_m_s2 + 0.01;
            assert_eq!(comfort_class(6.0 * inside), band.class);
        }
    }

    #[test]
    fn classes_have_their_bounds() {
        let at = [0.99, 1.0, 1.99, 2.0, 3.99, 4.0, 4.99, 5.0];
        let got: Vec<&str> = at.iter().map(|&n| comfort_class(n)).collect();
        assert_eq!(
            got,
            [
                "very comfortable",
                "comfortable",
                "comfortable",
                "medium",
                "medium",
                "uncomfortable",
                "uncomfortable",
                "very uncomfortable"
            ]
        );
    }
}
