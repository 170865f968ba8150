//! Sliding-summation weights c_j of eq. 7, fast: the broad part by a DCT-I.
//!
//! How the weights are computed. The integrand of eq. 7, sqrt(ω_c·G)·cos(jΔtω),
//! mixes a broad part (component 1 of Table 2 is tens of rad/s wide) with
//! narrow peaks (components 2–3 are ≈ 0.03–0.07 rad/s wide), so no single grid
//! suits both. We split sqrt(G) = sqrt(G_b) + r with G_b the sum of the broad
//! components and r = sqrt(G) − sqrt(G_b), which vanishes away from the narrow
//! peaks:
//! - A component is broad when sqrt of it spans at least four periods
//!   2π/(MΔt) of the fastest cosine; then it is cheap on a uniform grid and
//!   expensive on local panels, and the other way round for narrow ones.
//! - sqrt(G_b) is integrated by the trapezoid rule on ω_k = k·ω_c/K, which for
//!   all j at once is a DCT-I (one real FFT). The trapezoid rule converges
//!   exponentially for smooth integrands whose ends carry no Euler–Maclaurin
//!   error: G is even in ω, so the ω = 0 end has none, and the ω_c end gets
//!   analytic Euler–Maclaurin corrections (they matter only when G(ω_c) is
//!   not negligible, i.e. for a coarse Δt). K follows from the
//!   Poisson-summation (aliasing) bound of a Gaussian, which is sharp when
//!   sqrt(G_b) is one Gaussian (Table 2: component 1, centred at 0). Any
//!   other broad part (several components, off-centre peaks, G(ω_c) > 0) is
//!   accepted only once doubling K changes no c_j by more than 1e-13 of the
//!   scale, so an awkward broad part costs a larger FFT, not accuracy.
//! - r is integrated by composite Gauss–Legendre panels (16 points) in
//!   windows of ±8.6 sqrt-widths around the narrow peaks, bisected
//!   adaptively once for all j; the cosine sums over j then cost
//!   nodes × (M+1) multiply-adds with a three-term recurrence that is
//!   re-anchored every 64 lags to keep its rounding error at ≈ 1e-13.
//!
//! Default settings (Table 2, Δt = 1 ms, 2M = 9600) need a 9600-point FFT and
//! ≈ 350 panel nodes: under 1 ms, with |c_j − reference| ≈ 1e-15·c_0.

use std::f64::consts::PI;

use crate::sim::numeric::fft::FftPlans;

use super::peaks::{PanelRule, add_cosine_sums, refine};
use super::psd::{EXP_CUTOFF, Peak, peaks_at, sum_peaks};
use super::{TrackPsd, TrackSynthesizer, assert_speed, assert_step};
use crate::sim::numeric::quadrature::gauss_legendre;
/// A component is integrated with the DCT when its sqrt is this many cosine
/// periods (2π/(MΔt), the shortest period at the longest lag) wide or more.
pub(super) const BROAD_PERIODS: f64 = 4.0;
/// Narrow windows extend this many sqrt-standard deviations from the peak:
/// the neglected tail of sqrt(g_i) is erfc(8.6/√2) ≈ 1e-17 of its mass.
pub(super) const WINDOW_SQRT_SIGMAS: f64 = 8.6;
/// Gauss–Legendre points per panel in the narrow windows.
pub(super) const PANEL_POINTS: usize = 16;
/// Relative accuracy aimed at for each part (relative to ∫sqrt(G)).
pub(super) const PART_TOL: f64 = 1e-14;
/// Largest DCT grid tried for the broad part.
pub(super) const MAX_GRID: usize = 1 << 23;

/// Sliding-summation weights c_0..=c_M of eq. 7 (c_{−j} = c_j), ω_c = π/Δt,
/// c_j = (1/ω_c) ∫_0^{ω_c} sqrt(ω_c·G(ω,v)) cos(jπω/ω_c) dω; `m` = M
/// (2M = 9600 by default, so m = [`PAPER_HALF_WINDOW`]).
///
/// Accurate to ≈ 1e-13 of c_0 = max|c_j| for any parameters; see the module
/// docs for the method.
///
/// # Panics
/// If v or dt is not finite and positive, or the PSD fails
/// [`TrackPsd::validate`].
pub fn sliding_weights(psd: &TrackPsd, v: f64, dt: f64, m: usize) -> Vec<f64> {
    TrackSynthesizer::new().weights(psd, v, dt, m)
}

