//! The `control_laws` of a study document: each entry a controlled variant of the
//! electromechanical car (docs/control.md), checked field by field.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::law::Law;
use crate::sim::car::vehicle::{ControlName, VehicleParams};
use crate::sim::error::InputError;

/// The laws (field `law`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "kebab-case")]
pub enum LawKind {
    /// R_n = r_min when the body's velocity and the relative velocity share their sign, else r_max.
    SkyhookOnOff,
    /// The damping that gives the force c_sky·(body velocity), clipped.
    Skyhook,
    /// The damping that gives the force −c_ground·(bogie velocity) on the bogie, clipped.
    Groundhook,
    /// α·skyhook + (1 − α)·groundhook, as one wanted force, clipped.
    Hybrid,
    /// R_n held at `r_ohm`: the passive car through the controlled path, and a reference.
    Constant,
}

impl LawKind {
    pub fn name(self) -> &'static str {
        match self {
            LawKind::SkyhookOnOff => "skyhook-on-off",
            LawKind::Skyhook => "skyhook",
            LawKind::Groundhook => "groundhook",
            LawKind::Hybrid => "hybrid",
            LawKind::Constant => "constant",
        }
    }

    /// Which of the optional parameters the law takes: c_sky, c_ground, alpha, deadband,
    /// r_ohm; whether it needs each it takes (an on-off law's deadband defaults to 0).
    fn takes(self) -> [Takes; 5] {
        use Takes::{Needs, No, Optional};
        match self {
            LawKind::SkyhookOnOff => [No, No, No, Optional, No],
            LawKind::Skyhook => [Needs, No, No, No, No],
            LawKind::Groundhook => [No, Needs, No, No, No],
            LawKind::Hybrid => [Needs, Needs, Needs, No, No],
            LawKind::Constant => [No, No, No, No, Needs],
        }
    }
}

/// Whether a law takes an optional parameter of the entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Takes {
    Needs,
    Optional,
    No,
}

/// One controlled variant: the electromechanical car (its preset and overrides) with R_n(t)
/// set by `law` from the velocities it measures at each control instant, held until the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"name": "sky", "law": "skyhook", "c_sky_n_s_m": 40000, "r_min_ohm": 5, "r_max_ohm": 2000}))]
pub struct ControlLawSpec {
    /// The variant's name: `[a-z0-9-]{1,32}`, unique, neither `spring` nor `electromechanical`.
    pub name: String,
    pub law: LawKind,
    /// Skyhook gain, N·s/m (`skyhook`, `hybrid`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_sky_n_s_m: Option<f64>,
    /// Groundhook gain, N·s/m (`groundhook`, `hybrid`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_ground_n_s_m: Option<f64>,
    /// Blend of the two in [0, 1]: 1 is skyhook, 0 groundhook (`hybrid`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Lowest load resistance the law may set, Ω (largest damping).
    pub r_min_ohm: f64,
    /// Highest load resistance, Ω (smallest damping).
    pub r_max_ohm: f64,
    /// Time constant of a first-order lag on the measured velocities, ms (default 0).
    #[serde(default)]
    pub sensor_lag_ms: f64,
    /// The controller's period T_c, ms (default 1): it samples its sensors every T_c and
    /// holds the R_n it sets until the next sample. The time step `dt_s` must divide it.
    #[serde(default = "default_control_period")]
    pub control_period_ms: f64,
    /// `skyhook-on-off`: a hysteresis on its test of v_body·v_rel, m/s (default 0): R_n goes
    /// to r_min once the product exceeds d², to r_max once it falls below −d², and keeps
    /// its value in between.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadband_m_s: Option<f64>,
    /// `constant`: the load resistance held, Ω, within [r_min_ohm, r_max_ohm].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_ohm: Option<f64>,
}

fn default_control_period() -> f64 {
    DEFAULT_CONTROL_PERIOD_MS
}

/// The controller's period unless an entry gives one, ms: the paper's time step.
pub const DEFAULT_CONTROL_PERIOD_MS: f64 = 1.0;
/// The longest control period, ms.
pub const MAX_CONTROL_PERIOD_MS: f64 = 1000.0;
/// The widest deadband, m/s.
pub const MAX_DEADBAND_M_S: f64 = 10.0;

/// Largest load resistance, Ω: beyond it the absorber is open-circuited in all but name.
pub const MAX_RESISTANCE_OHM: f64 = 1e7;
/// Largest gain, N·s/m (a thousand times the paper's dampers).
pub const MAX_GAIN_N_S_M: f64 = 1e8;
/// Longest sensor lag, ms.
pub const MAX_SENSOR_LAG_MS: f64 = 1000.0;

