//! Both rails of eq. 6 and the synthesizer that keeps its FFT plans between calls.

use super::convolve::Convolver;
use super::weights::WeightPlan;
use super::{GaussianNoise, SampledProfile, TrackPsd};
use crate::sim::numeric::fft::FftPlans;

/// Left and right rail irregularity at one sample per time step (spacing
/// v·Δt along the track), docs/model.md §3.
#[derive(Clone, Debug, PartialEq)]
pub struct RailPair {
    /// η_L, m.
    pub left: Vec<f64>,
    /// η_R, m.
    pub right: Vec<f64>,
}

impl RailPair {
    /// The same samples as a profile along the track: sample i at x0 + i·dx
    /// (dx = v·Δt).
    pub fn into_profile(self, x0_m: f64, dx_m: f64) -> SampledProfile {
        SampledProfile {
            x0_m,
            dx_m,
            left: self.left,
            right: self.right,
        }
    }
}

/// Eq. 6 for both rails (docs/model.md §3): n samples each, η = η̄ + Σ c_j ε_{i−j};
/// the rails are independent by default (γ = 0); with coherence γ in [0, 1],
/// η_R − η̄ = γ·(η_L − η̄) + sqrt(1−γ²)·η′ with η′ an independent realization.
/// Seeds: the left rail uses stream 2·stream_base, the independent part of
/// the right rail 2·stream_base + 1.
///
/// # Panics
/// If `c` is empty, γ is outside [0, 1], η̄ is not finite, or
/// stream_base ≥ 2^63.
pub fn random_rails(
    c: &[f64],
    n: usize,
    coherence: f64,
    eta_mean: f64,
    seed: u64,
    stream_base: u64,
) -> RailPair {
    TrackSynthesizer::new().rails(c, n, coherence, eta_mean, seed, stream_base)
}

/// Convolvers a synthesizer keeps: one per process of a track (a standard spectrum has two).
const KEPT_CONVOLVERS: usize = 2;

/// What a pair of rails of eq. 6 is drawn with beside the weights: the coherence γ in
/// [0, 1], the mean irregularity η̄ (m), the seed and the realization's stream base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailDraw {
    pub coherence: f64,
    pub eta_mean: f64,
    pub seed: u64,
    pub stream_base: u64,
}

/// The synthesis of eq. 6–7 with its FFT plans kept between calls: the
/// free functions [`sliding_weights`], [`convolve_fft`] and [`random_rails`]
/// plan their FFTs afresh (≈ 1 ms at the default sizes), while one
/// synthesizer per worker thread reuses them across speeds and seeds. The
/// results are identical either way.
pub struct TrackSynthesizer {
    /// Planned per length, so that a result does not depend on the pieces run before.
    plans: FftPlans,
    /// The convolvers of the last two weights and lengths: the realizations of a piece share
    /// them (a filter spectrum is one FFT of the whole block length); two, because a standard
    /// spectrum draws its vertical profile and its roll angle with their own weights.
    last: Vec<(Vec<f64>, usize, Convolver)>,
    /// The white noise of one rail and the independent part of the right rail, kept so that
    /// the realizations of a piece allocate nothing ([`TrackSynthesizer::rails_into`]).
    noise: Vec<f64>,
    other: Vec<f64>,
}

impl Default for TrackSynthesizer {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for TrackSynthesizer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TrackSynthesizer").finish_non_exhaustive()
    }
}

impl TrackSynthesizer {
    /// A synthesizer with no plans yet.
    pub fn new() -> Self {
        Self {
            plans: FftPlans::default(),
            last: Vec::with_capacity(KEPT_CONVOLVERS),
            noise: Vec::new(),
            other: Vec::new(),
        }
    }

    /// As [`sliding_weights`] (eq. 7).
    pub fn weights(&mut self, psd: &TrackPsd, v: f64, dt: f64, m: usize) -> Vec<f64> {
        let plan = WeightPlan::new(psd, v, dt, m);
        let mut c = plan.broad_weights(&mut self.plans);
        plan.add_narrow_weights(&mut c);
        c
    }

