//! The report page of a study: self-contained HTML (inline CSS, inline SVG, no external
//! reference at all, so it works offline and survives being mailed), printable (each
//! section starts a page), and well-formed XML.
//!
//! Markers other code relies on (the browser test): `<title>` starts with
//! `metrodyn report`; `<table id="indicators">` with failed cells of class `fail`;
//! `<section id="plots">` holding `<figure class="plot" data-plot="NAME">` with an inline
//! `<svg>`; sections `allowable-speed`, `comparison` and `modal`; for design studies a
//! section `design` with its own figures (`data-plot="sweep"`, …); for route studies a
//! section `route` with tables `route-trip` and `route-interstations` and the figure
//! `data-plot="route"`.

use std::fmt::Write;

use serde_json::Value;

use super::applies::applicable;
use super::design_plots::{ChartQuery, chart};
use super::draw::DrawError;
use super::draw_design::figure;
use super::markup::{Cell, esc, num, table};
use super::plots::{DESIGN_PLOT_NAMES, ROUTE_PLOT_NAMES};
use super::{design_section, sections};
use crate::sim::study::Limits;
use crate::sim::{StudyRequest, StudyResult};

/// What the page is made of: the stored study and its result so far.
pub struct ReportInput<'a> {
    pub id: &'a str,
    /// `queued`, `running`, `succeeded`, `failed` or `cancelled`.
    pub status: &'a str,
    pub request: &'a StudyRequest,
    pub result: &'a StudyResult,
}

/// Arrays longer than this are summarized by their length (a measured profile has millions
/// of samples).
const MAX_LISTED: usize = 12;

const CSS: &str = include_str!("report.css");

/// Names the layout of the page. Final studies' pages are stored (by the service that
/// derives them); one stored by a version with another layout (before the design section, say) lacks this mark
/// and is derived again on its next read. Change it whenever the page gains or loses content.
const GENERATOR: &str = "metrodyn report 8 (trade-off and comfort charts, bounding cars of control laws, a nonlinear car's contact forces and stops, load cases, a route's run and comfort)";

/// Whether a stored page has this version's layout.
pub fn is_current(page: &str) -> bool {
    page.contains(&format!(
        "<meta name=\"generator\" content=\"{GENERATOR}\"/>"
    ))
}

/// The whole page; a study of several load cases is shown as its first case's, after a
/// section on them all.
pub fn render(input: &ReportInput) -> Result<String, DrawError> {
    let loads = super::load_section::load_cases(input.result);
    // A route's trips are listed for every load case.
    let route = super::route_section::route(input.result)?;
    let mut extra: Vec<Section> = Vec::new();
    extra.extend(loads.clone().map(|body| ("load-cases", "Load cases", body)));
    extra.extend(route.map(|body| ("route", "Route", body)));
    let Some(first) = loads
        .as_ref()
        .and_then(|_| input.result.of_load_case(None).ok())
    else {
        return render_one(input, extra);
    };
    let view = ReportInput {
        result: &first,
        ..*input
    };
    render_one(&view, extra)
}

/// A section of the page: its id, its title, its body.
type Section = (&'static str, &'static str, String);

