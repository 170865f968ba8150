//! A design point: what one sweep case or one evaluation of an optimisation changes. A design
//! parameter is a number of the vehicle by the dotted path of `vehicle.overrides`
//! (`variants.electromechanical.r_n`), or a number of one of the study's control laws by
//! `control_laws.<name>.<field>` (`control_laws.sky.c_sky_n_s_m`). A point holds both, so that
//! mixed paths work, and every law it changes is checked by the checks of a law in the
//! document ([`ControlLawSpec::check`], [`ControlLawSpec::check_car`],
//! [`ControlLawSpec::check_period`]).

use crate::sim::car::vehicle::VehicleParams;
use crate::sim::control::ControlLawSpec;
use crate::sim::error::InputError;

/// The prefix of a path into the study's control laws.
pub const LAW_PREFIX: &str = "control_laws.";

/// The car and the control laws of one design point (or of the study, its base).
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub vehicle: VehicleParams,
    /// The study's `control_laws`, in the document's order.
    pub laws: Vec<ControlLawSpec>,
    /// The study's time step, s: a law's period set by a point must be a whole number of them.
    pub dt_s: f64,
}

/// `control_laws.<name>.<field>` → (name, field); `None` for a vehicle path.
pub fn law_path(path: &str) -> Option<(&str, &str)> {
    let rest = path.strip_prefix(LAW_PREFIX)?;
    Some(rest.split_once('.').unwrap_or((rest, "")))
}

impl Point {
    pub fn new(vehicle: VehicleParams, laws: Vec<ControlLawSpec>, dt_s: f64) -> Point {
        Point {
            vehicle,
            laws,
            dt_s,
        }
    }

    /// This point with `values` set by path, validated: the vehicle as `vehicle.overrides` is,
    /// each law it changes as a law of the document is (and against the point's car). An
    /// unknown path, a law the study does not have or a field the law does not take is an
    /// error on field `path`, a value refused one on field `value`; the reason names the path.
    pub fn with<'a>(
        &self,
        values: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Point, InputError> {
        let mut laws = self.laws.clone();
        let mut changed = Vec::new();
        let mut overrides = Vec::new();
        for (path, value) in values {
            match law_path(path) {
                Some((name, field)) => {
                    let k = self.law_index(path, name)?;
                    let slot = laws[k].field_mut(field).ok_or_else(|| {
                        let why = takes(&self.laws[k], field);
                        InputError::new("path", format!("{path}: {why}"))
                    })?;
                    *slot = value;
                    changed.push((k, path, value));
                }
                None => overrides.push((path, value)),
            }
        }
        // A vehicle is read back through its JSON form only when a vehicle path asks it to.
        let vehicle = match overrides.is_empty() {
            true => self.vehicle.clone(),
            false => self.vehicle.with_overrides(overrides)?,
        };
        for (k, law) in laws.iter().enumerate() {
            let set: Vec<String> = changed
                .iter()
                .filter(|c| c.0 == k)
                .map(|(_, path, value)| format!("{path} = {value}"))
                .collect();
            if set.is_empty() {
                continue;
            }
            law.check()
                .and_then(|_| law.check_car(&vehicle))
                .and_then(|_| law.check_period(self.dt_s))
                .map_err(|e| {
                    let field = format!("{LAW_PREFIX}{}.{}", law.name, e.field);
                    InputError::new(
                        "value",
                        format!("{}: {field}: {}", set.join(", "), e.reason),
                    )
                })?;
        }
        Ok(Point {
            vehicle,
            laws,
            dt_s: self.dt_s,
        })
    }

    /// The index of the law `name` in the study, or why `path` names none.
    fn law_index(&self, path: &str, name: &str) -> Result<usize, InputError> {
        self.laws
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.laws.iter().map(|l| l.name.as_str()).collect();
                let have = match names.is_empty() {
                    true => "the study has no control_laws".to_string(),
                    false => format!("the study's control laws are {}", names.join(", ")),
                };
                InputError::new(
                    "path",
                    format!(
                        "{path}: no control law is named {name:?}; {have} \
                         (a law's parameter is control_laws.<name>.<field>)"
                    ),
                )
            })
    }
}

