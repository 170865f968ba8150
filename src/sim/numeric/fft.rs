//! Real FFT plans kept per length, each planned as if it were the first.
//!
//! Why not one `RealFftPlanner` kept for the life of a thread: rustfft's planner builds a new
//! length on top of the sub-transforms it already holds, so the algorithm it returns for a
//! length (and with it the rounding of every result) depends on which lengths were planned
//! before. A worker thread that had run other speeds of a study then drew different bits for
//! the same piece. Here each length gets a planner of its own, so a plan is a function of its
//! length alone; it is still planned once per length and kept.

use std::collections::HashMap;
use std::sync::Arc;

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

/// Forward and inverse real FFTs by length, independent of the order they were asked for in.
#[derive(Default)]
pub struct FftPlans {
    forward: HashMap<usize, Arc<dyn RealToComplex<f64>>>,
    inverse: HashMap<usize, Arc<dyn ComplexToReal<f64>>>,
}

impl std::fmt::Debug for FftPlans {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FftPlans")
            .field("forward", &self.forward.len())
            .field("inverse", &self.inverse.len())
            .finish()
    }
}

impl FftPlans {
    /// The forward real FFT of `n` samples.
    pub fn forward(&mut self, n: usize) -> Arc<dyn RealToComplex<f64>> {
        let plan = self.forward.entry(n);
        plan.or_insert_with(|| RealFftPlanner::new().plan_fft_forward(n))
            .clone()
    }

    /// The inverse real FFT to `n` samples.
    pub fn inverse(&mut self, n: usize) -> Arc<dyn ComplexToReal<f64>> {
        let plan = self.inverse.entry(n);
        plan.or_insert_with(|| RealFftPlanner::new().plan_fft_inverse(n))
            .clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use realfft::num_complex::Complex;

    fn spectrum(fft: &dyn RealToComplex<f64>, n: usize) -> Vec<u64> {
        let mut input: Vec<f64> = (0..n)
            .map(|i| ((i * 7919) % 1013) as f64 / 1013.0)
            .collect();
        let mut out = vec![Complex::default(); n / 2 + 1];
        fft.process(&mut input, &mut out).unwrap();
        out.iter()
            .flat_map(|z| [z.re.to_bits(), z.im.to_bits()])
            .collect()
    }

    #[test]
    fn a_plan_does_not_depend_on_the_lengths_planned_before() {
        // A shared rustfft planner builds 1728 from the sub-transforms it kept of 2160, and
        // its result then differs from a fresh plan's in the last bits.
        let (first, n) = (2160, 1728);
        let fresh = spectrum(&*FftPlans::default().forward(n), n);
        let mut plans = FftPlans::default();
        plans.forward(first);
        plans.inverse(first);
        assert_eq!(spectrum(&*plans.forward(n), n), fresh);
    }
}
