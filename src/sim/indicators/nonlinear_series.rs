//! The time series a nonlinear piece keeps for its plots (docs/nonlinear.md §3): from its
//! first realization, over the record's first seconds, each wheel's contact force and each
//! group of bump stops' stroke and force, as the least and the greatest value of each bin
//! (the run's binning, [`crate::sim::step::nonlinear::series`]).

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::nonlinear::WHEELS;
use crate::sim::step::nonlinear::{ElementRecord, ElementSeries, Group};

/// The series of one realization: bin k spans [k·`step_s`, (k+1)·`step_s`) from the record's
/// start (the end of the warm-up); the last bin may be shorter. Forces are rounded to 1 N and
/// strokes to 1 µm (the stored result stays small).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct NonlinearSeries {
    /// The width of a bin, s (10 ms, to within the time step).
    pub step_s: f64,
    /// Bins of every series (4 s of record, or the whole record when shorter).
    pub bins: usize,
    /// With a contact: each wheel 1L … 4R.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<WheelSeries>,
    /// With central stops: the four central sets together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub central_stops: Option<StopSeries>,
    /// With primary stops: the eight axle-box sets together.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primary_stops: Option<StopSeries>,
}

/// A wheel's contact force per bin: the contact law's force on the rail (C_H·δ^{3/2} or
/// k3·δ, the static load and its dynamic part), 0 while the wheel is off the rail.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct WheelSeries {
    /// `1L` … `4R`.
    pub wheel: String,
    pub force_min_n: Vec<f64>,
    pub force_max_n: Vec<f64>,
}

/// A group of bump stops per bin: the stroke (the sets' extension from the static position,
/// the deflection the stops act on; positive in extension) least and greatest over the
/// group's sets, and the largest stop force (0 while every stop is open).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct StopSeries {
    /// The free stroke in extension and in compression, m: a stop closes past
    /// +`clearance_up_m` or −`clearance_down_m`.
    pub clearance_up_m: f64,
    pub clearance_down_m: f64,
    pub stroke_min_m: Vec<f64>,
    pub stroke_max_m: Vec<f64>,
    pub force_max_n: Vec<f64>,
}

/// To 1 N, a positive force to at least 1 N: 0 stays what says that the wheel is off the rail
/// (or the stops open).
fn newtons(v: f64) -> f64 {
    if v > 0.0 {
        v.round().max(1.0)
    } else {
        v.round()
    }
}

fn micrometres(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

impl NonlinearSeries {
    /// The series of a record (its samples `record.dt` apart); `None` for a car with neither a contact
    /// nor stops (a current limit alone).
    pub fn of(record: &ElementRecord) -> Option<NonlinearSeries> {
        let dt = record.dt;
        let series = &record.series;
        let mut out = NonlinearSeries {
            step_s: series.bin_samples as f64 * dt,
            bins: series.bins,
            ..Default::default()
        };
        for (e, group) in record.groups.iter().enumerate() {
            if let Group::Wheel(w) = *group {
                out.wheels.push(WheelSeries {
                    wheel: WHEELS[w].to_string(),
                    force_min_n: series
                        .of(&series.force_min, e)
                        .iter()
                        .map(|&v| newtons(v))
                        .collect(),
                    force_max_n: series
                        .of(&series.force_max, e)
                        .iter()
                        .map(|&v| newtons(v))
                        .collect(),
                });
            }
        }
        let central = |g: &Group| matches!(g, Group::CentralStop(_));
        let primary = |g: &Group| matches!(g, Group::PrimaryStop(_));
        out.central_stops = stops_of(record, &central);
        out.primary_stops = stops_of(record, &primary);
        let any =
            !out.wheels.is_empty() || out.central_stops.is_some() || out.primary_stops.is_some();
        any.then_some(out)
    }

    /// The middle of each bin, s from the record's start.
    pub fn times(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.bins).map(|k| (k as f64 + 0.5) * self.step_s)
    }
}

