//! The charts that compare the variants at one speed (docs/results.md), taken from the study's
//! request and result and nothing else, so tests compare them with the results number for
//! number:
//!
//! - `trade-off`: the harvested power `power_total` (0 for the spring car, which harvests
//!   nothing) against a ride indicator (default `en12299_awz1`), one point per variant, or per
//!   variant and case of a sweep; the non-dominated points (no other has more power and a
//!   smoother ride) joined by a line: the chart a designer picks a law from.
//! - `comfort`: the continuous comfort C_Cz(t) above pivot 1 of each variant, from the first
//!   realization (every variant runs on its rails, so the curves are one ride).
//!
//! Both are drawn at the design speed when it is studied, else at the studied speed nearest it
//! (the higher of two as near: the more demanding), and the title says which; `speed_kmh`
//! asks for another speed with results.

use super::applies::StudyKind;
use super::design_plots::{ChartQuery, short_names, swept_paths};
use super::plots::{
    Draw, PlotData, PlotError, PointLabel, Series, at_speed, axis_label, curve_label, same_speed,
    short, spectra_speed,
};
use crate::sim::car::vehicle::Variant;
use crate::sim::indicators::block_samples;
use crate::sim::indicators::registry::{self, EN12299_WINDOWED, Family, INDICATORS};
use crate::sim::study::Method;
use crate::sim::{PieceResult, StudyRequest, StudyResult};

/// The charts of this module, in the order the report shows them.
pub const COMPARE_PLOT_NAMES: [&str; 2] = ["trade-off", "comfort"];

/// The ride indicator of the trade-off chart unless `indicator` names another.
pub const DEFAULT_RIDE: &str = "en12299_awz1";

/// The families whose indicators measure the ride (the smaller the better) and may stand on
/// the trade-off's y axis: the dynamic coefficients and the coupler are the track's and the
/// train's concern, not the passenger's.
const RIDE_FAMILIES: [Family; 5] = [
    Family::Smoothness,
    Family::Sperling,
    Family::Iso2631,
    Family::En12299,
    Family::Acceleration,
];

/// Beyond this many points only those on the front are labelled (the legend names the
/// variants; a label at each point of a large sweep would hide the points).
const LABELLED_POINTS: usize = 24;

/// Why chart `name` of this module does not apply to a study of `kind`, or `None` when it
/// does. The trade-off: several variants, or a sweep (each case a point); one variant alone
/// has nothing to trade. The comfort: a plain study by the time method with a record of one
/// 5 s window or more (the spectral method has no time history; a sweep would draw a curve per
/// case and variant, which its trade-off chart sums up).
pub fn why_not(request: &StudyRequest, kind: StudyKind, name: &str) -> Option<String> {
    let variants = request.variants.len() + request.control_laws.len();
    let why = match (name, kind) {
        (_, StudyKind::Optimize | StudyKind::Calibrate) => format!(
            "it compares the variants of a plain study or a sweep, and this study is {}",
            kind.phrase()
        ),
        ("trade-off", StudyKind::Plain) if variants < 2 => "it compares variants, and this \
             study has one alone, which has nothing to trade (`variants`, `control_laws`)"
            .to_string(),
        ("trade-off", _) => return None,
        (_, StudyKind::Sweep { .. }) => "it is drawn for a plain study, and this study is a \
             sweep (its `trade-off` chart sums up the cases)"
            .to_string(),
        _ if request.method != Method::Time => "it draws a time history, which the spectral \
             method does not compute (`method`)"
            .to_string(),
        _ if !has_time_history(request) => "it needs a record of one 5 s window or more, and \
             this study's is shorter (`samples`)"
            .to_string(),
        _ => return None,
    };
    Some(why)
}

/// Whether the pieces hold C_Cz(t): the time method and at least one whole 5 s window.
fn has_time_history(request: &StudyRequest) -> bool {
    request.method == Method::Time && request.samples >= block_samples(request.dt_s)
}

/// The speed a chart is drawn at, and how its title says so.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ChartSpeed {
    pub(super) kmh: f64,
    pub(super) phrase: String,
}

