//! `metrodyn validate`: the model beside the paper (Table 3, the comparison of the variants,
//! the power curve), the paper's study rerun with Hertz contact beside the linear one, the
//! sensitivity to the width α_1 of Table 2's first component, and every check of
//! docs/model.md §8 (and of the Hertz rerun) with its figure and tolerance.
//!
//! The report only prints; every number comes from `sim`. Where the model differs from the
//! paper it says so: the preset is data, and the code is not tuned to the paper (docs/model.md §7).

mod contact;

use std::fmt::Write;

use crate::sim::car::modal::{ModeKind, modal_analysis};
use crate::sim::car::model::Model;
use crate::sim::car::vehicle::{PRESET_81_717, Variant, VehicleParams};
use crate::sim::checks::{self, Check};
use crate::sim::run::batch::run_all;
use crate::sim::{Plan, StudyResult, assemble, parse_study};

/// The validation report: its text and what its checks found. Pass or fail is decided from
/// the checks' values, before the text is written, never read back from the text.
#[derive(Clone, Debug)]
pub struct Report {
    text: String,
    checks: usize,
    failed: usize,
}

impl Report {
    /// The report as `metrodyn validate` prints it, the outcome dropped.
    pub fn into_text(self) -> String {
        self.text
    }

    /// How many checks of docs/model.md §8 the report ran.
    pub fn checks(&self) -> usize {
        self.checks
    }

    /// How many of them failed.
    pub fn failed(&self) -> usize {
        self.failed
    }

    /// Every check passed.
    pub fn passed(&self) -> bool {
        self.failed == 0
    }
}