pub(super) struct WeightPlan {
    pub(super) dt: f64,
    pub(super) m: usize,
    pub(super) omega_c: f64,
    pub(super) broad: Vec<Peak>,
    pub(super) narrow: Vec<Peak>,
    /// Upper bound of ∫_0^∞ sqrt(G) dω (sqrt is subadditive).
    pub(super) scale: f64,
}

impl WeightPlan {
    pub(super) fn new(psd: &TrackPsd, v: f64, dt: f64, m: usize) -> Self {
        assert_speed(v);
        assert_step(dt);
        if let Err(e) = psd.validate() {
            panic!("{e}");
        }
        let omega_c = PI / dt;
        let period = 2.0 * PI / (m.max(1) as f64 * dt);
        let (broad, narrow): (Vec<Peak>, Vec<Peak>) = peaks_at(psd, v)
            .into_iter()
            .filter(|p| p.mu - p.support() < omega_c)
            .partition(|p| p.sqrt_sigma() >= BROAD_PERIODS * period);
        let scale = broad.iter().chain(&narrow).map(Peak::sqrt_mass).sum();
        Self {
            dt,
            m,
            omega_c,
            broad,
            narrow,
            scale,
        }
    }

    /// c_j = norm·∫ sqrt(G) cos(jΔtω) dω with norm = ω_c^{-1/2}.
    pub(super) fn norm(&self) -> f64 {
        self.omega_c.sqrt().recip()
    }

    pub(super) fn broad_weights(&self, plans: &mut FftPlans) -> Vec<f64> {
        if self.broad.is_empty() {
            return vec![0.0; self.m + 1];
        }
        let mut k = self.start_grid();
        let mut coarse = self.broad_trapezoid(plans, k);
        if self.bound_is_sharp() {
            return coarse;
        }
        let tol = 1e-13 * self.scale * self.norm();
        while 2 * k <= MAX_GRID {
            k *= 2;
            let fine = self.broad_trapezoid(plans, k);
            let change = coarse
                .iter()
                .zip(&fine)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            coarse = fine;
            if change <= tol {
                break;
            }
        }
        coarse
    }

    /// K ≥ M to have every c_j, the aliasing bound, and K ≥ 4M when the ω_c
    /// end is corrected: the Euler–Maclaurin series is in powers of
    /// h·jΔt = πj/K, useless when j is close to K.
    pub(super) fn start_grid(&self) -> usize {
        let mut k = self.m.max(self.gauss_grid()).max(64);
        if sum_peaks(&self.broad, self.omega_c) > 0.0 {
            k = k.max(4 * self.m);
        }
        smooth_at_least(k)
    }

    /// The a-priori grid of [`Self::gauss_grid`] is reliable when sqrt(G_b)
    /// is one Gaussian (a single broad component centred at ω = 0, like
    /// component 1 of Table 2) and G_b(ω_c) vanishes, so there is no end
    /// correction; otherwise the grid is refined until it stops mattering.
    pub(super) fn bound_is_sharp(&self) -> bool {
        let [p] = self.broad.as_slice() else {
            return false;
        };
        p.mu == 0.0 && sum_peaks(&self.broad, self.omega_c) == 0.0
    }

    /// Grid size K from the Poisson-summation bound for a lone Gaussian of
    /// sqrt-width σ_s: the first alias sits at (2K − M)Δt in lag, and
    /// exp(−(σ_s·(2K − M)Δt)²/2) ≤ e^{−72} needs σ_s(2K − M)Δt ≥ 12.
    /// Sums of several broad Gaussians are rougher; the doubling check in
    /// [`Self::broad_weights`] takes care of them.
    pub(super) fn gauss_grid(&self) -> usize {
        let narrowest = self
            .broad
            .iter()
            .map(Peak::sqrt_sigma)
            .fold(f64::INFINITY, f64::min);
        let k = 0.5 * (self.m as f64 + 12.0 / (narrowest * self.dt));
        k.ceil().min(MAX_GRID as f64) as usize
    }

