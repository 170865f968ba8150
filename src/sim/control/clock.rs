//! The controller's clock (docs/control.md §1): the law samples its sensors at each control
//! instant and holds the R_n it sets until the next, T_c later. The instants fall in the
//! middle of the controller's periods counted from t = 0, t_j = (j + ½)·T_c: each period of
//! the record is then sampled about its middle, not at the instant the resistance switches
//! (a record sampled at the switching instants sees the current as it is just before each
//! switch, never its transient after it: at dt = T_c = 1 ms an on-off law's floor
//! acceleration read so was 0.85 % off its time mean). With T_c an even number of steps the
//! instants are samples; with an odd number (the default T_c = dt among them) they fall in the
//! middle of a step, which the steppers then take in two halves.
//!
//! A sensor lag τ·ṁ = v − m filters the measured velocities between the instants, stepped
//! with the car and discretized exactly for a velocity linear over each (half) step
//! (first-order hold: no offset either way).

use nalgebra::DVector;

use super::law::{Law, LawBounds, Sensed};
use crate::sim::car::model::{Model, N_DOF};

/// A velocity as (state index, coefficient) pairs.
type SparseRow = Vec<(usize, f64)>;

/// The controller of one controlled variant: its law, its period in steps, its sensors.
#[derive(Clone, Debug)]
pub struct Controller {
    pub law: Law,
    pub bounds: LawBounds,
    /// Time steps per control period.
    pub per_period: usize,
    /// Per absorber, the body's and the bogie's velocity at its point as rows over q̇.
    sensors: [(SparseRow, SparseRow); 4],
    /// The lag's step over a whole step and over half of one, m ← a·m + b0·v_0 + b1·v_1;
    /// `None` without a lag.
    lag: Option<[[f64; 3]; 2]>,
}

/// Where a control instant falls relative to a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Instant {
    /// At the sample the step starts from.
    AtSample,
    /// In the middle of the step.
    MidStep,
}

/// What the controller holds between readings: the lagged velocities, the last raw reading,
/// and the resistances it set at its last instant.
#[derive(Clone, Copy, Debug)]
pub struct ControllerState {
    measured: [Sensed; 4],
    raw: [Sensed; 4],
    pub resistance: [f64; 4],
}

/// The length of the last reading's interval: a whole step or half of one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Since {
    Step,
    HalfStep,
}

impl Controller {
    /// The controller of `model` stepped at `dt`: `period_s` a whole number of steps (checked
    /// with the study), `lag_s` the sensors' time constant (0: none).
    pub fn new(
        model: &Model,
        law: Law,
        bounds: LawBounds,
        dt: f64,
        period_s: f64,
        lag_s: f64,
    ) -> Self {
        Controller {
            law,
            bounds,
            per_period: ((period_s / dt).round() as usize).max(1),
            sensors: std::array::from_fn(|j| sensors(&model.central_rows[j])),
            lag: (lag_s > 0.0).then(|| [lag_step(dt, lag_s), lag_step(dt / 2.0, lag_s)]),
        }
    }

    /// The state at the start of a run from the car's state `x` (at rest: the lag's output is
    /// what it reads), the resistances the law sets from that reading.
    pub fn start(&self, x: &[f64]) -> ControllerState {
        let raw = std::array::from_fn(|j| self.sense(j, x));
        let mut state = ControllerState {
            measured: raw,
            raw,
            resistance: [self.bounds.r_max; 4],
        };
        self.act(&mut state);
        state
    }

    /// The velocities absorber j's sensors read in state x.
    pub fn sense(&self, j: usize, x: &[f64]) -> Sensed {
        let dot = |row: &[(usize, f64)]| row.iter().map(|&(i, c)| c * x[i]).sum();
        Sensed {
            v_body: dot(&self.sensors[j].0),
            v_bogie: dot(&self.sensors[j].1),
        }
    }

    /// The sensors' rows over the state: absorber j's body velocity at 2j, its bogie's at
    /// 2j + 1 (for a stepper that reads them from its own step).
    pub fn sensor_rows(&self) -> [&[(usize, f64)]; 8] {
        std::array::from_fn(|r| {
            let (body, bogie) = &self.sensors[r / 2];
            if r % 2 == 0 {
                body.as_slice()
            } else {
                bogie.as_slice()
            }
        })
    }

