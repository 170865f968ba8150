//! Which charts apply to a study, in the order the report shows them, and why another does
//! not: one rule per chart, so that the charts listed, the charts drawn and the 404 of a chart
//! that does not apply (which says why) cannot disagree.
//!
//! A sweep's cases are different cars and a design study's pieces are its starts: the charts
//! against speed would mix them, so they apply to plain studies only; the track is the same
//! for every case of a sweep. The comparison of the variants at the design speed
//! ([`compare_plots`]) applies to plain studies and sweeps, as far as its conditions hold, and
//! a nonlinear car's charts ([`nonlinear_plots`]) to a plain study of such a car, and the
//! run along the line ([`route_plots`]) to a plain route study.

use super::plots::PLOT_NAMES;
use super::{compare_plots, nonlinear_plots, route_plots};
use crate::sim::StudyRequest;

/// The kind of study, which decides the charts that apply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StudyKind {
    Plain,
    Sweep { parameters: usize },
    Optimize,
    Calibrate,
}

impl StudyKind {
    /// What a study of this kind is, in words (`a sweep`).
    pub fn phrase(self) -> &'static str {
        match self {
            StudyKind::Plain => "a plain study",
            StudyKind::Sweep { .. } => "a sweep",
            StudyKind::Optimize => "an optimisation",
            StudyKind::Calibrate => "a calibration",
        }
    }
}

pub fn kind_of(request: &StudyRequest) -> StudyKind {
    if let Some(sweep) = &request.sweep {
        StudyKind::Sweep {
            parameters: sweep.parameters.len(),
        }
    } else if request.optimize.is_some() {
        StudyKind::Optimize
    } else if request.calibrate.is_some() {
        StudyKind::Calibrate
    } else {
        StudyKind::Plain
    }
}

/// Every chart in the order the report shows those that apply: a sweep's own before the
/// track's, the charts against speed, the comparison of the variants, the nonlinear car's,
/// and a calibration's residuals before its trace.
const REPORT_ORDER: [&str; 18] = [
    "sweep",
    "heatmap",
    PLOT_NAMES[0],
    PLOT_NAMES[1],
    PLOT_NAMES[2],
    PLOT_NAMES[3],
    PLOT_NAMES[4],
    PLOT_NAMES[5],
    PLOT_NAMES[6],
    PLOT_NAMES[7],
    compare_plots::COMPARE_PLOT_NAMES[0],
    compare_plots::COMPARE_PLOT_NAMES[1],
    nonlinear_plots::NONLINEAR_PLOT_NAMES[0],
    nonlinear_plots::NONLINEAR_PLOT_NAMES[1],
    route_plots::ROUTE_PLOT_NAMES[0],
    route_plots::ROUTE_PLOT_NAMES[1],
    "residuals",
    "trace",
];

/// The charts that apply to a study, in report order.
pub fn applicable(request: &StudyRequest) -> Vec<&'static str> {
    REPORT_ORDER
        .into_iter()
        .filter(|name| why_not(request, name).is_none())
        .collect()
}

