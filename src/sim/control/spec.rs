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
}

impl LawKind {
    pub fn name(self) -> &'static str {
        match self {
            LawKind::SkyhookOnOff => "skyhook-on-off",
            LawKind::Skyhook => "skyhook",
            LawKind::Groundhook => "groundhook",
            LawKind::Hybrid => "hybrid",
        }
    }

    /// Which of the optional parameters the law takes: c_sky, c_ground, alpha.
    fn takes(self) -> [bool; 3] {
        match self {
            LawKind::SkyhookOnOff => [false, false, false],
            LawKind::Skyhook => [true, false, false],
            LawKind::Groundhook => [false, true, false],
            LawKind::Hybrid => [true, true, true],
        }
    }
}

/// One controlled variant: the electromechanical car (its preset and overrides) with R_n(t)
/// set by `law` from the velocities it measures, held over each time step.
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
}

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
        let given = [self.c_sky_n_s_m, self.c_ground_n_s_m, self.alpha];
        let fields = ["c_sky_n_s_m", "c_ground_n_s_m", "alpha"];
        let limits = [MAX_GAIN_N_S_M, MAX_GAIN_N_S_M, 1.0];
        for (((value, takes), field), limit) in
            given.iter().zip(self.law.takes()).zip(fields).zip(limits)
        {
            match (value, takes) {
                (Some(v), true) => in_range(field, *v, limit).map(drop)?,
                (None, true) => {
                    return Err(InputError::new(
                        field,
                        format!("the {} law needs it", self.law.name()),
                    ));
                }
                (Some(_), false) => {
                    return Err(InputError::new(
                        field,
                        format!("the {} law takes no {field}", self.law.name()),
                    ));
                }
                (None, false) => {}
            }
        }
        Ok(name)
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
            LawKind::SkyhookOnOff => Law::SkyhookOnOff,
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
    pub const NUMERIC_FIELDS: [&str; 6] = [
        "c_sky_n_s_m",
        "c_ground_n_s_m",
        "alpha",
        "r_min_ohm",
        "r_max_ohm",
        "sensor_lag_ms",
    ];

    /// The numbers this entry's law takes, in the order of [`Self::NUMERIC_FIELDS`].
    pub fn numeric_fields(&self) -> Vec<&'static str> {
        let [sky, ground, alpha] = self.law.takes();
        let takes = [sky, ground, alpha, true, true, true];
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
