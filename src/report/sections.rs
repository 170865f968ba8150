//! The result sections of the report: allowable speed, indicators, comparison between
//! variants, modal tables, flags. Each returns escaped, well-formed HTML.

use std::collections::BTreeSet;

use super::design_plots::short_names;
use super::markup::{Cell, esc, num, opt_num, table};
use super::plots::{charted_indicators, curve_label, pretty_unit};
use crate::sim::car::modal::ModalTable;
use crate::sim::car::nonlinear::StopSet;
use crate::sim::car::vehicle::Variant;
use crate::sim::indicators::Checked;
use crate::sim::{PieceResult, StudyResult};

/// [v] per variant and whether it reaches the design speed.
pub fn allowable_speed(result: &StudyResult) -> String {
    let rows: Vec<Vec<Cell>> = result
        .verdicts()
        .map(|(variant, v)| {
            let (meets, class) = if v.meets_design_speed {
                ("yes", "pass")
            } else {
                ("no", "fail")
            };
            vec![
                Cell::plain(curve_label(variant)),
                Cell::plain(v.speed_kmh.map_or_else(|| "none".to_string(), num)),
                Cell::plain(snake_words(&v.bound)),
                Cell::plain(v.limited_by.as_deref().unwrap_or("–")),
                Cell::plain(meets)
                    .class(class)
                    .attr("data-variant", variant.name()),
            ]
        })
        .collect();
    let header = ["variant", "[v], km/h", "bound", "limited by", "meets v_k"].map(String::from);
    format!(
        "<p>The highest speed up to which every indicator stays within its limit \
         (interpolated between studied speeds), against the design speed v_k = {} km/h.</p>\n{}",
        num(result.design_speed_kmh),
        table(None, &header, &rows)
    )
}

/// A serde enum as words: `at_least_highest_studied` → `at least highest studied`.
fn snake_words(value: &impl serde::Serialize) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|v| v.as_str().map(|s| s.replace('_', " ")))
        .unwrap_or_default()
}

/// The charted indicators in the order of the paper's figures, then the others by name.
fn ordered_names(names: impl IntoIterator<Item = String>) -> Vec<String> {
    let names: BTreeSet<String> = names.into_iter().collect();
    let mut out: Vec<String> = charted_indicators()
        .filter(|n| names.contains(*n))
        .map(String::from)
        .collect();
    let rest: Vec<String> = names.into_iter().filter(|n| !out.contains(n)).collect();
    out.extend(rest);
    out
}

/// Speed × variant columns that have a piece, ascending in speed, spring first.
fn columns(result: &StudyResult) -> Vec<&PieceResult> {
    let mut pieces: Vec<&PieceResult> = result.pieces.iter().collect();
    pieces.sort_by(|a, b| {
        a.speed_kmh
            .total_cmp(&b.speed_kmh)
            .then(a.variant.cmp(&b.variant))
    });
    pieces
}

/// Every indicator (rows) at every speed × variant (columns); failed checks have class
/// `fail` and a ✗, so they stand out in colour and in black-and-white print alike.
pub fn indicators(result: &StudyResult) -> String {
    let pieces = columns(result);
    let names = ordered_names(pieces.iter().flat_map(|p| p.indicators.keys().cloned()));
    let mut header = ["indicator", "unit", "limit"].map(String::from).to_vec();
    header.extend(pieces.iter().map(|p| {
        format!(
            "{} km/h {}{}",
            num(p.speed_kmh),
            short_variant(p.variant),
            case_label(p)
        )
    }));
    let rows: Vec<Vec<Cell>> = names
        .iter()
        .map(|name| indicator_row(name, &pieces))
        .collect();
    // 14 speed × variant columns do not fit a page: the table scrolls on screen instead of
    // running off its edge (print shrinks the font instead).
    format!(
        "<div class=\"scroll\">{}</div>",
        table(Some("indicators"), &header, &rows)
    )
}

