//! The nonlinear elements of a car (docs/nonlinear.md §1), each optional and off by default:
//! a wheel–rail contact that can lift (`contact`), bump stops on the central and the primary
//! suspension (`stops`) and the absorbers' current limit (`variants.electromechanical.i_max_a`).
//! Here are their parameters, their checks and the defaults they take from the linear car.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::sim::error::{InputError, non_negative, positive};

/// The wheel–rail contact law (field `contact.law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ContactLaw {
    /// The linear support k3, which leaves the rail when the wheel unloads (F = k3·δ, δ > 0).
    Linear,
    /// Hertz: F = C_H·δ^{3/2} for δ > 0, 0 when the wheel leaves the rail.
    Hertz,
}

/// The wheel–rail contact (field `contact`). Without it the wheel is held on its support by the
/// linear, two-sided spring of docs/model.md §1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    pub law: ContactLaw,
    /// Hertz constant, N/m^1.5; by default the one whose tangent stiffness at the static wheel
    /// load is k3 (see `hertz_constant`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_h: Option<f64>,
}

/// A bump stop: a clearance each way from the static position and a stiffness, with an
/// optional cubic (progressive) term: F = k·x + k3·x³ for a penetration x past the clearance.
/// The clearances without a stiffness are a declared clearance: not integrated, the car stays
/// linear, and its stroke is checked against them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// Clearance in extension (the upper body moving away from the lower one), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_up_m: Option<f64>,
    /// Clearance in compression, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_down_m: Option<f64>,
    /// Stiffness of the stop, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_n_m: Option<f64>,
    /// Cubic stiffness of the stop, N/m³ (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k3_n_m3: Option<f64>,
}

/// The bump stops of the central (secondary) and the primary (axle-box) sets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Stops {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub central: Option<Stop>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primary: Option<Stop>,
}

/// A stop's checked values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopLaw {
    pub clearance_up: f64,
    pub clearance_down: f64,
    pub k: f64,
    pub k3: f64,
}

/// Largest clearance of a stop, m: a stop a metre away is no stop.
pub const MAX_CLEARANCE_M: f64 = 1.0;

/// A set of the suspension that can have a stop or a declared clearance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopSet {
    /// The four central (secondary) sets.
    Central,
    /// The eight axle-box (primary) sets.
    Primary,
}

impl StopSet {
    pub const ALL: [StopSet; 2] = [StopSet::Central, StopSet::Primary];

    /// `central`, `primary`.
    pub fn name(self) -> &'static str {
        match self {
            StopSet::Central => "central",
            StopSet::Primary => "primary",
        }
    }

    /// Its path in the vehicle document: `stops.central`, `stops.primary`.
    pub fn field(self) -> &'static str {
        match self {
            StopSet::Central => "stops.central",
            StopSet::Primary => "stops.primary",
        }
    }

    /// The indicator of its expected largest stroke (docs/nonlinear.md §5).
    pub fn stroke_indicator(self) -> &'static str {
        match self {
            StopSet::Central => "central_stroke",
            StopSet::Primary => "primary_stroke",
        }
    }
}

impl Stops {
    /// The stop or declared clearance of `set`, if any.
    pub fn of(&self, set: StopSet) -> Option<&Stop> {
        match set {
            StopSet::Central => self.central.as_ref(),
            StopSet::Primary => self.primary.as_ref(),
        }
    }
}

impl Stop {
    /// Whether the stop is integrated, a nonlinear element: with its stiffness `k_n_m`. Without
    /// it the two clearances are a declared clearance, the travel the design has, which the
    /// linear car checks its stroke against (docs/nonlinear.md §5) and does not integrate.
    pub fn is_integrated(&self) -> bool {
        self.k_n_m.is_some()
    }

    /// Check the stop, a bump stop or a declared clearance; `field` is its path (`stops.central`).
    pub fn check(&self, field: &str) -> Result<(), InputError> {
        match self.is_integrated() {
            true => self.law(field).map(drop),
            false => self.declared_clearance(field).map(drop),
        }
    }

