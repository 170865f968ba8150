//! Benchmark of a design study (issue 10 item 6): a sweep of 7 × 7 cases at 7 speeds by the
//! spectral method, one thread, as `metrodyn run` computes it. Run with
//! `cargo bench --bench designs`.
//!
//! Beside it, in the same run, its baseline: the 49 cases as 49 separate plain studies (the
//! same overrides, each compiled from nothing), which is what a designer did by hand before
//! sweeps; and one case alone, so the figures read as ratios on a noisy machine.

use metrodyn::sim::run::batch;
use metrodyn::sim::{self, parse_study};
use serde_json::json;

fn main() {
    divan::main();
}

const SPEEDS: [f64; 7] = [40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0];
const R_N: [f64; 7] = [30.0, 60.0, 90.0, 150.0, 270.0, 500.0, 900.0];
const K_E: [f64; 7] = [1600.0, 1900.0, 2200.0, 2500.0, 2800.0, 3100.0, 3400.0];

fn base() -> serde_json::Value {
    json!({"speeds_kmh": SPEEDS, "variants": ["electromechanical"], "method": "spectral"})
}

fn run(doc: &serde_json::Value) -> Vec<sim::PieceResult> {
    let study = parse_study(doc.to_string().as_bytes()).unwrap();
    batch::run_all(&sim::Plan::new(study), 1, &|_, _, _| {}).unwrap()
}

/// 49 cases × 7 speeds = 343 spectral pieces on one thread (target: under 3 s).
#[divan::bench(sample_count = 5)]
fn sweep_7x7_at_7_speeds_one_thread() {
    let mut doc = base();
    doc["sweep"] = json!({"parameters": [
        {"path": "variants.electromechanical.r_n", "values": R_N},
        {"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 7}]});
    let pieces = run(&doc);
    assert_eq!(pieces.len(), 343);
    divan::black_box(pieces);
}

/// Baseline: the same 49 cases as 49 plain studies with the same overrides, one thread.
#[divan::bench(sample_count = 3)]
fn the_same_cases_as_49_plain_studies() {
    let mut n = 0;
    for r_n in R_N {
        for k_e in K_E {
            let mut doc = base();
            doc["vehicle"] = json!({"preset": "metro-81-717", "overrides": {"variants.electromechanical.r_n": r_n,
                "variants.electromechanical.k_e": k_e}});
            n += run(&doc).len();
        }
    }
    assert_eq!(n, 343);
}

/// One case alone (7 spectral pieces), one thread.
#[divan::bench(sample_count = 10)]
fn one_case_at_7_speeds() {
    divan::black_box(run(&base()));
}
