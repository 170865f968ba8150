//! Parameter sweeps: `"sweep": {"parameters": [{"path": …, "values": […]}, {"path": …,
//! "from": …, "to": …, "steps": N}]}` → the Cartesian product of cases, each a set of
//! values by path: of the vehicle (the paths of `vehicle.overrides`) or of the study's
//! control laws (`control_laws.<name>.<field>`), a [`Point`] each.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::point::Point;
use crate::sim::error::InputError;

/// At most this many swept parameters (a heat map shows two; four is already 10⁴ cases).
pub const MAX_PARAMETERS: usize = 4;
/// At most this many values per parameter.
pub const MAX_VALUES: usize = 100;
/// At most this many cases in one sweep (the pieces are bounded separately by the study).
pub const MAX_CASES: usize = 2500;

/// The sweep of a study document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"parameters": [
    {"path": "variants.electromechanical.r_n", "values": [30, 90, 270]},
    {"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 7}]}))]
pub struct SweepSpec {
    /// 1–4 parameters; the cases are their Cartesian product, the last parameter varying
    /// fastest.
    pub parameters: Vec<SweptParameter>,
}

/// One swept parameter: a list of `values`, or an even range `from`, `to`, `steps`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 7}))]
pub struct SweptParameter {
    /// A numeric vehicle parameter by its dotted path, as in `vehicle.overrides`
    /// (`body.mass`, `variants.electromechanical.r_n`, …), or a number of one of the study's
    /// control laws, `control_laws.<name>.<field>` (`control_laws.sky.c_sky_n_s_m`).
    pub path: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<f64>,
    /// Number of evenly spaced values from `from` to `to`, both included (2–100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
}

/// One case of a sweep: a value for every swept path, in the order of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub parameters: Vec<(String, f64)>,
}

impl Case {
    /// `{"<path>": value, …}` as a JSON object (what every piece carries).
    pub fn to_json(&self) -> serde_json::Map<String, serde_json::Value> {
        self.parameters
            .iter()
            .map(|(p, v)| (p.clone(), serde_json::json!(v)))
            .collect()
    }

    /// The car and control laws of this case.
    pub fn apply(&self, base: &Point) -> Result<Point, InputError> {
        base.with(self.parameters.iter().map(|(p, v)| (p.as_str(), *v)))
    }
}

impl SweptParameter {
    /// The values of this parameter, checked; errors name the field within the parameter.
    pub fn values(&self) -> Result<Vec<f64>, InputError> {
        let range = [self.from.is_some(), self.to.is_some(), self.steps.is_some()];
        let values = match (&self.values, range) {
            (Some(v), [false, false, false]) => self.listed(v)?,
            (None, [true, true, true]) => self.range()?,
            (Some(_), _) => {
                return Err(InputError::new(
                    "values",
                    "give either `values` or `from`, `to` and `steps`, not both",
                ));
            }
            (None, _) => {
                let missing = ["from", "to", "steps"]
                    .iter()
                    .zip(range)
                    .find(|(_, given)| !given)
                    .map_or("values", |(name, _)| *name);
                return Err(InputError::new(
                    missing,
                    "missing: a swept parameter takes `values`, or `from`, `to` and `steps`",
                ));
            }
        };
        Ok(values)
    }

    fn listed(&self, v: &[f64]) -> Result<Vec<f64>, InputError> {
        if v.is_empty() || v.len() > MAX_VALUES {
            return Err(InputError::new(
                "values",
                format!("lists {} values; 1–{MAX_VALUES} are accepted", v.len()),
            ));
        }
        for (k, x) in v.iter().enumerate() {
            if !x.is_finite() {
                return Err(InputError::new(
                    format!("values[{k}]"),
                    "must be a finite number",
                ));
            }
            if v[..k].contains(x) {
                return Err(InputError::new(
                    format!("values[{k}]"),
                    format!("{x} is listed twice"),
                ));
            }
        }
        Ok(v.to_vec())
    }

    fn range(&self) -> Result<Vec<f64>, InputError> {
        let (from, to, steps) = (self.from.unwrap(), self.to.unwrap(), self.steps.unwrap());
        for (name, x) in [("from", from), ("to", to)] {
            if !x.is_finite() {
                return Err(InputError::new(name, "must be a finite number"));
            }
        }
        if !(2..=MAX_VALUES).contains(&steps) {
            return Err(InputError::new(
                "steps",
                format!("{steps} is outside 2–{MAX_VALUES}"),
            ));
        }
        if from == to {
            return Err(InputError::new("to", "equals `from`: the range is empty"));
        }
        let last = (steps - 1) as f64;
        // The ends exactly as given, so a range and a list of the same values agree.
        Ok((0..steps)
            .map(|k| match k {
                0 => from,
                k if k == steps - 1 => to,
                k => from + (to - from) * k as f64 / last,
            })
            .collect())
    }
}

