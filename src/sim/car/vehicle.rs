//! Vehicle parameters (docs/model.md §1–2, docs/reference-vehicle.md): the preset, overrides by
//! dotted path, and validation that names the offending field.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use super::model::G;
use super::nonlinear::{self, Contact, ContactLaw, OPTIONAL_PATHS, Stop, StopSet, Stops};
use crate::sim::error::{InputError, is_dotted_path, non_negative, positive};

/// The built-in preset: the paper's car (docs/reference-vehicle.md is generated from it).
pub const PRESET_81_717: &str = include_str!("metro-81-717.json");
pub const PRESET_NAMES: [&str; 1] = ["metro-81-717"];
/// The preset of a `vehicle` that names none (`{}`, `{"overrides": …}`) or is left out.
pub const DEFAULT_PRESET: &str = PRESET_NAMES[0];
/// The largest length of the geometry, m.
pub const MAX_DIMENSION_M: f64 = 100.0;

pub use super::variant::{ControlName, Variant};

/// Geometry in metres: pivots at x = ±l, wheelsets at ±l ± a, springs at y = ±b1 (primary),
/// ±b2 (central), wheels at ±s, couplers at x = ±l_c.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    pub l: f64,
    pub a: f64,
    pub b1: f64,
    pub b2: f64,
    pub s: f64,
    pub l_c: f64,
}

/// A rigid body with bounce, pitch and roll (kg, kg·m²).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RigidBody {
    pub mass: f64,
    pub pitch_inertia: f64,
    pub roll_inertia: f64,
}

/// A wheelset: bounce and roll only (kg, kg·m²).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Wheelset {
    pub mass: f64,
    pub roll_inertia: f64,
}

/// Primary (axle-box) set, per set: N/m, N·s/m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Primary {
    pub k1: f64,
    pub c1: f64,
}

/// Equivalent track and contact support under each wheel: N/m, N·s/m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackSupport {
    pub k3: f64,
    pub c3: f64,
}

/// Central set of the `spring` variant: N/m, N·s/m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SpringCentral {
    pub k2: f64,
    pub c2: f64,
}

/// Central set of the `electromechanical` variant: spring, parasitic damping and the machine
/// (k_e in N/A = V·s/m, resistances in Ω, inductance in H).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ElectromechanicalCentral {
    pub k2: f64,
    pub c2: f64,
    pub k_e: f64,
    pub r_a: f64,
    pub l_a: f64,
    pub r_n: f64,
    /// Current limit of the machine, A (docs/nonlinear.md §1): off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub i_max_a: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = VehicleVariants)]
pub struct Variants {
    pub spring: SpringCentral,
    pub electromechanical: ElectromechanicalCentral,
}

/// The full parameter set of a car, field names as in the preset `metro-81-717.json`, SI units
/// (`GET /v1/presets/metro-81-717` is one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    #[serde(default)]
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub geometry: Geometry,
    pub body: RigidBody,
    pub bogie: RigidBody,
    pub wheelset: Wheelset,
    pub primary: Primary,
    pub track_support: TrackSupport,
    pub variants: Variants,
    /// Wheel–rail contact that can lift (docs/nonlinear.md): off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<Contact>,
    /// Bump stops of the central and the primary sets: off when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stops: Option<Stops>,
    /// Provenance of the values (free-form, kept so a preset round-trips).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Value)]
    pub sources: Option<Value>,
    /// How the preset was fitted (free-form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Value)]
    pub fit: Option<Value>,
}

/// The permanent-magnet machine of one absorber (docs/model.md §2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Absorber {
    pub k_e: f64,
    pub r_a: f64,
    pub l_a: f64,
    pub r_n: f64,
}

impl Absorber {
    /// Total circuit resistance R_a + R_n.
    pub fn resistance(&self) -> f64 {
        self.r_a + self.r_n
    }

    /// Low-frequency damping of the absorber, c_em = k_e²/(R_a + R_n).
    pub fn damping(&self) -> f64 {
        self.k_e * self.k_e / self.resistance()
    }
}

/// The central stage of one variant, resolved from the parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Central {
    pub k2: f64,
    pub c2: f64,
    pub absorber: Option<Absorber>,
}

impl VehicleParams {
    /// The named preset, or an error listing the presets there are.
    pub fn preset(name: &str) -> Result<VehicleParams, InputError> {
        Ok(serde_json::from_value(preset_value(name)?).expect("embedded preset parses"))
    }