    /// Trapezoid rule on ω_k = k·ω_c/K for all j ≤ M via a DCT-I, with the
    /// Euler–Maclaurin correction at ω_c.
    pub(super) fn broad_trapezoid(&self, plans: &mut FftPlans, k: usize) -> Vec<f64> {
        let h = self.omega_c / k as f64;
        let reach = self
            .broad
            .iter()
            .map(|p| p.mu + p.support())
            .fold(0.0, f64::max);
        let last = ((reach / h).ceil() as usize).min(k);
        let samples: Vec<f64> = (0..=last)
            .map(|i| sum_peaks(&self.broad, i as f64 * h).sqrt())
            .collect();
        let dct = dct1(plans, &samples, k, self.m);
        let end = self.end_derivatives();
        let norm = self.norm();
        dct.iter()
            .enumerate()
            .map(|(j, &x)| norm * (0.5 * h * x - self.euler_maclaurin(&end, j, h)))
            .collect()
    }

    /// s′, s‴, s⁽⁵⁾ of s = sqrt(G_b) at ω_c, from Taylor series.
    pub(super) fn end_derivatives(&self) -> [f64; 3] {
        let g = taylor_broad(&self.broad, self.omega_c);
        if g[0] <= 0.0 {
            return [0.0; 3];
        }
        let s = sqrt_series(&g);
        [s[1], 6.0 * s[3], 120.0 * s[5]]
    }

    /// Σ_p B_{2p} h^{2p}/(2p)! · F^{(2p−1)}(ω_c), F = s·cos(jΔtω), p = 1..3.
    /// Only odd derivatives of s survive because cos(jΔtω) is even about ω_c.
    pub(super) fn euler_maclaurin(&self, d: &[f64; 3], j: usize, h: f64) -> f64 {
        if d.iter().all(|&x| x == 0.0) {
            return 0.0;
        }
        let b2 = (j as f64 * self.dt).powi(2);
        let f1 = d[0];
        let f3 = d[1] - 3.0 * b2 * d[0];
        let f5 = d[2] - 10.0 * b2 * d[1] + 5.0 * b2 * b2 * d[0];
        let h2 = h * h;
        let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
        sign * h2 * (f1 / 12.0 - h2 * (f3 / 720.0 - h2 * f5 / 30240.0))
    }

    pub(super) fn add_narrow_weights(&self, c: &mut [f64]) {
        if self.narrow.is_empty() {
            return;
        }
        let nodes = self.narrow_nodes();
        let norm = self.norm();
        let weights: Vec<f64> = nodes.iter().map(|n| n.1 * norm).collect();
        let omegas: Vec<f64> = nodes.iter().map(|n| n.0).collect();
        add_cosine_sums(&omegas, &weights, self.dt, c);
    }

    /// r(ω) = sqrt(G) − sqrt(G_b), written without cancellation.
    pub(super) fn remainder(&self, omega: f64) -> f64 {
        let gn = sum_peaks(&self.narrow, omega);
        if gn == 0.0 {
            return 0.0;
        }
        let gb = sum_peaks(&self.broad, omega);
        gn / ((gb + gn).sqrt() + gb.sqrt())
    }

