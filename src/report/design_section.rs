//! The "Design" section of the report (sweeps, optimisations, calibrations): what the study
//! searched and what it found, as tables; the charts follow it (see [`super::html`]).

use serde_json::{Map, Value};

use super::applies::{StudyKind, kind_of};
use super::design_plots::{default_indicator, short_names};
use super::markup::{Cell, esc, num, opt_num, table};
use super::plots::curve_label;
use crate::sim::car::vehicle::Variant;
use crate::sim::run::result::CaseResult;
use crate::sim::{StudyRequest, StudyResult};

/// The section's text and tables, or `None` for a plain study (which has no such section).
pub fn design(request: &StudyRequest, result: &StudyResult) -> Option<String> {
    match kind_of(request) {
        StudyKind::Plain => None,
        StudyKind::Sweep { .. } => Some(sweep(request, result)),
        StudyKind::Optimize => Some(optimum(request, result)),
        StudyKind::Calibrate => Some(calibration(result)),
    }
}

fn value_cells(paths: &[String], parameters: &Map<String, Value>) -> Vec<Cell> {
    paths
        .iter()
        .map(|p| {
            let v = parameters.get(p).and_then(Value::as_f64);
            Cell::plain(opt_num(v)).attr("data-path", p)
        })
        .collect()
}

/// The cases with their allowable speed per variant: which cars reach the design speed.
fn sweep(request: &StudyRequest, result: &StudyResult) -> String {
    let paths: Vec<String> = request
        .sweep
        .iter()
        .flat_map(|s| s.parameters.iter().map(|p| p.path.clone()))
        .collect();
    let names = short_names(&paths);
    let mut header = vec!["case".to_string()];
    header.extend(names.iter().cloned());
    header.push("pieces done".into());
    let variants = request.every_variant();
    header.extend(
        variants
            .iter()
            .map(|v| format!("[v] {}, km/h", curve_label(*v))),
    );
    let per_case = request.speeds_kmh.len() * variants.len();
    let rows: Vec<Vec<Cell>> = result
        .cases
        .iter()
        .map(|c| {
            let mut row = vec![Cell::plain((c.case + 1).to_string())];
            row.extend(value_cells(&paths, &c.parameters));
            row.push(Cell::plain(format!("{} of {per_case}", c.pieces_done)));
            row.extend(variants.iter().map(|&v| verdict_cell(c, v)));
            row
        })
        .collect();
    format!(
        "<p>A sweep of {} cases ({}), each run at every speed and variant. A case reaches the \
         design speed v_k = {} km/h when its allowable speed [v] is at least v_k (✗: it does \
         not). The charts show {}; the plot routes take <code>?indicator=</code> for another \
         indicator and <code>?speed_kmh=</code> for another speed.</p>\n{}",
        result.cases.len(),
        sweep_axes(request, result, &names).join(" × "),
        num(request.design_speed_kmh),
        esc(&default_indicator(request)),
        table(Some("design-cases"), &header, &rows)
    )
}

/// The allowable speed of `variant` in case `c`, marked where it falls short of the design
/// speed; a dash before any of the case's pieces is done.
fn verdict_cell(c: &CaseResult, variant: Variant) -> Cell {
    match c.verdict(variant) {
        Some(verdict) if c.pieces_done > 0 => {
            let speed = verdict.speed_kmh.map_or_else(|| "none".to_string(), num);
            let (mark, class) = match verdict.meets_design_speed {
                true => ("", "pass"),
                false => (" ✗", "fail"),
            };
            Cell::plain(format!("{speed}{mark}")).class(class)
        }
        _ => Cell::plain("–"),
    }
}

/// Each swept parameter by its short name, escaped, with the number of values its cases
/// take (`r_n (3 values)`).
fn sweep_axes(request: &StudyRequest, result: &StudyResult, names: &[String]) -> Vec<String> {
    request
        .sweep
        .iter()
        .flat_map(|s| &s.parameters)
        .zip(names)
        .map(|(p, name)| {
            let count = result
                .cases
                .iter()
                .filter_map(|c| c.parameters.get(&p.path).and_then(Value::as_f64))
                .fold(Vec::<f64>::new(), |mut seen, v| {
                    if !seen.contains(&v) {
                        seen.push(v);
                    }
                    seen
                })
                .len();
            format!("{} ({} values)", esc(name), count)
        })
        .collect()
}