/// The cases of a sweep, validated against the study's vehicle and control laws: every path
/// must be a numeric parameter and every value a valid one (a negative mass, or an r_min_ohm
/// above the law's r_max_ohm, names its `values[k]`). Errors are relative to the sweep
/// (`parameters[1].values[2]`).
pub fn expand(spec: &SweepSpec, base: &Point) -> Result<Vec<Case>, InputError> {
    let n = spec.parameters.len();
    if n == 0 || n > MAX_PARAMETERS {
        return Err(InputError::new(
            "parameters",
            format!("lists {n} parameters; 1–{MAX_PARAMETERS} are accepted"),
        ));
    }
    let mut axes = Vec::with_capacity(n);
    for (i, p) in spec.parameters.iter().enumerate() {
        let within = |e: InputError| e.within(&format!("parameters[{i}]"));
        if spec.parameters[..i].iter().any(|q| q.path == p.path) {
            return Err(within(InputError::new(
                "path",
                format!("{:?} is swept twice", p.path),
            )));
        }
        let values = p.values().map_err(within)?;
        for (k, &v) in values.iter().enumerate() {
            base.with([(p.path.as_str(), v)]).map_err(|e| {
                let field = match (e.field.as_str(), &p.values) {
                    ("path", _) => "path".to_string(),
                    (_, Some(_)) => format!("values[{k}]"),
                    (_, None) if k == 0 => "from".to_string(),
                    (_, None) if k + 1 == values.len() => "to".to_string(),
                    (_, None) => "steps".to_string(),
                };
                within(InputError::new(field, e.reason))
            })?;
        }
        axes.push((p.path.clone(), values));
    }
    let total = axes
        .iter()
        .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()));
    match total {
        Some(t) if t <= MAX_CASES => {}
        _ => {
            return Err(InputError::new(
                "parameters",
                format!(
                    "the sweep has {} cases; at most {MAX_CASES} are accepted",
                    axes.iter()
                        .map(|(_, v)| v.len().to_string())
                        .collect::<Vec<_>>()
                        .join(" × ")
                ),
            ));
        }
    }
    Ok(product(&axes))
}