/// Build the whole report (about a minute of CPU on one core; parallel where it can be).
pub fn report(threads: usize) -> Result<Report, String> {
    let mut out = String::new();
    table3(&mut out)?;
    let paper = study("{}", threads)?;
    let spectral = study(r#"{"method":"spectral"}"#, threads)?;
    comparison(&mut out, &paper, &spectral);
    let hertz = study(contact::HERTZ_STUDY, threads)?;
    let hertz_checks = contact::section(&mut out, &paper, &hertz);
    sensitivity(&mut out, threads)?;
    let mut checks = model_checks(&paper, &spectral);
    checks.extend(hertz_checks);
    let failed = checks.iter().filter(|c| !c.pass).count();
    let _ = writeln!(
        out,
        "\n## Checks of docs/model.md §8 and docs/nonlinear.md §5 (figure ≤ tolerance)\n"
    );
    for c in &checks {
        let _ = writeln!(out, "{c}");
    }
    let _ = writeln!(out, "\n{} checks, {failed} failed", checks.len());
    Ok(Report {
        text: out,
        checks: checks.len(),
        failed,
    })
}

/// Every check of docs/model.md §8, the ride-indicator one on both methods' paper study.
fn model_checks(paper: &StudyResult, spectral: &StudyResult) -> Vec<Check> {
    let mut checks = vec![
        checks::weights_against_direct_quadrature(),
        checks::harmonic_against_transfer_function(),
        checks::exact_against_runge_kutta(),
    ];
    checks.extend(checks::spectral_against_time(120));
    checks.extend(checks::power_balance_checks());
    checks.push(checks::table3());
    checks.push(checks::em_lowers_ride_indicators(
        paper,
        "time method, `{}`",
    ));
    checks.push(checks::em_lowers_ride_indicators(
        spectral,
        "spectral method",
    ));
    checks
}

fn study(doc: &str, threads: usize) -> Result<StudyResult, String> {
    let s = parse_study(doc.as_bytes()).map_err(|e| e.to_string())?;
    let plan = Plan::new(s);
    let pieces = run_all(&plan, threads, &|_, _, _| {}).map_err(|e| e.to_string())?;
    Ok(assemble(&plan.study, &pieces))
}

fn table3(out: &mut String) -> Result<(), String> {
    let fit: serde_json::Value = serde_json::from_str(PRESET_81_717).map_err(|e| e.to_string())?;
    let params = VehicleParams::preset("metro-81-717").map_err(|e| e.to_string())?;
    let _ = writeln!(
        out,
        "# metrodyn validation report\n\n## Table 3: natural frequencies, Hz (paper | model | difference)\n"
    );
    let _ = writeln!(
        out,
        "{:<16} {:>26} {:>26}",
        "kind", "spring", "electromechanical"
    );
    let tables: Vec<_> = Variant::ALL
        .iter()
        .map(|&v| {
            let model = Model::new(&params, v).map_err(|e| e.to_string())?;
            modal_analysis(&model, &[]).map_err(|e| e.to_string())
        })
        .collect::<Result<_, _>>()?;
    for kind in ModeKind::MECHANICAL {
        let mut line = format!("{:<16}", kind.label());
        for (v, t) in Variant::ALL.iter().zip(&tables) {
            let paper = fit["fit"]["table3_paper_hz"][v.name()][kind.label()]
                .as_f64()
                .unwrap_or(f64::NAN);
            let model = t.mean_hz(kind).unwrap_or(f64::NAN);
            let _ = write!(
                line,
                " {paper:>7.2} | {model:>7.3} | {:>+5.1}%",
                (model / paper - 1.0) * 100.0
            );
        }
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(
        out,
        "\nThe paper calls these partial frequencies; they are the coupled natural frequencies \
         (docs/model.md §6). Bogie pitch cannot differ between the variants in this model: the central \
         sets act at the bogie centre."
    );
    Ok(())
}

/// (em − spring)/spring in percent of `name` at each speed.
fn reductions(r: &StudyResult, names: &[&str]) -> Vec<f64> {
    r.comparison
        .iter()
        .map(|c| {
            names
                .iter()
                .filter_map(|n| c.percent_change.get(*n))
                .fold(f64::NAN, |a, &b| if a.is_nan() { b } else { a.max(b) })
        })
        .collect()
}

fn value(r: &StudyResult, speed: f64, v: Variant, name: &str) -> f64 {
    r.pieces
        .iter()
        .find(|p| p.speed_kmh == speed && p.variant == v)
        .and_then(|p| p.indicators.get(name))
        .map_or(f64::NAN, |c| c.value)
}

fn max_kdb(r: &StudyResult, v: Variant) -> f64 {
    r.pieces
        .iter()
        .filter(|p| p.variant == v)
        .flat_map(|p| {
            p.indicators
                .iter()
                .filter(|(n, _)| n.starts_with("kdb"))
                .map(|(_, c)| c.value)
        })
        .fold(0.0, f64::max)
}

fn range(x: &[f64]) -> (f64, f64) {
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

/// The paper's study beside the paper: the variants compared speed by speed, the paper's
/// claims against both methods, and where the model differs.
fn comparison(out: &mut String, time: &StudyResult, spectral: &StudyResult) {
    speed_table(out, time);
    let header = ["model, time", "model, spectral"].map(String::from);
    claim_row(out, "claim of the paper (40–100 km/h)", "paper", header);
    claimed_reductions(out, time, spectral);
    claimed_figures(out, time, spectral);
    let _ = writeln!(
        out,
        "\nWhere they differ (docs/model.md §7): with Table 2 as printed and S² = 13.01 mm² the \
         electromechanical variant is better in C, z'' and k_dc at every speed, with reductions \
         of the paper's size from about 60 km/h and smaller at 40 km/h; but the absorber power is \
         hundreds of watts and peaks near 70 km/h instead of rising to 189 W, k_db is far above \
         0.35 and the wheel unloading passes 1 (the wheel would lift; the linear model no longer \
         holds), so the allowable speed is below 40 km/h. The first component of Table 2 \
         (α_1 = 1 rad/m, 69.7 % of the variance) puts much energy at short wavelengths; the \
         sensitivity table below shows what a narrower one does. The code is not tuned to the paper."
    );
}

/// Electromechanical against spring at each speed of the time method's paper study.
fn speed_table(out: &mut String, time: &StudyResult) {
    let _ = writeln!(
        out,
        "\n## The paper's study `{{}}` (time method, seed 1): electromechanical against spring\n"
    );
    let _ = writeln!(
        out,
        "{:>6} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "km/h", "C1 %", "C2 %", "z''1 %", "z''2 %", "kdc %", "P W", "kdb spr", "kdb em", "unload"
    );
    for (i, c) in time.comparison.iter().enumerate() {
        let s = c.speed_kmh;
        let kdc = reductions(time, &["kdc1", "kdc2", "kdc3", "kdc4"])[i];
        let kdb = |v: Variant| {
            (1..=8)
                .map(|k| value(time, s, v, &format!("kdb{k}")))
                .fold(0.0, f64::max)
        };
        let _ = writeln!(
            out,
            "{s:>6} {:>8.1} {:>8.1} {:>8.1} {:>8.1} {:>9.1} {:>9.0} {:>9.2} {:>9.2} {:>8.2}",
            c.percent_change["C1"],
            c.percent_change["C2"],
            c.percent_change["zdd1"],
            c.percent_change["zdd2"],
            kdc,
            value(time, s, Variant::Electromechanical, "power_total"),
            kdb(Variant::Spring),
            kdb(Variant::Electromechanical),
            value(time, s, Variant::Electromechanical, "wheel_unloading")
        );
    }
    let _ = writeln!(
        out,
        "(kdc %: the weakest of the four reductions; unload: largest wheel unloading, electromechanical)\n"
    );
}

/// The paper's claimed reductions against the range of each method's reductions.
fn claimed_reductions(out: &mut String, time: &StudyResult, spectral: &StudyResult) {
    let claims: [(&str, &[&str], &str); 4] = [
        ("C1 lower by", &["C1"], "9.2–15.6 %"),
        ("C2 lower by", &["C2"], "13.3–14.5 %"),
        (
            "maximum accelerations lower by",
            &["zdd1", "zdd2"],
            "34–40 %",
        ),
        (
            "k_dc lower by",
            &["kdc1", "kdc2", "kdc3", "kdc4"],
            "30–35 %",
        ),
    ];
    for (what, names, paper) in claims {
        let show = |r: &StudyResult| {
            let all: Vec<f64> = names.iter().flat_map(|n| reductions(r, &[n])).collect();
            let (lo, hi) = range(&all);
            format!("{:.1}–{:.1} %", -hi, -lo)
        };
        claim_row(out, what, paper, [show(time), show(spectral)]);
    }
}

/// The paper's absorber power, largest k_db and allowable speed against each method's.
fn claimed_figures(out: &mut String, time: &StudyResult, spectral: &StudyResult) {
    let power = |s: f64| {
        move |r: &StudyResult| {
            format!(
                "{:.0}",
                value(r, s, Variant::Electromechanical, "power_total")
            )
        }
    };
    let kdb = |r: &StudyResult| {
        format!(
            "{:.2} / {:.2}",
            max_kdb(r, Variant::Spring),
            max_kdb(r, Variant::Electromechanical)
        )
    };
    let speed = |r: &StudyResult| {
        r.allowable_speed
            .values()
            .map(|v| {
                v.speed_kmh
                    .map_or("< lowest".to_string(), |s| format!("{s:.0}"))
            })
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let (p60, p100) = (power(60.0), power(100.0));
    claim_row(
        out,
        "absorber power at 60 km/h, W",
        "46",
        [p60(time), p60(spectral)],
    );
    claim_row(
        out,
        "absorber power at 100 km/h, W",
        "189",
        [p100(time), p100(spectral)],
    );
    claim_row(
        out,
        "largest k_db (spring / electromechanical)",
        "≤ 0.35",
        [kdb(time), kdb(spectral)],
    );
    claim_row(
        out,
        "allowable speed [v], km/h (spr / em)",
        "≥ 100",
        [speed(time), speed(spectral)],
    );
}

/// One row of the claims table: what the paper claims, its figure, the time and the spectral
/// method's.
fn claim_row(out: &mut String, what: &str, paper: &str, [time, spectral]: [String; 2]) {
    let _ = writeln!(out, "{what:<44} {paper:>20} {time:>20} {spectral:>20}");
}

fn sensitivity(out: &mut String, threads: usize) -> Result<(), String> {
    let _ = writeln!(
        out,
        "\n## Sensitivity to α_1 of Table 2 (the paper's study otherwise, time method, seed 1)\n"
    );
    let _ = writeln!(
        out,
        "{:>8} {:>10} {:>10} {:>16} {:>22}",
        "α_1", "P60 W", "P100 W", "max k_db s/e", "[v] km/h spr / em"
    );
    for alpha in [1.0, 0.6, 0.4, 0.3] {
        let doc = format!(
            r#"{{"track":{{"components":[{{"alpha_rad_m":{alpha},"omega_rad_m":0,"a":0.697}},{{"alpha_rad_m":0.0018,"omega_rad_m":0.20096,"a":0.12}},{{"alpha_rad_m":0.002,"omega_rad_m":0.25749,"a":0.109}},{{"alpha_rad_m":0.01,"omega_rad_m":0.314,"a":0.074}}]}}}}"#
        );
        let r = study(&doc, threads)?;
        let p = |s| value(&r, s, Variant::Electromechanical, "power_total");
        let speeds: Vec<String> = r
            .allowable_speed
            .values()
            .map(|v| {
                v.speed_kmh
                    .map_or("< 40".to_string(), |s| format!("{s:.0}"))
            })
            .collect();
        let _ = writeln!(
            out,
            "{alpha:>8.1} {:>10.0} {:>10.0} {:>16} {:>22}",
            p(60.0),
            p(100.0),
            format!(
                "{:.2} / {:.2}",
                max_kdb(&r, Variant::Spring),
                max_kdb(&r, Variant::Electromechanical)
            ),
            speeds.join(" / ")
        );
    }
    Ok(())
}
