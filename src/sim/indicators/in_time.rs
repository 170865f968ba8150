//! A frequency weighting applied to a record in time, with the warm-up before it and nothing
//! wrapping around (docs/model.md §5, EN 12299): the warm-up, the record and enough zeros for
//! the filter to forget (its [`Weighting::memory_s`]) are transformed together, weighted by
//! W(j2πf) on that longer grid and taken back. The product of the transforms is a circular
//! convolution over the padded length; the zeros after the record are what the start of the
//! warm-up sees of "before" it, so the record's start hears the warm-up before it, as a filter
//! running from the warm-up's start would, and never the record's end. A record weighted over
//! itself alone (the circular convolution this replaces) heard its own end through the
//! 0.4 Hz high-pass, and its first 5 s block was off by several per cent.
//!
//! With no warm-up (`warmup_s` 0) the filter starts at rest at the record's start.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

use super::weighting::Weighting;

/// The plans, the response and the buffers of one weighting of records of one length with
/// one warm-up, kept so that a realization transforms without allocating.
pub struct InTime {
    weighting: Weighting,
    warmup: usize,
    samples: usize,
    dt: f64,
    forward: Arc<dyn RealToComplex<f64>>,
    inverse: Arc<dyn ComplexToReal<f64>>,
    /// W(j2πf_k)/L on the padded grid f_k = k/(L·dt), k = 0..=L/2: the inverse transform's
    /// 1/L folded in.
    response: Vec<Complex<f64>>,
    input: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    forward_scratch: Vec<Complex<f64>>,
    inverse_scratch: Vec<Complex<f64>>,
    output: Vec<f64>,
}

impl std::fmt::Debug for InTime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("InTime")
            .field("warmup", &self.warmup)
            .field("samples", &self.samples)
            .field("padded", &self.input.len())
            .finish_non_exhaustive()
    }
}

/// The padded length for `warmup` + `samples` samples every `dt` of `weighting`: at least the
/// filter's memory of zeros after them, rounded up to a power of two (a fast transform).
pub fn padded_len(weighting: &Weighting, warmup: usize, samples: usize, dt: f64) -> usize {
    let memory = (weighting.memory_s() / dt).ceil() as usize;
    (warmup + samples + memory).next_power_of_two()
}

impl InTime {
    /// For records of `samples ≥ 1` samples every `dt` s with `warmup` samples before them.
    pub fn new(weighting: Weighting, warmup: usize, samples: usize, dt: f64) -> InTime {
        let len = padded_len(&weighting, warmup, samples, dt);
        let forward = RealFftPlanner::new().plan_fft_forward(len);
        let inverse = RealFftPlanner::new().plan_fft_inverse(len);
        let df = 1.0 / (len as f64 * dt);
        let scale = 1.0 / len as f64;
        let response = (0..=len / 2)
            .map(|k| weighting.response(k as f64 * df) * scale)
            .collect();
        InTime {
            weighting,
            warmup,
            samples,
            dt,
            input: forward.make_input_vec(),
            spectrum: forward.make_output_vec(),
            forward_scratch: forward.make_scratch_vec(),
            inverse_scratch: inverse.make_scratch_vec(),
            output: inverse.make_output_vec(),
            response,
            forward,
            inverse,
        }
    }

    /// Whether this serves `weighting` over `samples` after `warmup`, every `dt`.
    pub fn fits(&self, weighting: &Weighting, warmup: usize, samples: usize, dt: f64) -> bool {
        self.weighting == *weighting
            && (self.warmup, self.samples, self.dt) == (warmup, samples, dt)
    }