/// A sweep's columns say which case they are: ` · r_n = 30, k_e = 1600`.
fn case_label(piece: &PieceResult) -> String {
    let Some(parameters) = &piece.parameters else {
        return String::new();
    };
    let paths: Vec<String> = parameters.keys().cloned().collect();
    let values = short_names(&paths)
        .into_iter()
        .zip(parameters.values())
        .map(|(name, v)| format!("{name} = {}", v.as_f64().map_or_else(String::new, num)))
        .collect::<Vec<_>>();
    format!(" · {}", values.join(", "))
}

fn short_variant(v: Variant) -> String {
    match v {
        Variant::Spring => "spr. (1)".into(),
        Variant::Electromechanical => "e-m (2)".into(),
        Variant::Controlled(name) => format!("{} (ctl.)", name.as_str()),
    }
}

fn indicator_row(name: &str, pieces: &[&PieceResult]) -> Vec<Cell> {
    let first = pieces.iter().find_map(|p| p.indicators.get(name));
    let mut row = vec![
        Cell::plain(name),
        Cell::plain(first.map_or(String::new(), |c| pretty_unit(&c.unit))),
        Cell::plain(opt_num(first.and_then(|c| c.limit))),
    ];
    row.extend(pieces.iter().map(|p| match p.indicators.get(name) {
        Some(c) => checked_cell(name, p, c),
        None => Cell::plain(""),
    }));
    row
}

fn checked_cell(name: &str, piece: &PieceResult, c: &Checked) -> Cell {
    let cell = match c.pass {
        Some(false) => Cell::plain(format!("{} ✗", num(c.value))).class("fail"),
        Some(true) => Cell::plain(num(c.value)).class("pass"),
        None => Cell::plain(num(c.value)),
    };
    cell.attr("data-indicator", name)
        .attr("data-speed-kmh", &piece.speed_kmh.to_string())
        .attr("data-variant", piece.variant.name())
        .attr("data-value", &c.value.to_string())
}

/// Percent change electromechanical against spring, as the paper quotes it (§ Results:
/// "C1 … 9.2–15.6 % less than for spring suspension").
pub fn comparison(result: &StudyResult) -> String {
    if result.comparison.is_empty() {
        return "<p>No speed has results of both variants yet.</p>\n".to_string();
    }
    let names = ordered_names(
        result
            .comparison
            .iter()
            .flat_map(|c| c.percent_change.keys().cloned()),
    );
    let mut header = vec!["indicator".to_string()];
    header.extend(
        result
            .comparison
            .iter()
            .map(|c| format!("{} km/h", num(c.speed_kmh))),
    );
    let rows: Vec<Vec<Cell>> = names
        .iter()
        .map(|name| {
            let mut row = vec![Cell::plain(name)];
            row.extend(result.comparison.iter().map(|c| {
                c.percent_change.get(name).map_or(Cell::plain(""), |&p| {
                    Cell::plain(format!("{p:+.1} %"))
                        .attr("data-indicator", name)
                        .attr("data-percent", &p.to_string())
                })
            }));
            row
        })
        .collect();
    format!(
        "<p>(electromechanical − spring) / spring × 100 per indicator and speed: a negative \
         value means the electromechanical absorber lowers the indicator.</p>\n{}",
        table(None, &header, &rows)
    )
}

/// Natural frequencies per kind of motion, damping ratios and resonant speeds per variant;
/// for a controlled variant, of the two passive cars that bound it.
pub fn modal(result: &StudyResult) -> String {
    let tables = modal_tables(result);
    if tables.is_empty() {
        return "<p>No modal analysis: the model of no variant could be analysed.</p>\n"
            .to_string();
    }
    let mut out = String::new();
    if !result.controlled_modal.is_empty() {
        out.push_str(
            "<p>A controlled variant has no modes of its own: its law moves R_n in time. \
             Shown for it are the two passive electromechanical cars that bound it, with R_n \
             at the law's r_min and at its r_max.</p>\n",
        );
    }
    out.push_str("<h3>Natural frequencies by kind of motion, Hz (Table 3)</h3>\n");
    out.push_str(&by_kind(&tables));
    for modal in tables {
        out.push_str(&format!(
            "<h3>Damped modes: {}</h3>\n",
            esc(&modal_label(modal))
        ));
        out.push_str(&damped(modal));
        out.push_str(&resonant(modal));
    }
    out
}