/// Why chart `name` (a name the plot route knows) does not apply to the study, as words that
/// follow "does not apply to this study:", or `None` when it applies.
pub fn why_not(request: &StudyRequest, name: &str) -> Option<String> {
    let kind = kind_of(request);
    if compare_plots::COMPARE_PLOT_NAMES.contains(&name) {
        return compare_plots::why_not(request, kind, name);
    }
    if nonlinear_plots::NONLINEAR_PLOT_NAMES.contains(&name) {
        return nonlinear_plots::why_not(request, kind, name);
    }
    if route_plots::ROUTE_PLOT_NAMES.contains(&name) {
        return route_plots::why_not(request, kind);
    }
    let is = kind.phrase();
    Some(match (name, kind) {
        ("sweep", StudyKind::Sweep { .. })
        | ("heatmap", StudyKind::Sweep { parameters: 2 })
        | ("track-psd", StudyKind::Plain | StudyKind::Sweep { .. })
        | ("trace", StudyKind::Optimize | StudyKind::Calibrate)
        | ("residuals", StudyKind::Calibrate) => return None,
        ("sweep", _) => format!("it draws the cases of a `sweep`, and this study is {is}"),
        ("heatmap", StudyKind::Sweep { parameters: 1 }) => {
            "it draws a sweep of two parameters over their grid, and this study sweeps one"
                .to_string()
        }
        ("heatmap", StudyKind::Sweep { parameters }) => format!(
            "it draws a sweep of two parameters over their grid, and this study sweeps \
             {parameters}"
        ),
        ("heatmap", _) => {
            format!("it draws a sweep of two parameters over their grid, and this study is {is}")
        }
        ("trace", _) => format!(
            "it traces the evaluations of an optimisation or a calibration, and this study is \
             {is}"
        ),
        ("residuals", _) => {
            format!("it draws the residuals of a calibration, and this study is {is}")
        }
        ("track-psd", _) => {
            format!("it is drawn for a plain study or a sweep, and this study is {is}")
        }
        // The charts against speed.
        (_, StudyKind::Plain) => return None,
        (_, StudyKind::Sweep { .. }) => "it is drawn against speed, and the cases of a sweep \
             are different cars, which it would mix (the `sweep` chart draws them)"
            .to_string(),
        (_, _) => format!(
            "it is drawn against speed, and the pieces of {is} are its starts, which it would \
             mix (the `trace` chart draws its evaluations)"
        ),
    })
}

#[cfg(test)]
mod tests {
    use serde_json::{Value, json};

    use super::*;
    use crate::report::all_plot_names;
    use crate::sim::parse_study;

    const RN: &str = "variants.electromechanical.r_n";

    fn request(doc: Value) -> StudyRequest {
        let study = parse_study(doc.to_string().as_bytes()).unwrap();
        study.request().clone()
    }

    /// A study of each kind, and the charts that apply to it in report order.
    fn kinds() -> Vec<(Value, Vec<&'static str>)> {
        let speed_charts = PLOT_NAMES.to_vec();
        vec![
            (
                json!({}),
                [&speed_charts[..], &["trade-off", "comfort"]].concat(),
            ),
            (
                json!({"variants": ["spring"], "method": "spectral"}),
                speed_charts,
            ),
            (
                json!({"sweep": {"parameters": [{"path": RN, "values": [30, 270]}]}}),
                vec!["sweep", "track-psd", "trade-off"],
            ),
            (
                json!({"sweep": {"parameters": [{"path": RN, "values": [30, 270]},
                    {"path": "variants.electromechanical.k_e", "values": [1600, 3400]}]}}),
                vec!["sweep", "heatmap", "track-psd", "trade-off"],
            ),
            (
                json!({"optimize": {"parameters": [{"path": RN, "min": 20, "max": 400}],
                    "objective": {"maximize": "power_total"}}}),
                vec!["trace"],
            ),
            (
                json!({"speeds_kmh": [60],
                    "calibrate": {"parameters": [{"path": RN, "min": 20, "max": 2000}],
                    "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": 46}]}}),
                vec!["residuals", "trace"],
            ),
        ]
    }

    #[test]
    fn the_charts_that_apply_come_in_report_order() {
        for (doc, expected) in kinds() {
            assert_eq!(applicable(&request(doc.clone())), expected, "{doc}");
        }
        let mut ordered = REPORT_ORDER.to_vec();
        ordered.sort_unstable();
        let mut known = all_plot_names();
        known.sort_unstable();
        assert_eq!(ordered, known, "every chart once");
    }

    #[test]
    fn every_chart_that_does_not_apply_says_why() {
        for (doc, expected) in kinds() {
            let request = request(doc.clone());
            for name in all_plot_names() {
                match why_not(&request, name) {
                    None => assert!(expected.contains(&name), "{name} in {doc}"),
                    // Words that follow a colon and close the sentence with a full stop.
                    Some(why) => assert!(
                        !expected.contains(&name) && why.starts_with("it ") && !why.ends_with('.'),
                        "{name} in {doc}: {why}"
                    ),
                }
            }
        }
    }
}