impl ControlLawSpec {
    /// The entry's values, each alone; errors name the field within the entry.
    pub fn check(&self) -> Result<ControlName, InputError> {
        let name = ControlName::new(&self.name).map_err(|e| InputError::new("name", e))?;
        in_range("r_min_ohm", self.r_min_ohm, MAX_RESISTANCE_OHM)?;
        in_range("r_max_ohm", self.r_max_ohm, MAX_RESISTANCE_OHM)?;
        if self.r_max_ohm < self.r_min_ohm {
            return Err(InputError::new(
                "r_max_ohm",
                format!(
                    "{} Ω is below r_min_ohm = {} Ω: the range of R_n is inverted",
                    self.r_max_ohm, self.r_min_ohm
                ),
            ));
        }
        in_range("sensor_lag_ms", self.sensor_lag_ms, MAX_SENSOR_LAG_MS)?;
        in_range(
            "control_period_ms",
            self.control_period_ms,
            MAX_CONTROL_PERIOD_MS,
        )?;
        if self.control_period_ms == 0.0 {
            return Err(InputError::new("control_period_ms", "must be > 0"));
        }
        self.check_parameters()?;
        if let Some(r) = self.r_ohm
            && !(self.r_min_ohm..=self.r_max_ohm).contains(&r)
        {
            return Err(InputError::new(
                "r_ohm",
                format!(
                    "{r} Ω lies outside [r_min_ohm, r_max_ohm] = [{}, {}] Ω",
                    self.r_min_ohm, self.r_max_ohm
                ),
            ));
        }
        Ok(name)
    }

    /// The law's optional parameters: each it needs given, none it does not take.
    fn check_parameters(&self) -> Result<(), InputError> {
        let given = [
            self.c_sky_n_s_m,
            self.c_ground_n_s_m,
            self.alpha,
            self.deadband_m_s,
            self.r_ohm,
        ];
        let fields = [
            "c_sky_n_s_m",
            "c_ground_n_s_m",
            "alpha",
            "deadband_m_s",
            "r_ohm",
        ];
        let limits = [
            MAX_GAIN_N_S_M,
            MAX_GAIN_N_S_M,
            1.0,
            MAX_DEADBAND_M_S,
            MAX_RESISTANCE_OHM,
        ];
        let law = self.law.name();
        for (((value, takes), field), limit) in
            given.iter().zip(self.law.takes()).zip(fields).zip(limits)
        {
            match (value, takes) {
                (Some(v), Takes::Needs | Takes::Optional) => {
                    in_range(field, *v, limit).map(drop)?
                }
                (None, Takes::Needs) => {
                    return Err(InputError::new(field, format!("the {law} law needs it")));
                }
                (Some(_), Takes::No) => {
                    return Err(InputError::new(
                        field,
                        format!("the {law} law takes no {field}"),
                    ));
                }
                (None, Takes::Optional | Takes::No) => {}
            }
        }
        Ok(())
    }

    /// The controller's period, s.
    pub fn period_s(&self) -> f64 {
        self.control_period_ms * 1e-3
    }

    /// The period must be a whole number of time steps of `dt_s` (docs/control.md §1): its
    /// instants fall on the steps, and R_n is held over whole steps. Checked wherever a
    /// period is set, in the document or by a design point.
    pub fn check_period(&self, dt_s: f64) -> Result<(), InputError> {
        let period_ms = self.control_period_ms;
        let steps = period_ms * 1e-3 / dt_s;
        let whole = steps.round();
        if whole < 1.0 || (steps - whole).abs() > 1e-9 * whole {
            return Err(InputError::new(
                "control_period_ms",
                format!(
                    "{period_ms} ms is not a whole number of time steps (dt_s = {dt_s} s): the \
                     controller samples and sets R_n on the steps"
                ),
            ));
        }
        Ok(())
    }

    /// What the law needs of the car: an absorber with inductance (the currents are the
    /// states the law acts on) and a circuit that is not a short at r_min.
    pub fn check_car(&self, car: &VehicleParams) -> Result<(), InputError> {
        let em = &car.variants.electromechanical;
        if em.l_a <= 0.0 {
            return Err(InputError::new(
                "name",
                format!(
                    "{:?}: a controlled variant needs the absorbers' inductance \
                     (variants.electromechanical.l_a > 0; the car has {} H): the law acts on \
                     the currents, which are states only with L_a > 0",
                    self.name, em.l_a
                ),
            ));
        }
        if em.r_a + self.r_min_ohm <= 0.0 {
            return Err(InputError::new(
                "r_min_ohm",
                "with R_a = 0 it must be positive: R_a + R_n = 0 is a short circuit of \
                 unbounded damping",
            ));
        }
        Ok(())
    }