    /// Weights c_0..=c_m of eq. 7 for a PSD given as a function of ω (rad/s) that varies on
    /// no scale finer than `scale` rad/s (the standard spectra; see [`super::shaped`]).
    pub fn shaped_weights(
        &mut self,
        g: &dyn Fn(f64) -> f64,
        scale: f64,
        dt: f64,
        m: usize,
    ) -> Vec<f64> {
        super::shaped::shaped_weights(&mut self.plans, g, scale, dt, m)
    }

    /// Rails of a track given as vertical profile z and roll angle θ, independent processes
    /// of weights `c_z` and `c_roll` (the same length), into `out`: η_L = η̄ + z + s·θ,
    /// η_R = η̄ + z − s·θ with s the half contact spacing (`draw.coherence` does not apply).
    /// Streams as in [`Self::rails_into`]: z uses the left rail's, θ the right rail's
    /// independent part. Like it, allocates nothing once the buffers are sized.
    pub fn rolled_rails_into(
        &mut self,
        (c_z, c_roll): (&[f64], &[f64]),
        half_spacing: f64,
        n: usize,
        draw: RailDraw,
        out: &mut RailPair,
    ) {
        assert_eq!(c_z.len(), c_roll.len(), "one window for both processes");
        assert!(!c_z.is_empty(), "at least one weight c_0 is needed");
        let stream = draw
            .stream_base
            .checked_mul(2)
            .expect("stream_base must be below 2^63");
        let len = n + 2 * (c_z.len() - 1);
        let mut noise = std::mem::take(&mut self.noise);
        let mut theta = std::mem::take(&mut self.other);
        self.draw_into(c_z, len, (draw.seed, stream), &mut noise, &mut out.left);
        self.draw_into(c_roll, len, (draw.seed, stream + 1), &mut noise, &mut theta);
        let RailPair { left, right } = out;
        right.clear();
        right.extend(
            left.iter()
                .zip(&theta)
                .map(|(z, t)| draw.eta_mean + z - half_spacing * t),
        );
        for (z, t) in left.iter_mut().zip(&theta) {
            *z = draw.eta_mean + *z + half_spacing * t;
        }
        (self.noise, self.other) = (noise, theta);
    }

    /// One realization of eq. 6 of `len` samples, weights `c`, noise of (seed, stream), into
    /// `into`; `noise` is the scratch of the white noise.
    fn draw_into(
        &mut self,
        c: &[f64],
        len: usize,
        (seed, stream): (u64, u64),
        noise: &mut Vec<f64>,
        into: &mut Vec<f64>,
    ) {
        // `fill` writes every element: a kept buffer is only resized, not cleared.
        noise.resize(len, 0.0);
        GaussianNoise::new(seed, stream).fill(noise);
        self.convolver(c, len).apply_into(noise, into);
    }

    /// As [`convolve_fft`] (eq. 6).
    pub fn convolve(&mut self, c: &[f64], eps: &[f64]) -> Vec<f64> {
        Convolver::new(&mut self.plans, c, eps.len()).apply(eps)
    }

    /// The convolver for weights `c` and inputs of `len`, planned again only when they change.
    fn convolver(&mut self, c: &[f64], len: usize) -> &mut Convolver {
        let kept = self
            .last
            .iter()
            .position(|(kc, kl, _)| *kl == len && kc.as_slice() == c);
        let at = match kept {
            Some(at) => at,
            None => {
                if self.last.len() == KEPT_CONVOLVERS {
                    self.last.remove(0);
                }
                let conv = Convolver::new(&mut self.plans, c, len);
                self.last.push((c.to_vec(), len, conv));
                self.last.len() - 1
            }
        };
        &mut self.last[at].2
    }

    /// As [`random_rails`] (eq. 6, docs/model.md §3).
    pub fn rails(
        &mut self,
        c: &[f64],
        n: usize,
        coherence: f64,
        eta_mean: f64,
        seed: u64,
        stream_base: u64,
    ) -> RailPair {
        let mut out = RailPair {
            left: Vec::new(),
            right: Vec::new(),
        };
        let draw = RailDraw {
            coherence,
            eta_mean,
            seed,
            stream_base,
        };
        self.rails_into(c, n, draw, &mut out);
        out
    }

