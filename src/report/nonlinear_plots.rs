//! The charts of a nonlinear car (docs/nonlinear.md §3), from the series its pieces keep
//! (`details.nonlinear_series`, the first realization over the record's first seconds) and
//! nothing else:
//!
//! - `contact-forces`: the contact force of the leading wheelset's wheels (1L, 1R) against
//!   time, each variant; the zero line is the wheel off the rail.
//! - `stops`: the stroke of each group of bump stops (the central sets together, the axle-box
//!   sets together) against time, each variant, with the clearances each way.
//!
//! Each bin of the series is drawn by its least and its greatest value in turn, so the curve
//! covers every sample of the bin: a 2 ms lift reaches the zero line, an impact its peak.
//! Drawn at the design speed, or at the studied speed nearest it, as the trade-off chart.

use super::applies::StudyKind;
use super::compare_plots::chart_speed;
use super::design_plots::ChartQuery;
use super::plots::{Draw, LimitLine, PlotData, PlotError, Series, at_speed, curve_label, short};
use crate::sim::StudyRequest;
use crate::sim::StudyResult;
use crate::sim::car::nonlinear::Stop;
use crate::sim::car::vehicle::VehicleParams;
use crate::sim::indicators::nonlinear_series::{NonlinearSeries, StopSeries};
use crate::sim::study::{Method, vehicle_of};

/// The charts of this module, in the order the report shows them.
pub const NONLINEAR_PLOT_NAMES: [&str; 2] = ["contact-forces", "stops"];

/// The wheels the contact chart shows: the leading wheelset's (the other wheels' series are
/// in the results).
const SHOWN_WHEELS: [&str; 2] = ["1L", "1R"];

const TIME_AXIS: &str = "time after the warm-up t, s (first realization)";

/// Why chart `name` of this module does not apply to the study, or `None` when it does: it
/// applies to a plain study (a sweep would draw a curve per case) by the time method of a car
/// with a contact, or with bump stops.
pub fn why_not(request: &StudyRequest, kind: StudyKind, name: &str) -> Option<String> {
    let element = match name {
        "contact-forces" => "a wheel–rail contact that can lift (`contact.law`)",
        _ => {
            "bump stops (`stops.central` or `stops.primary` with its `k_n_m`; a declared clearance is not integrated)"
        }
    };
    if kind != StudyKind::Plain {
        return Some(format!(
            "it is drawn for a plain study, and this study is {}",
            kind.phrase()
        ));
    }
    let has = |p: &VehicleParams| match name {
        "contact-forces" => p.contact.is_some(),
        _ => p.stops.as_ref().is_some_and(|s| {
            [&s.central, &s.primary]
                .into_iter()
                .flatten()
                .any(Stop::is_integrated)
        }),
    };
    let holds = request.method == Method::Time && vehicle_of(request).is_ok_and(|p| has(&p));
    (!holds).then(|| {
        format!(
            "it needs {element} in the vehicle (docs/nonlinear.md), and this study's car has \
             none (its model is linear)"
        )
    })
}

/// A bin's least and greatest value in turn, at the bin's middle.
fn envelope(series: &NonlinearSeries, low: &[f64], high: &[f64], scale: f64) -> Vec<(f64, f64)> {
    series
        .times()
        .zip(low.iter().zip(high))
        .flat_map(|(t, (&a, &b))| [(t, a * scale), (t, b * scale)])
        .collect()
}

/// The `contact-forces` chart (see the module's documentation).
pub fn contact_forces(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<PlotData, PlotError> {
    let at = chart_speed(request, result, query.speed_kmh)?;
    let mut series = Vec::new();
    for piece in at_speed(result, Some(at.kmh)) {
        let Some(s) = &piece.details.nonlinear_series else {
            continue;
        };
        for wheel in s
            .wheels
            .iter()
            .filter(|w| SHOWN_WHEELS.contains(&w.wheel.as_str()))
        {
            series.push(Series {
                label: format!("{}, {}", wheel.wheel, curve_label(piece.variant)),
                variant: Some(piece.variant),
                draw: Draw::Line,
                points: envelope(s, &wheel.force_min_n, &wheel.force_max_n, 1e-3),
            });
        }
    }
    Ok(PlotData {
        name: "contact-forces".into(),
        title: format!("Wheel–rail contact force, wheelset 1, {}", at.phrase),
        x_label: TIME_AXIS.into(),
        y_label: "contact force Q, kN".into(),
        log_log: false,
        series,
        limit: Some(LimitLine {
            value: 0.0,
            label: "0: the wheel off the rail".into(),
        }),
        labels: Vec::new(),
    })
}

/// The clearances of a group as one line: +up across the series, then −down back.
fn clearance_line(group: &str, s: &NonlinearSeries, stops: &StopSeries) -> Series {
    let end = s.bins as f64 * s.step_s;
    let (up, down) = (stops.clearance_up_m * 1e3, -stops.clearance_down_m * 1e3);
    Series {
        label: format!("{group} clearances +{} / −{} mm", short(up), short(-down)),
        variant: None,
        draw: Draw::Line,
        points: vec![(0.0, up), (end, up), (end, down), (0.0, down)],
    }
}

/// A group of stops' series in a piece's.
type StopsOf = fn(&NonlinearSeries) -> Option<&StopSeries>;

/// The `stops` chart (see the module's documentation).
pub fn stops(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<PlotData, PlotError> {
    let at = chart_speed(request, result, query.speed_kmh)?;
    let pieces = at_speed(result, Some(at.kmh));
    let groups: [(&str, StopsOf); 2] = [
        ("central", |s| s.central_stops.as_ref()),
        ("primary", |s| s.primary_stops.as_ref()),
    ];
    // The clearances after every stroke: drawn last, they stay visible over the bands.
    let (mut series, mut lines) = (Vec::new(), Vec::new());
    for (group, of) in groups {
        let mut line = None;
        for piece in &pieces {
            let Some(s) = &piece.details.nonlinear_series else {
                continue;
            };
            let Some(stops) = of(s) else { continue };
            line.get_or_insert_with(|| clearance_line(group, s, stops));
            series.push(Series {
                label: format!("{group}, {}", curve_label(piece.variant)),
                variant: Some(piece.variant),
                draw: Draw::Line,
                points: envelope(s, &stops.stroke_min_m, &stops.stroke_max_m, 1e3),
            });
        }
        lines.extend(line);
    }
    series.append(&mut lines);
    Ok(PlotData {
        name: "stops".into(),
        title: format!("Stroke against the bump stops, {}", at.phrase),
        x_label: TIME_AXIS.into(),
        y_label: "stroke (extension of the sets), mm".into(),
        log_log: false,
        series,
        limit: None,
        labels: Vec::new(),
    })
}
