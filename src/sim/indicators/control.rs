//! What a controlled variant reports beside every passive indicator (docs/control.md §3):
//! how much of the mechanical power it harvests (a passive electromechanical variant reports
//! that too), where its load resistance sat and how often an on-off law switched.

use std::collections::BTreeMap;

use super::{Checked, check_over_realizations};
use crate::sim::indicators::measures::Measures;

/// The load resistance of one realization's record, per absorber.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControlMeasures {
    /// Time mean of R_n, Ω.
    pub mean_r_ohm: [f64; 4],
    /// Share of the record at r_min and at r_max.
    pub share_min: [f64; 4],
    pub share_max: [f64; 4],
    /// Changes of R_n per second.
    pub switchings_per_s: [f64; 4],
}

impl ControlMeasures {
    /// The measures of the resistances `r` (absorber j's `count` samples at `[j·count..]`)
    /// held over steps of `dt`, in the range [r_min, r_max].
    pub fn of(r: &[f64], count: usize, dt: f64, (r_min, r_max): (f64, f64)) -> Self {
        let mut m = ControlMeasures::default();
        for (j, series) in r.chunks_exact(count).enumerate().take(4) {
            let n = series.len() as f64;
            m.mean_r_ohm[j] = series.iter().sum::<f64>() / n;
            m.share_min[j] = series.iter().filter(|&&x| x == r_min).count() as f64 / n;
            m.share_max[j] = series.iter().filter(|&&x| x == r_max).count() as f64 / n;
            let changes = series.windows(2).filter(|w| w[0] != w[1]).count();
            m.switchings_per_s[j] = changes as f64 / (n * dt);
        }
        m
    }
}

/// The names of the indicators of a controlled variant (`switchings` for an on-off law).
pub const HARVESTED_FRACTION: &str = "harvested_fraction";
pub const RN_MEAN: &str = "rn_mean_ohm";
pub const RN_SHARE_MIN: &str = "rn_share_at_min";
pub const RN_SHARE_MAX: &str = "rn_share_at_max";
pub const SWITCHINGS: &str = "rn_switchings_per_s";

/// The indicators of a controlled piece from its realizations' measures (mean over the
/// absorbers; over realizations the mean with min/max, as the registry's).
pub fn indicators(ms: &[Measures], on_off: bool) -> BTreeMap<String, Checked> {
    let mut out = BTreeMap::new();
    let of = |f: &dyn Fn(&Measures) -> f64| -> Vec<f64> { ms.iter().map(f).collect() };
    let control = |m: &Measures| m.control.clone().unwrap_or_default();
    let mean4 = |x: [f64; 4]| x.iter().sum::<f64>() / 4.0;
    let mut rows: Vec<(&str, Vec<f64>, &str)> = vec![
        (RN_MEAN, of(&|m| mean4(control(m).mean_r_ohm)), "Ω"),
        (RN_SHARE_MIN, of(&|m| mean4(control(m).share_min)), "1"),
        (RN_SHARE_MAX, of(&|m| mean4(control(m).share_max)), "1"),
    ];
    if on_off {
        rows.push((
            SWITCHINGS,
            of(&|m| mean4(control(m).switchings_per_s)),
            "1/s",
        ));
    }
    for (name, values, unit) in rows {
        out.insert(
            name.to_string(),
            check_over_realizations(&values, unit, None),
        );
    }
    out.insert(HARVESTED_FRACTION.to_string(), harvested_fraction(ms));
    out
}

/// The share of the absorbers' mechanical power k_e·i·w that their loads take (the rest heats
/// the windings), of a passive or a controlled electromechanical variant.
pub fn harvested_fraction(ms: &[Measures]) -> Checked {
    let fraction: Vec<f64> = ms
        .iter()
        .map(|m| m.load_w.iter().sum::<f64>() / m.mechanical_w.iter().sum::<f64>())
        .collect();
    check_over_realizations(&fraction, "1", None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_means_and_switchings_of_a_record() {
        // Absorber 0 at r_min for 2 of 4 samples, switching twice; the others constant.
        let mut r = vec![5.0, 5.0, 100.0, 5.0];
        r.extend([50.0; 12]);
        let m = ControlMeasures::of(&r, 4, 0.5, (5.0, 100.0));
        assert_eq!(m.mean_r_ohm[0], 28.75);
        assert_eq!((m.share_min[0], m.share_max[0]), (0.75, 0.25));
        assert_eq!(m.switchings_per_s[0], 2.0 / 2.0);
        assert_eq!(
            (m.share_min[1], m.share_max[1], m.switchings_per_s[1]),
            (0.0, 0.0, 0.0)
        );
    }
}
