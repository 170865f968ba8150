//! The rails a run reads: every wheel's rail sampled on the time grid (docs/model.md §2–3),
//! and the inputs of each step formed from those samples as the step needs them.

use nalgebra::DMatrix;

use super::contract::{N_INPUT, Window};
use crate::sim::car::model::N_RAIL;

/// Rail inputs sampled on the time grid: `eta[(w, k)]` is rail w (wheel order 1L…4R) at
/// t_k = k·dt, k = 0..=steps. Whatever the speed does (constant, or a route's profile), each
/// wheel's samples are its rail at its own position at t_k, so the step reads only these.
pub struct RailSamples {
    pub eta: DMatrix<f64>,
    /// The time step of the samples, s.
    pub dt: f64,
}

impl RailSamples {
    /// The samples `eta` (N_RAIL rows, one column per time step) at steps of `dt`.
    pub fn new(eta: DMatrix<f64>, dt: f64) -> RailSamples {
        debug_assert_eq!(eta.nrows(), N_RAIL);
        RailSamples { eta, dt }
    }

    /// No samples yet: a buffer to fill.
    pub fn empty() -> RailSamples {
        RailSamples {
            eta: DMatrix::zeros(0, 0),
            dt: 0.0,
        }
    }

    /// The inputs of each step, formed from the samples.
    pub fn inputs(&self) -> Inputs<'_> {
        Inputs::new(self)
    }

    pub fn steps(&self) -> usize {
        self.eta.ncols() - 1
    }

    /// The rail heights at t = 0, where a run starts from static equilibrium.
    pub fn at_start(&self) -> [f64; N_RAIL] {
        std::array::from_fn(|w| self.eta[(w, 0)])
    }

    /// Checks that `window` lies inside the rails.
    pub fn check_window(&self, window: Window) {
        assert!(
            window.count > 0 && window.end() <= self.steps() + 1,
            "record exceeds the rail samples"
        );
    }
}

/// The inputs of step k, [η_k; δ_k] with δ_k = (η_{k+1} − η_k)/dt the slope of the step,
/// formed from the rail samples as each step needs them (a buffer of every step's inputs
/// was 5 MB written and read again per run: 5 % of a run, in memory traffic).
#[derive(Clone, Copy)]
pub struct Inputs<'a> {
    eta: &'a [f64],
    /// The last step of the rails (steps − 1).
    last_step: usize,
    /// 1/dt: a product, not a quotient per slope (a division was a further 1 %; the slope
    /// differs by at most an ulp).
    per_dt: f64,
}

impl<'a> Inputs<'a> {
    fn new(rails: &'a RailSamples) -> Self {
        Inputs {
            eta: rails.eta.as_slice(),
            last_step: rails.steps() - 1,
            per_dt: 1.0 / rails.dt,
        }
    }

    /// The rail heights η_k at sample k.
    #[inline(always)]
    pub fn heights(&self, k: usize) -> &'a [f64] {
        &self.eta[k * N_RAIL..(k + 1) * N_RAIL]
    }

    /// The slope of rail w over step k; past the last step, that of the last step (the
    /// slope the outputs of the last sample see).
    #[inline(always)]
    pub fn slope(&self, k: usize, w: usize) -> f64 {
        let k = k.min(self.last_step);
        (self.eta[(k + 1) * N_RAIL + w] - self.eta[k * N_RAIL + w]) * self.per_dt
    }

    /// [η_k; δ_k] into `u`.
    #[inline(always)]
    pub fn step_into(&self, k: usize, u: &mut [f64]) {
        debug_assert_eq!(u.len(), N_INPUT);
        let (heights, slopes) = u.split_at_mut(N_RAIL);
        heights.copy_from_slice(self.heights(k));
        for (w, d) in slopes.iter_mut().enumerate() {
            *d = self.slope(k, w);
        }
    }
}
