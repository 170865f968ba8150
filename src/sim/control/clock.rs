//! The controller's clock (docs/control.md §1): the law samples its sensors at each control
//! instant t_k = k·T_c (a whole number of time steps) and holds the R_n it sets over
//! [t_k, t_k + T_c). A sensor lag τ·ṁ = v − m filters the measured velocities between the
//! instants, stepped with the car on the time grid and discretized exactly for a velocity
//! linear over each step (first-order hold: no half-step offset either way).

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
    /// The lag's step: m_{k+1} = a·m_k + b0·v_k + b1·v_{k+1}; `None` without a lag.
    lag: Option<[f64; 3]>,
}

/// What the controller holds between steps: the lagged velocities, the last raw reading, and
/// the resistances it set at its last instant.
#[derive(Clone, Copy, Debug)]
pub struct ControllerState {
    measured: [Sensed; 4],
    raw: [Sensed; 4],
    pub resistance: [f64; 4],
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
        let a = (-dt / lag_s).exp();
        let lag = (lag_s > 0.0).then(|| {
            // v linear over the step: m(h) = a·m_0 + ∫₀^h e^{−(h−s)/τ}/τ·(v_0 + (v_1 − v_0)·s/h) ds.
            let ramp = lag_s / dt * (1.0 - a);
            [a, ramp - a, 1.0 - ramp]
        });
        Controller {
            law,
            bounds,
            per_period: ((period_s / dt).round() as usize).max(1),
            sensors: std::array::from_fn(|j| sensors(&model.central_rows[j])),
            lag,
        }
    }

    /// The state at the start of a run from the car's state `x` (at rest: the lag's output is
    /// what it reads), before the first instant: R_n at r_max.
    pub fn start(&self, x: &[f64]) -> ControllerState {
        let raw = std::array::from_fn(|j| self.sense(j, x));
        ControllerState {
            measured: raw,
            raw,
            resistance: [self.bounds.r_max; 4],
        }
    }

    /// The velocities absorber j's sensors read in state x.
    fn sense(&self, j: usize, x: &[f64]) -> Sensed {
        let dot = |row: &[(usize, f64)]| row.iter().map(|&(i, c)| c * x[i]).sum();
        Sensed {
            v_body: dot(&self.sensors[j].0),
            v_bogie: dot(&self.sensors[j].1),
        }
    }

    /// Whether step k starts at a control instant.
    #[inline(always)]
    pub fn is_instant(&self, k: usize) -> bool {
        k.is_multiple_of(self.per_period)
    }

    /// At sample k with the car in state x: the sensors move on to it, and at a control instant
    /// the law sets R_n from what they read. Whether the resistances changed.
    pub fn sample(&self, k: usize, x: &[f64], state: &mut ControllerState) -> bool {
        if k > 0 {
            for j in 0..4 {
                let now = self.sense(j, x);
                state.measured[j] = match self.lag {
                    Some([a, b0, b1]) => {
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
        if !self.is_instant(k) {
            return false;
        }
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

#[cfg(test)]
mod tests {

    /// The lag's step is exact for a velocity linear over the step: a ramp v = t from rest
    /// reaches m(t) = t − τ·(1 − e^{−t/τ}) at every step, whatever the step.
    #[test]
    fn the_lag_is_exact_for_a_ramp() {
        let tau: f64 = 2e-3;
        for dt in [1e-4, 1e-3, 5e-3] {
            let a = (-dt / tau).exp();
            let ramp = tau / dt * (1.0 - a);
            let [a, b0, b1] = [a, ramp - a, 1.0 - ramp];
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
