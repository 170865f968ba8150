//! The response statistics of the spectral method: the response PSDs on the quadrature
//! nodes and what they integrate to (variances, derivative variances, Rice frequencies, cross
//! moments, weighted band mean squares).

use std::f64::consts::PI;

use nalgebra::Complex;

use super::grid::GL_NODES;
use crate::sim::numeric::quadrature::gauss_legendre;

/// Response PSDs of every output of the model, on the quadrature grid (docs/model.md §8.3).
#[derive(Clone, Debug)]
pub struct ResponseSpectra {
    pub(super) names: Vec<String>,
    /// γ_k = S_LR/G at node k (constant for the paper's rails).
    pub(super) coherence: Vec<f64>,
    /// Panel bounds; panel p holds the nodes p·GL_NODES .. (p+1)·GL_NODES.
    pub(super) panels: Vec<(f64, f64)>,
    pub(super) omega: Vec<f64>,
    pub(super) weight: Vec<f64>,
    pub(super) rail_psd: Vec<f64>,
    /// (H_L, H_R) at node k of output y, at k·n_outputs + y.
    pub(super) response: Vec<[Complex<f64>; 2]>,
    /// G_y at node k, at y·n_nodes + k.
    pub(super) psd: Vec<f64>,
    pub(super) m0: Vec<f64>,
    pub(super) m2: Vec<f64>,
}

impl ResponseSpectra {
    /// Number of outputs (the model's outputs, in its order).
    pub fn n_outputs(&self) -> usize {
        self.names.len()
    }

    /// Output names, as in [`Model::outputs`](crate::sim::car::model::Model::outputs).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The quadrature nodes ω_k (rad/s), ascending.
    pub fn omega(&self) -> &[f64] {
        &self.omega
    }

    /// The one-sided response PSD G_y(ω_k) (unit²·s/rad) at the nodes.
    pub fn psd(&self, y: usize) -> &[f64] {
        let n = self.omega.len();
        &self.psd[y * n..(y + 1) * n]
    }

    /// m0 = ∫G_y dω: the variance of output y.
    pub fn variance(&self, y: usize) -> f64 {
        self.m0[y]
    }

    /// m2 = ∫ω²·G_y dω: the variance of the derivative of output y.
    pub fn derivative_variance(&self, y: usize) -> f64 {
        self.m2[y]
    }

    /// Rice's mean zero-crossing (upward) frequency f_e = sqrt(m2/m0)/2π, Hz (eq. 12's f_e
    /// for a Gaussian process).
    pub fn rice_frequency_hz(&self, y: usize) -> f64 {
        (self.m2[y] / self.m0[y]).sqrt() / (2.0 * PI)
    }

    /// E[y1·y2] = ∫Re S_12 dω, with S_12 the one-sided cross PSD (e.g. for the mechanical
    /// power k_e·i·w of an absorber, docs/model.md §2).
    pub fn cross(&self, y1: usize, y2: usize) -> f64 {
        let n_out = self.n_outputs();
        (0..self.omega.len())
            .map(|k| {
                let a = self.response[k * n_out + y1];
                let b = self.response[k * n_out + y2];
                self.weight[k] * self.rail_psd[k] * self.cross_factor(k, a, b)
            })
            .sum()
    }

    /// ∫ over the band (Hz) of w(f)²·G_y dω, f = ω/2π: the weighted mean square (eq. 2 with
    /// the correcting filter q_n as `weight`). A panel cut by a band edge is integrated over
    /// its part with G_y interpolated through the panel's nodes: that interpolant is what
    /// the Gauss–Legendre rule integrates, so the edge costs next to no accuracy.
    pub fn band_mean_square(
        &self,
        y: usize,
        band_hz: (f64, f64),
        weight: &dyn Fn(f64) -> f64,
    ) -> f64 {
        let (a, b) = (2.0 * PI * band_hz.0, 2.0 * PI * band_hz.1);
        let (x, w) = gauss_legendre(GL_NODES);
        let psd = self.psd(y);
        let mut total = 0.0;
        for (p, &(lo, hi)) in self.panels.iter().enumerate() {
            let (from, to) = (lo.max(a), hi.min(b));
            if from >= to {
                continue;
            }
            let nodes = p * GL_NODES..(p + 1) * GL_NODES;
            let weighted = |omega: f64, g: f64| weight(omega / (2.0 * PI)).powi(2) * g;
            if from == lo && to == hi {
                total += nodes
                    .map(|k| self.weight[k] * weighted(self.omega[k], psd[k]))
                    .sum::<f64>();
            } else {
                let (xs, gs) = (&self.omega[nodes.clone()], &psd[nodes]);
                let (mid, half) = (0.5 * (from + to), 0.5 * (to - from));
                total += x
                    .iter()
                    .zip(&w)
                    .map(|(xi, wi)| {
                        let omega = mid + half * xi;
                        half * wi * weighted(omega, lagrange(xs, gs, omega))
                    })
                    .sum::<f64>();
            }
        }
        total
    }

    /// One-sided PSD of output y in unit²/Hz against frequency in Hz (2π·G_y(ω) at f = ω/2π),
    /// at the quadrature nodes, for plots.
    pub fn psd_hz(&self, y: usize) -> (Vec<f64>, Vec<f64>) {
        let f = self.omega.iter().map(|w| w / (2.0 * PI)).collect();
        let g = self.psd(y).iter().map(|g| 2.0 * PI * g).collect();
        (f, g)
    }

    /// Re of H_a·S·H_bᴴ per unit G at node k, S = [[1, γ_k], [γ_k, 1]] the rails'
    /// coherence matrix.
    fn cross_factor(&self, k: usize, a: [Complex<f64>; 2], b: [Complex<f64>; 2]) -> f64 {
        let direct = a[0] * b[0].conj() + a[1] * b[1].conj();
        let mixed = a[0] * b[1].conj() + a[1] * b[0].conj();
        (direct + mixed * self.coherence[k]).re
    }

    pub(super) fn fill_psd_and_moments(&mut self) {
        let (n, n_out) = (self.omega.len(), self.n_outputs());
        self.psd = vec![0.0; n * n_out];
        for k in 0..n {
            let (g, wk, omega) = (self.rail_psd[k], self.weight[k], self.omega[k]);
            for y in 0..n_out {
                let h = self.response[k * n_out + y];
                let gy = g * self.cross_factor(k, h, h);
                self.psd[y * n + k] = gy;
                self.m0[y] += wk * gy;
                self.m2[y] += wk * omega * omega * gy;
            }
        }
    }
}

/// Value at `x` of the polynomial through (xs, ys) (Lagrange form; 8 points, well inside
/// the panel, so the form is well conditioned).
fn lagrange(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let mut sum = 0.0;
    for (i, (xi, yi)) in xs.iter().zip(ys).enumerate() {
        let l: f64 = xs
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, xj)| (x - xj) / (xi - xj))
            .product();
        sum += l * yi;
    }
    sum
}