/// The speed asked for (one with results), else the design speed or the studied speed nearest
/// (of a route study, its pieces' top speed).
pub(super) fn chart_speed(
    request: &StudyRequest,
    result: &StudyResult,
    asked: Option<f64>,
) -> Result<ChartSpeed, PlotError> {
    if let Some(v) = asked {
        spectra_speed(result, Some(v))?;
        return Ok(ChartSpeed {
            kmh: v,
            phrase: format!("at {} km/h", short(v)),
        });
    }
    let design = request.design_speed_kmh;
    // A route's pieces run its whole profile, each filed at the route's top speed (a study
    // with a route has no `speeds_kmh`).
    if request.route.is_some()
        && let Some(piece) = result.pieces.first()
    {
        return Ok(ChartSpeed {
            kmh: piece.speed_kmh,
            phrase: format!("over the route (top speed {} km/h)", short(piece.speed_kmh)),
        });
    }
    let distance = |v: f64| (v - design).abs();
    let nearest = request
        .speeds_kmh
        .iter()
        .copied()
        .min_by(|a, b| distance(*a).total_cmp(&distance(*b)).then(b.total_cmp(a)))
        .unwrap_or(design);
    let phrase = if same_speed(nearest, design) {
        format!("at {} km/h (design speed)", short(nearest))
    } else {
        format!(
            "at {} km/h (nearest the design speed {} km/h)",
            short(nearest),
            short(design)
        )
    };
    Ok(ChartSpeed {
        kmh: nearest,
        phrase,
    })
}

/// The ride indicators a study's pieces report: the windowed EN 12299 terms need the time
/// history of [`has_time_history`].
fn ride_indicators(request: &StudyRequest) -> Vec<&'static str> {
    INDICATORS
        .iter()
        .filter(|i| RIDE_FAMILIES.contains(&i.family))
        .map(|i| i.name)
        .filter(|n| has_time_history(request) || !EN12299_WINDOWED.contains(n))
        .collect()
}

fn ride_of(request: &StudyRequest, asked: Option<&str>) -> Result<&'static str, PlotError> {
    let known = ride_indicators(request);
    let name = asked.unwrap_or(DEFAULT_RIDE);
    known
        .iter()
        .find(|k| **k == name)
        .copied()
        .ok_or_else(|| PlotError::NotARide {
            asked: name.to_string(),
            rides: known.iter().map(|k| k.to_string()).collect(),
        })
}

/// The indices of the non-dominated points, ascending in x: those no other point beats,
/// with at least as much power (x) and at most as rough a ride (y), better in one. Points
/// that are not finite are never on the front.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let beats =
        |q: &(f64, f64), p: &(f64, f64)| q.0 >= p.0 && q.1 <= p.1 && (q.0 > p.0 || q.1 < p.1);
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| finite(&points[i]))
        .filter(|&i| {
            !points
                .iter()
                .filter(|q| finite(q))
                .any(|q| beats(q, &points[i]))
        })
        .collect();
    front.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0).then(a.cmp(&b)));
    front
}

/// One point of the trade-off: a piece's harvested power and ride.
#[derive(Clone, Debug, PartialEq)]
struct TradePoint {
    variant: Variant,
    x: f64,
    y: f64,
    label: String,
}

/// The harvested power of a piece: `power_total`, 0 for the spring car.
fn power_of(piece: &PieceResult) -> Option<f64> {
    match piece.variant.has_absorbers() {
        true => Some(piece.indicators.get(registry::POWER_TOTAL)?.value),
        false => Some(0.0),
    }
}

/// The points of the pieces at the chart's speed, in variant (then case) order. A variant
/// whose cases all give one point (a sweep of another variant's law) is that one point,
/// labelled by its name; else each point is labelled by its case's swept values.
fn trade_points(
    request: &StudyRequest,
    result: &StudyResult,
    ride: &str,
    kmh: f64,
) -> Vec<TradePoint> {
    let paths = swept_paths(request);
    let names = short_names(&paths);
    let case_label = |p: &PieceResult| {
        let values: Vec<String> = paths
            .iter()
            .zip(&names)
            .filter_map(|(path, name)| {
                let v = p.parameters.as_ref()?.get(path)?.as_f64()?;
                Some(format!("{name} = {}", short(v)))
            })
            .collect();
        match values.is_empty() {
            true => p.variant.name().to_string(),
            false => format!("{}, {}", p.variant.name(), values.join(", ")),
        }
    };
    let mut out: Vec<TradePoint> = Vec::new();
    let pieces = at_speed(result, Some(kmh));
    let mut variants: Vec<Variant> = pieces.iter().map(|p| p.variant).collect();
    variants.dedup();
    for variant in variants {
        let mut mine: Vec<TradePoint> = pieces
            .iter()
            .filter(|p| p.variant == variant)
            .filter_map(|p| {
                Some(TradePoint {
                    variant,
                    x: power_of(p)?,
                    y: p.indicators.get(ride)?.value,
                    label: case_label(p),
                })
            })
            .collect();
        if mine
            .windows(2)
            .all(|w| (w[0].x, w[0].y) == (w[1].x, w[1].y))
        {
            mine.truncate(1);
            mine.iter_mut()
                .for_each(|p| p.label = variant.name().to_string());
        }
        out.extend(mine);
    }
    out
}

