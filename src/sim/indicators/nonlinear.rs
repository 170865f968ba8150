//! What a nonlinear car reports beside every indicator of the linear one (docs/nonlinear.md
//! §3): per wheel the time off the rail and the number of lifts, per group of bump stops the
//! contacts and the largest stop force, and the time the current limit holds.

use std::collections::BTreeMap;

use super::{Checked, check_over_realizations};
use crate::sim::indicators::measures::Measures;
use crate::sim::step::nonlinear::{ElementRecord, Group};

/// What one realization's record saw of the nonlinear elements (present groups only).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NonlinearMeasures {
    /// Per wheel 1L … 4R: time off the rail (s) and lifts, with a contact that can lift.
    pub wheels: Option<[(f64, f64); 8]>,
    /// With a contact that can lift: the largest contact force of any wheel, N.
    pub contact_force_max: Option<f64>,
    /// Central stops, then primary stops: closings over the group and its largest force (N).
    pub central_stops: Option<(f64, f64)>,
    pub primary_stops: Option<(f64, f64)>,
    /// With a current limit: the longest time an absorber's current was at it, s.
    pub current_limit_s: Option<f64>,
    /// With a current limit: the mean power the limiter takes, all four absorbers, W.
    pub limiter_w: Option<f64>,
}

impl NonlinearMeasures {
    /// The measures of a record (its samples `record.dt` apart).
    pub fn of(record: &ElementRecord) -> Self {
        let dt = record.dt;
        let mut m = NonlinearMeasures::default();
        let (mut central, mut primary) = (None::<(f64, f64)>, None::<(f64, f64)>);
        for (e, group) in record.groups.iter().enumerate() {
            let (time, count) = (record.engaged_s[e], record.engagements[e] as f64);
            let force = record.max_force[e];
            let add = |slot: &mut Option<(f64, f64)>| {
                let (n, f) = slot.get_or_insert((0.0, 0.0));
                *n += count;
                // A stop that never closed reports no force (its law has none while open).
                *f = f.max(force);
            };
            match *group {
                Group::Wheel(w) => {
                    m.wheels.get_or_insert([(0.0, 0.0); 8])[w] = (time, count);
                    let largest = m.contact_force_max.get_or_insert(0.0);
                    *largest = largest.max(force);
                }
                Group::CentralStop(_) => add(&mut central),
                Group::PrimaryStop(_) => add(&mut primary),
            }
        }
        m.central_stops = central;
        m.primary_stops = primary;
        if record.limited {
            let longest = record.at_limit.iter().copied().max().unwrap_or(0);
            m.current_limit_s = Some(longest as f64 * dt);
            let span = record.samples.saturating_sub(1).max(1) as f64 * dt;
            m.limiter_w = Some(record.limiter_j.iter().sum::<f64>() / span);
        }
        m
    }
}

/// A group of stops' (closings, largest force) in a realization's measures.
type StopsOf = fn(&NonlinearMeasures) -> Option<(f64, f64)>;

/// Wheel labels in element order.
pub(crate) const WHEELS: [&str; 8] = ["1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R"];

/// The indicators of a nonlinear piece from its realizations' measures (over realizations
/// the mean with min/max, as the registry's). None of them has a limit.
pub fn indicators(ms: &[Measures]) -> BTreeMap<String, Checked> {
    let mut out = BTreeMap::new();
    let all: Vec<NonlinearMeasures> = ms.iter().filter_map(|m| m.nonlinear.clone()).collect();
    let Some(first) = all.first() else {
        return out;
    };
    let mut put = |name: String, unit: &str, f: &dyn Fn(&NonlinearMeasures) -> f64| {
        let values: Vec<f64> = all.iter().map(f).collect();
        out.insert(name, check_over_realizations(&values, unit, None));
    };
    if first.wheels.is_some() {
        for (w, label) in WHEELS.iter().enumerate() {
            let wheel = move |m: &NonlinearMeasures| m.wheels.unwrap_or_default()[w];
            put(format!("off_rail_s_{label}"), "s", &|m| wheel(m).0);
            put(format!("lifts_{label}"), "1", &|m| wheel(m).1);
        }
        put("contact_force_max_n".into(), "N", &|m| {
            m.contact_force_max.unwrap_or_default()
        });
    }
    let groups: [(&str, StopsOf); 2] = [
        ("central", |m| m.central_stops),
        ("primary", |m| m.primary_stops),
    ];
    for (name, of) in groups {
        if of(first).is_some() {
            put(format!("{name}_stop_contacts"), "1", &|m| {
                of(m).unwrap_or_default().0
            });
            put(format!("{name}_stop_force_max_n"), "N", &|m| {
                of(m).unwrap_or_default().1
            });
        }
    }
    if first.current_limit_s.is_some() {
        put("current_limit_s".into(), "s", &|m| {
            m.current_limit_s.unwrap_or_default()
        });
        put("limiter_power_w".into(), "W", &|m| {
            m.limiter_w.unwrap_or_default()
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_becomes_times_counts_and_forces() {
        let record = ElementRecord {
            groups: vec![Group::Wheel(0), Group::Wheel(1), Group::CentralStop(2)],
            engaged: vec![10, 0, 4],
            engaged_s: vec![10.5e-3, 0.0, 4e-3],
            engagements: vec![2, 0, 3],
            max_force: vec![9e4, 8e4, 5e3],
            at_limit: [0, 7, 3, 0],
            samples: 100,
            limited: true,
            dt: 1e-3,
            ..Default::default()
        };
        let m = NonlinearMeasures::of(&record);
        let wheels = m.wheels.unwrap();
        assert_eq!(wheels[0], (10.5e-3, 2.0));
        assert_eq!(wheels[1], (0.0, 0.0));
        assert_eq!(m.contact_force_max, Some(9e4));
        assert_eq!(m.central_stops, Some((3.0, 5e3)));
        assert_eq!(m.primary_stops, None);
        assert_eq!(m.current_limit_s, Some(7.0 * 1e-3));
    }
}
