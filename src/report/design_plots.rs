//! Plot data of design studies (sweeps, optimisations, calibrations; issue 10 §5), taken from
//! the study's request and result and nothing else, so tests compare them with the results
//! number for number.
//!
//! - `sweep`: an indicator against the first swept parameter with the limit as a line; one
//!   curve per speed (and variant) for a one-parameter sweep; with more parameters one curve
//!   per value of the others (and variant), at one speed.
//! - `heatmap`: a two-parameter sweep, the indicator at one speed and variant over the grid;
//!   cells where a Table 1 limit (the indicators that decide [v]) fails are marked.
//! - `trace`: the objective of every evaluation in order, feasible and infeasible points apart,
//!   and the best feasible value so far.
//! - `residuals`: the relative deviation of every calibration target.

use serde::Serialize;

use super::applies::{applicable, why_not};
use super::plots::{
    Draw, LimitLine, PlotData, PlotError, Series, all_plot_names, axis_label, curve_label, short,
    spectra_speed,
};
use super::{compare_plots, nonlinear_plots};
use crate::sim::car::vehicle::Variant;
use crate::sim::indicators::registry;
use crate::sim::study::design::point::law_path;
use crate::sim::study::design::spec::{Objective, indicator_names};
use crate::sim::{PieceResult, StudyRequest, StudyResult};

/// What the caller may choose of a chart; `None` takes the default.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChartQuery {
    /// The indicator of the sweep charts (default [`default_indicator`]).
    pub indicator: Option<String>,
    /// The speed of the spectra, of the heat map and of a multi-parameter sweep chart.
    pub speed_kmh: Option<f64>,
    /// The variant of the heat map (default electromechanical when the study has it).
    pub variant: Option<Variant>,
    /// The swept path along x of the sweep chart (default the first swept).
    pub parameter: Option<String>,
    /// The load case charted, of a study that names its load cases (default the first).
    pub load_case: Option<String>,
}

/// A chart of any kind.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Chart {
    Lines(PlotData),
    Heat(HeatMap),
    Bars(BarChart),
    Route(super::route_plots::RouteChart),
}

impl Chart {
    pub fn title(&self) -> &str {
        match self {
            Chart::Lines(p) => &p.title,
            Chart::Heat(h) => &h.title,
            Chart::Bars(b) => &b.title,
            Chart::Route(r) => &r.title,
        }
    }
}

/// A colour grid over two swept parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeatMap {
    pub name: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// What the colour shows (indicator and unit).
    pub value_label: String,
    /// The values of the first swept parameter (columns) and of the second (rows), as swept.
    pub x_values: Vec<f64>,
    pub y_values: Vec<f64>,
    /// The cells with a result; a cell not done yet is absent.
    pub cells: Vec<HeatCell>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeatCell {
    /// Indices into `x_values` and `y_values`.
    pub x: usize,
    pub y: usize,
    pub value: f64,
    /// Every indicator that decides [v] within its limit in this cell.
    pub feasible: bool,
}

/// Horizontal bars, one per category.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BarChart {
    pub name: String,
    pub title: String,
    pub value_label: String,
    pub bars: Vec<Bar>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bar {
    pub label: String,
    pub value: f64,
}

/// The indicator the sweep charts show by default: the optimisation objective, else the
/// harvested power when a variant with absorbers is studied, else the smoothness C1.
pub fn default_indicator(request: &StudyRequest) -> String {
    if let Some(o) = &request.optimize {
        return o.objective.indicator().to_string();
    }
    if request.every_variant().iter().any(Variant::has_absorbers) {
        registry::POWER_TOTAL.to_string()
    } else {
        "C1".to_string()
    }
}