/// The Cartesian product, the last axis fastest.
fn product(axes: &[(String, Vec<f64>)]) -> Vec<Case> {
    let mut cases = vec![Case { parameters: vec![] }];
    for (path, values) in axes {
        cases = cases
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |&v| {
                    let mut parameters = c.parameters.clone();
                    parameters.push((path.clone(), v));
                    Case { parameters }
                })
            })
            .collect();
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    use crate::sim::car::vehicle::VehicleParams;

    fn preset() -> VehicleParams {
        VehicleParams::preset("metro-81-717").unwrap()
    }

    fn car() -> Point {
        Point::new(preset(), vec![], 1e-3)
    }

    fn spec(v: serde_json::Value) -> SweepSpec {
        serde_json::from_value(v).unwrap()
    }

    #[test]
    fn the_issue_example_is_a_product_of_three_by_seven() {
        let s = spec(json!({"parameters": [
            {"path": "variants.electromechanical.r_n", "values": [30, 90, 270]},
            {"path": "variants.electromechanical.k_e", "from": 1600, "to": 3400, "steps": 7}]}));
        let cases = expand(&s, &car()).unwrap();
        assert_eq!(cases.len(), 21);
        assert_eq!(
            cases[0].parameters,
            vec![
                ("variants.electromechanical.r_n".to_string(), 30.0),
                ("variants.electromechanical.k_e".to_string(), 1600.0)
            ]
        );
        assert_eq!(cases[1].parameters[1].1, 1900.0);
        assert_eq!(cases[6].parameters[1].1, 3400.0);
        assert_eq!(cases[7].parameters[0].1, 90.0);
        let v = cases[20].apply(&car()).unwrap().vehicle;
        assert_eq!(
            (
                v.variants.electromechanical.r_n,
                v.variants.electromechanical.k_e
            ),
            (270.0, 3400.0)
        );
        assert_eq!(v.body, preset().body);
        assert_eq!(
            serde_json::Value::Object(cases[20].to_json()),
            json!({"variants.electromechanical.r_n": 270.0, "variants.electromechanical.k_e": 3400.0})
        );
    }

    #[test]
    fn bad_sweeps_name_the_field() {
        let cases = [
            (json!({"parameters": []}), "parameters"),
            (
                json!({"parameters": [{"path": "body.masss", "values": [1]}]}),
                "parameters[0].path",
            ),
            (
                json!({"parameters": [{"path": "body", "values": [1]}]}),
                "parameters[0].path",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "values": [30000, -1]}]}),
                "parameters[0].values[1]",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "values": [30000, 30000]}]}),
                "parameters[0].values[1]",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "values": []}]}),
                "parameters[0].values",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "from": 1, "to": 2}]}),
                "parameters[0].steps",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "from": 1, "to": 2, "steps": 1}]}),
                "parameters[0].steps",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "from": 2, "to": 2, "steps": 3}]}),
                "parameters[0].to",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "values": [1], "from": 1}]}),
                "parameters[0].values",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "from": -10, "to": 20000, "steps": 3}]}),
                "parameters[0].from",
            ),
            (
                json!({"parameters": [{"path": "body.mass", "values": [3e4]}, {"path": "body.mass", "values": [2e4]}]}),
                "parameters[1].path",
            ),
            (
                json!({"parameters": [
                {"path": "body.mass", "from": 2e4, "to": 4e4, "steps": 100},
                {"path": "bogie.mass", "from": 5e3, "to": 8e3, "steps": 100}]}),
                "parameters",
            ),
        ];
        for (doc, field) in cases {
            let err = expand(&spec(doc.clone()), &car()).expect_err(&doc.to_string());
            assert_eq!(err.field, field, "{doc}: {err}");
        }
        let unknown = serde_json::from_value::<SweepSpec>(
            json!({"parameters": [{"path": "body.mass", "value": [1]}]}),
        );
        assert!(unknown.is_err());
    }

    fn study(doc: serde_json::Value) -> crate::sim::Study {
        crate::sim::parse_study(doc.to_string().as_bytes()).unwrap()
    }

    #[test]
    fn a_swept_case_equals_the_plain_study_number_for_number() {
        use crate::sim::run_piece;
        for method in ["spectral", "time"] {
            let base = json!({"speeds_kmh": [50, 90], "method": method, "samples": 4096,
                "warmup_s": 1, "vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 30000}}});
            let mut swept = base.clone();
            swept["sweep"] = json!({"parameters": [
                {"path": "variants.electromechanical.r_n", "values": [30, 270]},
                {"path": "primary.c1", "from": 10000, "to": 20000, "steps": 3}]});
            let s = study(swept);
            assert_eq!((s.cases().len(), s.pieces().len()), (6, 24));
            // Case 4 is r_n = 270, c1 = 15000; its piece 2 is 90 km/h, spring.
            let mut plain = base.clone();
            plain["vehicle"]["overrides"]["variants.electromechanical.r_n"] = json!(270);
            plain["vehicle"]["overrides"]["primary.c1"] = json!(15000);
            let p = study(plain);
            for k in 0..4 {
                let a = run_piece(&s, 4 * 4 + k).unwrap();
                let b = run_piece(&p, k).unwrap();
                assert_eq!(a.index, 16 + k);
                assert_eq!(a.indicators, b.indicators, "{method}, piece {k}");
                assert_eq!(a.details, b.details);
                assert_eq!(
                    serde_json::Value::Object(a.parameters.unwrap()),
                    json!({"variants.electromechanical.r_n": 270.0, "primary.c1": 15000.0})
                );
            }
        }
    }

    #[test]
    fn a_swept_law_case_equals_the_plain_study_with_that_law() {
        use crate::sim::run_piece;
        let sky = json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
            "r_min_ohm": 1, "r_max_ohm": 2000});
        let base = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
            "variants": ["electromechanical"], "control_laws": [sky]});
        let mut swept = base.clone();
        // A law path and a vehicle path in one sweep.
        swept["sweep"] = json!({"parameters": [
            {"path": "control_laws.sky.c_sky_n_s_m", "values": [20000, 80000]},
            {"path": "variants.electromechanical.k_e", "values": [2000, 3000]}]});
        let s = study(swept);
        assert_eq!((s.cases().len(), s.pieces().len()), (4, 8));
        // Case 3 is c_sky = 80000, k_e = 3000; its pieces are electromechanical, then sky.
        let mut plain = base.clone();
        plain["control_laws"][0]["c_sky_n_s_m"] = json!(80000);
        plain["vehicle"] = json!({"preset": "metro-81-717",
            "overrides": {"variants.electromechanical.k_e": 3000}});
        let p = study(plain);
        for k in 0..2 {
            let (a, b) = (run_piece(&s, 6 + k).unwrap(), run_piece(&p, k).unwrap());
            assert_eq!(
                (a.variant, a.indicators),
                (b.variant, b.indicators),
                "piece {k}"
            );
            assert_eq!(
                serde_json::Value::Object(a.parameters.unwrap()),
                json!({"control_laws.sky.c_sky_n_s_m": 80000.0,
                    "variants.electromechanical.k_e": 3000.0})
            );
        }
        // The gain changes the controlled variant, not the passive one.
        let (low, high) = (run_piece(&s, 3).unwrap(), run_piece(&s, 7).unwrap());
        assert_ne!(low.indicators["zdd1"], high.indicators["zdd1"]);
        let (low, high) = (run_piece(&s, 2).unwrap(), run_piece(&s, 6).unwrap());
        assert_eq!(low.indicators, high.indicators);
    }

    #[test]
    fn bad_law_paths_name_the_field() {
        let sky = json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
            "r_min_ohm": 1, "r_max_ohm": 2000});
        let cases = [
            (
                json!({"path": "control_laws.skyy.c_sky_n_s_m", "values": [1]}),
                "parameters[0].path",
            ),
            (
                json!({"path": "control_laws.sky.alpha", "values": [0.5]}),
                "parameters[0].path",
            ),
            (
                json!({"path": "control_laws.sky.r_min_ohm", "values": [1, 3000]}),
                "parameters[0].values[1]",
            ),
            (
                json!({"path": "control_laws.sky.r_max_ohm", "from": 0.5, "to": 9, "steps": 3}),
                "parameters[0].from",
            ),
            (
                json!({"path": "control_laws.sky.c_sky_n_s_m", "from": 0, "to": -1, "steps": 2}),
                "parameters[0].to",
            ),
            // A period that is not a whole number of the study's 1 ms steps, as in the document.
            (
                json!({"path": "control_laws.sky.control_period_ms", "values": [1, 1.5]}),
                "parameters[0].values[1]",
            ),
        ];
        let laws = vec![serde_json::from_value(sky).unwrap()];
        let base = Point::new(preset(), laws, 1e-3);
        for (p, field) in cases {
            let doc = json!({"parameters": [p]});
            let err = expand(&spec(doc.clone()), &base).expect_err(&doc.to_string());
            assert_eq!(err.field, field, "{doc}: {err}");
        }
        // Each value alone is valid, their combination inverts the range.
        let both = json!({"speeds_kmh": [80], "samples": 4096, "warmup_s": 1,
            "control_laws": [{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000,
                "r_min_ohm": 1, "r_max_ohm": 2000}],
            "sweep": {"parameters": [{"path": "control_laws.sky.r_min_ohm", "values": [1, 100]},
                {"path": "control_laws.sky.r_max_ohm", "values": [50, 2000]}]}});
        let err = crate::sim::parse_study(both.to_string().as_bytes()).unwrap_err();
        assert!(
            err.field == "sweep" && err.reason.contains("control_laws.sky.r_max_ohm = 50"),
            "{err}"
        );
    }

    #[test]
    fn sweeps_are_bounded_and_results_go_by_case() {
        let too_many = json!({"speeds_kmh": [40, 50, 60, 70, 80, 90, 100], "method": "spectral",
            "sweep": {"parameters": [{"path": "body.mass", "from": 2e4, "to": 4e4, "steps": 100},
                {"path": "bogie.mass", "from": 5e3, "to": 8e3, "steps": 10}]}});
        let err = crate::sim::parse_study(too_many.to_string().as_bytes()).unwrap_err();
        assert_eq!(err.field, "sweep");
        let invalid = json!({"sweep": {"parameters": [{"path": "geometry.a", "values": [1.0, 5.0]},
            {"path": "geometry.l", "values": [6.3, 4.0]}]}});
        let err = crate::sim::parse_study(invalid.to_string().as_bytes()).unwrap_err();
        assert!(
            err.field == "sweep" && err.reason.contains("geometry.a = 5"),
            "{err}"
        );
        let s = study(
            json!({"speeds_kmh": [60], "method": "spectral", "variants": ["electromechanical"],
            "sweep": {"parameters": [{"path": "variants.electromechanical.r_n", "values": [30, 270]}]}}),
        );
        let plan = crate::sim::Plan::new(s.clone());
        let pieces: Vec<_> = (0..2).map(|k| plan.run_piece(k).unwrap()).collect();
        let r = crate::sim::assemble(&s, &pieces);
        assert!(r.allowable_speed.is_empty() && r.power_curve.is_empty());
        assert_eq!(r.cases.len(), 2);
        assert_eq!(
            r.cases[1].power_curve[0].power_w,
            pieces[1].indicators["power_total"].value
        );
        let csv = crate::sim::results_csv(&r);
        let mut lines = csv.lines();
        assert!(
            lines
                .next()
                .unwrap()
                .starts_with("speed_kmh,variant,control_law,variants.electromechanical.r_n,")
        );
        assert!(
            lines
                .nth(1)
                .unwrap()
                .starts_with("60,electromechanical,,270,")
        );
    }

    #[test]
    fn a_range_ends_exactly_on_its_ends() {
        let p = SweptParameter {
            path: "body.mass".into(),
            values: None,
            from: Some(0.1),
            to: Some(0.7),
            steps: Some(7),
        };
        let v = p.values().unwrap();
        assert_eq!((v[0], v[6], v.len()), (0.1, 0.7, 7));
        assert!((v[3] - 0.4).abs() < 1e-15);
    }
}