/// The optimum: its point, objective, feasibility; the number of evaluations.
fn optimum(request: &StudyRequest, result: &StudyResult) -> String {
    let Some(spec) = &request.optimize else {
        return String::new();
    };
    let goal = match &spec.objective {
        crate::sim::study::design::spec::Objective::Maximize(n) => format!("maximize mean {n}"),
        crate::sim::study::design::spec::Objective::Minimize(n) => format!("minimize mean {n}"),
    };
    let intro = format!(
        "<p>Objective: {}, over {} evaluations in {} independent starts ({} of {} done).</p>\n",
        esc(&goal),
        spec.max_evaluations,
        spec.starts,
        result.pieces_done,
        result.pieces_total
    );
    let Some(o) = &result.optimum else {
        return format!("{intro}<p>No start has finished yet.</p>\n");
    };
    let mut rows: Vec<Vec<Cell>> = o
        .parameters
        .iter()
        .map(|(path, v)| {
            vec![
                Cell::plain(path),
                Cell::plain(opt_num(v.as_f64())).attr("data-path", path),
            ]
        })
        .collect();
    rows.push(vec![
        Cell::plain("objective"),
        Cell::plain(opt_num(o.objective)).attr("data-value", &format!("{:?}", o.objective)),
    ]);
    let (text, class) = match o.feasible {
        true => ("yes: every constrained limit holds", "pass"),
        false => ("no: the least infeasible point found", "fail"),
    };
    rows.push(vec![
        Cell::plain("feasible"),
        Cell::plain(text).class(class),
    ]);
    rows.push(vec![
        Cell::plain("violation Σ max(0, value/limit − 1)"),
        Cell::plain(opt_num(o.violation)),
    ]);
    format!(
        "{intro}{}",
        table(
            Some("design-optimum"),
            &["optimum".into(), "value".into()],
            &rows
        )
    )
}

/// The fitted values (those at a bound marked), and every target's residual.
fn calibration(result: &StudyResult) -> String {
    let Some(c) = &result.calibration else {
        return "<p>No start of the calibration has finished yet.</p>\n".to_string();
    };
    let fitted: Vec<Vec<Cell>> = c
        .fitted
        .iter()
        .map(|(path, v)| {
            let bound = c.at_bound.iter().find(|b| &b.path == path);
            vec![
                Cell::plain(path),
                Cell::plain(opt_num(v.as_f64())).attr("data-path", path),
                match bound {
                    Some(b) => Cell::plain(format!("at its {} bound", b.bound)).class("fail"),
                    None => Cell::plain("inside its bounds"),
                },
            ]
        })
        .collect();
    let residuals: Vec<Vec<Cell>> = c
        .residuals
        .iter()
        .map(|r| {
            vec![
                Cell::plain(&r.indicator),
                Cell::plain(num(r.speed_kmh)),
                Cell::plain(num(r.target)),
                Cell::plain(num(r.model)),
                Cell::plain(format!("{:+.2} %", r.relative * 100.0))
                    .attr("data-relative", &r.relative.to_string()),
            ]
        })
        .collect();
    let header = [
        "indicator",
        "speed, km/h",
        "target",
        "model",
        "(model − target)/target",
    ]
    .map(String::from);
    format!(
        "<p>Least squares on the relative deviations; Σ r² = {}. A parameter at a bound means \
         the best fit lies outside the range searched, or the targets cannot be met by it \
         alone.</p>\n{}<h3>Residuals</h3>\n{}",
        opt_num(c.cost),
        table(
            Some("design-fitted"),
            &["parameter".into(), "fitted".into(), "bound".into()],
            &fitted
        ),
        table(Some("design-residuals"), &header, &residuals)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_studies_have_no_design_section() {
        let study = crate::sim::parse_study(br#"{"speeds_kmh": [60]}"#).unwrap();
        let result = crate::report::plots::tests::small_result();
        assert_eq!(design(study.request(), result), None);
    }
}