    /// A preset with overrides applied by dotted path (`"body.mass": 30000`), validated.
    pub fn from_preset(
        name: &str,
        overrides: &serde_json::Map<String, Value>,
    ) -> Result<VehicleParams, InputError> {
        let mut doc = preset_value(name)?;
        for (path, value) in overrides {
            apply_override(&mut doc, path, value).map_err(|e| override_error(path, e))?;
        }
        if doc.get("contact").is_some_and(|c| c.get("law").is_none()) {
            return Err(InputError::new(
                "overrides.contact.law",
                "a contact needs its law, `linear` or `hertz`",
            ));
        }
        // The path of a value serde refuses (`contact.law` = "herz") names the override.
        let params: VehicleParams = serde_path_to_error::deserialize(doc).map_err(|e| {
            let field = match e.path().to_string() {
                p if p == "." => "overrides".to_string(),
                p => format!("overrides.{p}"),
            };
            InputError::new(field, e.into_inner().to_string())
        })?;
        params.validate()?;
        Ok(params)
    }

    /// These parameters with numbers replaced by dotted path (a sweep case), validated. An
    /// unknown or non-numeric path is an error on field `path`, a value the car cannot have
    /// one on field `value`; the reason names the parameter.
    pub fn with_overrides<'a>(
        &self,
        overrides: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<VehicleParams, InputError> {
        let mut doc = serde_json::to_value(self).expect("parameters serialize");
        for (path, value) in overrides {
            apply_override(&mut doc, path, &serde_json::json!(value))
                .map_err(|e| InputError::new("path", format!("{path}: {e}")))?;
        }
        let params: VehicleParams =
            serde_json::from_value(doc).map_err(|e| InputError::new("value", e.to_string()))?;
        params
            .validate()
            .map_err(|e| InputError::new("value", e.to_string()))?;
        Ok(params)
    }

    /// The central stage of `variant` (a controlled one's with the passive R_n).
    pub fn central(&self, variant: Variant) -> Central {
        match variant {
            Variant::Spring => Central {
                k2: self.variants.spring.k2,
                c2: self.variants.spring.c2,
                absorber: None,
            },
            // A controlled variant is the electromechanical car; its law sets R_n in time.
            Variant::Electromechanical | Variant::Controlled(_) => {
                let em = &self.variants.electromechanical;
                Central {
                    k2: em.k2,
                    c2: em.c2,
                    absorber: Some(Absorber {
                        k_e: em.k_e,
                        r_a: em.r_a,
                        l_a: em.l_a,
                        r_n: em.r_n,
                    }),
                }
            }
        }
    }

    /// Check every value; the error names the field (`body.mass`) and the value found.
    pub fn validate(&self) -> Result<(), InputError> {
        let g = &self.geometry;
        for (field, v) in [
            ("geometry.l", g.l),
            ("geometry.a", g.a),
            ("geometry.b1", g.b1),
            ("geometry.b2", g.b2),
            ("geometry.s", g.s),
            ("geometry.l_c", g.l_c),
        ] {
            positive(field, v)?;
            if v > MAX_DIMENSION_M {
                return Err(InputError::new(
                    field,
                    format!("{v} m is not a railway-car dimension (at most {MAX_DIMENSION_M} m)"),
                ));
            }
        }
        if g.a >= g.l {
            return Err(InputError::new(
                "geometry.a",
                format!(
                    "half wheelbase {} m must be smaller than the half pivot distance l = {} m",
                    g.a, g.l
                ),
            ));
        }
        self.validate_bodies()?;
        self.validate_springs()?;
        self.validate_nonlinear()
    }

    fn validate_nonlinear(&self) -> Result<(), InputError> {
        if let Some(contact) = &self.contact {
            nonlinear::check_contact(contact)?;
            self.track_in_series()?;
        }
        if let Some(stops) = &self.stops {
            nonlinear::check_stops(stops)?;
        }
        let em = &self.variants.electromechanical;
        if let Some(i_max) = em.i_max_a {
            nonlinear::check_current_limit(i_max, em.l_a)?;
        }
        Ok(())
    }