    /// The instant step k meets, if any: one a period, in its middle.
    #[inline(always)]
    pub fn instant(&self, k: usize) -> Option<Instant> {
        let n = self.per_period;
        if n.is_multiple_of(2) {
            (k % n == n / 2).then_some(Instant::AtSample)
        } else {
            (k % n == n / 2).then_some(Instant::MidStep)
        }
    }

    /// The sensors move on to the reading `now` (absorber j's at `[j]`), taken `since` after
    /// the last one.
    pub fn read(&self, now: [Sensed; 4], since: Since, state: &mut ControllerState) {
        for (j, now) in now.into_iter().enumerate() {
            state.measured[j] = match self.lag {
                Some(lag) => {
                    let [a, b0, b1] = lag[usize::from(since == Since::HalfStep)];
                    let (m, v) = (state.measured[j], state.raw[j]);
                    Sensed {
                        v_body: a * m.v_body + b0 * v.v_body + b1 * now.v_body,
                        v_bogie: a * m.v_bogie + b0 * v.v_bogie + b1 * now.v_bogie,
                    }
                }
                None => now,
            };
            state.raw[j] = now;
        }
    }

    /// The sensors move on to the car's state x.
    pub fn read_state(&self, x: &[f64], since: Since, state: &mut ControllerState) {
        let now = std::array::from_fn(|j| self.sense(j, x));
        self.read(now, since, state);
    }

    /// The law sets R_n from what the sensors read; whether any resistance changed.
    pub fn act(&self, state: &mut ControllerState) -> bool {
        let was = state.resistance;
        for (j, r) in state.resistance.iter_mut().enumerate() {
            *r = self.law.resistance(&state.measured[j], &self.bounds, *r);
        }
        was != state.resistance
    }
}

/// Absorber j's sensors from its kinematic row: the body's and the bogie's velocity at its
/// point as rows over q̇ (the state's velocities).
fn sensors(row: &DVector<f64>) -> (SparseRow, SparseRow) {
    let part = |range: std::ops::Range<usize>, sign: f64| {
        range
            .filter(|&i| row[i] != 0.0)
            .map(|i| (N_DOF + i, sign * row[i]))
            .collect()
    };
    // d = r·q is body minus bogie: the body's part of the row, and minus the bogie's.
    (part(0..3, 1.0), part(3..9, -1.0))
}

/// The sensor lag's step over h, [a, b_0, b_1] of m_1 = a·m_0 + b_0·v_0 + b_1·v_1: exact for
/// v linear over h, m(h) = a·m_0 + ∫₀^h e^{−(h−s)/τ}/τ·(v_0 + (v_1 − v_0)·s/h) ds.
fn lag_step(h: f64, tau: f64) -> [f64; 3] {
    let a = (-h / tau).exp();
    let ramp = tau / h * (1.0 - a);
    [a, ramp - a, 1.0 - ramp]
}

#[cfg(test)]
mod tests {
    use super::lag_step;

    /// The lag's step is exact for a velocity linear over the step: a ramp v = t from rest
    /// reaches m(t) = t − τ·(1 − e^{−t/τ}) at every step, whatever the step.
    #[test]
    fn the_lag_is_exact_for_a_ramp() {
        let tau: f64 = 2e-3;
        for dt in [1e-4, 1e-3, 5e-3] {
            let [a, b0, b1] = lag_step(dt, tau);
            let mut m = 0.0;
            for k in 0..50 {
                let (v0, v1) = (k as f64 * dt, (k + 1) as f64 * dt);
                m = a * m + b0 * v0 + b1 * v1;
                let t = (k + 1) as f64 * dt;
                let exact = t - tau * (1.0 - (-t / tau).exp());
                assert!(
                    (m - exact).abs() < 1e-15 + 1e-12 * exact,
                    "dt {dt}, k {k}: {m} vs {exact}"
                );
            }
        }
    }
}
