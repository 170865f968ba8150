//! Ride comfort by EN 12299, vertical (docs/model.md §5 "further indicators"): from the
//! Wb-weighted floor acceleration, its r.m.s., the continuous comfort (the r.m.s. over a
//! running 5 s window) and the vertical term of the mean comfort N_MV (6 × the 95th
//! percentile of the r.m.s. of consecutive 5 s blocks), with the class of that term.

use super::weighting::WB;

/// The window of the continuous comfort and the blocks of the mean comfort, s.
pub const BLOCK_S: f64 = 5.0;

/// Percentile of the block r.m.s. values the mean comfort takes.
pub const PERCENTILE: f64 = 0.95;

/// Factor of the mean comfort: N_MV = 6·√(Σ a²_P95); its vertical term is 6·a_ZP95.
pub const NMV_FACTOR: f64 = 6.0;

/// |Wb(f)| of EN 12299 as ISO 8041 tabulates it (constants at [`WB`]).
pub fn en12299_wb(f_hz: f64) -> f64 {
    WB.gain(f_hz)
}

/// What one Wb-weighted record gives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ComfortTerms {
    /// r.m.s. of the whole weighted record, m/s².
    pub awz: f64,
    /// The largest r.m.s. over a running 5 s window (None: the record is shorter than 5 s).
    pub cc_max: Option<f64>,
    /// The vertical term of N_MV, 6·a_ZP95 (None: no whole 5 s block).
    pub nmv: Option<f64>,
    /// Consecutive whole 5 s blocks in the record.
    pub blocks: usize,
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

/// The EN 12299 terms of a weighted record `y` (mean zero) sampled every `dt`; `blocks`
/// is scratch for the block r.m.s. values (kept by the caller so a realization does not
/// allocate). With `series`, it is cleared and receives C_Cz(t), the r.m.s. of the window
/// ending at every [`series_samples`]-th sample from the first whole window on; the same
/// pass over the record gives the largest one.
pub fn comfort_terms(
    y: &[f64],
    dt: f64,
    blocks: &mut Vec<f64>,
    series: Option<&mut Vec<f64>>,
) -> ComfortTerms {
    let window = block_samples(dt);
    let every = series_samples(dt);
    let awz = rms(y);
    blocks.clear();
    blocks.extend(y.chunks_exact(window).map(rms));
    let nmv = (!blocks.is_empty()).then(|| {
        blocks.sort_by(f64::total_cmp);
        NMV_FACTOR * percentile_of_sorted(blocks, PERCENTILE)
    });
    ComfortTerms {
        awz,
        cc_max: running_windows(y, window, every, series),
        nmv,
        blocks: blocks.len(),
    }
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

/// The p-quantile of ascending `sorted` by linear interpolation between order statistics at
/// rank p·(n − 1) (Hyndman and Fan's type 7, the default of R and NumPy).
pub fn percentile_of_sorted(sorted: &[f64], p: f64) -> f64 {
    let rank = p * (sorted.len() - 1) as f64;
    let (lo, frac) = (rank.floor() as usize, rank.fract());
    match sorted.get(lo + 1) {
        Some(&hi) => sorted[lo] + frac * (hi - sorted[lo]),
        None => sorted[lo],
    }
}

/// The comfort class of the mean comfort N_MV (EN 12299): < 1 very comfortable, 1–2
/// comfortable, 2–4 medium, 4–5 uncomfortable, ≥ 5 very uncomfortable.
pub fn comfort_class(n_mv: f64) -> &'static str {
    match n_mv {
        n if n < 1.0 => "very comfortable",
        n if n < 2.0 => "comfortable",
        n if n < 4.0 => "medium",
        n if n < 5.0 => "uncomfortable",
        _ => "very uncomfortable",
    }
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
        let t = comfort_terms(&y, dt, &mut Vec::new(), None);
        assert_eq!(t.blocks, 6);
        // Rank 0.95·5 = 4.75: 5 + 0.75·(6 − 5).
        assert!((t.nmv.unwrap() - 6.0 * 5.75).abs() < 1e-12);
        let short = comfort_terms(&y[..4], dt, &mut Vec::new(), None);
        assert_eq!((short.blocks, short.nmv, short.cc_max), (0, None, None));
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
        let t = comfort_terms(&y, dt, &mut Vec::new(), Some(&mut series));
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
        comfort_terms(&y[..window - 1], dt, &mut Vec::new(), Some(&mut series));
        assert!(series.is_empty(), "no whole window, no value");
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
