//! The first figure of a piece's result that is not a finite number, named by where it sits in
//! the stored JSON (`indicators.C1.value`, `details.wheel_unloading[3]`).
//!
//! JSON has no NaN or infinity: serde_json writes them as `null`, which no read turns back into
//! a number. A worker asks here before it stores a piece, so that the study fails saying where
//! rather than storing a row that no read can parse. The walk visits the figures in the order
//! they are written, so it names the one a reader of the JSON would trip on first. Optional
//! figures (`Option<f64>`: a limit, a margin, a spread, an observed maximum, an objective) are
//! not looked at: one stored as `null` reads back as absent, which is what a reader gets today.

use std::collections::BTreeMap;

use crate::sim::indicators::Checked;
use crate::sim::indicators::measures::ProcessStats;
use crate::sim::indicators::spectra::Spectra;
use crate::sim::piece::result::{DesignRun, PieceDetails, PieceResult, Residual};

impl PieceResult {
    /// The path of the first required figure that is NaN or infinite, if any.
    pub fn first_non_finite(&self) -> Option<String> {
        let At(segments) = piece(self)?;
        let mut path = String::new();
        for segment in segments.iter().rev() {
            match segment {
                Segment::Index(k) => path.push_str(&format!("[{k}]")),
                Segment::Key(key) if path.is_empty() => path.push_str(key),
                Segment::Key(key) => path.push_str(&format!(".{key}")),
            }
        }
        Some(path)
    }
}

/// Where a non-finite figure sits: the path's segments, innermost first (the walk returns
/// outwards, each level adding its own).
struct At(Vec<Segment>);

enum Segment {
    /// A field or a map's key.
    Key(String),
    /// A position in a list.
    Index(usize),
}

fn within(segment: &str, at: Option<At>) -> Option<At> {
    push(Segment::Key(segment.to_string()), at)
}

fn push(segment: Segment, at: Option<At>) -> Option<At> {
    at.map(|At(mut segments)| {
        segments.push(segment);
        At(segments)
    })
}

fn number(x: f64) -> Option<At> {
    (!x.is_finite()).then(|| At(Vec::new()))
}

fn numbers(xs: &[f64]) -> Option<At> {
    items(xs, |&x| number(x))
}

fn items<T>(xs: &[T], first: impl Fn(&T) -> Option<At>) -> Option<At> {
    xs.iter()
        .enumerate()
        .find_map(|(k, x)| push(Segment::Index(k), first(x)))
}

fn entries<T>(map: &BTreeMap<String, T>, first: impl Fn(&T) -> Option<At>) -> Option<At> {
    map.iter().find_map(|(key, x)| within(key, first(x)))
}

fn piece(p: &PieceResult) -> Option<At> {
    within("speed_kmh", number(p.speed_kmh))
        .or_else(|| within("indicators", entries(&p.indicators, indicator)))
        .or_else(|| within("details", details(&p.details)))
        .or_else(|| within("design", p.design.as_deref().and_then(design)))
}

/// An indicator's value (its limit, margin and spread are optional figures).
fn indicator(c: &Checked) -> Option<At> {
    within("value", number(c.value))
}

fn details(d: &PieceDetails) -> Option<At> {
    within("record_s", number(d.record_s))
        .or_else(|| within("processes", entries(&d.processes, process)))
        .or_else(|| within("wheel_unloading", numbers(&d.wheel_unloading)))
        .or_else(|| within("spectra", spectra(&d.spectra)))
}

fn process(p: &ProcessStats) -> Option<At> {
    within("s_q", number(p.s_q))
        .or_else(|| within("f_e_hz", number(p.f_e_hz)))
        .or_else(|| within("expected_max", number(p.expected_max)))
}

fn spectra(s: &Spectra) -> Option<At> {
    within("f_hz", numbers(&s.f_hz))
        .or_else(|| within("floor_psd", items(&s.floor_psd, |psd| numbers(psd))))
        .or_else(|| {
            within(
                "track_generated",
                s.track_generated.as_deref().and_then(numbers),
            )
        })
        .or_else(|| within("track_target", s.track_target.as_deref().and_then(numbers)))
        .or_else(|| within("track_filter", s.track_filter.as_deref().and_then(numbers)))
}

/// A design start: its evaluations hold only optional figures; its best point's pieces and
/// its residuals hold required ones.
fn design(run: &DesignRun) -> Option<At> {
    within("pieces", items(&run.pieces, piece))
        .or_else(|| within("residuals", items(&run.residuals, residual)))
}