    /// The record `record` weighted with the warm-up `warmup` before it (the lengths this was
    /// made for). No mean is removed: the weightings of ISO 8041 have no gain at 0 Hz (the DC
    /// bin is zero), and the zeros before the warm-up are the car at rest, where it starts.
    pub fn weigh(&mut self, warmup: &[f64], record: &[f64]) -> &[f64] {
        assert_eq!((warmup.len(), record.len()), (self.warmup, self.samples));
        let (head, zeros) = self.input.split_at_mut(self.warmup + self.samples);
        let (before, during) = head.split_at_mut(self.warmup);
        before.copy_from_slice(warmup);
        during.copy_from_slice(record);
        zeros.fill(0.0);
        self.forward
            .process_with_scratch(
                &mut self.input,
                &mut self.spectrum,
                &mut self.forward_scratch,
            )
            .expect("buffers come from the plan, so their lengths match");
        for (x, h) in self.spectrum.iter_mut().zip(&self.response) {
            *x *= h;
        }
        // A real signal's DC and (even length) Nyquist bins are real.
        let last = self.spectrum.len() - 1;
        self.spectrum[0].im = 0.0;
        self.spectrum[last].im = 0.0;
        self.inverse
            .process_with_scratch(
                &mut self.spectrum,
                &mut self.output,
                &mut self.inverse_scratch,
            )
            .expect("buffers come from the plan and the end bins are real");
        &self.output[self.warmup..self.warmup + self.samples]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::indicators::WB;
    use crate::sim::track::GaussianNoise;

    /// A stationary test signal from its first sample on: white noise through a known filter,
    /// x_k = a·x_{k−1} + e_k (a first-order low-pass, pole at f_c) plus a resonance at 1.2 Hz
    /// (the body's bounce), each started in its stationary distribution (the AR(1) from its
    /// variance, the resonance after a long discarded run-in).
    fn stationary(seed: u64, n: usize, dt: f64) -> Vec<f64> {
        let mut noise = GaussianNoise::new(seed, 0);
        let a = (-std::f64::consts::TAU * 0.05 * dt).exp();
        let mut slow = noise.next() / (1.0 - a * a).sqrt();
        // The resonance: a damped oscillator stepped by its exact 2 × 2 recursion's AR(2) form.
        let (w, zeta) = (std::f64::consts::TAU * 1.2, 0.25);
        let r = (-zeta * w * dt).exp();
        let c = 2.0 * r * (w * dt * (1.0 - zeta * zeta).sqrt()).cos();
        let (mut y1, mut y2) = (0.0, 0.0);
        let run_in = (60.0 / dt) as usize;
        let mut out = Vec::with_capacity(n);
        for k in 0..run_in + n {
            slow = a * slow + noise.next();
            let y = c * y1 - r * r * y2 + noise.next();
            (y2, y1) = (y1, y);
            if k >= run_in {
                out.push(0.05 * slow + y);
            }
        }
        out
    }

    fn rms(y: &[f64]) -> f64 {
        (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
    }

    /// The record's circular weighting over itself alone, as before this module: the reference
    /// the test must be able to tell apart.
    fn circular(record: &[f64], dt: f64) -> Vec<f64> {
        let n = record.len();
        let forward = RealFftPlanner::new().plan_fft_forward(n);
        let inverse = RealFftPlanner::new().plan_fft_inverse(n);
        let mut input = record.to_vec();
        let mut spectrum = forward.make_output_vec();
        forward.process(&mut input, &mut spectrum).unwrap();
        let df = 1.0 / (n as f64 * dt);
        for (k, x) in spectrum.iter_mut().enumerate() {
            *x *= WB.response(k as f64 * df) / n as f64;
        }
        let last = spectrum.len() - 1;
        spectrum[0].im = 0.0;
        spectrum[last].im = 0.0;
        let mut out = inverse.make_output_vec();
        inverse.process(&mut spectrum, &mut out).unwrap();
        out
    }

    /// The mean over `seeds` of each 5 s block's r.m.s. of the weighted record, by `weigh`.
    fn block_means(
        seeds: u64,
        (warmup, blocks, dt): (usize, usize, f64),
        mut weigh: impl FnMut(&[f64], &[f64]) -> Vec<f64>,
    ) -> Vec<f64> {
        let block = (5.0 / dt) as usize;
        let mut sums = vec![0.0; blocks];
        for seed in 0..seeds {
            let x = stationary(seed, warmup + blocks * block, dt);
            let y = weigh(&x[..warmup], &x[warmup..]);
            for (s, b) in sums.iter_mut().zip(y.chunks_exact(block)) {
                *s += rms(b) / seeds as f64;
            }
        }
        sums
    }

    /// Issue 27, item 5: on a stationary signal the first 5 s block's mean r.m.s. over many
    /// seeds is within 1 % of the others' (5 s of warm-up before a 30 s record, 6 blocks, 2000
    /// seeds; the spread of a block's r.m.s. is ~8 %, so the mean of 2000 to ~0.2 %). Measured:
    /// +0.02 %. The record weighted over itself alone (circularly, as before) misses by
    /// +1.8 %: its start hears its end, a jump the 0.4 Hz high-pass passes. Weighted from
    /// rest at the record's start, with no warm-up, this signal's first block is +0.07 % off
    /// (printed, not checked: what the warm-up adds depends on the signal's content near
    /// 0.4 Hz).
    #[test]
    fn the_first_block_of_a_stationary_signal_is_like_the_others() {
        let dt = 0.01;
        let (warmup, blocks) = (500, 6);
        let first_against_rest = |m: &[f64]| m[0] / (m[1..].iter().sum::<f64>() / 5.0) - 1.0;
        let mut plan = InTime::new(WB, warmup, blocks * 500, dt);
        let with = block_means(2000, (warmup, blocks, dt), |w, r| plan.weigh(w, r).to_vec());
        let off = first_against_rest(&with);
        assert!(off.abs() < 0.01, "with the warm-up: {off:+.4} ({with:?})");
        let wrapped = block_means(2000, (warmup, blocks, dt), |_, r| circular(r, dt));
        let off_wrapped = first_against_rest(&wrapped);
        let mut from_rest = InTime::new(WB, 0, blocks * 500, dt);
        let at_rest = block_means(2000, (warmup, blocks, dt), |_, r| {
            from_rest.weigh(&[], r).to_vec()
        });
        let off_at_rest = first_against_rest(&at_rest);
        eprintln!(
            "first block: {off:+.4} with the warm-up, {off_wrapped:+.4} circular, {off_at_rest:+.4} from rest"
        );
        assert!(off_wrapped.abs() > 0.01, "circular: {off_wrapped:+.4}");
    }

    /// Nothing wraps: a record silent until its middle and loud (white noise) after it weighs
    /// to silence before the onset, down to the band limit's ripple (the response is sampled
    /// up to the Nyquist frequency only, where |Wb| ≈ 1.3e-3 at dt = 1 ms: the kernel
    /// anticipates by a tail falling as 1/n; measured, 2.5e-5 of the loud r.m.s. from 1 s
    /// before the onset back); weighted circularly, the loud end is heard at the start, 3.5 %.
    #[test]
    fn a_loud_end_is_not_heard_at_the_start() {
        let dt = 1e-3;
        let n = 20_000;
        let mut noise = GaussianNoise::new(3, 1);
        let record: Vec<f64> = (0..n)
            .map(|k| if k < n / 2 { 0.0 } else { noise.next() })
            .collect();
        let mut plan = InTime::new(WB, 0, n, dt);
        let loud = rms(&plan.weigh(&[], &record)[n / 2..]);
        let quiet = rms(&plan.weigh(&[], &record)[..n / 2 - 1000]);
        let circular = circular(&record, dt);
        let heard = rms(&circular[..n / 2 - 1000]);
        eprintln!("before the onset: {quiet:e}, circularly {heard:e}, after it {loud:e}");
        assert!(quiet < 1e-4 * loud, "{quiet} against {loud}");
        assert!(heard > 1e-2 * loud);
    }

    /// Away from the record's ends, the weighting of a sine on the padded grid has the modulus
    /// |W| at its frequency: the padded transform weighs as the analogue filter does.
    #[test]
    fn a_sine_settles_to_the_gain() {
        let dt = 1e-3;
        let (warmup, n) = (10_000, 16_384);
        for f in [0.7, 2.0, 6.3, 20.0] {
            let x: Vec<f64> = (0..warmup + n)
                .map(|k| (std::f64::consts::TAU * f * k as f64 * dt).sin())
                .collect();
            let mut plan = InTime::new(WB, warmup, n, dt);
            let y = plan.weigh(&x[..warmup], &x[warmup..]);
            // Whole periods from the record's start, clear of its end.
            let periods = ((n - 2000) as f64 * dt * f).floor();
            let span = (periods / f / dt).round() as usize;
            let got = rms(&y[..span]) * 2f64.sqrt();
            assert!(
                (got / WB.gain(f) - 1.0).abs() < 1e-3,
                "{f} Hz: {got} against {}",
                WB.gain(f)
            );
        }
    }
}