    /// The law with its parameters (the entry checked).
    pub fn law(&self) -> Law {
        let (sky, ground) = (
            self.c_sky_n_s_m.unwrap_or(0.0),
            self.c_ground_n_s_m.unwrap_or(0.0),
        );
        match self.law {
            LawKind::SkyhookOnOff => Law::SkyhookOnOff {
                deadband: self.deadband_m_s.unwrap_or(0.0),
            },
            LawKind::Constant => Law::Constant {
                r: self.r_ohm.unwrap_or(self.r_min_ohm),
            },
            LawKind::Skyhook => Law::Blend {
                sky,
                ground: 0.0,
                alpha: 1.0,
            },
            LawKind::Groundhook => Law::Blend {
                sky: 0.0,
                ground,
                alpha: 0.0,
            },
            LawKind::Hybrid => Law::Blend {
                sky,
                ground,
                alpha: self.alpha.unwrap_or(0.5),
            },
        }
    }

    /// The numbers an entry may have, by field name: what a design parameter
    /// `control_laws.<name>.<field>` may set.
    pub const NUMERIC_FIELDS: [&str; 9] = [
        "c_sky_n_s_m",
        "c_ground_n_s_m",
        "alpha",
        "deadband_m_s",
        "r_ohm",
        "r_min_ohm",
        "r_max_ohm",
        "sensor_lag_ms",
        "control_period_ms",
    ];

    /// The numbers this entry's law takes, in the order of [`Self::NUMERIC_FIELDS`] (an on-off
    /// law's deadband once the entry gives one).
    pub fn numeric_fields(&self) -> Vec<&'static str> {
        let [sky, ground, alpha, deadband, r] = self.law.takes().map(|t| t != Takes::No);
        let deadband = deadband && self.deadband_m_s.is_some();
        let takes = [sky, ground, alpha, deadband, r, true, true, true, true];
        Self::NUMERIC_FIELDS
            .into_iter()
            .zip(takes)
            .filter_map(|(field, t)| t.then_some(field))
            .collect()
    }

    /// A number of the entry by field name (a design parameter `control_laws.<name>.<field>`);
    /// `None` for a field its law does not take (a checked entry has every one it takes).
    pub fn field_mut(&mut self, field: &str) -> Option<&mut f64> {
        match field {
            "r_min_ohm" => Some(&mut self.r_min_ohm),
            "r_max_ohm" => Some(&mut self.r_max_ohm),
            "sensor_lag_ms" => Some(&mut self.sensor_lag_ms),
            "control_period_ms" => Some(&mut self.control_period_ms),
            "deadband_m_s" => self.deadband_m_s.as_mut(),
            "r_ohm" => self.r_ohm.as_mut(),
            "c_sky_n_s_m" => self.c_sky_n_s_m.as_mut(),
            "c_ground_n_s_m" => self.c_ground_n_s_m.as_mut(),
            "alpha" => self.alpha.as_mut(),
            _ => None,
        }
    }
}

fn in_range(field: &str, v: f64, max: f64) -> Result<f64, InputError> {
    if !v.is_finite() || v < 0.0 {
        return Err(InputError::new(field, format!("must be ≥ 0, got {v}")));
    }
    if v > max {
        return Err(InputError::new(
            field,
            format!("{v} is above the largest accepted, {max}"),
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::ControlLawSpec;

    #[test]
    fn the_period_is_a_whole_number_of_steps() {
        let law = |period: f64| -> ControlLawSpec {
            serde_json::from_value(serde_json::json!({"name": "sky", "law": "skyhook",
                "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000,
                "control_period_ms": period}))
            .expect("a law")
        };
        assert!(law(1.0).check_period(1e-3).is_ok());
        assert!(law(1.0).check_period(1.25e-4).is_ok());
        assert!(law(3.0).check_period(1e-3).is_ok());
        for (period, dt) in [(1.0, 3e-4), (0.5, 1e-3), (1.0, 7e-4)] {
            let e = law(period).check_period(dt).unwrap_err();
            assert_eq!(e.field, "control_period_ms", "{period} ms at {dt} s");
        }
    }
}
