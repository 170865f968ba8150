//! docs/reference-vehicle.md, generated from the preset: every parameter with its symbol,
//! meaning, unit and source, and the fit to Table 3.

use std::fmt::Write as _;

use serde_json::Value;

use crate::{read, repo_file, updating};

/// Symbol, meaning and unit of every parameter of the preset, in its order.
const PARAMETERS: &[(&str, &str, &str, &str)] = &[
    (
        "geometry.l",
        "l",
        "half the distance between the bogie pivots",
        "m",
    ),
    ("geometry.a", "a", "half the bogie wheelbase", "m"),
    (
        "geometry.b1",
        "b1",
        "half the lateral spacing of the axle-box sets",
        "m",
    ),
    (
        "geometry.b2",
        "b2",
        "half the lateral spacing of the central sets",
        "m",
    ),
    (
        "geometry.s",
        "s",
        "half the spacing of the wheel–rail contact points",
        "m",
    ),
    (
        "geometry.l_c",
        "l_c",
        "distance of each coupler from the car centre",
        "m",
    ),
    ("body.mass", "M", "body mass", "kg"),
    ("body.pitch_inertia", "J_by", "body pitch inertia", "kg·m²"),
    ("body.roll_inertia", "J_bx", "body roll inertia", "kg·m²"),
    ("bogie.mass", "m_t", "bogie mass (each)", "kg"),
    (
        "bogie.pitch_inertia",
        "J_ty",
        "bogie pitch inertia",
        "kg·m²",
    ),
    ("bogie.roll_inertia", "J_tx", "bogie roll inertia", "kg·m²"),
    ("wheelset.mass", "m_w", "wheelset mass (each)", "kg"),
    (
        "wheelset.roll_inertia",
        "J_wx",
        "wheelset roll inertia",
        "kg·m²",
    ),
    ("primary.k1", "k1", "stiffness of one axle-box set", "N/m"),
    ("primary.c1", "c1", "damping of one axle-box set", "N·s/m"),
    (
        "track_support.k3",
        "k3",
        "track and contact stiffness under one wheel",
        "N/m",
    ),
    (
        "track_support.c3",
        "c3",
        "track and contact damping under one wheel",
        "N·s/m",
    ),
    (
        "variants.spring.k2",
        "k2",
        "stiffness of one central set (spring variant)",
        "N/m",
    ),
    (
        "variants.spring.c2",
        "c2",
        "damping of one central set (spring variant)",
        "N·s/m",
    ),
    (
        "variants.electromechanical.k2",
        "k2",
        "spring of one absorber",
        "N/m",
    ),
    (
        "variants.electromechanical.c2",
        "c2",
        "parasitic damping of one absorber",
        "N·s/m",
    ),
    (
        "variants.electromechanical.k_e",
        "k_e",
        "machine constant",
        "V·s/m",
    ),
    (
        "variants.electromechanical.r_a",
        "R_a",
        "armature resistance",
        "Ω",
    ),
    (
        "variants.electromechanical.l_a",
        "L_a",
        "armature inductance",
        "H",
    ),
    (
        "variants.electromechanical.r_n",
        "R_n",
        "load resistance",
        "Ω",
    ),
];

/// The numeric parameters of the preset by dotted path.
fn numeric_leaves(v: &Value, path: &str, out: &mut Vec<String>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                if path.is_empty() && matches!(k.as_str(), "sources" | "fit") {
                    continue;
                }
                numeric_leaves(child, &p, out);
            }
        }
        Value::Number(_) => out.push(path.to_string()),
        _ => {}
    }
}

fn reference_vehicle_page(preset: &Value) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# The reference vehicle: metro car 81-717\n\n\
         <!-- Generated from src/sim/car/metro-81-717.json by tests/readme/reference_vehicle.rs; edit the preset and \
         run `UPDATE_DOCS=1 cargo test --test readme` rather than this page. -->\n\n\
         The preset `{}` is the car of the paper cited in [model.md](model.md), embedded in the \
         binary from `src/sim/car/metro-81-717.json`. A study uses it with `\"vehicle\": {{\"preset\": \
         \"{0}\"}}` and may override any value by its dotted path, e.g. `\"overrides\": \
         {{\"body.mass\": 30000}}` (docs/model.md §7).\n\n{}\n",
        preset["name"].as_str().unwrap(),
        preset["description"].as_str().unwrap()
    );
    let _ = writeln!(out, "## Parameters\n");
    let _ = writeln!(
        out,
        "| parameter | symbol | meaning | value | unit | source |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    let mut leaves = Vec::new();
    numeric_leaves(preset, "", &mut leaves);
    let mut present: Vec<&str> = leaves.iter().map(String::as_str).collect();
    let mut documented: Vec<&str> = PARAMETERS.iter().map(|p| p.0).collect();
    present.sort_unstable();
    documented.sort_unstable();
    assert_eq!(
        present, documented,
        "the preset's parameters and the table of tests/readme/reference_vehicle.rs differ: give each a symbol, \
         a meaning and a unit"
    );
    for (path, symbol, meaning, unit) in PARAMETERS {
        let value = preset
            .pointer(&format!("/{}", path.replace('.', "/")))
            .unwrap();
        let source = preset["sources"][path]
            .as_str()
            .unwrap_or_else(|| panic!("the preset gives no source for {path}"));
        let _ = writeln!(
            out,
            "| `{path}` | {symbol} | {meaning} | {value} | {unit} | {source} |"
        );
    }
    let fit = &preset["fit"];
    let _ = writeln!(
        out,
        "\n## The fit to Table 3\n\n{}.\n\nNatural frequencies in Hz: the paper's Table 3, the \
         fitting program's own implementation of the model, and the difference. A unit test \
         (`src/sim/car/modal.rs`) keeps metrodyn's model within 5e-5 Hz of these values; \
         `metrodyn validate` prints metrodyn's beside the paper's.\n",
        fit["method"].as_str().unwrap()
    );
    let _ = writeln!(
        out,
        "| kind of motion | spring: paper | model | difference | electromechanical: paper | model | difference |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    let kinds = fit["table3_paper_hz"]["spring"].as_object().unwrap();
    for kind in kinds.keys() {
        let mut row = format!("| {kind} |");
        for variant in ["spring", "electromechanical"] {
            let at = |section: &str| fit[section][variant][kind].as_f64().unwrap();
            let _ = write!(
                row,
                " {} | {} | {:+.2} % |",
                at("table3_paper_hz"),
                at("model_hz"),
                at("residuals_percent")
            );
        }
        let _ = writeln!(out, "{row}");
    }
    out
}

#[test]
fn the_reference_vehicle_page_is_the_preset() {
    let preset: Value = serde_json::from_str(metrodyn::sim::car::vehicle::PRESET_81_717).unwrap();
    let want = reference_vehicle_page(&preset);
    let path = "docs/reference-vehicle.md";
    if updating() {
        std::fs::write(repo_file(path), &want).unwrap();
        return;
    }
    let have = read(path);
    assert!(
        have == want,
        "{path} is stale: UPDATE_DOCS=1 cargo test --test readme rewrites it from the preset"
    );
}