    /// [`TrackSynthesizer::rails`] into `out`, whose vectors are reused: once the first
    /// realization of a piece has sized them, the others allocate nothing. The same bits.
    pub fn rails_into(&mut self, c: &[f64], n: usize, draw: RailDraw, out: &mut RailPair) {
        let RailDraw {
            coherence,
            eta_mean,
            seed,
            stream_base,
        } = draw;
        assert!(
            (0.0..=1.0).contains(&coherence),
            "coherence {coherence} must be in [0, 1]"
        );
        assert!(
            eta_mean.is_finite(),
            "mean irregularity {eta_mean} m must be finite"
        );
        let stream = stream_base
            .checked_mul(2)
            .expect("stream_base must be below 2^63");
        assert!(!c.is_empty(), "at least one weight c_0 is needed");
        let len = n + 2 * (c.len() - 1);
        let mut noise = std::mem::take(&mut self.noise);
        let mut other = std::mem::take(&mut self.other);
        self.draw_into(c, len, (seed, stream), &mut noise, &mut out.left);
        let RailPair { left, right } = out;
        right.clear();
        if coherence == 1.0 {
            right.extend_from_slice(left);
        } else {
            self.draw_into(c, len, (seed, stream + 1), &mut noise, &mut other);
            let own = (1.0 - coherence * coherence).sqrt();
            right.extend(
                left.iter()
                    .zip(&other)
                    .map(|(l, o)| coherence * l + own * o),
            );
        }
        for x in left.iter_mut().chain(right.iter_mut()) {
            *x += eta_mean;
        }
        (self.noise, self.other) = (noise, other);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::test_support::*;
    use crate::sim::track::*;
    use std::f64::consts::PI;
    use std::sync::Arc;

    use realfft::num_complex::Complex;
    use realfft::{RealFftPlanner, RealToComplex};

    use crate::sim::track::convolve::smooth_even;

    /// Autocovariance R(m), m = 0..=2M, of the process of eq. 6 with unit
    /// white noise: the autocorrelation of the taps.
    fn autocovariance(c: &[f64]) -> Vec<f64> {
        let m = c.len() - 1;
        let taps = 2 * m + 1;
        let n = smooth_even(2 * taps);
        let mut planner = RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        let mut h = vec![0.0; n];
        for (k, hk) in h.iter_mut().take(taps).enumerate() {
            *hk = c[k.abs_diff(m)];
        }
        let mut spec = fwd.make_output_vec();
        fwd.process(&mut h, &mut spec).unwrap();
        for z in spec.iter_mut() {
            *z = Complex::new(z.norm_sqr() / n as f64, 0.0);
        }
        let mut r = vec![0.0; n];
        inv.process(&mut spec, &mut r).unwrap();
        r.truncate(taps);
        r
    }

    /// Relative standard error of the mean of η² over `n` samples of a
    /// zero-mean Gaussian process: var = (2/n)·Σ_m R(m)².
    fn variance_standard_error(c: &[f64], n: usize) -> f64 {
        let r = autocovariance(c);
        let sum_r2 = r[0] * r[0] + 2.0 * r[1..].iter().map(|x| x * x).sum::<f64>();
        (2.0 * sum_r2 / n as f64).sqrt() / r[0]
    }

    /// Welch's estimate (Hann window, 50 % overlap), accumulated over records.
    struct Welch {
        len: usize,
        window: Vec<f64>,
        fft: Arc<dyn RealToComplex<f64>>,
        sum: Vec<f64>,
        segments: usize,
    }

    impl Welch {
        fn new(len: usize) -> Self {
            let window = (0..len)
                .map(|n| 0.5 * (1.0 - (2.0 * PI * n as f64 / len as f64).cos()))
                .collect();
            let fft = RealFftPlanner::<f64>::new().plan_fft_forward(len);
            Self {
                len,
                window,
                fft,
                sum: vec![0.0; len / 2 + 1],
                segments: 0,
            }
        }

        fn add(&mut self, x: &[f64]) {
            let mut buf = vec![0.0; self.len];
            let mut spec = self.fft.make_output_vec();
            let mut start = 0;
            while start + self.len <= x.len() {
                for ((b, xi), w) in buf.iter_mut().zip(&x[start..]).zip(&self.window) {
                    *b = xi * w;
                }
                self.fft.process(&mut buf, &mut spec).unwrap();
                for (s, z) in self.sum.iter_mut().zip(&spec) {
                    *s += z.norm_sqr();
                }
                self.segments += 1;
                start += self.len / 2;
            }
        }

        /// One-sided PSD per rad/s at ω_k = 2πk/(len·Δt): Δt·|X_k|²/(π·Σw²).
        fn psd(&self, dt: f64) -> Vec<f64> {
            let w2: f64 = self.window.iter().map(|w| w * w).sum();
            let norm = dt / (PI * w2 * self.segments as f64);
            self.sum.iter().map(|s| s * norm).collect()
        }
    }

    #[test]
    fn generated_irregularity_has_the_truncated_filter_variance_and_psd() {
        let psd = TrackPsd::paper();
        let c = sliding_weights(&psd, 40.0 * KMH, DT, PAPER_HALF_WINDOW);
        let (seeds, n) = (6_u64, 2_500_000);
        let mut welch = Welch::new(1 << 16);
        let mut sum_sq = 0.0;
        for seed in 0..seeds {
            let rails = random_rails(&c, n, 0.0, 0.0, 100 + seed, 0);
            for rail in [&rails.left, &rails.right] {
                sum_sq += rail.iter().map(|x| x * x).sum::<f64>();
                welch.add(rail);
            }
        }
        let count = 2 * seeds as usize * n;
        let var = filter_variance(&c);
        let se = variance_standard_error(&c, count);
        assert!(
            4.0 * se <= 0.03,
            "standard error {se} too large for the test"
        );
        let sample = sum_sq / count as f64;
        assert!(
            (sample / var - 1.0).abs() <= 0.03,
            "{sample} vs Σc² = {var}"
        );

        // Band averages. Per band of B bins and K segments the relative
        // standard error is ≈ sqrt(ξ/(B·K)), ξ ≈ 2.5: a periodogram bin has
        // relative variance 1, neighbouring Hann bins are correlated by
        // (2/3)² and (1/6)² (so B bins count as B/1.94), and 50 % overlapping
        // segments by (1/3)² (K segments count as K/1.22). The bias of the
        // Hann kernel against filter_psd, from the exact expectation of the
        // estimator, is below 0.05 % in these bands at this length.
        let est = welch.psd(DT);
        let df = 1.0 / (welch.len as f64 * DT);
        for band in [0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0].windows(2) {
            let bins = (band[0] / df).ceil() as usize..(band[1] / df).ceil() as usize;
            let se = (2.5 / (bins.len() * welch.segments) as f64).sqrt();
            assert!(4.0 * se <= 0.05, "band {band:?}: standard error {se}");
            let got: f64 = est[bins.clone()].iter().sum();
            let want: f64 = bins
                .map(|k| filter_psd(&c, DT, 2.0 * PI * k as f64 * df))
                .sum();
            assert!(
                (got / want - 1.0).abs() <= 0.05,
                "band {band:?} Hz: {got} vs {want}"
            );
        }
    }

    #[test]
    fn long_window_reaches_the_psd_variance() {
        // 2M = 72 000 at 40 km/h: Σc² is 99 % of ∫_0^{ω_c}G, the rest is bias.
        let psd = TrackPsd::paper();
        let v = 40.0 * KMH;
        let c = sliding_weights(&psd, v, DT, 36_000);
        let target = psd.integral(PI / DT, v);
        let bias = 1.0 - filter_variance(&c) / target;
        let (seeds, n) = (4_u64, 10_000_000);
        let se = variance_standard_error(&c, 2 * seeds as usize * n);
        assert!(
            bias.abs() + 4.0 * se <= 0.03,
            "bias {bias}, standard error {se}"
        );
        let mut sum_sq = 0.0;
        for seed in 0..seeds {
            let rails = random_rails(&c, n, 0.0, 0.0, 200 + seed, 0);
            sum_sq += rails
                .left
                .iter()
                .chain(&rails.right)
                .map(|x| x * x)
                .sum::<f64>();
        }
        let sample = sum_sq / (2 * seeds as usize * n) as f64;
        assert!(
            (sample / target - 1.0).abs() <= 0.03,
            "{sample} vs {target}"
        );
    }

    fn correlation(a: &[f64], b: &[f64]) -> f64 {
        let n = a.len() as f64;
        let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
        let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
        let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
        let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
        cov / (va * vb).sqrt()
    }

    #[test]
    fn rails_have_the_requested_coherence_and_mean() {
        let c = sliding_weights(&TrackPsd::paper(), 70.0 * KMH, DT, PAPER_HALF_WINDOW);
        let n = 2_000_000;
        // Standard error of a sample correlation here ≈ sqrt(Σρ²/n) ≈ 0.0075
        // for γ = 0 (Σρ² ≈ 112), smaller for γ > 0: the tolerance is 4 of them.
        for gamma in [0.0, 0.6] {
            let rails = random_rails(&c, n, gamma, 0.0, 31, 4);
            let r = correlation(&rails.left, &rails.right);
            assert!((r - gamma).abs() < 0.03, "γ = {gamma}: {r}");
            let ratio = rails.right.iter().map(|x| x * x).sum::<f64>()
                / rails.left.iter().map(|x| x * x).sum::<f64>();
            assert!(
                (ratio - 1.0).abs() < 0.06,
                "γ = {gamma}: variance ratio {ratio}"
            );
        }
        let same = random_rails(&c, 1000, 1.0, 0.0, 31, 4);
        assert_eq!(same.left, same.right);
        let shifted = random_rails(&c, 1000, 0.6, 0.002, 31, 4);
        let plain = random_rails(&c, 1000, 0.6, 0.0, 31, 4);
        for (s, p) in shifted.left.iter().zip(&plain.left) {
            assert!((s - p - 0.002).abs() < 1e-15);
        }
    }

    #[test]
    fn rails_are_deterministic_and_use_the_documented_streams() {
        let c = sliding_weights(&TrackPsd::paper(), 50.0 * KMH, DT, 300);
        let a = random_rails(&c, 5000, 0.3, 0.0, 77, 5);
        let b = random_rails(&c, 5000, 0.3, 0.0, 77, 5);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.left), bits(&b.left));
        assert_eq!(bits(&a.right), bits(&b.right));
        assert_eq!(a.left.len(), 5000);
        assert_ne!(a.left, random_rails(&c, 5000, 0.3, 0.0, 78, 5).left);
        assert_ne!(a.left, random_rails(&c, 5000, 0.3, 0.0, 77, 6).left);
        // Left rail = eq. 6 on stream 2·base; independent right part on 2·base+1.
        let len = 5000 + 2 * 300;
        let stream = |s: u64| {
            let mut eps = vec![0.0; len];
            GaussianNoise::new(77, s).fill(&mut eps);
            convolve_direct(&c, &eps)
        };
        let (left, other) = (stream(10), stream(11));
        assert_close_rel(&a.left, &left, 1e-12);
        let right: Vec<f64> = left
            .iter()
            .zip(&other)
            .map(|(l, o)| 0.3 * l + (1.0f64 - 0.09).sqrt() * o)
            .collect();
        assert_close_rel(&a.right, &right, 1e-12);
        // Reused plans give the same bits as fresh ones.
        let mut synth = TrackSynthesizer::new();
        let psd = TrackPsd::paper();
        for _ in 0..2 {
            let c2 = synth.weights(&psd, 50.0 * KMH, DT, 300);
            assert_eq!(bits(&c2), bits(&c));
            let again = synth.rails(&c, 5000, 0.3, 0.0, 77, 5);
            assert_eq!(bits(&again.right), bits(&a.right));
        }
    }

    #[test]
    fn synthesizer_can_move_to_a_worker_thread() {
        fn is_send<T: Send>() {}
        is_send::<TrackSynthesizer>();
        is_send::<GaussianNoise>();
    }
}