    /// Merged windows [μ_i ± 8.6·σ_s,i] ∩ [0, ω_c] around the narrow peaks.
    pub(super) fn windows(&self) -> Vec<(f64, f64)> {
        let mut w: Vec<(f64, f64)> = self
            .narrow
            .iter()
            .map(|p| {
                let half = WINDOW_SQRT_SIGMAS * p.sqrt_sigma();
                ((p.mu - half).max(0.0), (p.mu + half).min(self.omega_c))
            })
            .filter(|(a, b)| a < b)
            .collect();
        w.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(w.len());
        for (a, b) in w {
            match merged.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => merged.push((a, b)),
            }
        }
        merged
    }

    /// Panel edges: window ends, each narrow peak's μ + k·σ, and no panel
    /// longer than one cosine period at the longest lag.
    pub(super) fn panel_edges(&self, a: f64, b: f64) -> Vec<f64> {
        let mut edges = vec![a, b];
        for p in &self.narrow {
            for k in [-4.0, 0.0, 4.0] {
                let x = p.mu + k * p.sigma;
                if x > a && x < b {
                    edges.push(x);
                }
            }
        }
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let cap = if self.m == 0 {
            f64::INFINITY
        } else {
            2.0 * PI / (self.m as f64 * self.dt)
        };
        let mut out = vec![edges[0]];
        for w in edges.windows(2) {
            let pieces = ((w[1] - w[0]) / cap).ceil().max(1.0) as usize;
            for i in 1..=pieces {
                let x = if i == pieces {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * i as f64 / pieces as f64
                };
                out.push(x);
            }
        }
        out
    }

    /// Quadrature nodes (ω, weight·r(ω)) for ∫ r(ω)·cos(jΔtω) dω, chosen
    /// adaptively (independent of j).
    pub(super) fn narrow_nodes(&self) -> Vec<(f64, f64)> {
        let (x, w) = gauss_legendre(PANEL_POINTS);
        let rule = PanelRule {
            x,
            w,
            lag: self.m as f64 * self.dt,
        };
        let windows = self.windows();
        let length: f64 = windows.iter().map(|(a, b)| b - a).sum();
        let density = PART_TOL * self.scale / length.max(f64::MIN_POSITIVE);
        let mut nodes = Vec::new();
        for (a, b) in windows {
            let edges = self.panel_edges(a, b);
            for e in edges.windows(2) {
                let whole = rule.apply(&|x| self.remainder(x), e[0], e[1]);
                refine(&rule, &|x| self.remainder(x), whole, density, 0, &mut nodes);
            }
        }
        nodes
    }
}

/// Taylor coefficients g_0..g_5 of G_b about ω0: for each Gaussian
/// A·exp(−(ω−μ)²/(2σ²)), the coefficient of δ^n is A·e^{−z²/2}·He_n(−z)/(n!σ^n)
/// with z = (ω0 − μ)/σ (generating function of the Hermite polynomials He_n).
pub(super) fn taylor_broad(peaks: &[Peak], omega0: f64) -> [f64; 6] {
    let mut g = [0.0; 6];
    for p in peaks {
        for centre in [p.mu, -p.mu] {
            let z = (omega0 - centre) / p.sigma;
            if 0.5 * z * z >= EXP_CUTOFF {
                continue;
            }
            let e = p.amp * (-0.5 * z * z).exp();
            let x = -z;
            let (mut he_prev, mut he) = (1.0, x);
            let mut factor = 1.0; // 1/(n!σ^n)
            g[0] += e;
            for (n, gn) in g.iter_mut().enumerate().skip(1) {
                factor /= n as f64 * p.sigma;
                *gn += e * he * factor;
                let next = x * he - n as f64 * he_prev;
                he_prev = he;
                he = next;
            }
        }
    }
    g
}

/// Taylor coefficients of sqrt(g) from those of g (g_0 > 0).
pub(super) fn sqrt_series(g: &[f64; 6]) -> [f64; 6] {
    let mut s = [0.0; 6];
    s[0] = g[0].sqrt();
    for n in 1..6 {
        let cross: f64 = (1..n).map(|k| s[k] * s[n - k]).sum();
        s[n] = (g[n] - cross) / (2.0 * s[0]);
    }
    s
}

/// DCT-I of `samples` (zero beyond its end) on a grid of K intervals:
/// X_j = x_0 + (−1)^j x_K + 2·Σ_{k=1}^{K−1} x_k cos(πjk/K), for j = 0..=m.
pub(super) fn dct1(plans: &mut FftPlans, samples: &[f64], k: usize, m: usize) -> Vec<f64> {
    let n = 2 * k;
    let fft = plans.forward(n);
    let mut input = vec![0.0; n];
    for (i, &x) in samples.iter().enumerate().take(k + 1) {
        input[i] = x;
        if i > 0 && i < k {
            input[n - i] = x;
        }
    }
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut input, &mut spectrum)
        .expect("buffer lengths come from the plan");
    spectrum.iter().take(m + 1).map(|z| z.re).collect()
}