/// The page of one load case's result, with the sections on every case and on a route's run
/// (`extra`, in that order after the inputs) if any.
fn render_one(input: &ReportInput, extra: Vec<Section>) -> Result<String, DrawError> {
    let mut page = head(input);
    page.push_str(&status(input));
    let mut sections: Vec<(&str, &str, String)> = vec![
        (
            "inputs",
            "Inputs",
            inputs(input.request, &input.result.limits),
        ),
        (
            "allowable-speed",
            "Allowable speed",
            sections::allowable_speed(input.result),
        ),
        (
            "indicator-table",
            "Indicators",
            wide(&sections::indicators(input.result)),
        ),
        (
            "comparison",
            "Electromechanical against spring",
            wide(&sections::comparison(input.result)),
        ),
        ("modal", "Modal analysis", sections::modal(input.result)),
        (
            "comfort",
            "Ride comfort (EN 12299, vertical)",
            sections::comfort(input.result),
        ),
        (
            "linear-limits",
            "Where the linear model stops",
            sections::linear_limits(input.result),
        ),
        ("flags", "Flags", sections::flags(input.result)),
        ("plots", "Plots", plots(input, false)?),
    ];
    for section in extra.into_iter().rev() {
        sections.insert(1, section);
    }
    // Sweeps, optimisations and calibrations: what they found, before the tables of pieces.
    if let Some(body) = design_section::design(input.request, input.result) {
        let charts = plots(input, true)?;
        sections.insert(1, ("design", "Design", format!("{body}{charts}")));
    }
    page.push_str(&contents(&sections));
    for (id, title, body) in &sections {
        let _ = write!(
            page,
            "<section id=\"{id}\">\n<h2>{}</h2>\n{body}</section>\n",
            esc(title)
        );
    }
    page.push_str("</body>\n</html>\n");
    Ok(page)
}

fn head(input: &ReportInput) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n\
         <meta name=\"generator\" content=\"{GENERATOR}\"/>\n\
         <title>metrodyn report: study {id}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n\
         <header>\n<h1>metrodyn report</h1>\n<p>Study <code>{id}</code>: dynamic quality of \
         the metro car with spring (1) and electromechanical (2) central suspension.</p>\n\
         </header>\n",
        id = esc(input.id)
    )
}

/// The status, with a banner no reader can miss when the results are incomplete.
fn status(input: &ReportInput) -> String {
    let r = input.result;
    let mut out = format!(
        "<p id=\"status\">Status: <strong class=\"status-{s}\">{s}</strong>; {} of {} \
         pieces done.</p>\n",
        r.pieces_done,
        r.pieces_total,
        s = esc(input.status)
    );
    if r.partial {
        let _ = writeln!(
            out,
            "<p class=\"banner partial\" role=\"status\">Partial results: {} of {} pieces are \
             done and the study is {}. The allowable speed, the comparison and the plots \
             cover only the pieces done so far.</p>",
            r.pieces_done,
            r.pieces_total,
            esc(input.status)
        );
    }
    out
}

fn contents(sections: &[(&str, &str, String)]) -> String {
    let mut out = "<nav><ul>".to_string();
    for (id, title, _) in sections {
        let _ = write!(out, "<li><a href=\"#{id}\">{}</a></li>", esc(title));
    }
    out.push_str("</ul></nav>\n");
    out
}

/// Wide tables scroll on screen and wrap onto the page in print.
fn wide(html: &str) -> String {
    format!("<div class=\"scroll\">\n{html}</div>\n")
}

/// The study as it was run: every default filled in.
fn inputs(request: &StudyRequest, limits: &Limits) -> String {
    let list = |xs: &[f64]| xs.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ");
    let controlled = request.control_laws.iter().map(|l| l.name.as_str());
    let variants: Vec<&str> = request
        .variants
        .iter()
        .map(|v| v.name())
        .chain(controlled)
        .collect();
    let rows: Vec<Vec<Cell>> = [
        ("vehicle", vehicle(&request.vehicle)),
        ("variants", variants.join(", ")),
        ("speeds, km/h", list(&request.speeds_kmh)),
        ("design speed v_k, km/h", num(request.design_speed_kmh)),
        ("track", track(&request.track)),
        ("method", words(&request.method)),
        ("seed", request.seed.to_string()),
        ("realizations", request.realizations.to_string()),
        ("time step, s", num(request.dt_s)),
        ("samples per realization", request.samples.to_string()),
        ("warm-up, s", num(request.warmup_s)),
        ("smoothness band, Hz", list(&request.band_hz)),
    ]
    .into_iter()
    .map(|(k, v)| vec![Cell::plain(k), Cell::plain(v)])
    .collect();
    format!(
        "{}<h3>Limits checked against</h3>\n{}",
        table(
            Some("inputs-table"),
            &["input".into(), "value".into()],
            &rows
        ),
        limits_table(limits)
    )
}

