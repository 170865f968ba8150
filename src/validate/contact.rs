//! The paper's study rerun with Hertz contact (`contact.law = hertz`, docs/nonlinear.md) beside
//! the linear one: per variant and speed the ride indicators of both cars and their
//! difference, the time the Hertz wheels spend off the rail, and the speed from which the two
//! answers part. The linear contact pulls a lifting wheel back; the Hertz one lets it go, so
//! the comparison measures what that error costs the linear answer.

use std::fmt::Write;

use crate::sim::StudyResult;
use crate::sim::car::vehicle::Variant;
use crate::sim::checks::Check;

/// The rerun: the paper's study `{}` with the wheels on Hertz contacts (Hertz theory's C_H)
/// in series with the track.
pub(super) const HERTZ_STUDY: &str =
    r#"{"vehicle":{"preset":"metro-81-717","overrides":{"contact.law":"hertz"}}}"#;

/// A relative difference above this in any compared indicator is where the two answers part.
const PART: f64 = 0.05;
/// A finer mark, stated beside it: where the difference first becomes visible.
const VISIBLE: f64 = 0.01;
/// At the lowest speed, where no wheel lifts, Hertz and linear agree within this in C1, z''1
/// and k_db (the ride; not the wheel unloading, which differs by 8 %, see the check). The track in
/// series with the Hertz spring is chosen so that the series stiffness at the static load is
/// the linear k3 and its low-frequency damping c3, so the two differ only by the law's
/// curvature, the series' dynamic stiffness near the wheelsets' modes and the node's
/// second-order step (docs/nonlinear.md §4); a wrong track or a contact law read wrongly moves
/// the answer by far more.
const AGREE: f64 = 0.01;

/// The compared indicators, as the table labels them; `kdb` is the worst of kdb1 … kdb8.
const COMPARED: [(&str, &str); 4] = [
    ("C1", "C1"),
    ("zdd1", "z''1 m/s²"),
    ("kdb", "kdb (worst)"),
    ("wheel_unloading", "unload"),
];

const WHEELS: [&str; 8] = ["1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R"];

/// One variant at one speed: the compared indicators of both cars, and the Hertz wheels'
/// longest time off the rail (s) and their lifts (all eight wheels).
#[derive(Clone, Debug, PartialEq)]
struct Row {
    variant: Variant,
    speed: f64,
    linear: [f64; 4],
    hertz: [f64; 4],
    off_rail_s: f64,
    lifts: f64,
}

impl Row {
    /// (Hertz − linear) / linear of each compared indicator.
    fn differences(&self) -> [f64; 4] {
        std::array::from_fn(|k| self.hertz[k] / self.linear[k] - 1.0)
    }

    /// The compared indicator that differs most, and its difference.
    fn largest(&self) -> (usize, f64) {
        self.differences()
            .into_iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap_or((0, f64::NAN))
    }
}

/// The section of the report, and its checks (for the list of checks at the end).
pub(super) fn section(out: &mut String, linear: &StudyResult, hertz: &StudyResult) -> Vec<Check> {
    let rows = rows(linear, hertz);
    table(out, &rows);
    summary(out, &rows, linear);
    vec![agreement_check(&rows), lift_check(&rows, linear)]
}

fn rows(linear: &StudyResult, hertz: &StudyResult) -> Vec<Row> {
    let mut rows = Vec::new();
    for v in Variant::ALL {
        for c in &linear.comparison {
            let s = c.speed_kmh;
            let of = |r: &StudyResult| COMPARED.map(|(name, _)| indicator(r, s, v, name));
            let wheels =
                |prefix: &str| WHEELS.map(|w| super::value(hertz, s, v, &format!("{prefix}{w}")));
            rows.push(Row {
                variant: v,
                speed: s,
                linear: of(linear),
                hertz: of(hertz),
                off_rail_s: wheels("off_rail_s_").into_iter().fold(0.0, f64::max),
                lifts: wheels("lifts_").into_iter().sum(),
            });
        }
    }
    rows
}

/// An indicator of a piece; `kdb` is the largest of the eight.
fn indicator(r: &StudyResult, speed: f64, v: Variant, name: &str) -> f64 {
    if name == "kdb" {
        return (1..=8)
            .map(|k| super::value(r, speed, v, &format!("kdb{k}")))
            .fold(f64::NAN, f64::max);
    }
    super::value(r, speed, v, name)
}