    /// The bump stop's values, each checked; `field` is its path (`stops.central`).
    pub fn law(&self, field: &str) -> Result<StopLaw, InputError> {
        let k = self.k_n_m.ok_or_else(|| {
            InputError::new(
                format!("{field}.k_n_m"),
                "a bump stop needs its stiffness k_n_m beside both clearances",
            )
        })?;
        let (up, down) = self.clearances(field)?;
        positive(&format!("{field}.k_n_m"), k)?;
        let k3 = non_negative(&format!("{field}.k3_n_m3"), self.k3_n_m3.unwrap_or(0.0))?;
        Ok(StopLaw {
            clearance_up: up,
            clearance_down: down,
            k,
            k3,
        })
    }

    /// A declared clearance (no `k_n_m`), checked: the smaller of its two sides, m, the one a
    /// symmetric linear stroke reaches first.
    pub fn declared_clearance(&self, field: &str) -> Result<f64, InputError> {
        if self.k3_n_m3.is_some() && !self.is_integrated() {
            return Err(InputError::new(
                format!("{field}.k_n_m"),
                "a progressive term k3_n_m3 is a bump stop's and needs its stiffness k_n_m \
                 (without k_n_m and k3_n_m3 the two clearances are a declared clearance, which \
                 the linear study checks its stroke against)",
            ));
        }
        let (up, down) = self.clearances(field)?;
        Ok(up.min(down))
    }

    /// Both clearances, each checked.
    fn clearances(&self, field: &str) -> Result<(f64, f64), InputError> {
        let reason = match self.is_integrated() {
            true => "a bump stop needs both clearances beside its stiffness k_n_m",
            false => {
                "a clearance needs both sides, clearance_up_m and clearance_down_m (with k_n_m \
                 too they are a bump stop; without it, a declared clearance that the linear \
                 study checks its stroke against)"
            }
        };
        let need = |name: &str, v: Option<f64>| {
            let f = format!("{field}.{name}");
            let v = v.ok_or_else(|| InputError::new(f.clone(), reason))?;
            non_negative(&f, v)?;
            if v > MAX_CLEARANCE_M {
                return Err(InputError::new(
                    f,
                    format!("{v} m is not a bump-stop clearance (at most {MAX_CLEARANCE_M} m)"),
                ));
            }
            Ok(v)
        };
        Ok((
            need("clearance_up_m", self.clearance_up_m)?,
            need("clearance_down_m", self.clearance_down_m)?,
        ))
    }
}

/// The Hertz constant whose tangent stiffness at the static wheel load `p` equals the linear
/// support `k3`: dF/dδ = 3/2·C_H·δ0^{1/2} = k3 with C_H·δ0^{3/2} = P gives
/// C_H = (2·k3/3)^{3/2}/√P (small motions then agree with the linear car).
pub fn hertz_constant(k3: f64, p: f64) -> f64 {
    (2.0 * k3 / 3.0).powf(1.5) / p.sqrt()
}

/// Check the contact.
pub fn check_contact(contact: &Contact) -> Result<(), InputError> {
    if let Some(c_h) = contact.c_h {
        positive("contact.c_h", c_h)?;
        if contact.law != ContactLaw::Hertz {
            return Err(InputError::new(
                "contact.c_h",
                "only the hertz law takes a Hertz constant",
            ));
        }
    }
    Ok(())
}

/// Check the stops.
pub fn check_stops(stops: &Stops) -> Result<(), InputError> {
    for set in StopSet::ALL {
        if let Some(stop) = stops.of(set) {
            stop.check(set.field())?;
        }
    }
    Ok(())
}