/// The `trade-off` chart (see the module's documentation).
pub fn trade_off(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<PlotData, PlotError> {
    let ride = ride_of(request, query.indicator.as_deref())?;
    let at = chart_speed(request, result, query.speed_kmh)?;
    let points = trade_points(request, result, ride, at.kmh);
    let xy: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.y)).collect();
    let front = pareto_front(&xy);
    let mut series: Vec<Series> = Vec::new();
    for p in &points {
        match series.iter_mut().find(|s| s.variant == Some(p.variant)) {
            Some(s) => s.points.push((p.x, p.y)),
            None => series.push(Series {
                label: curve_label(p.variant),
                variant: Some(p.variant),
                draw: Draw::Points,
                points: vec![(p.x, p.y)],
            }),
        }
    }
    if !front.is_empty() {
        series.push(Series {
            label: "non-dominated (Pareto front)".into(),
            variant: None,
            draw: Draw::Line,
            points: front.iter().map(|&i| xy[i]).collect(),
        });
    }
    let labels = points
        .iter()
        .enumerate()
        .filter(|(i, _)| points.len() <= LABELLED_POINTS || front.contains(i))
        .map(|(_, p)| PointLabel {
            x: p.x,
            y: p.y,
            text: p.label.clone(),
        })
        .collect();
    let unit = registry::find(ride).map(|i| i.unit);
    Ok(PlotData {
        name: "trade-off".into(),
        title: format!("Harvested power against {ride} {}", at.phrase),
        x_label: "harvested power (power_total), W".into(),
        y_label: axis_label(ride, unit),
        log_log: false,
        series,
        limit: None,
        labels,
    })
}

