//! The time grid of one run (docs/model.md §4): warm-up, then the record.

use super::contract::Window;

/// The time grid of one run at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunGrid {
    pub dt: f64,
    pub warmup_steps: usize,
    pub samples: usize,
    /// Speed, m/s.
    pub v: f64,
}

impl RunGrid {
    pub fn new(dt_s: f64, warmup_s: f64, samples: usize, speed_kmh: f64) -> Self {
        RunGrid {
            dt: dt_s,
            warmup_steps: (warmup_s / dt_s).round() as usize,
            samples,
            v: speed_kmh / 3.6,
        }
    }

    /// Steps simulated: the record's last sample is at k = warmup + samples − 1.
    pub fn steps(&self) -> usize {
        self.warmup_steps + self.samples - 1
    }

    /// The samples the record keeps: those after the warm-up.
    pub fn window(&self) -> Window {
        Window::new(self.warmup_steps, self.samples)
    }

    pub fn record_s(&self) -> f64 {
        self.samples as f64 * self.dt
    }
}