    /// The nonlinear elements `variant` has, by the field that switches each on (empty for
    /// the linear car): `contact`, `stops.central`, `stops.primary` (a stop with its stiffness;
    /// a declared clearance is not one), `variants.electromechanical.i_max_a` (absorbers only).
    pub fn nonlinear_elements(&self, variant: Variant) -> Vec<&'static str> {
        let current = variant.has_absorbers() && self.variants.electromechanical.i_max_a.is_some();
        let integrated = |set| self.stop(set).is_some();
        [
            ("contact", self.contact.is_some()),
            ("stops.central", integrated(StopSet::Central)),
            ("stops.primary", integrated(StopSet::Primary)),
            ("variants.electromechanical.i_max_a", current),
        ]
        .into_iter()
        .filter_map(|(name, on)| on.then_some(name))
        .collect()
    }

    /// The bump stop of `set` the car integrates (one with its stiffness `k_n_m`), if any.
    pub fn stop(&self, set: StopSet) -> Option<&Stop> {
        let stop = self.stops.as_ref()?.of(set)?;
        stop.is_integrated().then_some(stop)
    }

    /// The declared clearance of `set` (docs/nonlinear.md §5: clearances without a stiffness,
    /// not integrated), m: the smaller of its two sides. `None` without one, or with a stop.
    pub fn declared_clearance(&self, set: StopSet) -> Option<f64> {
        let stop = self.stops.as_ref()?.of(set)?;
        if stop.is_integrated() {
            return None;
        }
        Some(stop.clearance_up_m?.min(stop.clearance_down_m?))
    }

    /// The Hertz constant of the contact (N/m^1.5), given or by default Hertz theory's from
    /// the wheel's and the rail head's radii; `None` unless the law is `hertz`.
    pub fn hertz_constant(&self) -> Option<f64> {
        let contact = self
            .contact
            .as_ref()
            .filter(|c| c.law == ContactLaw::Hertz)?;
        Some(contact.hertz_constant())
    }

    /// The static load on a wheel, N.
    pub fn wheel_load(&self) -> f64 {
        let (mb, mt, mw) = (self.body.mass, self.bogie.mass, self.wheelset.mass);
        (mb + 2.0 * mt + 4.0 * mw) * G / 8.0
    }

    /// The track (k_t, c_t) under a Hertz contact's rail node (docs/nonlinear.md §1); an
    /// error on `contact.c_h` when the contact is too soft for any track in series.
    pub fn track_in_series(&self) -> Result<Option<(f64, f64)>, InputError> {
        let Some(c_h) = self.hertz_constant() else {
            return Ok(None);
        };
        let ts = &self.track_support;
        nonlinear::track_in_series(c_h, self.wheel_load(), ts.k3, ts.c3).map(Some)
    }

    fn validate_bodies(&self) -> Result<(), InputError> {
        for (field, v) in [
            ("body.mass", self.body.mass),
            ("body.pitch_inertia", self.body.pitch_inertia),
            ("body.roll_inertia", self.body.roll_inertia),
            ("bogie.mass", self.bogie.mass),
            ("bogie.pitch_inertia", self.bogie.pitch_inertia),
            ("bogie.roll_inertia", self.bogie.roll_inertia),
            ("wheelset.mass", self.wheelset.mass),
            ("wheelset.roll_inertia", self.wheelset.roll_inertia),
        ] {
            positive(field, v)?;
        }
        Ok(())
    }

    fn validate_springs(&self) -> Result<(), InputError> {
        let s = &self.variants.spring;
        let em = &self.variants.electromechanical;
        for (field, v) in [
            ("primary.k1", self.primary.k1),
            ("track_support.k3", self.track_support.k3),
            ("variants.spring.k2", s.k2),
            ("variants.electromechanical.k2", em.k2),
            ("variants.electromechanical.k_e", em.k_e),
            ("variants.electromechanical.r_n", em.r_n),
        ] {
            positive(field, v)?;
        }
        for (field, v) in [
            ("primary.c1", self.primary.c1),
            ("track_support.c3", self.track_support.c3),
            ("variants.spring.c2", s.c2),
            ("variants.electromechanical.c2", em.c2),
            ("variants.electromechanical.r_a", em.r_a),
            ("variants.electromechanical.l_a", em.l_a),
        ] {
            non_negative(field, v)?;
        }
        Ok(())
    }
}

/// The error of the override at `path`: on its own field (`overrides.body.mass`), or on
/// `overrides` for a key that is no dotted path (`""`, `body..mass`), which the reason names.
fn override_error(path: &str, reason: String) -> InputError {
    match is_dotted_path(path) {
        true => InputError::new(format!("overrides.{path}"), reason),
        false => InputError::new("overrides", format!("{path:?}: {reason}")),
    }
}