/// Smallest 2^a·3^b·5^c ≥ n (fast FFT sizes).
pub(super) fn smooth_at_least(n: usize) -> usize {
    let n = n.max(1);
    let mut best = n.next_power_of_two();
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut x = p35;
            while x < n {
                x *= 2;
            }
            best = best.min(x);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::test_support::*;
    use crate::sim::track::*;

    /// docs/model.md §8.1: relative 1e-8 of max|c|, and of |c_j| where
    /// |c_j| > 1e-3·max|c|.
    fn assert_fast_equals_direct(psd: &TrackPsd, v: f64, dt: f64, m: usize) {
        let c = sliding_weights(psd, v, dt, m);
        assert_eq!(c.len(), m + 1);
        let mut js: Vec<usize> = [0, 1, 10, 100, 1000, 4800, m / 3, m]
            .into_iter()
            .filter(|&j| j <= m)
            .collect();
        js.sort_unstable();
        js.dedup();
        let direct = sliding_weights_direct(psd, v, dt, &js);
        let cmax = max_abs(&c);
        for (&j, d) in js.iter().zip(&direct) {
            let err = (c[j] - d).abs();
            let ctx = format!("v = {v}, dt = {dt}, M = {m}, j = {j}: {} vs {d}", c[j]);
            assert!(err <= 1e-8 * cmax, "{ctx}");
            if c[j].abs() > 1e-3 * cmax {
                assert!(err <= 1e-8 * c[j].abs(), "{ctx}");
            }
        }
    }

    #[test]
    fn fast_weights_equal_direct_quadrature_paper_speeds() {
        let psd = TrackPsd::paper();
        for kmh in [40.0, 70.0, 100.0] {
            assert_fast_equals_direct(&psd, kmh * KMH, DT, PAPER_HALF_WINDOW);
        }
    }

    #[test]
    fn fast_weights_equal_direct_quadrature_overrides() {
        let mut soft = TrackPsd::paper();
        soft.components[0].alpha_rad_m = 0.3;
        assert_fast_equals_direct(&soft, 40.0 * KMH, DT, PAPER_HALF_WINDOW);
        assert_fast_equals_direct(&soft, 100.0 * KMH, DT, PAPER_HALF_WINDOW);
        let paper = TrackPsd::paper();
        assert_fast_equals_direct(&paper, 40.0 * KMH, 0.5e-3, PAPER_HALF_WINDOW);
        assert_fast_equals_direct(&paper, 100.0 * KMH, 0.5e-3, PAPER_HALF_WINDOW);
    }

    #[test]
    fn fast_weights_equal_direct_quadrature_awkward_cases() {
        let paper = TrackPsd::paper();
        // Coarse step: G(ω_c) is not negligible, so the Euler–Maclaurin end
        // correction and the grid doubling are exercised.
        assert_fast_equals_direct(&paper, 100.0 * KMH, 20e-3, 1000);
        // Short window: every component is narrow (no DCT at all).
        assert_fast_equals_direct(&paper, 70.0 * KMH, DT, 100);
        // Every component broad, one off-centre: sqrt of a sum for the DCT.
        let broad = TrackPsd {
            variance_m2: 1e-5,
            components: vec![
                PsdComponent {
                    alpha_rad_m: 1.0,
                    omega_rad_m: 0.0,
                    a: 0.6,
                },
                PsdComponent {
                    alpha_rad_m: 0.5,
                    omega_rad_m: 2.0,
                    a: 0.4,
                },
            ],
        };
        assert_fast_equals_direct(&broad, 70.0 * KMH, DT, PAPER_HALF_WINDOW);
        assert_fast_equals_direct(&broad, 100.0 * KMH, 20e-3, 2000);
    }

    #[test]
    fn end_correction_makes_one_grid_enough() {
        // Δt = 20 ms at 100 km/h: sqrt(G) at ω_c is 2 % of its peak, and the
        // plain trapezoid rule would be off by O(h²) at its ω_c end.
        let psd = TrackPsd::paper();
        let (v, dt, m) = (100.0 * KMH, 20e-3, 1000);
        let plan = WeightPlan::new(&psd, v, dt, m);
        assert_eq!(plan.broad.len(), 1);
        assert!(!plan.bound_is_sharp());
        let k = plan.start_grid();
        let mut c = plan.broad_trapezoid(&mut FftPlans::default(), k);
        plan.add_narrow_weights(&mut c);
        let js = [0, 1, 10, 100, 999, 1000];
        let direct = sliding_weights_direct(&psd, v, dt, &js);
        let (end, h) = (plan.end_derivatives(), plan.omega_c / k as f64);
        for (&j, d) in js.iter().zip(&direct) {
            assert!((c[j] - d).abs() < 1e-12 * c[0], "j = {j}: {} vs {d}", c[j]);
            let correction = plan.norm() * plan.euler_maclaurin(&end, j, h);
            assert!(correction.abs() > 1e-9 * c[0], "j = {j}: {correction}");
        }
    }

    #[test]
    fn weights_scale_with_the_root_of_the_variance() {
        let mut psd = TrackPsd::paper();
        let v = 60.0 * KMH;
        let c1 = sliding_weights(&psd, v, DT, 600);
        psd.variance_m2 *= 4.0;
        let c2 = sliding_weights(&psd, v, DT, 600);
        for (a, b) in c1.iter().zip(&c2) {
            assert!((b - 2.0 * a).abs() <= 1e-14 * c1[0]);
        }
        // f ≥ 0 in eq. 7, so c_0 is the largest weight.
        assert_eq!(max_abs(&c1), c1[0]);
    }

    /// docs/model.md §3 states these fractions; they are asserted as stated.
    #[test]
    fn generated_variance_fractions_of_model_section_3() {
        let psd = TrackPsd::paper();
        for kmh in [40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0] {
            let c = sliding_weights(&psd, kmh * KMH, DT, PAPER_HALF_WINDOW);
            let share = filter_variance(&c) / psd.variance_m2;
            assert!((0.87..=0.93).contains(&share), "{kmh} km/h: {share}");
        }
        let c = sliding_weights(&psd, 40.0 * KMH, DT, 36_000);
        let share = filter_variance(&c) / psd.variance_m2;
        assert!(share >= 0.98, "2M = 72 000 at 40 km/h: {share}");
    }

    #[test]
    fn filter_psd_integrates_to_filter_variance() {
        let c = sliding_weights(&TrackPsd::paper(), 80.0 * KMH, DT, 300);
        // |H|² is a cosine polynomial of degree 2M in ωΔt: the trapezoid rule
        // with more than 2M intervals over [0, ω_c] is exact.
        let n = 1024;
        let h = PI / DT / n as f64;
        let ends = 0.5 * (filter_psd(&c, DT, 0.0) + filter_psd(&c, DT, PI / DT));
        let inner: f64 = (1..n).map(|k| filter_psd(&c, DT, k as f64 * h)).sum();
        let integral = h * (ends + inner);
        let var = filter_variance(&c);
        assert!((integral / var - 1.0).abs() < 1e-12, "{integral} vs {var}");
    }

    #[test]
    fn filter_psd_evaluates_the_cosine_sum() {
        let c = [0.5, 0.25, -0.125, 0.0625];
        let theta: f64 = 0.7;
        let h = c[0] + 2.0 * (1..4).map(|j| c[j] * (j as f64 * theta).cos()).sum::<f64>();
        let want = h * h * DT / PI;
        assert!((filter_psd(&c, DT, theta / DT) / want - 1.0).abs() < 1e-14);
        assert_eq!(
            filter_variance(&c),
            0.25 + 2.0 * (0.0625 + 0.015625 + 0.00390625)
        );
    }
}