fn limits_table(l: &Limits) -> String {
    let rows: Vec<Vec<Cell>> = [
        ("smoothness coefficient [C]", num(l.smoothness)),
        ("floor acceleration [z̈], g", num(l.acceleration_g)),
        ("dynamic coefficient, central sets [k_dc]", num(l.kdc)),
        ("dynamic coefficient, axle-box sets [k_db]", num(l.kdb)),
        ("coupler displacement [z_k], m", num(l.coupler_m)),
        ("wheel unloading ΔF/P (informative)", num(l.wheel_unloading)),
    ]
    .into_iter()
    .map(|(k, v)| vec![Cell::plain(k), Cell::plain(v)])
    .collect();
    table(Some("limits"), &["limit".into(), "value".into()], &rows)
}

/// `preset metro-81-717; overrides: body.mass = 30000` or a note for a full object.
fn vehicle(v: &Value) -> String {
    let Some(preset) = v.get("preset").and_then(Value::as_str) else {
        return format!("full parameter object: {}", compact(v));
    };
    let overrides = match v.get("overrides").and_then(Value::as_object) {
        Some(o) if !o.is_empty() => o
            .iter()
            .map(|(k, v)| format!("{k} = {}", compact(v)))
            .collect::<Vec<_>>()
            .join(", "),
        _ => "none".to_string(),
    };
    format!("preset {preset}; overrides: {overrides}")
}

fn track(spec: &impl serde::Serialize) -> String {
    let value = serde_json::to_value(spec).unwrap_or(Value::Null);
    let Some(fields) = value.as_object() else {
        return compact(&value);
    };
    let kind = fields.get("kind").and_then(Value::as_str).unwrap_or("?");
    let rest: Vec<String> = fields
        .iter()
        .filter(|(k, _)| k.as_str() != "kind")
        .map(|(k, v)| format!("{k}: {}", compact(v)))
        .collect();
    format!("{kind}; {}", rest.join("; "))
}

/// A JSON value on one line; long arrays only by their length.
fn compact(v: &Value) -> String {
    match v {
        Value::Array(a) if a.len() > MAX_LISTED => format!("[{} values]", a.len()),
        Value::Object(o) if o.len() > MAX_LISTED => format!("{{{} fields}}", o.len()),
        other => other.to_string(),
    }
}