/// Why `field` is not a number `law` takes, and which it takes.
fn takes(law: &ControlLawSpec, field: &str) -> String {
    let known = law.numeric_fields().join(", ");
    let what = match ControlLawSpec::NUMERIC_FIELDS.contains(&field) {
        true => format!(
            "the {} law of {:?} takes no {field}",
            law.law.name(),
            law.name
        ),
        false => format!("{field:?} is not a number of a control law"),
    };
    format!("{what}; its parameters are {known}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn base() -> Point {
        let laws = serde_json::from_value(json!([
            {"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000},
            {"name": "mix", "law": "hybrid", "c_sky_n_s_m": 1, "c_ground_n_s_m": 1, "alpha": 0.5,
             "r_min_ohm": 1, "r_max_ohm": 2000}]))
        .unwrap();
        Point::new(VehicleParams::preset("metro-81-717").unwrap(), laws, 1e-3)
    }

    #[test]
    fn a_law_path_sets_that_law_and_a_vehicle_path_the_car() {
        let b = base();
        let p = b
            .with([
                ("control_laws.sky.c_sky_n_s_m", 20000.0),
                ("control_laws.mix.alpha", 0.25),
                ("body.mass", 30000.0),
            ])
            .unwrap();
        assert_eq!(p.laws[0].c_sky_n_s_m, Some(20000.0));
        assert_eq!(p.laws[1].alpha, Some(0.25));
        assert_eq!(p.vehicle.body.mass, 30000.0);
        let unchanged = b.with([("control_laws.sky.r_max_ohm", 2000.0)]).unwrap();
        assert_eq!(unchanged, b, "the same value, the same point");
        assert_eq!(b.with([]).unwrap(), b);
    }

    #[test]
    fn what_a_law_refuses_is_refused_at_the_point() {
        let b = base();
        let cases = [
            ("control_laws.sky.r_min_ohm", 3000.0, "value", "inverted"),
            ("control_laws.mix.alpha", 1.5, "value", "alpha"),
            ("control_laws.sky.sensor_lag_ms", -1.0, "value", "≥ 0"),
            ("control_laws.sky.alpha", 0.5, "path", "takes no alpha"),
            ("control_laws.sky.gain", 1.0, "path", "not a number"),
            ("control_laws.sky", 1.0, "path", "c_sky_n_s_m, r_min_ohm"),
            ("control_laws.skyy.c_sky_n_s_m", 1.0, "path", "sky, mix"),
            ("body.masss", 1.0, "path", "body.masss"),
        ];
        for (path, value, field, reason) in cases {
            let e = b.with([(path, value)]).expect_err(path);
            assert_eq!(e.field, field, "{path}: {e}");
            assert!(e.reason.contains(reason) && e.reason.contains(path), "{e}");
        }
        let none = Point::new(b.vehicle.clone(), vec![], b.dt_s);
        let e = none
            .with([("control_laws.sky.r_min_ohm", 1.0)])
            .unwrap_err();
        assert!(e.reason.contains("no control_laws"), "{e}");
        // A law checked against the point's car: with R_a = 0, r_min must be positive.
        let e = b
            .with([
                ("variants.electromechanical.r_a", 0.0),
                ("control_laws.sky.r_min_ohm", 0.0),
            ])
            .unwrap_err();
        assert!(
            e.field == "value" && e.reason.contains("short circuit"),
            "{e}"
        );
    }

    #[test]
    fn law_paths_are_told_from_vehicle_paths() {
        assert_eq!(law_path("control_laws.sky.alpha"), Some(("sky", "alpha")));
        assert_eq!(law_path("control_laws.sky"), Some(("sky", "")));
        assert_eq!(law_path("variants.electromechanical.r_n"), None);
    }
}