/// The `comfort` chart (see the module's documentation).
pub fn comfort(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<PlotData, PlotError> {
    let at = chart_speed(request, result, query.speed_kmh)?;
    let series = at_speed(result, Some(at.kmh))
        .into_iter()
        .filter_map(|p| {
            let cc = p.details.en12299.as_ref()?.continuous_comfort.as_ref()?;
            Some(Series {
                label: curve_label(p.variant),
                variant: Some(p.variant),
                draw: Draw::Line,
                points: cc.times().zip(cc.cc_z1.iter().copied()).collect(),
            })
        })
        .collect();
    Ok(PlotData {
        name: "comfort".into(),
        title: format!("Continuous comfort, pivot 1, {}", at.phrase),
        x_label: "time after the warm-up t, s (first realization)".into(),
        y_label: "C_Cz(t), m/s²".into(),
        log_log: false,
        series,
        limit: None,
        labels: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::design_plots::tests::run;
    use crate::sim::{assemble, parse_study};
    use serde_json::json;

    /// Spring, electromechanical and a skyhook law at 80 km/h, the design speed; a 6 s
    /// record (one 5 s window and two more values of C_Cz), one realization.
    fn three_variants() -> &'static (StudyRequest, StudyResult) {
        static R: std::sync::OnceLock<(StudyRequest, StudyResult)> = std::sync::OnceLock::new();
        R.get_or_init(|| {
            run(
                json!({"speeds_kmh": [80], "design_speed_kmh": 80, "samples": 6000,
                "warmup_s": 1, "realizations": 1,
                "control_laws": [{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
                    "r_min_ohm": 1, "r_max_ohm": 2000}]}),
            )
        })
    }

    fn query(indicator: Option<&str>, speed_kmh: Option<f64>) -> ChartQuery {
        ChartQuery {
            indicator: indicator.map(String::from),
            speed_kmh,
            ..Default::default()
        }
    }

    /// Does `q` beat `p`: as much power or more, as smooth or smoother, better in one?
    fn beats(q: (f64, f64), p: (f64, f64)) -> bool {
        q.0 >= p.0 && q.1 <= p.1 && (q.0 > p.0 || q.1 < p.1)
    }

    #[test]
    fn the_front_is_the_non_dominated_set() {
        let points = [
            (0.0, 1.0),      // 0: beaten by 1 (more power, smoother)
            (100.0, 0.9),    // 1
            (150.0, 1.1),    // 2
            (120.0, 1.2),    // 3: beaten by 2
            (80.0, 0.7),     // 4: the smoothest
            (100.0, 0.9),    // 5: equal to 1, and neither beats the other
            (f64::NAN, 0.1), // 6: not a point
            (200.0, 2.0),    // 7: the most power
            (200.0, 2.5),    // 8: beaten by 7 (as much power, rougher)
            (60.0, 0.7),     // 9: beaten by 4 (less power, as smooth)
        ];
        let front = pareto_front(&points);
        assert_eq!(front, [4, 1, 5, 2, 7]);
        // The same by the definition, point by point.
        for (i, &p) in points.iter().enumerate() {
            let beaten = points.iter().any(|&q| beats(q, p));
            let on = front.contains(&i);
            assert_eq!(on, !beaten && p.0.is_finite(), "point {i}");
        }
        assert!(pareto_front(&[]).is_empty());
        assert_eq!(pareto_front(&[(3.0, 4.0)]), [0]);
    }

    #[test]
    fn the_trade_off_points_are_the_results() {
        let (request, result) = three_variants();
        for ride in ["en12299_awz1", "C1"] {
            let indicator = (ride != DEFAULT_RIDE).then_some(ride);
            let plot = trade_off(request, result, &query(indicator, None)).unwrap();
            assert_eq!(
                plot.title,
                format!("Harvested power against {ride} at 80 km/h (design speed)")
            );
            let labels: Vec<&str> = plot.series.iter().map(|s| s.label.as_str()).collect();
            assert_eq!(
                labels,
                [
                    "spring (1)",
                    "electromechanical (2)",
                    "sky (controlled)",
                    "non-dominated (Pareto front)"
                ]
            );
            let mut all = Vec::new();
            for series in &plot.series[..3] {
                let variant = series.variant.unwrap();
                let piece = result.pieces.iter().find(|p| p.variant == variant).unwrap();
                let power = match variant {
                    Variant::Spring => 0.0,
                    _ => piece.indicators["power_total"].value,
                };
                assert_eq!(
                    series.points,
                    [(power, piece.indicators[ride].value)],
                    "{ride}"
                );
                assert_eq!(series.draw, Draw::Points);
                all.push(series.points[0]);
            }
            assert!(all[1].0 > 0.0 && all[2].0 > 0.0, "the absorbers harvest");
            let front: Vec<(f64, f64)> = pareto_front(&all).iter().map(|&i| all[i]).collect();
            assert_eq!(plot.series[3].points, front);
            let texts: Vec<(&str, (f64, f64))> = plot
                .labels
                .iter()
                .map(|l| (l.text.as_str(), (l.x, l.y)))
                .collect();
            assert_eq!(
                texts,
                [
                    ("spring", all[0]),
                    ("electromechanical", all[1]),
                    ("sky", all[2])
                ]
            );
            assert_eq!(plot.x_label, "harvested power (power_total), W");
        }
        let plot = trade_off(request, result, &ChartQuery::default()).unwrap();
        assert_eq!(plot.y_label, "en12299_awz1, m/s²");
    }

    #[test]
    fn the_comfort_curves_are_the_series_of_the_results() {
        let (request, result) = three_variants();
        let plot = comfort(request, result, &ChartQuery::default()).unwrap();
        assert_eq!(plot.series.len(), 3);
        assert_eq!(
            plot.title,
            "Continuous comfort, pivot 1, at 80 km/h (design speed)"
        );
        for (series, piece) in plot.series.iter().zip(&result.pieces) {
            assert_eq!(series.variant, Some(piece.variant));
            assert_eq!(series.label, curve_label(piece.variant));
            let cc = piece
                .details
                .en12299
                .as_ref()
                .unwrap()
                .continuous_comfort
                .as_ref()
                .unwrap();
            // 6 s of record: the windows ending at 5, 5.5 and 6 s.
            let times: Vec<f64> = series.points.iter().map(|p| p.0).collect();
            assert_eq!(times, [5.0, 5.5, 6.0]);
            let values: Vec<f64> = series.points.iter().map(|p| p.1).collect();
            assert_eq!(values, cc.cc_z1);
            assert_eq!(series.draw, Draw::Line);
        }
    }

    #[test]
    fn the_design_speed_or_the_nearest_studied_one() {
        let study = |design: f64| {
            let doc = json!({"speeds_kmh": [60, 100], "design_speed_kmh": design});
            let study = parse_study(doc.to_string().as_bytes()).unwrap();
            (study.request().clone(), assemble(&study, &[]))
        };
        let (request, result) = study(80.0);
        let at = chart_speed(&request, &result, None).unwrap();
        assert_eq!(at.kmh, 100.0, "of two as near, the higher");
        assert_eq!(at.phrase, "at 100 km/h (nearest the design speed 80 km/h)");
        let (request, result) = study(65.0);
        assert_eq!(chart_speed(&request, &result, None).unwrap().kmh, 60.0);
        let (request, result) = study(60.0);
        let at = chart_speed(&request, &result, None).unwrap();
        assert_eq!(at.phrase, "at 60 km/h (design speed)");
        // No piece yet: the chart is empty, the speed still the design speed's.
        let plot = trade_off(&request, &result, &ChartQuery::default()).unwrap();
        assert!(plot.series.is_empty() && plot.labels.is_empty());
        assert!(matches!(
            chart_speed(&request, &result, Some(60.0)),
            Err(PlotError::NoSuchSpeed { .. })
        ));
    }

    #[test]
    fn another_speed_with_results_can_be_asked_for() {
        let (request, result) = three_variants();
        let at = chart_speed(request, result, Some(80.0)).unwrap();
        assert_eq!(at.phrase, "at 80 km/h");
        assert!(matches!(
            chart_speed(request, result, Some(70.0)),
            Err(PlotError::NoSuchSpeed { asked: 70.0, .. })
        ));
    }

    #[test]
    fn the_ride_is_a_ride_indicator_the_method_gives() {
        let (request, _) = three_variants();
        assert_eq!(ride_of(request, None), Ok("en12299_awz1"));
        assert_eq!(
            ride_of(request, Some("en12299_nmv_z1")),
            Ok("en12299_nmv_z1")
        );
        let err = ride_of(request, Some("kdc1")).unwrap_err();
        let PlotError::NotARide { asked, rides } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(asked, "kdc1");
        assert_eq!(rides[..4], ["C1", "C2", "zdd1", "zdd2"]);
        assert_eq!(rides.len(), 14, "{rides:?}");
        assert!(
            !rides
                .iter()
                .any(|r| r.starts_with("power") || r.starts_with("kd"))
        );
        let spectral = parse_study(br#"{"method": "spectral"}"#).unwrap();
        let Err(PlotError::NotARide { rides, .. }) =
            ride_of(spectral.request(), Some("en12299_cc_z1_max"))
        else {
            panic!("the spectral method has no windowed terms")
        };
        assert_eq!(rides.len(), 10, "{rides:?}");
    }

    #[test]
    fn a_sweep_gives_a_point_per_case_labelled_by_its_values() {
        let (request, result) = run(json!({"speeds_kmh": [80], "design_speed_kmh": 80,
            "method": "spectral",
            "sweep": {"parameters": [{"path": "variants.electromechanical.r_n", "values": [30, 270]}]}}));
        let plot = trade_off(&request, &result, &query(Some("C1"), None)).unwrap();
        let texts: Vec<&str> = plot.labels.iter().map(|l| l.text.as_str()).collect();
        // The spring car is the same in both cases: one point.
        assert_eq!(
            texts,
            [
                "spring",
                "electromechanical, r_n = 30",
                "electromechanical, r_n = 270"
            ]
        );
        let em: Vec<(f64, f64)> = result
            .pieces
            .iter()
            .filter(|p| p.variant == Variant::Electromechanical)
            .map(|p| (p.indicators["power_total"].value, p.indicators["C1"].value))
            .collect();
        assert_eq!(plot.series[1].points, em);
        assert_eq!(plot.series[0].points.len(), 1);
    }

    #[test]
    fn which_charts_apply() {
        let names = |doc: serde_json::Value| {
            let study = parse_study(doc.to_string().as_bytes()).unwrap();
            let all = crate::report::applicable(study.request());
            all.into_iter()
                .filter(|name| COMPARE_PLOT_NAMES.contains(name))
                .collect::<Vec<_>>()
        };
        assert_eq!(names(json!({})), ["trade-off", "comfort"]);
        assert_eq!(names(json!({"variants": ["spring"]})), ["comfort"]);
        assert_eq!(names(json!({"method": "spectral"})), ["trade-off"]);
        assert_eq!(
            names(json!({"samples": 4096})),
            ["trade-off"],
            "a 4 s record"
        );
        let sweep = json!({"variants": ["electromechanical"], "method": "spectral",
            "sweep": {"parameters": [{"path": "variants.electromechanical.r_n", "values": [30, 270]}]}});
        assert_eq!(names(sweep), ["trade-off"]);
        let optimize = json!({"speeds_kmh": [60],
            "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400}],
                "objective": {"maximize": "power_total"}}});
        assert!(names(optimize).is_empty());
    }
}