/// The chart `name` of a study: unknown names and charts that do not apply are errors that
/// list the known or applicable ones.
pub fn chart(
    request: &StudyRequest,
    result: &StudyResult,
    name: &str,
    query: &ChartQuery,
) -> Result<Chart, PlotError> {
    if !all_plot_names().contains(&name) {
        return Err(PlotError::UnknownPlot(name.to_string()));
    }
    if let Some(reason) = why_not(request, name) {
        return Err(PlotError::NotApplicable {
            plot: name.to_string(),
            applicable: applicable(request).iter().map(|s| s.to_string()).collect(),
            reason,
        });
    }
    // A law's name is a variant only of the study that declares it, whichever the chart.
    if let Some(v @ Variant::Controlled(_)) = query.variant
        && !request.every_variant().contains(&v)
    {
        return Err(PlotError::BadVariant(v, request.every_variant()));
    }
    if super::route_plots::ROUTE_PLOT_NAMES.contains(&name) {
        return super::route_plots::asked(result, name, query).map(Chart::Route);
    }
    // A study of several load cases is charted one case at a time.
    let asked = query.load_case.as_deref();
    let view;
    let result = match (result.load_cases.is_empty(), asked) {
        (true, None | Some("tare")) => result,
        _ => {
            view = result
                .of_load_case(asked)
                .map_err(|known| PlotError::BadLoadCase(asked.unwrap_or_default().into(), known))?;
            &view
        }
    };
    let chart = match name {
        "sweep" => sweep_chart(request, result, query).map(Chart::Lines),
        "heatmap" => heat_map(request, result, query).map(Chart::Heat),
        "trace" => Ok(Chart::Lines(trace(request, result))),
        "residuals" => Ok(Chart::Bars(residuals(result))),
        "trade-off" => compare_plots::trade_off(request, result, query).map(Chart::Lines),
        "comfort" => compare_plots::comfort(request, result, query).map(Chart::Lines),
        "contact-forces" => {
            nonlinear_plots::contact_forces(request, result, query).map(Chart::Lines)
        }
        "stops" => nonlinear_plots::stops(request, result, query).map(Chart::Lines),
        _ => super::plots::plot_data(result, name, query.speed_kmh).map(Chart::Lines),
    }?;
    Ok(match (chart, result.load_cases.first()) {
        (Chart::Lines(mut data), Some(case)) => {
            data.title = format!("{}, load case {}", data.title, case.load_case);
            Chart::Lines(data)
        }
        (chart, _) => chart,
    })
}

/// The indicator asked for (or the default), checked against the study's variants: the
/// variants that report it.
fn indicator_of(
    request: &StudyRequest,
    query: &ChartQuery,
) -> Result<(String, Vec<Variant>), PlotError> {
    let name = query
        .indicator
        .clone()
        .unwrap_or_else(|| default_indicator(request));
    let run = request.every_variant();
    let variants: Vec<Variant> = run
        .iter()
        .copied()
        .filter(|&v| indicator_names(v).contains(&name))
        .collect();
    if variants.is_empty() {
        let mut known: Vec<String> = run.iter().flat_map(|&v| indicator_names(v)).collect();
        known.sort();
        known.dedup();
        return Err(PlotError::BadIndicator {
            asked: name,
            known: known.join(", "),
        });
    }
    Ok((name, variants))
}

/// The swept paths in sweep order.
pub(crate) fn swept_paths(request: &StudyRequest) -> Vec<String> {
    request
        .sweep
        .iter()
        .flat_map(|s| s.parameters.iter().map(|p| p.path.clone()))
        .collect()
}

/// The values of `path` over the cases, in the order swept, without repeats.
fn axis_values(result: &StudyResult, path: &str) -> Vec<f64> {
    let mut values: Vec<f64> = Vec::new();
    for case in &result.cases {
        if let Some(v) = case.parameters.get(path).and_then(|v| v.as_f64())
            && !values.contains(&v)
        {
            values.push(v);
        }
    }
    values
}

fn parameter(piece: &PieceResult, path: &str) -> Option<f64> {
    piece.parameters.as_ref()?.get(path)?.as_f64()
}

/// Short names of the swept paths for labels: the last segment, or the whole path where two
/// paths end alike (`variants.spring.c2`, `variants.electromechanical.c2`).
pub fn short_names(paths: &[String]) -> Vec<String> {
    let last = |p: &str| p.rsplit('.').next().unwrap_or(p).to_string();
    paths
        .iter()
        .map(|p| {
            let mine = last(p);
            let shared = paths.iter().filter(|q| last(q) == mine).count() > 1;
            if shared { p.clone() } else { mine }
        })
        .collect()
}