/// The tables in the order shown: the built-in variants', then each controlled variant's
/// bounding cars, r_min first.
fn modal_tables(result: &StudyResult) -> Vec<&ModalTable> {
    let bounds = result.controlled_modal.values().flat_map(|b| b.both());
    result.modal.values().chain(bounds).collect()
}

/// `spring (1)`, or a bounding car's `sky at R_n = r_min = 1 Ω`.
fn modal_label(table: &ModalTable) -> String {
    table
        .bound_label()
        .unwrap_or_else(|| curve_label(table.variant))
}

fn by_kind(tables: &[&ModalTable]) -> String {
    let mut header = vec!["kind".to_string()];
    header.extend(tables.iter().map(|t| modal_label(t)));
    let kinds = tables[0].by_kind.iter().map(|k| k.kind);
    let rows: Vec<Vec<Cell>> = kinds
        .map(|kind| {
            let mut row = vec![Cell::plain(kind.label())];
            row.extend(tables.iter().map(|t| Cell::plain(opt_num(t.mean_hz(kind)))));
            row
        })
        .collect();
    table(None, &header, &rows)
}

fn damped(modal: &ModalTable) -> String {
    let header = ["kind", "damped f, Hz", "natural f, Hz", "damping ratio ζ"].map(String::from);
    let rows: Vec<Vec<Cell>> = modal
        .damped
        .iter()
        .map(|m| {
            vec![
                Cell::plain(m.kind.label()),
                Cell::plain(num(m.frequency_hz)),
                Cell::plain(num(m.natural_hz)),
                Cell::plain(num(m.damping_ratio)),
            ]
        })
        .collect();
    table(None, &header, &rows)
}

fn resonant(modal: &ModalTable) -> String {
    if modal.resonant_speeds.is_empty() {
        return String::new();
    }
    let header = [
        "body mode",
        "f, Hz",
        "spectral peak ω_j, rad/m",
        "resonant speed, km/h",
    ]
    .map(String::from);
    let rows: Vec<Vec<Cell>> = modal
        .resonant_speeds
        .iter()
        .map(|r| {
            vec![
                Cell::plain(r.kind.label()),
                Cell::plain(num(r.frequency_hz)),
                Cell::plain(num(r.peak_rad_m)),
                Cell::plain(num(r.speed_kmh)),
            ]
        })
        .collect();
    format!(
        "<p>Resonant speeds V = 2π·f/ω_j (eq. 14).</p>\n{}",
        table(None, &header, &rows)
    )
}

/// Conditions a reader must know about, per piece (wheel lift, meaningless maximum, …).
pub fn flags(result: &StudyResult) -> String {
    let rows: Vec<Vec<Cell>> = columns(result)
        .into_iter()
        .filter(|p| !p.details.flags.is_empty())
        .map(|p| {
            vec![
                Cell::plain(format!("{} km/h", num(p.speed_kmh))),
                Cell::plain(curve_label(p.variant)),
                Cell::plain(p.details.flags.join("; ")).class("flag"),
            ]
        })
        .collect();
    if rows.is_empty() {
        return "<p>No piece raised a flag.</p>\n".to_string();
    }
    let header = ["speed", "variant", "flags"].map(String::from);
    table(None, &header, &rows)
}