fn words(value: &impl serde::Serialize) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Every chart that applies to the study inline ([`figure`]): the design charts (`design`) or
/// the others.
fn plots(input: &ReportInput, design: bool) -> Result<String, DrawError> {
    let mut out = String::new();
    let names = applicable(input.request);
    let shown = names
        .iter()
        .filter(|n| DESIGN_PLOT_NAMES.contains(n) == design)
        // The route's chart is in the route section.
        .filter(|n| !ROUTE_PLOT_NAMES.contains(n));
    for name in shown {
        let Ok(plot) = chart(input.request, input.result, name, &ChartQuery::default()) else {
            continue;
        };
        out.push_str(&figure(name, &plot)?);
    }
    if out.is_empty() && !design {
        out.push_str("<p>No chart against speed applies: see the design section.</p>\n");
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::PLOT_NAMES;
    use crate::report::plots::tests::small_result;
    use crate::sim::parse_study;

    fn page(status: &str, result: &StudyResult) -> String {
        let study =
            parse_study(br#"{"speeds_kmh": [60, 80], "samples": 4096, "warmup_s": 1}"#).unwrap();
        render(&ReportInput {
            id: "0190-test",
            status,
            request: study.request(),
            result,
        })
        .unwrap()
    }

    fn xml(html: &str) -> roxmltree::Document<'_> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        roxmltree::Document::parse_with_options(html, options)
            .unwrap_or_else(|e| panic!("not well-formed ({e})"))
    }

    fn by_id<'a>(doc: &'a roxmltree::Document, id: &str) -> roxmltree::Node<'a, 'a> {
        doc.descendants()
            .find(|n| n.attribute("id") == Some(id))
            .unwrap_or_else(|| panic!("no #{id}"))
    }

    #[test]
    fn the_page_is_well_formed_and_has_its_markers() {
        let html = page("succeeded", small_result());
        let doc = xml(&html);
        let title = doc.descendants().find(|n| n.has_tag_name("title")).unwrap();
        assert!(title.text().unwrap().starts_with("metrodyn report"));
        for id in [
            "allowable-speed",
            "comparison",
            "modal",
            "plots",
            "inputs",
            "comfort",
            "flags",
        ] {
            assert!(by_id(&doc, id).has_tag_name("section"), "{id}");
        }
        assert!(by_id(&doc, "indicators").has_tag_name("table"));
        let figures: Vec<&str> = by_id(&doc, "plots")
            .children()
            .filter(|n| n.has_tag_name("figure") && n.attribute("class") == Some("plot"))
            .filter(|n| n.children().any(|c| c.has_tag_name("svg")))
            .filter_map(|n| n.attribute("data-plot"))
            .collect();
        // Two variants: their trade-off too; a 4 s record has no 5 s window, so no comfort.
        let mut expected = PLOT_NAMES.to_vec();
        expected.push("trade-off");
        assert_eq!(figures, expected);
        assert!(!html.contains("http://") && !html.contains("https://"));
        assert!(!html.contains("Partial results"));
        assert!(is_current(&html));
        assert!(!is_current("<!DOCTYPE html>\n<html lang=\"en\">…</html>"));
    }

    #[test]
    fn every_indicator_value_is_in_the_table_and_failures_stand_out() {
        let mut result = small_result().clone();
        let forced = result.pieces[0].indicators.get_mut("C1").unwrap();
        forced.pass = Some(false);
        let html = page("succeeded", &result);
        let doc = xml(&html);
        let cells: Vec<roxmltree::Node> = by_id(&doc, "indicators")
            .descendants()
            .filter(|n| n.attribute("data-indicator").is_some())
            .collect();
        let count: usize = result.pieces.iter().map(|p| p.indicators.len()).sum();
        assert_eq!(cells.len(), count);
        for p in &result.pieces {
            for (name, c) in &p.indicators {
                let cell = cells
                    .iter()
                    .find(|n| {
                        n.attribute("data-indicator") == Some(name)
                            && n.attribute("data-variant") == Some(p.variant.name())
                            && n.attribute("data-speed-kmh") == Some(&p.speed_kmh.to_string())
                    })
                    .unwrap();
                let value: f64 = cell.attribute("data-value").unwrap().parse().unwrap();
                assert_eq!(value, c.value);
                assert_eq!(
                    cell.attribute("class") == Some("fail"),
                    c.pass == Some(false)
                );
            }
        }
    }

    #[test]
    fn a_running_study_says_its_results_are_partial() {
        let mut result = small_result().clone();
        result.pieces.truncate(1);
        result.pieces_done = 1;
        result.partial = true;
        let html = page("running", &result);
        xml(&html);
        assert!(html.contains("class=\"banner partial\""));
        assert!(html.contains("Partial results: 1 of 4 pieces"));
    }

    #[test]
    fn user_strings_are_escaped() {
        let v = serde_json::json!({"preset": "<b>x</b>", "overrides": {"a&b": "\"q\""}});
        let text = vehicle(&v);
        let row = table(None, &["k".into()], &[vec![Cell::plain(&text)]]);
        assert!(row.contains("&lt;b&gt;x&lt;/b&gt;"), "{row}");
        assert!(
            row.contains("a&amp;b = &quot;\\&quot;q\\&quot;&quot;"),
            "{row}"
        );
    }

    #[test]
    fn long_arrays_are_summarized() {
        let v =
            serde_json::json!({"kind": "measured", "left_m": vec![0.0; 100], "spacing_m": 0.25});
        assert_eq!(track(&v), "measured; left_m: [100 values]; spacing_m: 0.25");
    }
}
