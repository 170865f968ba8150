//! The chart of a route study (docs/routes.md): the run along the line, from the series its
//! pieces keep (`details.route.series`, 50 m bins) and nothing else.
//!
//! - `route`: two panels over the distance along the line, the mean speed of each bin above
//!   and the mean harvested power below, a line per variant (and load case, when the study
//!   names several and the chart is not asked for one), the stations marked on both.
//!
//! Each bin's mean is drawn at the bin's middle. The stations are where the interstations
//! start and end, so a given profile's stops are marked as a generated line's stations are.

use serde::Serialize;

use super::applies::StudyKind;
use super::design_plots::ChartQuery;
use super::plots::{Draw, PlotError, Series, curve_label};
use crate::sim::car::vehicle::Variant;
use crate::sim::{PieceResult, StudyRequest, StudyResult};

/// The charts of this module.
pub const ROUTE_PLOT_NAMES: [&str; 1] = ["route"];

/// The two panels of the route chart over one distance axis, with the stations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RouteChart {
    pub name: String,
    pub title: String,
    pub x_label: String,
    /// The stations along the line, m from the first.
    pub stations_m: Vec<f64>,
    /// The line's length, m (the axis ends there).
    pub distance_m: f64,
    /// The upper panel: each variant's mean speed per bin, km/h.
    pub speed: Panel,
    /// The lower panel: each variant's mean harvested power per bin, W (variants with
    /// absorbers, not controlled).
    pub power: Panel,
}

/// One panel: its axis label and its lines, points ascending in distance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
}

/// Why the route chart does not apply, or `None` when it does: a plain study with a route.
pub fn why_not(request: &StudyRequest, kind: StudyKind) -> Option<String> {
    if request.route.is_none() {
        return Some(
            "it draws a route study's run along the line, and this study has no `route` \
             (docs/routes.md)"
                .to_string(),
        );
    }
    (kind != StudyKind::Plain).then(|| {
        format!(
            "it is drawn for a plain route study, and this study is {}",
            kind.phrase()
        )
    })
}

/// A piece's label: its variant, and its load case if `with_case` (a chart names it when the
/// study has several; the route section's tables always).
pub(super) fn label(piece: &PieceResult, with_case: bool) -> String {
    match (&piece.load_case, with_case) {
        (Some(case), true) => format!("{}, {case}", curve_label(piece.variant)),
        _ => curve_label(piece.variant),
    }
}

/// Each bin's middle along the line paired with its value; bins the record did not reach
/// (no time in them) are left out.
fn along(from: &[f64], bin: f64, end: f64, time: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    from.iter()
        .zip(time.iter().zip(values))
        .filter(|(_, (t, v))| **t > 0.0 && v.is_finite())
        .map(|(&x, (_, &v))| ((x + (x + bin).min(end)) / 2.0, v))
        .collect()
}

fn line(label: String, variant: Variant, points: Vec<(f64, f64)>) -> Series {
    Series {
        label,
        variant: Some(variant),
        draw: Draw::Line,
        points,
    }
}

/// The `route` chart of the load case asked for, or of every one.
pub fn asked(result: &StudyResult, query: &ChartQuery) -> Result<RouteChart, PlotError> {
    let Some(case) = query.load_case.as_deref() else {
        return Ok(route_chart(result));
    };
    let view = result
        .of_load_case(Some(case))
        .map_err(|known| PlotError::BadLoadCase(case.into(), known))?;
    Ok(route_chart(&view))
}

/// The `route` chart of a route study's result (every piece with a route's series).
pub fn route_chart(result: &StudyResult) -> RouteChart {
    let cases = result.load_cases.len();
    let (mut speed, mut power) = (Vec::new(), Vec::new());
    let mut line_of = None;
    for piece in &result.pieces {
        let Some(route) = &piece.details.route else {
            continue;
        };
        let Some(s) = &route.series else { continue };
        line_of.get_or_insert(route);
        let end = route.distance_m;
        let name = label(piece, cases > 1);
        let v = along(&s.from_m, s.bin_m, end, &s.time_s, &s.speed_kmh);
        speed.push(line(name.clone(), piece.variant, v));
        if let Some(p) = &s.power_w {
            let p = along(&s.from_m, s.bin_m, end, &s.time_s, p);
            power.push(line(name, piece.variant, p));
        }
    }
    let (stations_m, distance_m) = line_of.map_or((Vec::new(), 0.0), |route| {
        let stops = route.interstations.iter().map(|i| i.from_m);
        let last = route.interstations.last().map(|i| i.to_m);
        (stops.chain(last).collect(), route.distance_m)
    });
    RouteChart {
        name: "route".into(),
        title: "Speed and harvested power along the line".into(),
        x_label: "distance along the line x, m (stations marked)".into(),
        stations_m,
        distance_m,
        speed: Panel {
            y_label: "mean speed, km/h".into(),
            series: speed,
        },
        power: Panel {
            y_label: "mean harvested power, W".into(),
            series: power,
        },
    }
}
