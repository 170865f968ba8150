//! The charts of a route study (docs/routes.md): the run along the line, from the series its
//! pieces keep (`details.route.series`, 50 m bins) and nothing else.
//!
//! - `route`: two panels over the distance along the line, the mean speed of each bin above
//!   and the mean harvested power below, a line per variant (and load case, when the study
//!   names several and the chart is not asked for one), the stations marked on both;
//! - `route-comfort`: the same two panels of EN 12299's continuous comfort C_Cz above pivot 1
//!   and pivot 2 (the largest of the 5 s windows ending in each bin), over the bands of N_MV's
//!   comfort classes (6·C_Cz in each class, [`continuous_comfort_bands`]).
//!
//! Each bin's mean is drawn at the bin's middle. The stations are where the interstations
//! start and end, so a given profile's stops are marked as a generated line's stations are.

use serde::Serialize;

use super::applies::StudyKind;
use super::design_plots::ChartQuery;
use super::plots::{Draw, PlotError, Series, curve_label};
use crate::sim::car::vehicle::Variant;
use crate::sim::indicators::{ComfortBand, continuous_comfort_bands};
use crate::sim::piece::result::{RouteDetails, RouteSeries};
use crate::sim::{PieceResult, StudyRequest, StudyResult};

/// The charts of this module.
pub const ROUTE_PLOT_NAMES: [&str; 2] = ["route", "route-comfort"];

/// The two panels of a route chart over one distance axis, with the stations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RouteChart {
    pub name: String,
    pub title: String,
    pub x_label: String,
    /// The stations along the line, m from the first.
    pub stations_m: Vec<f64>,
    /// The line's length, m (the axis ends there).
    pub distance_m: f64,
    /// `route`: each variant's mean speed per bin, km/h; `route-comfort`: its continuous
    /// comfort above pivot 1, m/s².
    pub upper: Panel,
    /// `route`: each variant's mean harvested power per bin, W (variants with absorbers, not
    /// controlled); `route-comfort`: the continuous comfort above pivot 2.
    pub lower: Panel,
    /// The bands shaded behind both panels' lines (`route-comfort`; none for `route`).
    pub bands: Vec<ComfortBand>,
}

/// One panel: its axis label, its lines (points ascending in distance) and what it says
/// when it has none.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Panel {
    pub y_label: String,
    pub series: Vec<Series>,
    pub none: String,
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

/// The chart `name` (one of [`ROUTE_PLOT_NAMES`]) of the load case asked for, or of every one.
pub fn asked(
    result: &StudyResult,
    name: &str,
    query: &ChartQuery,
) -> Result<RouteChart, PlotError> {
    let draw = if name == ROUTE_PLOT_NAMES[0] {
        route_chart
    } else {
        comfort_chart
    };
    let Some(case) = query.load_case.as_deref() else {
        return Ok(draw(result));
    };
    let view = result
        .of_load_case(Some(case))
        .map_err(|known| PlotError::BadLoadCase(case.into(), known))?;
    Ok(draw(&view))
}

/// Each piece with a route's series: its label and its series, and the route of the first.
fn routed(result: &StudyResult) -> (Vec<(String, Variant, &RouteSeries)>, Option<&RouteDetails>) {
    let with_case = result.load_cases.len() > 1;
    let mut first = None;
    let pieces = result
        .pieces
        .iter()
        .filter_map(|piece| {
            let route = piece.details.route.as_ref()?;
            let series = route.series.as_ref()?;
            first.get_or_insert(route);
            Some((label(piece, with_case), piece.variant, series))
        })
        .collect();
    (pieces, first)
}

/// The stations along the line (where its interstations start, and the last's end) and its
/// length, m.
fn stations(route: Option<&RouteDetails>) -> (Vec<f64>, f64) {
    route.map_or((Vec::new(), 0.0), |route| {
        let stops = route.interstations.iter().map(|i| i.from_m);
        let last = route.interstations.last().map(|i| i.to_m);
        (stops.chain(last).collect(), route.distance_m)
    })
}

/// The distance axis both route charts share.
const X_LABEL: &str = "distance along the line x, m (stations marked)";

/// The `route` chart of a route study's result (every piece with a route's series).
pub fn route_chart(result: &StudyResult) -> RouteChart {
    let (pieces, first) = routed(result);
    let (stations_m, end) = stations(first);
    let (mut speed, mut power) = (Vec::new(), Vec::new());
    for (name, variant, s) in &pieces {
        let v = along(&s.from_m, s.bin_m, end, &s.time_s, &s.speed_kmh);
        speed.push(line(name.clone(), *variant, v));
        if let Some(p) = &s.power_w {
            let p = along(&s.from_m, s.bin_m, end, &s.time_s, p);
            power.push(line(name.clone(), *variant, p));
        }
    }
    let none = if pieces.is_empty() {
        NO_RESULTS
    } else {
        "no variant with absorbers harvests power here"
    };
    RouteChart {
        name: ROUTE_PLOT_NAMES[0].into(),
        title: "Speed and harvested power along the line".into(),
        x_label: X_LABEL.into(),
        stations_m,
        distance_m: end,
        upper: Panel {
            y_label: "mean speed, km/h".into(),
            series: speed,
            none: NO_RESULTS.into(),
        },
        lower: Panel {
            y_label: "mean harvested power, W".into(),
            series: power,
            none: none.into(),
        },
        bands: Vec::new(),
    }
}

/// What a panel says before any piece has ended.
const NO_RESULTS: &str = "no results yet";

/// The `route-comfort` chart of a route study's result: each piece's continuous comfort along
/// the line above pivot 1 (upper panel) and pivot 2 (lower), over the classes' bands.
pub fn comfort_chart(result: &StudyResult) -> RouteChart {
    let (pieces, first) = routed(result);
    let (stations_m, end) = stations(first);
    let panel = |pivot: usize| {
        let series = pieces
            .iter()
            .filter_map(|(name, variant, s)| {
                let cc = if pivot == 1 { &s.cc_z1 } else { &s.cc_z2 };
                let values: Vec<f64> = cc.as_ref()?.iter().map(|c| c.unwrap_or(f64::NAN)).collect();
                let points = along(&s.from_m, s.bin_m, end, &s.time_s, &values);
                Some(line(name.clone(), *variant, points))
            })
            .collect();
        let none = match pieces.is_empty() {
            true => NO_RESULTS,
            false => "no continuous comfort: the record is shorter than 5 s",
        };
        Panel {
            y_label: format!("C_Cz above pivot {pivot}, m/s²"),
            series,
            none: none.into(),
        }
    };
    RouteChart {
        name: ROUTE_PLOT_NAMES[1].into(),
        title: "Continuous comfort along the line (EN 12299)".into(),
        x_label: X_LABEL.into(),
        stations_m,
        distance_m: end,
        upper: panel(1),
        lower: panel(2),
        bands: continuous_comfort_bands(),
    }
}