fn table(out: &mut String, rows: &[Row]) {
    let _ = writeln!(
        out,
        "\n## The paper's study with Hertz contact beside the linear one (`contact.law = hertz`, time method, seed 1)\n"
    );
    let mut groups = format!("{:11}", "");
    for (_, label) in COMPARED {
        let _ = write!(groups, " {label:^23}");
    }
    let _ = writeln!(out, "{}", format!("{groups}  {:^13}", "Hertz").trim_end());
    let mut header = format!("{:<4} {:>6}", "var", "km/h");
    for _ in COMPARED {
        let _ = write!(header, " {:>8} {:>7} {:>6}", "linear", "Hertz", "Δ %");
    }
    let _ = writeln!(out, "{header}  {:>6} {:>6}", "off s", "lifts");
    for r in rows {
        let mut line = format!("{:<4} {:>6}", &r.variant.name()[..3], r.speed);
        for ((l, h), d) in r.linear.iter().zip(r.hertz).zip(r.differences()) {
            let _ = write!(line, " {l:>8.3} {h:>7.3} {:>+6.1}", d * 100.0);
        }
        let _ = writeln!(out, "{line}  {:>6.3} {:>6.0}", r.off_rail_s, r.lifts);
    }
    let _ = writeln!(
        out,
        "(Δ %: (Hertz − linear)/linear; unload: the largest wheel unloading; off s: the longest time \
         a wheel spends off the rail over the record; lifts: those of all eight wheels)"
    );
}

/// Where the wheels lift, where the two answers part, and the largest difference.
fn summary(out: &mut String, rows: &[Row], linear: &StudyResult) {
    let lifts: Vec<String> = Variant::ALL
        .iter()
        .map(|&v| {
            let from = first_lift(rows, v)
                .map_or("at no studied speed".into(), |s| format!("from {s} km/h"));
            let named = speeds(lift_speeds(linear, v));
            format!(
                "{from} on the {} car (the linear result's linear_limits: {named})",
                v.name()
            )
        })
        .collect();
    let part = |t: f64| {
        parting_speed(rows, t).map_or("at no studied speed".to_string(), |s| {
            format!("from {s} km/h")
        })
    };
    let _ = writeln!(
        out,
        "\nWith Hertz contact the wheels leave the rail {}. Taking a difference above {:.0} % in \
         C1, z''1, kdb or the unloading as the two answers parting, they part {} (above {:.0} %: {}).",
        lifts.join(" and "),
        PART * 100.0,
        part(PART),
        VISIBLE * 100.0,
        part(VISIBLE)
    );
    if let Some(r) = rows
        .iter()
        .max_by(|a, b| a.largest().1.abs().total_cmp(&b.largest().1.abs()))
    {
        let (k, d) = r.largest();
        let _ = writeln!(
            out,
            "The largest difference is {:+.1} % ({}, {}, {} km/h).",
            d * 100.0,
            COMPARED[k].0,
            r.variant.name(),
            r.speed
        );
    }
}

/// The speeds where the linear result says the variant's wheel would lift.
fn lift_speeds(linear: &StudyResult, v: Variant) -> &[f64] {
    linear
        .linear_limits
        .get(&v)
        .and_then(|b| b.iter().find(|b| b.indicator == "wheel_unloading"))
        .map_or(&[], |b| &b.speeds_kmh)
}

/// "60–100 km/h" or "60 km/h" for an ascending list of speeds.
fn speeds(s: &[f64]) -> String {
    match (s.first(), s.last()) {
        (Some(a), Some(b)) if a != b => format!("{a}–{b} km/h"),
        (Some(a), _) => format!("{a} km/h"),
        _ => "no speed".into(),
    }
}

/// The lowest speed at which a Hertz wheel of the variant leaves the rail.
fn first_lift(rows: &[Row], v: Variant) -> Option<f64> {
    rows.iter()
        .filter(|r| r.variant == v && r.lifts > 0.0)
        .map(|r| r.speed)
        .min_by(f64::total_cmp)
}