fn residual(r: &Residual) -> Option<At> {
    within("speed_kmh", number(r.speed_kmh))
        .or_else(|| within("target", number(r.target)))
        .or_else(|| within("model", number(r.model)))
        .or_else(|| within("relative", number(r.relative)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::piece::result::Evaluation;
    use crate::sim::{Plan, parse_study};

    /// What a test does to a piece that has no non-finite figure.
    type Spoil = Box<dyn Fn(&mut PieceResult)>;

    fn a_piece() -> PieceResult {
        let doc = br#"{"speeds_kmh":[60],"samples":1024,"warmup_s":0.1}"#;
        let plan = Plan::new(parse_study(doc).unwrap());
        plan.run_piece(0).unwrap()
    }

    /// Where a reader of the stored JSON stops: the route the walk replaces.
    fn where_a_reader_trips(p: &PieceResult) -> Option<String> {
        let json = serde_json::to_string(p).unwrap();
        let mut reader = serde_json::Deserializer::from_str(&json);
        serde_path_to_error::deserialize::<_, PieceResult>(&mut reader)
            .err()
            .map(|e| e.path().to_string())
    }

    fn with_design(mut p: PieceResult) -> PieceResult {
        let best = Evaluation {
            start: 0,
            parameters: serde_json::Map::new(),
            objective: Some(f64::NAN),
            violation: None,
            feasible: true,
            error: None,
        };
        p.design = Some(Box::new(DesignRun {
            start: 0,
            evaluations: vec![best.clone()],
            best,
            pieces: vec![p.clone(), p.clone()],
            residuals: vec![Residual {
                indicator: "C1".into(),
                speed_kmh: 60.0,
                target: 2.0,
                model: 2.5,
                relative: 0.25,
            }],
            at_bound: Vec::new(),
        }));
        p
    }

    #[test]
    fn a_finite_piece_has_none() {
        let p = with_design(a_piece());
        assert_eq!(p.first_non_finite(), None);
        assert_eq!(where_a_reader_trips(&p), None);
    }

    #[test]
    fn the_walk_names_the_figure_a_reader_of_the_json_trips_on_first() {
        let base = with_design(a_piece());
        let (first, last) = (base.indicators.keys().next().unwrap().clone(), "zdd1");
        let output = base.details.processes.keys().last().unwrap().clone();
        let spoilt: Vec<(&str, Spoil)> = vec![
            ("speed_kmh", Box::new(|p| p.speed_kmh = f64::NAN)),
            (
                "indicators.C1.value",
                Box::new(|p| {
                    p.indicators.get_mut("C1").unwrap().value = f64::INFINITY;
                    p.indicators.get_mut(last).unwrap().value = f64::NAN;
                }),
            ),
            (
                "first indicator",
                Box::new(move |p| {
                    p.indicators.get_mut(&first).unwrap().value = f64::NEG_INFINITY;
                }),
            ),
            (
                "details.record_s",
                Box::new(|p| p.details.record_s = f64::NAN),
            ),
            (
                "last process",
                Box::new(move |p| {
                    p.details.processes.get_mut(&output).unwrap().expected_max = f64::NAN;
                }),
            ),
            (
                "details.wheel_unloading[3]",
                Box::new(|p| p.details.wheel_unloading[3] = f64::NAN),
            ),
            (
                "details.spectra.floor_psd[1][7]",
                Box::new(|p| {
                    p.details.spectra.floor_psd[1][7] = f64::INFINITY;
                }),
            ),
            (
                "details.spectra.track_filter[0]",
                Box::new(|p| {
                    p.details.spectra.track_filter = Some(vec![f64::NAN]);
                }),
            ),
            (
                "design.pieces[1].details.record_s",
                Box::new(|p| {
                    p.design.as_mut().unwrap().pieces[1].details.record_s = f64::NAN;
                }),
            ),
            (
                "design.residuals[0].relative",
                Box::new(|p| {
                    p.design.as_mut().unwrap().residuals[0].relative = f64::NAN;
                }),
            ),
        ];
        for (what, spoil) in spoilt {
            let mut p = base.clone();
            spoil(&mut p);
            let named = p.first_non_finite();
            assert!(named.is_some(), "{what}: not found");
            assert_eq!(named, where_a_reader_trips(&p), "{what}");
        }
    }

    #[test]
    fn optional_figures_are_not_looked_at() {
        let mut p = a_piece();
        let c1 = p.indicators.get_mut("C1").unwrap();
        c1.margin = Some(f64::NAN);
        c1.max = Some(f64::INFINITY);
        assert_eq!(p.first_non_finite(), None);
        assert_eq!(where_a_reader_trips(&p), None, "null reads back as absent");
    }
}