fn preset_value(name: &str) -> Result<Value, InputError> {
    match name {
        "metro-81-717" => Ok(serde_json::from_str(PRESET_81_717).expect("embedded preset is JSON")),
        other => Err(InputError::new(
            "preset",
            format!(
                "unknown preset {other:?}; known presets: {}",
                PRESET_NAMES.join(", ")
            ),
        )),
    }
}

/// Replace the number at a dotted path; only existing numeric parameters can be overridden, so
/// a typo is an error rather than a silently ignored field.
fn apply_override(doc: &mut Value, path: &str, value: &Value) -> Result<(), String> {
    // The optional parameters (the nonlinear elements) may be absent from the preset: their
    // groups are made as the path goes, and `contact.law` takes a string.
    let optional = OPTIONAL_PATHS.iter().find(|(p, _)| *p == path);
    let mut node = doc;
    for key in path.split('.') {
        if matches!(key, "sources" | "fit" | "name" | "description") {
            return Err("is metadata, not a parameter".into());
        }
        if optional.is_some()
            && node.get(key).is_none()
            && let Some(group) = node.as_object_mut()
        {
            group.insert(key.to_string(), Value::Object(Default::default()));
        }
        node = node
            .get_mut(key)
            .ok_or_else(|| format!("no parameter {path:?} in the preset"))?;
    }
    let textual = optional.is_some_and(|(_, text)| *text);
    if textual {
        if !value.is_string() {
            return Err(format!("must be a string, got {value}"));
        }
    } else if !(node.is_number() || optional.is_some()) {
        return Err(format!("{path:?} is a group of parameters, not a number"));
    } else if !value.is_number() {
        return Err(format!("must be a number, got {value}"));
    }
    *node = value.clone();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn overrides(v: Value) -> serde_json::Map<String, Value> {
        v.as_object().unwrap().clone()
    }

    #[test]
    fn preset_parses_validates_and_names_the_paper_springs() {
        let p = VehicleParams::preset("metro-81-717").unwrap();
        p.validate().unwrap();
        assert_eq!(p.variants.spring.k2, 2_174_200.0);
        assert_eq!(p.variants.electromechanical.k2, 1_311_200.0);
    }

    #[test]
    fn override_replaces_one_number() {
        let p = VehicleParams::from_preset("metro-81-717", &overrides(json!({"body.mass": 30000})))
            .unwrap();
        assert_eq!(p.body.mass, 30000.0);
        assert_eq!(p.bogie.mass, 8000.0);
    }

    #[test]
    fn bad_overrides_name_the_field() {
        let cases = [
            (json!({"body.mass": -1}), "overrides.body.mass"),
            (json!({"body.mass": 0}), "overrides.body.mass"),
            (json!({"body.masss": 1}), "overrides.body.masss"),
            (json!({"body": 1}), "overrides.body"),
            (json!({"body.mass": "heavy"}), "overrides.body.mass"),
            (json!({"geometry.a": 7.0}), "overrides.geometry.a"),
        ];
        for (ov, field) in cases {
            let err = VehicleParams::from_preset("metro-81-717", &overrides(ov.clone()));
            let err = err.expect_err(&format!("{ov} must fail"));
            // Validation errors name the parameter itself; parse errors the override path.
            assert!(
                field.ends_with(&err.field) || err.field == field,
                "{ov}: field {:?}, want {field:?}",
                err.field
            );
        }
    }

    #[test]
    fn unknown_preset_lists_the_known_ones() {
        let err = VehicleParams::preset("metro-81-720").unwrap_err();
        assert_eq!(err.field, "preset");
        assert!(err.reason.contains("metro-81-717"));
    }

    #[test]
    fn full_object_round_trips_and_rejects_unknown_fields() {
        let p = VehicleParams::preset("metro-81-717").unwrap();
        let text = serde_json::to_string(&p).unwrap();
        let back: VehicleParams = serde_json::from_str(&text).unwrap();
        assert_eq!(back, p);
        let mut v: Value = serde_json::from_str(&text).unwrap();
        v["body"]["colour"] = json!("red");
        assert!(serde_json::from_value::<VehicleParams>(v).is_err());
    }
}