/// The lowest speed at which, for either variant, a compared indicator differs by more than
/// `threshold`.
fn parting_speed(rows: &[Row], threshold: f64) -> Option<f64> {
    rows.iter()
        .filter(|r| r.largest().1.abs() > threshold || r.largest().1.is_nan())
        .map(|r| r.speed)
        .min_by(f64::total_cmp)
}

/// At the lowest speed the two cars agree: the largest difference of C1, z''1 and k_db
/// over both variants.
fn agreement_check(rows: &[Row]) -> Check {
    let lowest = rows.iter().map(|r| r.speed).fold(f64::INFINITY, f64::min);
    let figure = rows
        .iter()
        .filter(|r| r.speed == lowest)
        // The ride indicators: the wheel unloading is not compared here, for the series
        // contact transmits less of the track's fast force than the lumped support's damper
        // (docs/validation.md says by how much).
        .flat_map(|r| {
            let ride = COMPARED.iter().map(|(name, _)| *name != "wheel_unloading");
            r.differences()
                .into_iter()
                .zip(ride)
                .filter(|(_, ride)| *ride)
                .map(|(d, _)| d)
        })
        .map(f64::abs)
        .fold(
            0.0,
            |a: f64, b| if b.is_nan() { f64::INFINITY } else { a.max(b) },
        );
    Check::new(
        "nl.5",
        format!("Hertz vs linear contact at {lowest} km/h: largest difference of C1, z''1, kdb"),
        figure,
        AGREE,
    )
}

/// The Hertz wheels leave the rail at exactly the speeds the linear result's `linear_limits`
/// names: the studied (variant, speed) pairs where the two disagree.
fn lift_check(rows: &[Row], linear: &StudyResult) -> Check {
    let disagree = rows
        .iter()
        .filter(|r| lift_speeds(linear, r.variant).contains(&r.speed) != (r.lifts > 0.0))
        .count();
    Check::new(
        "nl.5",
        "Hertz wheels lift where linear_limits says a linear wheel would: speeds that disagree",
        disagree as f64,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(variant: Variant, speed: f64, c1_hertz: f64, lifts: f64) -> Row {
        Row {
            variant,
            speed,
            linear: [2.0, 1.0, 1.0, 1.0],
            hertz: [c1_hertz, 1.0, 1.0, 1.0],
            off_rail_s: 0.0,
            lifts,
        }
    }

    #[test]
    fn the_answers_part_at_the_lowest_speed_past_the_threshold() {
        let rows = [
            row(Variant::Spring, 40.0, 2.0, 0.0),
            row(Variant::Spring, 60.0, 2.06, 3.0),
            row(Variant::Electromechanical, 50.0, 2.12, 0.0),
            row(Variant::Electromechanical, 70.0, 2.3, 5.0),
        ];
        assert_eq!(rows[1].largest(), (0, 2.06 / 2.0 - 1.0));
        assert_eq!(parting_speed(&rows, 0.05), Some(50.0));
        assert_eq!(parting_speed(&rows, 0.10), Some(70.0));
        assert_eq!(parting_speed(&rows, 0.2), None);
        assert_eq!(first_lift(&rows, Variant::Spring), Some(60.0));
        assert_eq!(first_lift(&rows, Variant::Electromechanical), Some(70.0));
    }

    #[test]
    fn agreement_is_judged_at_the_lowest_speed_and_fails_past_its_tolerance() {
        let close = [
            row(Variant::Spring, 40.0, 2.01, 0.0),
            row(Variant::Spring, 60.0, 3.0, 1.0),
        ];
        let c = agreement_check(&close);
        assert!(c.pass && (c.figure - 0.005).abs() < 1e-12, "{c}");
        let far = [row(Variant::Spring, 40.0, 2.1, 0.0)];
        assert!(!agreement_check(&far).pass);
        let missing = [row(Variant::Spring, 40.0, f64::NAN, 0.0)];
        assert!(!agreement_check(&missing).pass);
    }

    #[test]
    fn speed_lists_read_as_ranges() {
        assert_eq!(speeds(&[60.0, 70.0, 100.0]), "60–100 km/h");
        assert_eq!(speeds(&[60.0]), "60 km/h");
        assert_eq!(speeds(&[]), "no speed");
    }
}
