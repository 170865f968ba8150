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

/// Samples in a 5 s window at step `dt` (rounded: 5 s to within dt/2).
pub fn block_samples(dt: f64) -> usize {
    (BLOCK_S / dt).round().max(1.0) as usize
}

/// The EN 12299 terms of a weighted record `y` (mean zero) sampled every `dt`; `blocks`
/// is scratch for the block r.m.s. values (kept by the caller so a realization does not
/// allocate).
pub fn comfort_terms(y: &[f64], dt: f64, blocks: &mut Vec<f64>) -> ComfortTerms {
    let window = block_samples(dt);
    let awz = rms(y);
    blocks.clear();
    blocks.extend(y.chunks_exact(window).map(rms));
    let nmv = (!blocks.is_empty()).then(|| {
        blocks.sort_by(f64::total_cmp);
        NMV_FACTOR * percentile_of_sorted(blocks, PERCENTILE)
    });
    ComfortTerms {
        awz,
        cc_max: running_rms_max(y, window),
        nmv,
        blocks: blocks.len(),
    }
}

fn rms(y: &[f64]) -> f64 {
    (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

/// The largest r.m.s. of `window` consecutive samples over every window inside `y`, or None
/// when `y` is shorter than one window. The sum of squares slides by one sample; it is
/// summed afresh every window length so that rounding cannot accumulate over a long record.
pub fn running_rms_max(y: &[f64], window: usize) -> Option<f64> {
    if window == 0 || y.len() < window {
        return None;
    }
    let mut sum: f64 = y[..window].iter().map(|v| v * v).sum();
    let mut largest = sum;
    for end in window..y.len() {
        let start = end + 1 - window;
        sum = if start.is_multiple_of(window) {
            y[start..=end].iter().map(|v| v * v).sum()
        } else {
            sum + y[end] * y[end] - y[start - 1] * y[start - 1]
        };
        largest = largest.max(sum);
    }
    Some((largest.max(0.0) / window as f64).sqrt())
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
        let t = comfort_terms(&y, dt, &mut Vec::new());
        assert_eq!(t.blocks, 6);
        // Rank 0.95·5 = 4.75: 5 + 0.75·(6 − 5).
        assert!((t.nmv.unwrap() - 6.0 * 5.75).abs() < 1e-12);
        let short = comfort_terms(&y[..4], dt, &mut Vec::new());
        assert_eq!((short.blocks, short.nmv, short.cc_max), (0, None, None));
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