/// EN 12299 vertical comfort per piece: the vertical term of N_MV above each pivot with its
/// comfort class, and the 5 s blocks it rests on (the values are in the indicator table too).
pub fn comfort(result: &StudyResult) -> String {
    let rows: Vec<Vec<Cell>> = columns(result)
        .into_iter()
        .filter_map(|p| {
            let c = p.details.en12299.as_ref()?;
            let term = |k: usize| {
                let value = p.indicators.get(&format!("en12299_nmv_z{}", k + 1));
                match (value, c.nmv_vertical_class.get(k).cloned().flatten()) {
                    (Some(v), Some(class)) => format!("{} ({class})", num(v.value)),
                    (Some(v), None) => format!(
                        "{} (no class: fewer than {} blocks)",
                        num(v.value),
                        c.blocks_required
                    ),
                    _ => "–".to_string(),
                }
            };
            Some(vec![
                Cell::plain(format!("{} km/h", num(p.speed_kmh))),
                Cell::plain(curve_label(p.variant)),
                Cell::plain(c.nmv_blocks.unwrap_or(c.blocks).to_string()),
                Cell::plain(term(0)),
                Cell::plain(term(1)),
            ])
        })
        .collect();
    if rows.is_empty() {
        return "<p>No piece reports the EN 12299 terms.</p>\n".to_string();
    }
    let header = [
        "speed",
        "variant",
        "5 s blocks (all realizations)",
        "N_MV vertical term, pivot 1",
        "N_MV vertical term, pivot 2",
    ]
    .map(String::from);
    format!(
        "<p>EN 12299, vertical: 6 × the 95th percentile of the r.m.s. of the Wb-weighted floor \
         acceleration over consecutive 5 s blocks, pooled over the realizations — the vertical \
         term of the mean comfort N_MV, not N_MV itself — with its comfort class (&lt; 1 very \
         comfortable, 1–2 comfortable, 2–4 medium, 4–5 uncomfortable, ≥ 5 very uncomfortable) \
         once it rests on the standard's 60 blocks (5 min); – where the record gave no whole \
         block (the flags say why).</p>\n{}",
        table(Some("comfort-table"), &header, &rows)
    )
}

/// Where the linear answer stops being physics, per variant (docs/model.md §5,
/// docs/nonlinear.md §5): the speeds, the largest value, and the nonlinear element that would
/// answer it: a wheel that would lift, a stroke past its declared clearance.
pub fn linear_limits(result: &StudyResult) -> String {
    let unit = |name: &str| {
        let unit = result
            .pieces
            .iter()
            .find_map(|p| Some(p.indicators.get(name)?.unit.clone()));
        unit.filter(|u| u != "1")
            .map_or(String::new(), |u| format!(" {u}"))
    };
    let rows: Vec<Vec<Cell>> = result
        .linear_limits
        .iter()
        .flat_map(|(&v, breaches)| breaches.iter().map(move |b| (v, b)))
        .map(|(v, b)| {
            let speeds: Vec<String> = b.speeds_kmh.iter().map(|&s| num(s)).collect();
            let u = unit(&b.indicator);
            vec![
                Cell::plain(curve_label(v)),
                Cell::plain(format!("{} km/h", speeds.join(", "))).class("fail"),
                Cell::plain(format!(
                    "{} > {}{u} ({}{u} at {} km/h)",
                    b.indicator,
                    num(b.threshold),
                    num(b.largest),
                    num(b.at_speed_kmh)
                )),
                Cell::plain(format!("{}: {}", b.element, b.reason)),
            ]
        })
        .collect();
    if rows.is_empty() {
        // A stroke is reported only where a clearance is declared for it.
        let declared = result.pieces.iter().any(|p| {
            StopSet::ALL
                .iter()
                .any(|s| p.indicators.contains_key(s.stroke_indicator()))
        });
        return format!(
            "<p>At every studied speed the linear model holds: no wheel's expected largest \
             dynamic force passes its static load{}.</p>\n",
            if declared {
                ", and no set's expected largest stroke passes its declared clearance"
            } else {
                ""
            }
        );
    }
    let header = [
        "variant",
        "speeds",
        "what passes",
        "the element that answers it",
    ];
    format!(
        "<p>The linear model stops being physics at these speeds, where its contact pulls back \
         a wheel that would leave the rail or its suspension runs on past a declared clearance \
         where a stop would close: the indicators there are not what the car does.</p>\n{}",
        table(None, &header.map(String::from), &rows)
    )
}