/// The envelope over the group's sets (those `in_group`), if it has any.
fn stops_of(record: &ElementRecord, in_group: &dyn Fn(&Group) -> bool) -> Option<StopSeries> {
    let series: &ElementSeries = &record.series;
    let members: Vec<usize> = (0..record.groups.len())
        .filter(|&e| in_group(&record.groups[e]))
        .collect();
    let (up, down) = series.clearances[*members.first()?]?;
    let fold = |values: &[f64], pick: fn(f64, f64) -> f64, start: f64| -> Vec<f64> {
        (0..series.bins)
            .map(|b| {
                members
                    .iter()
                    .map(|&e| series.of(values, e)[b])
                    .fold(start, pick)
            })
            .collect()
    };
    let s_min = fold(&series.s_min, f64::min, f64::INFINITY);
    let s_max = fold(&series.s_max, f64::max, f64::NEG_INFINITY);
    let f_max = fold(&series.force_max, f64::max, f64::NEG_INFINITY);
    Some(StopSeries {
        clearance_up_m: up,
        clearance_down_m: down,
        stroke_min_m: s_min.into_iter().map(micrometres).collect(),
        stroke_max_m: s_max.into_iter().map(micrometres).collect(),
        force_max_n: f_max.into_iter().map(newtons).collect(),
    })
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use crate::sim::{PieceResult, parse_study, run_piece};

    /// The paper's track at 100 km/h, 3 s of record at 1 ms (the series covers all of it):
    /// Hertz contact and tight stops, so that wheels lift and stops close.
    fn lifting_piece() -> PieceResult {
        let doc = json!({"speeds_kmh": [100], "variants": ["spring"], "samples": 3000,
            "warmup_s": 1, "realizations": 1,
            "vehicle": {"preset": "metro-81-717", "overrides": {"contact.law": "hertz",
                "stops.central.clearance_up_m": 0.004, "stops.central.clearance_down_m": 0.004,
                "stops.central.k_n_m": 2e7,
                "stops.primary.clearance_up_m": 0.002, "stops.primary.clearance_down_m": 0.002,
                "stops.primary.k_n_m": 2e7}}});
        let study = parse_study(doc.to_string().as_bytes()).unwrap();
        run_piece(&study, 0).unwrap()
    }

    /// The series is what the step saw: the bins where a wheel's force is 0 hold its samples
    /// off the rail (as many as `off_rail_s` counts, within a bin each), each run of them is
    /// one lift or more, and the stops' largest force is the indicator's.
    #[test]
    fn the_series_is_what_the_step_saw() {
        let piece = lifting_piece();
        let series = piece.details.nonlinear_series.as_ref().expect("a series");
        let dt = 1e-3;
        assert_eq!(series.bins, 300);
        assert!((series.step_s - 0.01).abs() < 1e-12);
        assert_eq!(series.wheels.len(), 8);
        let mut lifted = 0;
        for w in &series.wheels {
            let off = piece.indicators[&format!("off_rail_s_{}", w.wheel)].value;
            let samples_off = (off / dt).round() as usize;
            let zero: Vec<bool> = w.force_min_n.iter().map(|&f| f == 0.0).collect();
            let bins_off = zero.iter().filter(|&&z| z).count();
            assert!(
                bins_off <= samples_off && samples_off <= bins_off * 10,
                "{}: {bins_off} bins with a zero, {samples_off} samples off",
                w.wheel
            );
            let runs = zero.windows(2).filter(|p| p[1] && !p[0]).count() + usize::from(zero[0]);
            let lifts = piece.indicators[&format!("lifts_{}", w.wheel)].value;
            assert!(
                runs as f64 <= lifts,
                "{}: {runs} runs, {lifts} lifts",
                w.wheel
            );
            assert!(
                w.force_min_n
                    .iter()
                    .zip(&w.force_max_n)
                    .all(|(a, b)| a <= b)
            );
            assert!(w.force_min_n.iter().all(|&f| f >= 0.0));
            lifted += usize::from(bins_off > 0);
            eprintln!(
                "{}: {samples_off} samples off the rail in {bins_off} bins, {runs} runs, {lifts} lifts, largest {} N",
                w.wheel,
                w.force_max_n.iter().copied().fold(0.0, f64::max)
            );
        }
        assert!(lifted > 0, "no wheel lifts: the check would be empty");
        for (name, stops) in [
            ("central", series.central_stops.as_ref().unwrap()),
            ("primary", series.primary_stops.as_ref().unwrap()),
        ] {
            let largest = stops.force_max_n.iter().copied().fold(0.0, f64::max);
            let indicator = piece.indicators[&format!("{name}_stop_force_max_n")].value;
            assert!(
                (largest - indicator).abs() <= 0.5,
                "{name}: {largest} vs {indicator}"
            );
            let contacts = piece.indicators[&format!("{name}_stop_contacts")].value;
            assert_eq!(largest > 0.0, contacts > 0.0, "{name}");
            eprintln!(
                "{name} stops: {contacts} closings, largest force {largest} N (indicator {indicator} N)"
            );
            // A stop pushes only in the bins where a set passes its clearance.
            for b in 0..series.bins {
                let outside = stops.stroke_max_m[b] > stops.clearance_up_m - 1e-6
                    || stops.stroke_min_m[b] < -stops.clearance_down_m + 1e-6;
                assert!(stops.force_max_n[b] == 0.0 || outside, "{name}, bin {b}");
            }
        }
        assert!(piece.indicators["central_stop_contacts"].value > 0.0);
    }

    /// A linear car keeps no series, and its details say nothing of one.
    #[test]
    fn a_linear_piece_has_no_series() {
        let doc = json!({"speeds_kmh": [60], "variants": ["spring"], "samples": 1024,
            "warmup_s": 0.5, "realizations": 1});
        let study = parse_study(doc.to_string().as_bytes()).unwrap();
        let piece = run_piece(&study, 0).unwrap();
        assert!(piece.details.nonlinear_series.is_none());
        let text = serde_json::to_string(&piece.details).unwrap();
        assert!(!text.contains("nonlinear_series"));
    }
}