/// Check the current limit, A, given the absorbers' inductance `l_a`.
pub fn check_current_limit(i_max: f64, l_a: f64) -> Result<(), InputError> {
    let field = "variants.electromechanical.i_max_a";
    positive(field, i_max)?;
    if l_a <= 0.0 {
        return Err(InputError::new(
            field,
            format!(
                "a current limit needs the absorbers' inductance (variants.electromechanical.l_a \
                 > 0; the car has {l_a} H): the limit holds the current, which is a state only \
                 with L_a > 0"
            ),
        ));
    }
    Ok(())
}

/// The optional parameters a preset's dotted `overrides` may add although the preset lacks
/// them, with whether each is a string (`contact.law`) rather than a number.
pub const OPTIONAL_PATHS: [(&str, bool); 11] = [
    ("contact.law", true),
    ("contact.c_h", false),
    ("stops.central.clearance_up_m", false),
    ("stops.central.clearance_down_m", false),
    ("stops.central.k_n_m", false),
    ("stops.central.k3_n_m3", false),
    ("stops.primary.clearance_up_m", false),
    ("stops.primary.clearance_down_m", false),
    ("stops.primary.k_n_m", false),
    ("stops.primary.k3_n_m3", false),
    ("variants.electromechanical.i_max_a", false),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_hertz_constant_has_the_linear_tangent_at_the_static_load() {
        let (k3, p) = (65.1e6, 66_955.0);
        let c_h = hertz_constant(k3, p);
        let delta0 = (p / c_h).powf(2.0 / 3.0);
        assert!((c_h * delta0.powf(1.5) - p).abs() < 1e-9 * p);
        let tangent = 1.5 * c_h * delta0.sqrt();
        assert!((tangent - k3).abs() < 1e-12 * k3, "{tangent} vs {k3}");
    }

    #[test]
    fn a_stop_names_what_it_lacks_or_what_is_wrong() {
        let stop = Stop {
            clearance_up_m: Some(0.02),
            clearance_down_m: None,
            k_n_m: Some(1e7),
            k3_n_m3: None,
        };
        let err = stop.law("stops.central").unwrap_err();
        assert_eq!(err.field, "stops.central.clearance_down_m");
        let bad = Stop {
            clearance_down_m: Some(-0.01),
            ..stop.clone()
        };
        assert_eq!(
            bad.law("stops.primary").unwrap_err().field,
            "stops.primary.clearance_down_m"
        );
        let ok = Stop {
            clearance_down_m: Some(0.03),
            ..stop
        };
        assert_eq!(ok.law("stops.central").unwrap().k3, 0.0);
    }

    #[test]
    fn clearances_without_a_stiffness_are_a_declared_clearance_checked_as_one() {
        let declared = Stop {
            clearance_up_m: Some(0.04),
            clearance_down_m: Some(0.025),
            k_n_m: None,
            k3_n_m3: None,
        };
        assert!(!declared.is_integrated());
        assert_eq!(declared.check("stops.central"), Ok(()));
        // The linear stroke is symmetric: the nearer side is the one it reaches first.
        assert_eq!(declared.declared_clearance("stops.central"), Ok(0.025));
        let field = |stop: &Stop| stop.check("stops.primary").unwrap_err().field;
        let progressive = Stop {
            k3_n_m3: Some(1e11),
            ..declared.clone()
        };
        assert_eq!(field(&progressive), "stops.primary.k_n_m");
        let one_sided = Stop {
            clearance_down_m: None,
            ..declared.clone()
        };
        assert_eq!(field(&one_sided), "stops.primary.clearance_down_m");
        let too_far = Stop {
            clearance_up_m: Some(1.5),
            ..declared
        };
        assert_eq!(field(&too_far), "stops.primary.clearance_up_m");
        let stiffness_alone = Stop {
            clearance_up_m: None,
            clearance_down_m: None,
            k_n_m: Some(1e7),
            k3_n_m3: None,
        };
        let err = stiffness_alone.check("stops.central").unwrap_err();
        assert_eq!(err.field, "stops.central.clearance_up_m");
        assert!(err.reason.contains("both clearances"), "{}", err.reason);
    }
}