fn unit_of(result: &StudyResult, indicator: &str) -> Option<String> {
    result
        .pieces
        .iter()
        .find_map(|p| p.indicators.get(indicator))
        .map(|c| c.unit.clone())
        .or_else(|| registry::find(indicator).map(|i| i.unit.to_string()))
}

/// The limit the indicator was checked against (the study's own before any piece).
fn limit_line(result: &StudyResult, indicator: &str) -> Option<LimitLine> {
    let checked = result
        .pieces
        .iter()
        .find_map(|p| p.indicators.get(indicator)?.limit);
    let value = checked.or_else(|| registry::find(indicator)?.limit.of(&result.limits))?;
    Some(LimitLine {
        value,
        label: format!("permissible {indicator} = {}", short(value)),
    })
}

/// (parameter, indicator) of the pieces `keep` selects, ascending in the parameter.
fn sweep_points(
    result: &StudyResult,
    path: &str,
    indicator: &str,
    keep: impl Fn(&PieceResult) -> bool,
) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = result
        .pieces
        .iter()
        .filter(|p| keep(p))
        .filter_map(|p| Some((parameter(p, path)?, p.indicators.get(indicator)?.value)))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

fn sweep_chart(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<PlotData, PlotError> {
    let (indicator, variants) = indicator_of(request, query)?;
    let paths = swept_paths(request);
    let along = x_parameter(&paths, query.parameter.as_deref())?;
    let x = &paths[along];
    let mut title = format!("{indicator} against {}", short_names(&paths)[along]);
    let mut series = Vec::new();
    if paths.len() == 1 {
        series = curves_per_speed(result, &variants, x, &indicator);
    } else if let Some(speed) = spectra_speed(result, query.speed_kmh)? {
        title = format!("{title} at {} km/h", short(speed));
        series = curves_per_held_values(result, &variants, &paths, along, speed, &indicator);
    }
    series.retain(|s| !s.points.is_empty());
    Ok(PlotData {
        name: "sweep".into(),
        title,
        x_label: x.clone(),
        y_label: axis_label(&indicator, unit_of(result, &indicator).as_deref()),
        log_log: false,
        series,
        limit: limit_line(result, &indicator),
        labels: Vec::new(),
    })
}

/// A one-parameter sweep's curves: `indicator` against the swept path `x`, one per variant
/// and speed.
fn curves_per_speed(
    result: &StudyResult,
    variants: &[Variant],
    x: &str,
    indicator: &str,
) -> Vec<Series> {
    let mut series = Vec::new();
    for &variant in variants {
        for speed in super::plots::speeds_with_results(result) {
            let points = sweep_points(result, x, indicator, |p| {
                p.variant == variant && p.speed_kmh == speed
            });
            series.push(Series {
                label: format!("{} km/h {}", short(speed), curve_label(variant)),
                variant: Some(variant),
                draw: Draw::Curve,
                points,
            });
        }
    }
    series
}

/// A sweep of several parameters at one speed: `indicator` against `paths[along]`, one curve
/// per variant and combination of the values of the other parameters, which its label names.
fn curves_per_held_values(
    result: &StudyResult,
    variants: &[Variant],
    paths: &[String],
    along: usize,
    speed: f64,
    indicator: &str,
) -> Vec<Series> {
    let names = short_names(paths);
    let mut series = Vec::new();
    for &variant in variants {
        for others in other_values(result, paths, along) {
            let points = sweep_points(result, &paths[along], indicator, |p| {
                p.variant == variant
                    && p.speed_kmh == speed
                    && others
                        .iter()
                        .all(|(k, v)| parameter(p, &paths[*k]) == Some(*v))
            });
            let held: Vec<String> = others
                .iter()
                .map(|(k, v)| format!("{} = {}", names[*k], short(*v)))
                .collect();
            series.push(Series {
                label: format!("{} {}", held.join(", "), curve_label(variant)),
                variant: Some(variant),
                draw: Draw::Curve,
                points,
            });
        }
    }
    series
}

/// The index of the swept path asked for along x (default the first).
fn x_parameter(paths: &[String], asked: Option<&str>) -> Result<usize, PlotError> {
    let Some(asked) = asked else { return Ok(0) };
    paths
        .iter()
        .position(|p| p == asked)
        .ok_or_else(|| PlotError::BadParameter {
            asked: asked.to_string(),
            swept: paths.to_vec(),
        })
}

/// Every combination of the parameters other than the one along x, as (index of the path,
/// value), in the order the cases sweep them.
fn other_values(result: &StudyResult, paths: &[String], along: usize) -> Vec<Vec<(usize, f64)>> {
    let mut out: Vec<Vec<(usize, f64)>> = Vec::new();
    for case in &result.cases {
        let combo: Vec<(usize, f64)> = (0..paths.len())
            .filter(|&k| k != along)
            .filter_map(|k| Some((k, case.parameters.get(&paths[k])?.as_f64()?)))
            .collect();
        if combo.len() == paths.len() - 1 && !out.contains(&combo) {
            out.push(combo);
        }
    }
    out
}

fn heat_map(
    request: &StudyRequest,
    result: &StudyResult,
    query: &ChartQuery,
) -> Result<HeatMap, PlotError> {
    let (indicator, variants) = indicator_of(request, query)?;
    let variant = match query.variant {
        Some(v) if variants.contains(&v) => v,
        Some(v) if request.every_variant().contains(&v) => {
            return Err(PlotError::BadIndicator {
                asked: indicator.clone(),
                known: indicator_names(v).join(", "),
            });
        }
        Some(v) => return Err(PlotError::BadVariant(v, request.every_variant())),
        None => default_map_variant(&swept_paths(request), &variants),
    };
    let paths = swept_paths(request);
    let names = short_names(&paths);
    let (x_values, y_values) = (
        axis_values(result, &paths[0]),
        axis_values(result, &paths[1]),
    );
    let speed = spectra_speed(result, query.speed_kmh)?;
    let cells = speed.map_or_else(Vec::new, |v| {
        result
            .pieces
            .iter()
            .filter(|p| p.variant == variant && p.speed_kmh == v)
            .filter_map(|p| {
                let x = x_values
                    .iter()
                    .position(|&a| Some(a) == parameter(p, &paths[0]))?;
                let y = y_values
                    .iter()
                    .position(|&b| Some(b) == parameter(p, &paths[1]))?;
                Some(HeatCell {
                    x,
                    y,
                    value: p.indicators.get(&indicator)?.value,
                    feasible: within_limits(p),
                })
            })
            .collect()
    });
    let at = speed.map_or_else(
        || " (no results yet)".to_string(),
        |v| format!(" at {} km/h", short(v)),
    );
    Ok(HeatMap {
        name: "heatmap".into(),
        title: format!("{indicator}{at}, {}", curve_label(variant)),
        x_label: names[0].clone(),
        y_label: names[1].clone(),
        value_label: axis_label(&indicator, unit_of(result, &indicator).as_deref()),
        x_values,
        y_values,
        cells,
    })
}

/// The variant a heat map shows unless asked: the controlled variant of the first swept law
/// (the passive ones do not change over a law's parameters), else the electromechanical one,
/// else the first that reports the indicator.
fn default_map_variant(paths: &[String], variants: &[Variant]) -> Variant {
    let law = paths
        .iter()
        .filter_map(|p| law_path(p))
        .find_map(|(name, _)| variants.iter().find(|v| v.name() == name));
    match law {
        Some(&v) => v,
        None if variants.contains(&Variant::Electromechanical) => Variant::Electromechanical,
        None => variants[0],
    }
}

/// No indicator that decides [v] fails its limit in this piece.
pub fn within_limits(piece: &PieceResult) -> bool {
    piece
        .indicators
        .iter()
        .filter(|(name, _)| registry::governs_speed(name))
        .all(|(_, c)| c.pass != Some(false))
}

/// The objective of every evaluation (numbered from 1 in the order of the result), and the
/// best feasible objective so far; evaluations that failed have no point.
fn trace(request: &StudyRequest, result: &StudyResult) -> PlotData {
    let maximize = matches!(
        request.optimize.as_ref().map(|o| &o.objective),
        Some(Objective::Maximize(_))
    );
    let (mut feasible, mut infeasible, mut best) = (Vec::new(), Vec::new(), Vec::new());
    let mut so_far: Option<f64> = None;
    for (k, e) in result.evaluations.iter().enumerate() {
        let Some(value) = e.objective else { continue };
        let n = (k + 1) as f64;
        if e.feasible {
            feasible.push((n, value));
            so_far = Some(match so_far {
                Some(b) if maximize => b.max(value),
                Some(b) => b.min(value),
                None => value,
            });
        } else {
            infeasible.push((n, value));
        }
        if let Some(b) = so_far {
            best.push((n, b));
        }
    }
    // A calibration has no constraints: every evaluation counts.
    let (best_label, point_label) = match request.optimize {
        Some(_) => ("best feasible so far", "feasible"),
        None => ("best so far", "evaluation"),
    };
    let series = [
        (best_label, Draw::Curve, best),
        (point_label, Draw::Dots, feasible),
        ("infeasible (a limit fails)", Draw::Crosses, infeasible),
    ]
    .into_iter()
    .filter(|(_, _, points)| !points.is_empty())
    .map(|(label, draw, points)| Series {
        label: label.to_string(),
        variant: None,
        draw,
        points,
    })
    .collect();
    let (title, y_label) = trace_labels(request, result);
    PlotData {
        name: "trace".into(),
        title,
        x_label: "evaluation".into(),
        y_label,
        log_log: false,
        series,
        limit: None,
        labels: Vec::new(),
    }
}

fn trace_labels(request: &StudyRequest, result: &StudyResult) -> (String, String) {
    match &request.optimize {
        Some(o) => {
            let name = o.objective.indicator();
            let verb = match o.objective {
                Objective::Maximize(_) => "maximize",
                Objective::Minimize(_) => "minimize",
            };
            (
                format!("Optimisation trace: {verb} mean {name}"),
                axis_label(&format!("mean {name}"), unit_of(result, name).as_deref()),
            )
        }
        None => (
            "Calibration trace: sum of squared relative deviations".into(),
            "Σ r²".into(),
        ),
    }
}

/// Per calibration target, (model − target)/target in percent, labelled `indicator @ speed`.
fn residuals(result: &StudyResult) -> BarChart {
    let bars = result
        .calibration
        .iter()
        .flat_map(|c| &c.residuals)
        .map(|r| Bar {
            label: format!("{} @ {} km/h", r.indicator, short(r.speed_kmh)),
            value: r.relative * 100.0,
        })
        .collect();
    BarChart {
        name: "residuals".into(),
        title: "Calibration residuals (model − target)/target".into(),
        value_label: "relative deviation, %".into(),
        bars,
    }
}

#[cfg(test)]
pub mod tests {
    use super::*;
    use crate::sim::{Plan, assemble, parse_study};
    use serde_json::json;

    /// `doc` run piece by piece and assembled: its request and result.
    pub fn run(doc: serde_json::Value) -> (StudyRequest, StudyResult) {
        let plan = Plan::new(parse_study(doc.to_string().as_bytes()).unwrap());
        let pieces: Vec<PieceResult> = (0..plan.pieces().len())
            .map(|k| plan.run_piece(k).unwrap())
            .collect();
        (plan.study.request().clone(), assemble(&plan.study, &pieces))
    }

    fn sweep_of(params: serde_json::Value, variants: serde_json::Value) -> serde_json::Value {
        json!({"speeds_kmh": [60, 100], "variants": variants, "method": "spectral",
            "sweep": {"parameters": params}})
    }

    fn one_parameter() -> &'static (StudyRequest, StudyResult) {
        static R: std::sync::OnceLock<(StudyRequest, StudyResult)> = std::sync::OnceLock::new();
        R.get_or_init(|| {
            run(sweep_of(
                json!([{"path": "variants.electromechanical.r_n", "values": [270, 30, 90]}]),
                json!(["spring", "electromechanical"]),
            ))
        })
    }

    fn two_parameters() -> &'static (StudyRequest, StudyResult) {
        static R: std::sync::OnceLock<(StudyRequest, StudyResult)> = std::sync::OnceLock::new();
        R.get_or_init(|| {
            run(sweep_of(
                json!([{"path": "variants.electromechanical.r_n", "values": [30, 270]},
                {"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 3}]),
                json!(["electromechanical"]),
            ))
        })
    }

    #[test]
    fn a_law_sweep_maps_the_law_s_variant_by_default() {
        let (sky, e) = (Variant::parse("sky").unwrap(), Variant::Electromechanical);
        let paths = |p: [&str; 2]| p.map(String::from).to_vec();
        let law = paths(["body.mass", "control_laws.sky.r_min_ohm"]);
        assert_eq!(default_map_variant(&law, &[e, sky]), sky);
        let car = paths(["body.mass", "variants.electromechanical.r_n"]);
        assert_eq!(default_map_variant(&car, &[e, sky]), e);
        // A law that does not report the indicator (not among `variants`) is passed over.
        assert_eq!(
            default_map_variant(&law, &[Variant::Spring]),
            Variant::Spring
        );
    }

    fn lines(c: Chart) -> PlotData {
        match c {
            Chart::Lines(p) => p,
            other => panic!("not a line chart: {other:?}"),
        }
    }

    #[test]
    fn a_one_parameter_sweep_has_a_curve_per_speed_and_variant() {
        let (request, result) = one_parameter();
        let q = ChartQuery {
            indicator: Some("C1".into()),
            ..Default::default()
        };
        let plot = lines(chart(request, result, "sweep", &q).unwrap());
        let labels: Vec<&str> = plot.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "60 km/h spring (1)",
                "100 km/h spring (1)",
                "60 km/h electromechanical (2)",
                "100 km/h electromechanical (2)"
            ]
        );
        let path = "variants.electromechanical.r_n";
        for s in &plot.series {
            let speed: f64 = s.label.split(' ').next().unwrap().parse().unwrap();
            let mut expected: Vec<(f64, f64)> = result
                .pieces
                .iter()
                .filter(|p| Some(p.variant) == s.variant && p.speed_kmh == speed)
                .map(|p| (parameter(p, path).unwrap(), p.indicators["C1"].value))
                .collect();
            expected.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert_eq!(s.points, expected, "{}", s.label);
            assert_eq!(
                s.points.iter().map(|p| p.0).collect::<Vec<_>>(),
                [30.0, 90.0, 270.0]
            );
        }
        assert_eq!(plot.limit.unwrap().value, result.limits.smoothness);
        assert_eq!(plot.x_label, path);
        assert_eq!(plot.y_label, "C1");
    }

    #[test]
    fn the_default_indicator_is_the_power_when_the_absorber_is_studied() {
        let (request, result) = one_parameter();
        let plot = lines(chart(request, result, "sweep", &ChartQuery::default()).unwrap());
        assert!(
            plot.title.starts_with("power_total against r_n"),
            "{}",
            plot.title
        );
        assert_eq!(plot.series.len(), 2, "the spring variant has no power");
        assert_eq!(plot.limit, None);
        assert_eq!(plot.y_label, "power_total, W");
        let mut request = request.clone();
        request.variants = vec![Variant::Spring];
        assert_eq!(default_indicator(&request), "C1");
    }

    #[test]
    fn a_bad_indicator_names_the_known_ones() {
        let (request, result) = one_parameter();
        let q = ChartQuery {
            indicator: Some("C9".into()),
            ..Default::default()
        };
        let err = chart(request, result, "sweep", &q).unwrap_err();
        assert!(
            matches!(&err, PlotError::BadIndicator { asked, known } if asked == "C9" && known.contains("power_total")),
            "{err:?}"
        );
    }

    #[test]
    fn a_two_parameter_sweep_has_a_curve_per_value_of_the_other_at_one_speed() {
        let (request, result) = two_parameters();
        let plot = lines(chart(request, result, "sweep", &ChartQuery::default()).unwrap());
        assert!(plot.title.ends_with("at 100 km/h"), "{}", plot.title);
        let labels: Vec<&str> = plot.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "k_e = 1600 electromechanical (2)",
                "k_e = 2500 electromechanical (2)",
                "k_e = 3400 electromechanical (2)"
            ]
        );
        let at = |rn: f64, ke: f64| {
            result
                .pieces
                .iter()
                .find(|p| {
                    p.speed_kmh == 100.0
                        && parameter(p, "variants.electromechanical.r_n") == Some(rn)
                        && parameter(p, "variants.electromechanical.k_e") == Some(ke)
                })
                .unwrap()
                .indicators["power_total"]
                .value
        };
        assert_eq!(
            plot.series[1].points,
            [(30.0, at(30.0, 2500.0)), (270.0, at(270.0, 2500.0))]
        );
        let q = ChartQuery {
            parameter: Some("variants.electromechanical.k_e".into()),
            ..Default::default()
        };
        let along_ke = lines(chart(request, result, "sweep", &q).unwrap());
        assert_eq!(along_ke.series.len(), 2, "a curve per r_n");
        assert_eq!(along_ke.series[0].label, "r_n = 30 electromechanical (2)");
        assert_eq!(
            along_ke.series[0].points,
            [1600.0, 2500.0, 3400.0].map(|ke| (ke, at(30.0, ke)))
        );
        let q = ChartQuery {
            parameter: Some("body.mass".into()),
            ..Default::default()
        };
        assert!(matches!(
            chart(request, result, "sweep", &q),
            Err(PlotError::BadParameter { .. })
        ));
    }

    #[test]
    fn the_heat_map_is_the_grid_of_the_results_with_infeasible_cells_marked() {
        let (request, result) = two_parameters();
        let q = ChartQuery {
            indicator: Some("kdc1".into()),
            speed_kmh: Some(60.0),
            ..Default::default()
        };
        let Chart::Heat(map) = chart(request, result, "heatmap", &q).unwrap() else {
            panic!("not a heat map")
        };
        assert_eq!(map.x_values, [30.0, 270.0]);
        assert_eq!(map.y_values, [1600.0, 2500.0, 3400.0]);
        assert_eq!(map.cells.len(), 6);
        for cell in &map.cells {
            let (rn, ke) = (map.x_values[cell.x], map.y_values[cell.y]);
            let piece = result
                .pieces
                .iter()
                .find(|p| {
                    p.speed_kmh == 60.0
                        && parameter(p, "variants.electromechanical.r_n") == Some(rn)
                        && parameter(p, "variants.electromechanical.k_e") == Some(ke)
                })
                .unwrap();
            assert_eq!(cell.value, piece.indicators["kdc1"].value);
            let fails = piece
                .indicators
                .iter()
                .any(|(n, c)| registry::governs_speed(n) && c.pass == Some(false));
            assert_eq!(cell.feasible, !fails);
        }
        assert_eq!(map.title, "kdc1 at 60 km/h, electromechanical (2)");
        let spring = ChartQuery {
            variant: Some(Variant::Spring),
            ..Default::default()
        };
        assert!(matches!(
            chart(request, result, "heatmap", &spring),
            Err(PlotError::BadVariant(..))
        ));
    }

    #[test]
    fn infeasible_cells_are_those_with_a_failing_limit() {
        let (request, result) = two_parameters();
        let mut result = result.clone();
        // Limits every cell meets but one.
        result.pieces.iter_mut().for_each(|p| {
            p.indicators
                .values_mut()
                .for_each(|c| c.pass = c.pass.map(|_| true))
        });
        let k = result
            .pieces
            .iter()
            .position(|p| p.speed_kmh == 100.0)
            .unwrap();
        result.pieces[k].indicators.get_mut("C2").unwrap().pass = Some(false);
        let Chart::Heat(map) = chart(request, &result, "heatmap", &ChartQuery::default()).unwrap()
        else {
            panic!()
        };
        let infeasible: Vec<(usize, usize)> = map
            .cells
            .iter()
            .filter(|c| !c.feasible)
            .map(|c| (c.x, c.y))
            .collect();
        assert_eq!(infeasible, [(0, 0)]);
    }

    #[test]
    fn charts_that_do_not_apply_name_the_applicable_ones() {
        let (request, result) = one_parameter();
        let err = chart(request, result, "heatmap", &ChartQuery::default()).unwrap_err();
        assert_eq!(
            err,
            PlotError::NotApplicable {
                plot: "heatmap".into(),
                applicable: vec!["sweep".into(), "track-psd".into(), "trade-off".into()],
                reason: "it draws a sweep of two parameters over their grid, and this study \
                         sweeps one"
                    .into(),
            }
        );
        assert_eq!(
            err.to_string(),
            "The chart `heatmap` does not apply to this study: it draws a sweep of two \
             parameters over their grid, and this study sweeps one. The charts that apply: \
             sweep, track-psd, trade-off."
        );
        assert!(matches!(
            chart(request, result, "smoothness", &ChartQuery::default()),
            Err(PlotError::NotApplicable { .. })
        ));
        assert!(matches!(
            chart(request, result, "bogus", &ChartQuery::default()),
            Err(PlotError::UnknownPlot(_))
        ));
    }

    #[test]
    fn the_trace_is_every_evaluation_with_the_best_feasible_so_far() {
        let (request, result) = run(json!({"speeds_kmh": [60],
            "optimize": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 400}],
                "objective": {"maximize": "power_total"}, "subject_to": ["C1"], "max_evaluations": 12, "starts": 2}}));
        let plot = lines(chart(&request, &result, "trace", &ChartQuery::default()).unwrap());
        let of = |label: &str| {
            plot.series
                .iter()
                .find(|s| s.label.starts_with(label))
                .map(|s| s.points.clone())
                .unwrap_or_default()
        };
        let evals = &result.evaluations;
        let feasible: Vec<(f64, f64)> = evals
            .iter()
            .enumerate()
            .filter(|(_, e)| e.feasible)
            .map(|(k, e)| ((k + 1) as f64, e.objective.unwrap()))
            .collect();
        assert_eq!(of("feasible"), feasible);
        assert_eq!(of("feasible").len() + of("infeasible").len(), evals.len());
        let best = of("best");
        assert_eq!(
            best.last().unwrap().1,
            result.optimum.as_ref().unwrap().objective.unwrap()
        );
        assert!(best.windows(2).all(|w| w[1].1 >= w[0].1), "never worse");
        assert_eq!(plot.y_label, "mean power_total, W");
    }

    #[test]
    fn the_residuals_are_the_calibrations_in_percent() {
        let (request, result) = run(json!({"speeds_kmh": [60, 100],
            "calibrate": {"parameters": [{"path": "variants.electromechanical.r_n", "min": 20, "max": 2000}],
                "targets": [{"indicator": "power_total", "speed_kmh": 60, "value": 46},
                            {"indicator": "C1", "speed_kmh": 100, "value": 2.5}],
                "max_evaluations": 8, "starts": 1}}));
        let Chart::Bars(bars) =
            chart(&request, &result, "residuals", &ChartQuery::default()).unwrap()
        else {
            panic!()
        };
        let c = result.calibration.as_ref().unwrap();
        let labels: Vec<&str> = bars.bars.iter().map(|b| b.label.as_str()).collect();
        assert_eq!(labels, ["power_total @ 60 km/h", "C1 @ 100 km/h"]);
        for (bar, r) in bars.bars.iter().zip(&c.residuals) {
            assert_eq!(bar.value, r.relative * 100.0);
        }
        assert_eq!(
            applicable(&request),
            ["residuals", "trace"],
            "a calibration has no chart against speed"
        );
        let trace = lines(chart(&request, &result, "trace", &ChartQuery::default()).unwrap());
        assert_eq!(trace.y_label, "Σ r²");
    }

    #[test]
    fn short_names_keep_the_path_where_the_ends_agree() {
        let paths = [
            "variants.spring.c2",
            "variants.electromechanical.c2",
            "body.mass",
        ]
        .map(String::from);
        assert_eq!(
            short_names(&paths),
            [
                "variants.spring.c2",
                "variants.electromechanical.c2",
                "mass"
            ]
        );
    }
}
