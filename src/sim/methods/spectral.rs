//! Expected response statistics from the transfer function, without random sampling
//! (docs/model.md §8.3).
//!
//! For each output y and rail side σ the four wheels of that side combine with their delays,
//! `H_y,σ(ω) = Σ_j H_y,jσ(ω)·e^{−iωτ_j}`, and the one-sided response PSD is
//! `G_y = (|H_L|² + |H_R|² + 2γ·Re(H_L·conj H_R))·G(ω)` for rails with the PSD G and the
//! coherence γ. The moments m0 = ∫G_y dω, m2 = ∫ω²G_y dω (Rice: f_e = sqrt(m2/m0)/2π), the
//! cross moments and band mean squares under a weighting filter follow by quadrature.
//!
//! # The ω grid
//!
//! Composite Gauss–Legendre quadrature ([`GL_NODES`] nodes per panel) from 0 to ω_max. The
//! panel breakpoints are marched from 0, each panel as wide as the narrowest of these limits
//! that applies where it lies:
//!
//! - log spacing: [`LOG_PANEL`]·max(ω, |λ|_min) (|λ|_min the lowest mechanical eigenvalue of
//!   A), and [`TAIL_PANEL`]·ω beyond ω_cut;
//! - the wheelset delays: the phases e^{−iω(τ_j − τ_k)} make |H_σ|² oscillate with periods
//!   down to 2π/τ_max in ω (τ_max = 2(l + a)/v), so up to ω_cut a panel spans at most one
//!   such period;
//! - each rail-PSD feature (c, w), taken as exp(−((ω − c)/w)²)-like: panels 2w wide over
//!   c ± 8w, with c itself a breakpoint (so that a step in G at c is integrated exactly too);
//! - each resonance, a pole of the response at ω = Im λ at the distance |Re λ| from the
//!   real axis (λ an eigenvalue of A with Im λ > 0): nested zones Im λ ± 4·2^k·|Re λ| with
//!   panels 2^k·|Re λ| wide, so that every panel is at least twice its half-width away from
//!   the pole (a Bernstein-ellipse parameter ≥ 4.2, an 8-point error below 1e-10). The pole's
//!   real-axis position is Im λ rather than |λ|; they differ by ≈ ζ²|λ|/2.
//!
//! ω_cut is where the rail PSD, weighted by (1 + (ω/|λ|_min)²)³ to allow for outputs whose
//! |H|² grows with ω (accelerations, forces through dampers) and for the ω² of m2, has a
//! tail integral below 1e-13 of its total; it also covers every declared feature. Beyond it
//! the integrand is negligible and the panels grow geometrically to ω_max.
//!
//! Error: the 8-point rule errs by ≈ 1e-10 relative on a full period of e^{iτω}, by
//! ≈ 1e-9 on a Gaussian two widths per panel, by < 1e-10 on a pole as above. Measured for
//! the preset on the paper's track (40–100 km/h, both variants): splitting every panel in
//! four changes m0 and m2 of every output by at most 1.1e-10 relative, with 80–90 panels
//! (≈ 700 nodes, two 17×17 complex solves each). The psd must be smooth on the scale of the
//! log spacing except at the declared features.

use std::f64::consts::PI;

use nalgebra::Complex;

use crate::sim::cancel::Cancel;
use crate::sim::car::modal::state_eigenvalues;
use crate::sim::car::model::{Model, N_DOF, N_RAIL};
use crate::sim::car::vehicle::Absorber;
use crate::sim::error::{InputError, SimError};
use crate::sim::numeric::quadrature::gauss_legendre;

/// Gauss–Legendre nodes per panel.
pub const GL_NODES: usize = 8;
/// Panel width relative to ω where no other limit applies.
pub const LOG_PANEL: f64 = 0.2;
/// Panel width relative to ω beyond ω_cut (integrand negligible there).
pub const TAIL_PANEL: f64 = 1.0;
/// Panels beyond this count mean a feature or a speed the grid cannot resolve sensibly.
const MAX_PANELS: usize = 200_000;
/// Relative weighted tail of the rail PSD left to the coarse tail panels.
const TAIL_FRACTION: f64 = 1e-13;
/// Half-width of a feature's refined zone, in feature widths.
const FEATURE_HALF_WIDTHS: f64 = 8.0;
/// Panel width in a feature's zone, in feature widths.
const FEATURE_PANEL: f64 = 2.0;
/// Panel width below ω_cut, in periods 2π/τ_max of the fastest delay phase.
const DELAY_PANEL: f64 = 1.0;

/// The rails' input to [`response_spectra`]: the PSD is passed in so that this module does
/// not depend on the track model (docs/model.md §3).
pub struct RailSpectrum<'a> {
    /// One-sided PSD G(ω) of each rail at this speed, m²·s/rad, ω in rad/s.
    pub psd: &'a dyn Fn(f64) -> f64,
    /// (centre, width) in rad/s of the narrow peaks where the grid must be refined; the
    /// width is w of a shape like exp(−((ω − c)/w)²) (for eq. 5: c = ω_j·v, w = 2α_j·v).
    pub features: Vec<(f64, f64)>,
    /// Upper end of the integral (π/Δt: what the time method sees).
    pub omega_max: f64,
    /// γ: S_LR = γ·G (left/right), 0 = independent rails, 1 = identical rails.
    pub coherence: f64,
    /// S_LR(ω) when the rails' coherence varies with ω (a standard spectrum's z ± s·θ);
    /// `None`: γ·G. |S_LR| ≤ G is required.
    pub cross_psd: Option<&'a dyn Fn(f64) -> f64>,
    /// For the wheelset delays τ_j = (x_w1 − x_wj)/v, m/s.
    pub speed_m_s: f64,
}

/// Response PSDs of every output of the model, on the quadrature grid (docs/model.md §8.3).
#[derive(Clone, Debug)]
pub struct ResponseSpectra {
    names: Vec<String>,
    /// γ_k = S_LR/G at node k (constant for the paper's rails).
    coherence: Vec<f64>,
    /// Panel bounds; panel p holds the nodes p·GL_NODES .. (p+1)·GL_NODES.
    panels: Vec<(f64, f64)>,
    omega: Vec<f64>,
    weight: Vec<f64>,
    rail_psd: Vec<f64>,
    /// (H_L, H_R) at node k of output y, at k·n_outputs + y.
    response: Vec<[Complex<f64>; 2]>,
    /// G_y at node k, at y·n_nodes + k.
    psd: Vec<f64>,
    m0: Vec<f64>,
    m2: Vec<f64>,
}

/// Response spectra of every output of `model` on the rails `rails` (docs/model.md §8.3).
pub fn response_spectra(model: &Model, rails: &RailSpectrum) -> Result<ResponseSpectra, SimError> {
    spectra_on_split_grid(model, rails, 1, Cancel::never())
}

/// [`response_spectra`], stopped with [`SimError::Cancelled`] at the next panel of the
/// frequency grid once `cancel` is set.
pub fn response_spectra_until(
    model: &Model,
    rails: &RailSpectrum,
    cancel: &Cancel,
) -> Result<ResponseSpectra, SimError> {
    spectra_on_split_grid(model, rails, 1, cancel)
}

/// [`response_spectra`] with every panel of the grid split into `split` equal panels (the
/// convergence check of the grid).
fn spectra_on_split_grid(
    model: &Model,
    rails: &RailSpectrum,
    split: usize,
    cancel: &Cancel,
) -> Result<ResponseSpectra, SimError> {
    validate(rails)?;
    let eigenvalues = state_eigenvalues(model)?;
    let tau = model.wheel_delays(rails.speed_m_s);
    let coarse = breakpoints(rails, &eigenvalues, tau[3].abs())?;
    let breaks = split_panels(&coarse, split);
    let (x, w) = gauss_legendre(GL_NODES);
    let evaluator = Evaluator::new(model);
    let n_out = model.outputs.len();
    let mut spectra = ResponseSpectra {
        names: model.outputs.iter().map(|o| o.name.clone()).collect(),
        coherence: Vec::new(),
        panels: breaks.windows(2).map(|p| (p[0], p[1])).collect(),
        omega: Vec::new(),
        weight: Vec::new(),
        rail_psd: Vec::new(),
        response: Vec::new(),
        psd: Vec::new(),
        m0: vec![0.0; n_out],
        m2: vec![0.0; n_out],
    };
    let mut h = vec![[Complex::from(0.0); 2]; n_out];
    for &(lo, hi) in &spectra.panels {
        cancel.check()?;
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for (xi, wi) in x.iter().zip(&w) {
            let omega = mid + half * xi;
            let g = (rails.psd)(omega);
            check_psd(omega, g)?;
            let gamma = match rails.cross_psd {
                Some(cross) => coherence_of(omega, g, cross(omega))?,
                None => rails.coherence,
            };
            evaluator.evaluate(omega, &side_inputs(omega, &tau), &mut h)?;
            spectra.coherence.push(gamma);
            spectra.omega.push(omega);
            spectra.weight.push(half * wi);
            spectra.rail_psd.push(g);
            spectra.response.extend_from_slice(&h);
        }
    }
    spectra.fill_psd_and_moments();
    Ok(spectra)
}

fn validate(rails: &RailSpectrum) -> Result<(), InputError> {
    let bad = |field: &str, why: String| Err(InputError::new(format!("rails.{field}"), why));
    if !(rails.omega_max.is_finite() && rails.omega_max > 0.0) {
        return bad(
            "omega_max",
            format!("must be finite and > 0, got {}", rails.omega_max),
        );
    }
    if !(rails.speed_m_s.is_finite() && rails.speed_m_s > 0.0) {
        return bad(
            "speed_m_s",
            format!("must be finite and > 0, got {}", rails.speed_m_s),
        );
    }
    if !(-1.0..=1.0).contains(&rails.coherence) {
        return bad(
            "coherence",
            format!("must lie in [-1, 1], got {}", rails.coherence),
        );
    }
    for (j, &(c, w)) in rails.features.iter().enumerate() {
        if !(c.is_finite() && w.is_finite() && w > 0.0) {
            return bad(
                &format!("features[{j}]"),
                format!("centre must be finite and width finite and > 0, got ({c}, {w})"),
            );
        }
    }
    Ok(())
}

/// S_LR/G at ω, checked to lie in [−1, 1] (0 where G vanishes).
fn coherence_of(omega: f64, g: f64, cross: f64) -> Result<f64, InputError> {
    if !(cross.is_finite() && cross.abs() <= g * (1.0 + 1e-12)) {
        return Err(InputError::new(
            "rails.cross_psd",
            format!("|S_LR| = {cross} exceeds G = {g} at {omega} rad/s"),
        ));
    }
    Ok(if g > 0.0 {
        (cross / g).clamp(-1.0, 1.0)
    } else {
        0.0
    })
}

/// A PSD value must be a finite number ≥ 0.
fn check_psd(omega: f64, g: f64) -> Result<(), InputError> {
    if g.is_finite() && g >= 0.0 {
        Ok(())
    } else {
        Err(InputError::new(
            "rails.psd",
            format!("must be finite and >= 0, got {g} at {omega} rad/s"),
        ))
    }
}

impl ResponseSpectra {
    /// Number of outputs (the model's outputs, in its order).
    pub fn n_outputs(&self) -> usize {
        self.names.len()
    }

    /// Output names, as in [`Model::outputs`].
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

    fn fill_psd_and_moments(&mut self) {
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

/// The rail inputs of the two sides for one harmonic at ω: wheel (j, σ) of side σ sees
/// e^{−iωτ_j}, the other side's wheels nothing.
fn side_inputs(omega: f64, tau: &[f64; 4]) -> [[Complex<f64>; N_RAIL]; 2] {
    let mut u = [[Complex::from(0.0); N_RAIL]; 2];
    for (j, t) in tau.iter().enumerate() {
        let phase = Complex::from_polar(1.0, -omega * t);
        u[0][2 * j] = phase;
        u[1][2 * j + 1] = phase;
    }
    u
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

/// A stretch of ω where panels may be at most `h` wide.
#[derive(Clone, Copy, Debug)]
struct Zone {
    lo: f64,
    hi: f64,
    h: f64,
}

/// Panel breakpoints from 0 to ω_max (module docs: "The ω grid").
fn breakpoints(
    rails: &RailSpectrum,
    eigenvalues: &[Complex<f64>],
    tau_max: f64,
) -> Result<Vec<f64>, SimError> {
    let omega_max = rails.omega_max;
    let lowest = eigenvalues
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| l.norm())
        .fold(f64::INFINITY, f64::min);
    let omega_low = if lowest.is_finite() { lowest } else { 1.0 };
    let omega_cut = tail_cut(rails, omega_low, tau_max)?;
    let mut zones = Vec::new();
    if tau_max > 0.0 {
        zones.push(Zone {
            lo: 0.0,
            hi: omega_cut,
            h: DELAY_PANEL * 2.0 * PI / tau_max,
        });
    }
    let mut pins = Vec::new();
    for &(c, w) in &rails.features {
        let half = FEATURE_HALF_WIDTHS * w;
        zones.push(Zone {
            lo: c - half,
            hi: c + half,
            h: FEATURE_PANEL * w,
        });
        pins.push(c);
    }
    for l in eigenvalues.iter().filter(|l| l.im > 0.0 && l.re < 0.0) {
        resonance_zones(l.im, -l.re, &mut zones);
    }
    let base = |omega: f64| {
        let rel = if omega < omega_cut {
            LOG_PANEL
        } else {
            TAIL_PANEL
        };
        rel * omega.max(omega_low)
    };
    march(omega_max, &zones, &pins, base)
}

fn split_panels(breaks: &[f64], split: usize) -> Vec<f64> {
    let mut out = vec![breaks[0]];
    for p in breaks.windows(2) {
        out.extend((1..split).map(|s| p[0] + (p[1] - p[0]) * s as f64 / split as f64));
        out.push(p[1]);
    }
    out
}

/// Nested zones around a pole at ω0 − iσ: within ω0 ± 4·2^k·σ, panels at most 2^k·σ wide.
fn resonance_zones(omega0: f64, sigma: f64, zones: &mut Vec<Zone>) {
    let floor = LOG_PANEL * omega0;
    let mut h = sigma;
    while h < floor {
        zones.push(Zone {
            lo: omega0 - 4.0 * h,
            hi: omega0 + 4.0 * h,
            h,
        });
        h *= 2.0;
    }
}

/// Where the rail PSD, weighted by (1 + (ω/ω_low)²)³, has a tail integral below
/// [`TAIL_FRACTION`] of its total; never before the end of a declared feature's zone.
fn tail_cut(rails: &RailSpectrum, omega_low: f64, tau_max: f64) -> Result<f64, SimError> {
    let omega_max = rails.omega_max;
    // Log-spaced probe down to 1e-6·ω_max (1.4 % steps), trapezoid rule: the cut needs only
    // a rough location, and the declared features are covered separately below.
    let n_probe = 1024;
    let ratio = 1e-6_f64.powf(1.0 / n_probe as f64);
    let mut probe = Vec::with_capacity(n_probe + 1);
    for k in 0..=n_probe {
        let omega = omega_max * ratio.powi((n_probe - k) as i32);
        let g = (rails.psd)(omega);
        check_psd(omega, g)?;
        probe.push((omega, g * (1.0 + (omega / omega_low).powi(2)).powi(3)));
    }
    let pieces: Vec<f64> = probe
        .windows(2)
        .map(|p| 0.5 * (p[1].0 - p[0].0) * (p[0].1 + p[1].1))
        .collect();
    let total: f64 = pieces.iter().sum();
    let mut tail = 0.0;
    let mut cut = omega_max;
    for (k, piece) in pieces.iter().enumerate().rev() {
        tail += piece;
        if tail > TAIL_FRACTION * total {
            cut = probe[k + 1].0;
            break;
        }
    }
    let features_end = rails
        .features
        .iter()
        .map(|&(c, w)| c + FEATURE_HALF_WIDTHS * w)
        .fold(0.0, f64::max);
    // Half a delay period of margin: the last oscillations before the cut stay resolved.
    let margin = if tau_max > 0.0 { PI / tau_max } else { 0.0 };
    Ok((cut + margin).max(features_end).min(omega_max))
}

/// March from 0 to ω_max, each panel as wide as `base` allows, narrowed by every zone it
/// would enter and stopped at every pin.
fn march(
    omega_max: f64,
    zones: &[Zone],
    pins: &[f64],
    base: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, SimError> {
    let mut breaks = vec![0.0];
    let mut at = 0.0;
    while at < omega_max {
        let mut end = (at + base(at)).min(omega_max);
        loop {
            let mut narrowed = false;
            for z in zones {
                if z.lo < end && z.hi > at && at + z.h < end {
                    end = if z.lo > at { z.lo } else { at + z.h };
                    narrowed = true;
                }
            }
            for &p in pins {
                if p > at && p < end {
                    end = p;
                    narrowed = true;
                }
            }
            if !narrowed {
                break;
            }
        }
        breaks.push(end);
        at = end;
        if breaks.len() > MAX_PANELS {
            return Err(SimError::NonFinite {
                what: format!(
                    "the spectral grid (more than {MAX_PANELS} panels below {at} rad/s: \
                     a feature or a delay too fine to resolve)"
                ),
            });
        }
    }
    Ok(breaks)
}

/// Elimination order: wheelsets first (each couples only to its bogie), then bogies, then
/// the body, so that Gaussian elimination of the dynamic stiffness creates little fill-in.
const ORDER: [usize; N_DOF] = [9, 10, 11, 12, 13, 14, 15, 16, 3, 4, 5, 6, 7, 8, 0, 1, 2];

/// One output's terms: per coordinate (index in ORDER, q, q̇, q̈ and current coefficients;
/// the current of absorber k is g(ω)·r_k·q) and per rail (η, η̇ coefficients).
#[derive(Clone, Debug)]
struct OutputTerms {
    dofs: Vec<(usize, [f64; 4])>,
    rails: Vec<(usize, f64, f64)>,
}

/// The second-order frequency response of [`Model::frequency_response`], restructured for
/// many frequencies: the same K, C, M, absorber admittance and output definitions, in the
/// elimination order, with only the nonzero terms kept.
struct Evaluator {
    k: Vec<f64>,
    c: Vec<f64>,
    central: Vec<f64>,
    mass: [f64; N_DOF],
    absorber: Option<Absorber>,
    k3: f64,
    c3: f64,
    /// Nonzero (row, col) of K, C and Σ r·rᵀ in the elimination order.
    pattern: Vec<(usize, usize)>,
    /// Per rail input: the wheel row's nonzero entries in the elimination order.
    wheels: Vec<Vec<(usize, f64)>>,
    outputs: Vec<OutputTerms>,
}

impl Evaluator {
    fn new(model: &Model) -> Self {
        let reorder = |m: &dyn Fn(usize, usize) -> f64| {
            let mut v = vec![0.0; N_DOF * N_DOF];
            for a in 0..N_DOF {
                for b in 0..N_DOF {
                    v[a * N_DOF + b] = m(ORDER[a], ORDER[b]);
                }
            }
            v
        };
        let k = reorder(&|i, j| model.stiffness[(i, j)]);
        let c = reorder(&|i, j| model.damping[(i, j)]);
        let central = reorder(&|i, j| model.central_rows.iter().map(|r| r[i] * r[j]).sum());
        let pattern = (0..N_DOF * N_DOF)
            .filter(|&e| k[e] != 0.0 || c[e] != 0.0 || central[e] != 0.0 || e / N_DOF == e % N_DOF)
            .map(|e| (e / N_DOF, e % N_DOF))
            .collect();
        let sparse = |v: &dyn Fn(usize) -> f64| -> Vec<(usize, f64)> {
            (0..N_DOF)
                .map(|a| (a, v(ORDER[a])))
                .filter(|(_, x)| *x != 0.0)
                .collect()
        };
        let wheels = model.wheel_rows.iter().map(|r| sparse(&|i| r[i])).collect();
        let outputs = model
            .outputs
            .iter()
            .map(|o| {
                let cur = |i: usize| -> f64 {
                    (0..4)
                        .map(|k| o.current[k] * model.central_rows[k][i])
                        .sum()
                };
                let dofs = (0..N_DOF)
                    .map(|a| {
                        let i = ORDER[a];
                        (a, [o.q[i], o.v[i], o.acc[i], cur(i)])
                    })
                    .filter(|(_, t)| t.iter().any(|x| *x != 0.0))
                    .collect();
                let rails = (0..N_RAIL)
                    .filter(|&w| o.eta[w] != 0.0 || o.deta[w] != 0.0)
                    .map(|w| (w, o.eta[w], o.deta[w]))
                    .collect();
                OutputTerms { dofs, rails }
            })
            .collect();
        let mut mass = [0.0; N_DOF];
        for (a, m) in mass.iter_mut().enumerate() {
            *m = model.mass[ORDER[a]];
        }
        Self {
            k,
            c,
            central,
            mass,
            absorber: model.central.absorber,
            k3: model.params.track_support.k3,
            c3: model.params.track_support.c3,
            pattern,
            wheels,
            outputs,
        }
    }

    /// Outputs for the two rail-input vectors `u` (each 8 complex amplitudes), written to
    /// `out[y] = [y for u[0], y for u[1]]`. Two right-hand sides, one factorization.
    fn evaluate(
        &self,
        omega: f64,
        u: &[[Complex<f64>; N_RAIL]; 2],
        out: &mut [[Complex<f64>; 2]],
    ) -> Result<(), SimError> {
        let jw = Complex::new(0.0, omega);
        // Absorber: F = k_e·i, (R + iωL)·i = k_e·iω·d (docs/model.md §2).
        let (g, c_em) = match self.absorber {
            Some(ab) => {
                let z = Complex::new(ab.resistance(), omega * ab.l_a);
                (jw * ab.k_e / z, jw * ab.k_e * ab.k_e / z)
            }
            None => (Complex::from(0.0), Complex::from(0.0)),
        };
        let mut d = [Complex::from(0.0); N_DOF * N_DOF];
        for &(a, b) in &self.pattern {
            let e = a * N_DOF + b;
            d[e] = Complex::new(self.k[e], omega * self.c[e]) + c_em * self.central[e];
        }
        for a in 0..N_DOF {
            d[a * N_DOF + a] -= omega * omega * self.mass[a];
        }
        let support = Complex::new(self.k3, omega * self.c3);
        let mut q = [[Complex::from(0.0); 2]; N_DOF];
        for (s, us) in u.iter().enumerate() {
            for (row, uw) in self.wheels.iter().zip(us) {
                for &(a, r) in row {
                    q[a][s] += support * *uw * r;
                }
            }
        }
        if !solve_two(&mut d, &mut q) {
            return Err(SimError::Singular {
                what: format!("the dynamic stiffness at {omega} rad/s"),
            });
        }
        for (o, y) in self.outputs.iter().zip(out.iter_mut()) {
            *y = [Complex::from(0.0); 2];
            for &(a, [cq, cv, ca, ci]) in &o.dofs {
                let coef = Complex::new(cq - omega * omega * ca, omega * cv) + g * ci;
                y[0] += coef * q[a][0];
                y[1] += coef * q[a][1];
            }
            for &(w, ce, cd) in &o.rails {
                let coef = Complex::new(ce, omega * cd);
                y[0] += coef * u[0][w];
                y[1] += coef * u[1][w];
            }
        }
        Ok(())
    }
}

/// Solve D·X = B in place for two right-hand sides (Gaussian elimination with partial
/// pivoting; zero multipliers skipped, which is where the elimination order pays).
/// Returns false if D is singular.
fn solve_two(d: &mut [Complex<f64>; N_DOF * N_DOF], b: &mut [[Complex<f64>; 2]; N_DOF]) -> bool {
    const N: usize = N_DOF;
    for col in 0..N {
        let pivot = (col..N)
            .max_by(|&i, &j| {
                d[i * N + col]
                    .norm_sqr()
                    .total_cmp(&d[j * N + col].norm_sqr())
            })
            .unwrap_or(col);
        if d[pivot * N + col].norm_sqr() == 0.0 {
            return false;
        }
        if pivot != col {
            for j in col..N {
                d.swap(pivot * N + j, col * N + j);
            }
            b.swap(pivot, col);
        }
        let inv = d[col * N + col].inv();
        for i in col + 1..N {
            let f = d[i * N + col] * inv;
            if f.re == 0.0 && f.im == 0.0 {
                continue;
            }
            for j in col + 1..N {
                let p = d[col * N + j];
                if p.re != 0.0 || p.im != 0.0 {
                    d[i * N + j] -= f * p;
                }
            }
            let (b0, b1) = (b[col][0], b[col][1]);
            b[i][0] -= f * b0;
            b[i][1] -= f * b1;
        }
    }
    for col in (0..N).rev() {
        let inv = d[col * N + col].inv();
        let (mut s0, mut s1) = (b[col][0], b[col][1]);
        for j in col + 1..N {
            let p = d[col * N + j];
            s0 -= p * b[j][0];
            s1 -= p * b[j][1];
        }
        b[col] = [s0 * inv, s1 * inv];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::car::model::OutputKind;
    use crate::sim::car::vehicle::{Variant, VehicleParams};
    use crate::sim::track::TrackPsd;

    fn preset() -> VehicleParams {
        VehicleParams::preset("metro-81-717").unwrap()
    }

    fn model(variant: Variant) -> Model {
        Model::new(&preset(), variant).unwrap()
    }

    /// Eq. 5 (docs/model.md §3), written out here so that this module's tests do not depend on
    /// the track module.
    fn paper_psd(v: f64) -> impl Fn(f64) -> f64 {
        let t = TrackPsd::paper();
        move |omega: f64| {
            let s = t.variance_m2 / (2.0 * PI.sqrt());
            t.components
                .iter()
                .map(|c| {
                    let scale = c.alpha_rad_m * v;
                    let peak = c.omega_rad_m * v;
                    c.a / scale
                        * ((-(omega + peak).powi(2) / (4.0 * scale * scale)).exp()
                            + (-(omega - peak).powi(2) / (4.0 * scale * scale)).exp())
                })
                .sum::<f64>()
                * s
        }
    }

    fn paper_features(v: f64) -> Vec<(f64, f64)> {
        TrackPsd::paper()
            .components
            .iter()
            .map(|c| (c.omega_rad_m * v, 2.0 * c.alpha_rad_m * v))
            .collect()
    }

    fn rails<'a>(psd: &'a dyn Fn(f64) -> f64, v: f64, coherence: f64) -> RailSpectrum<'a> {
        RailSpectrum {
            psd,
            features: paper_features(v),
            omega_max: PI / 1e-3,
            coherence,
            cross_psd: None,
            speed_m_s: v,
        }
    }

    /// |H_L|² + |H_R|² from [`Model::frequency_response`] with each side's delayed wheels.
    fn direct_power(m: &Model, omega: f64, v: f64) -> Vec<f64> {
        let u = side_inputs(omega, &m.wheel_delays(v));
        let l = m.frequency_response(omega, &u[0]).unwrap();
        let r = m.frequency_response(omega, &u[1]).unwrap();
        l.iter()
            .zip(&r)
            .map(|(a, b)| a.norm_sqr() + b.norm_sqr())
            .collect()
    }

    /// Nodes and weights of Simpson's rule on n (even) uniform intervals of [0, b].
    fn simpson(b: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
        let h = b / n as f64;
        (0..=n).map(move |k| {
            let end = k == 0 || k == n;
            let w = if end {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            (k as f64 * h, h / 3.0 * w)
        })
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn gauss_legendre_integrates_degree_fifteen_exactly() {
        let (x, w) = gauss_legendre(GL_NODES);
        for p in 0..2 * GL_NODES {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p as i32)).sum();
            let exact = if p % 2 == 0 {
                2.0 / (p as f64 + 1.0)
            } else {
                0.0
            };
            assert!((q - exact).abs() < 1e-14, "x^{p}: {q} vs {exact}");
        }
    }

    #[test]
    fn white_band_matches_brute_force_integration_of_the_transfer_function() {
        // Flat G = 1 on [0, 150] rad/s (the band is the whole integration range, so it has
        // no edges inside). Reference: Simpson on 20 000 uniform intervals, h = 7.5e-3 rad/s,
        // against the narrowest structures (the 0.73 s wheelbase delay: a 8.5 rad/s period;
        // resonance half-widths ≥ 1 rad/s): its error is ≈ (hτ)⁴/180 < 1e-11. The tolerance
        // 1e-7 leaves room only for that and rounding.
        let (v, omega_max, n) = (20.0, 150.0, 20_000);
        let flat = |_: f64| 1.0;
        for variant in Variant::ALL {
            let m = model(variant);
            let spec = RailSpectrum {
                psd: &flat,
                features: Vec::new(),
                omega_max,
                coherence: 0.0,
                cross_psd: None,
                speed_m_s: v,
            };
            let s = response_spectra(&m, &spec).unwrap();
            let (mut m0, mut m2) = (vec![0.0; s.n_outputs()], vec![0.0; s.n_outputs()]);
            for (omega, wk) in simpson(omega_max, n) {
                for (y, p) in direct_power(&m, omega, v).into_iter().enumerate() {
                    m0[y] += wk * p;
                    m2[y] += wk * omega * omega * p;
                }
            }
            for y in 0..s.n_outputs() {
                assert!(
                    close(s.variance(y), m0[y], 1e-7),
                    "{variant:?} {}: m0 {} vs {}",
                    s.names()[y],
                    s.variance(y),
                    m0[y]
                );
                assert!(
                    close(s.derivative_variance(y), m2[y], 1e-7),
                    "{variant:?} {}: m2 {} vs {}",
                    s.names()[y],
                    s.derivative_variance(y),
                    m2[y]
                );
            }
        }
    }

    #[test]
    fn single_wheel_response_matches_frequency_response() {
        for variant in Variant::ALL {
            let m = model(variant);
            let ev = Evaluator::new(&m);
            let mut out = vec![[Complex::from(0.0); 2]; m.outputs.len()];
            for omega in [0.0, 3.0, 14.0, 37.0, 290.0, 2000.0] {
                for w in 0..N_RAIL {
                    let mut u = [[Complex::from(0.0); N_RAIL]; 2];
                    u[0][w] = Complex::from(1.0);
                    u[1][(w + 3) % N_RAIL] = Complex::new(0.0, 1.0);
                    ev.evaluate(omega, &u, &mut out).unwrap();
                    for s in 0..2 {
                        let direct = m.frequency_response(omega, &u[s]).unwrap();
                        for (y, o) in m.outputs.iter().enumerate() {
                            let err = (out[y][s] - direct[y]).norm();
                            assert!(
                                err <= 1e-10 * direct[y].norm() + 1e-300,
                                "{variant:?} ω={omega} wheel {w} {}: {} vs {}",
                                o.name,
                                out[y][s],
                                direct[y]
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn full_coherence_equals_the_in_phase_response() {
        let v = 15.0;
        let psd = paper_psd(v);
        for variant in Variant::ALL {
            let m = model(variant);
            let s = response_spectra(&m, &rails(&psd, v, 1.0)).unwrap();
            let tau = m.wheel_delays(v);
            for k in (0..s.omega().len()).step_by(7) {
                let omega = s.omega()[k];
                let u = side_inputs(omega, &tau);
                let both: [Complex<f64>; N_RAIL] = std::array::from_fn(|w| u[0][w] + u[1][w]);
                let h = m.frequency_response(omega, &both).unwrap();
                for (y, hy) in h.iter().enumerate() {
                    let expected = hy.norm_sqr() * psd(omega);
                    // 1e-7, not 1e-12: near ω = 0 a wheel force is k3·(q_w − η), a small
                    // difference of large terms, which the two solves round differently.
                    assert!(
                        (s.psd(y)[k] - expected).abs() <= 1e-7 * expected + 1e-300,
                        "{variant:?} ω={omega} {}: {} vs {expected}",
                        s.names()[y],
                        s.psd(y)[k]
                    );
                }
            }
        }
    }

    #[test]
    fn narrow_gaussian_feature_is_integrated_exactly() {
        // ∫ h(ω)·exp(−((ω − c)/w)²) dω = w√π·(h(c) + w²/4·h''(c) + O(w⁴h⁗)), h = |H_L|² + |H_R|²;
        // h'' by central differences (step 0.01 rad/s). The neglected terms are ≈ 1e-9.
        let (c, w, v) = (5.0, 0.02, 12.0);
        let bump = move |omega: f64| (-((omega - c) / w).powi(2)).exp();
        let m = model(Variant::Spring);
        let spec = RailSpectrum {
            psd: &bump,
            features: vec![(c, w)],
            omega_max: PI / 1e-3,
            coherence: 0.0,
            cross_psd: None,
            speed_m_s: v,
        };
        let s = response_spectra(&m, &spec).unwrap();
        let d = 0.01;
        let (h0, hp, hm) = (
            direct_power(&m, c, v),
            direct_power(&m, c + d, v),
            direct_power(&m, c - d, v),
        );
        for y in 0..s.n_outputs() {
            let curvature = (hp[y] - 2.0 * h0[y] + hm[y]) / (d * d);
            let expected = w * PI.sqrt() * (h0[y] + w * w / 4.0 * curvature);
            assert!(
                close(s.variance(y), expected, 1e-7),
                "{}: {} vs {expected}",
                s.names()[y],
                s.variance(y)
            );
            assert!(close(s.variance(y), w * PI.sqrt() * h0[y], 1e-3));
        }
    }

    #[test]
    fn rice_frequency_of_a_lightly_damped_single_resonance() {
        // Body bounce alone: bogies and wheelsets made rigid (k1, k3 × 1e4), in-phase rails at
        // a speed where the delays vanish, c2 small (ζ ≈ 0.002). The coupler then moves as
        // z_b of one mass M on 4·k2, 4·c2 with the base input η: T = (k + iωc)/(k − ω²M + iωc).
        let mut p = preset();
        p.primary.k1 *= 1e4;
        p.track_support.k3 *= 1e4;
        p.variants.spring.c2 = 500.0;
        let m = Model::new(&p, Variant::Spring).unwrap();
        let flat = |_: f64| 1.0;
        let omega_max = 60.0;
        let spec = RailSpectrum {
            psd: &flat,
            features: Vec::new(),
            omega_max,
            coherence: 1.0,
            cross_psd: None,
            speed_m_s: 1e7,
        };
        let s = response_spectra(&m, &spec).unwrap();
        let y = m.outputs_of(OutputKind::CouplerDisplacement)[0];
        let (k, c, mass) = (
            4.0 * p.variants.spring.k2,
            4.0 * p.variants.spring.c2,
            p.body.mass,
        );
        let t2 = |omega: f64| {
            let t = Complex::new(k, omega * c) / Complex::new(k - omega * omega * mass, omega * c);
            // In phase, each side carries half the car: H_L = H_R = T/2, so G_y = |T|².
            t.norm_sqr()
        };
        let n = 2_000_000;
        let (mut m0, mut m2) = (0.0, 0.0);
        for (omega, wk) in simpson(omega_max, n) {
            m0 += wk * t2(omega);
            m2 += wk * omega * omega * t2(omega);
        }
        let f_ref = (m2 / m0).sqrt() / (2.0 * PI);
        let f_n = (k / mass).sqrt() / (2.0 * PI);
        let f_e = s.rice_frequency_hz(y);
        assert!(
            close(f_e, f_ref, 1e-4),
            "Rice {f_e} Hz vs single-mass {f_ref} Hz"
        );
        // Both limited by the residual compliance of the stiffened stages (k2/(1e4·k1) ≈ 5e-5):
        // measured 1.3e-5 in f_e and 5e-5 in m0.
        assert!(
            close(s.variance(y), m0, 2e-4),
            "m0 {} vs {m0}",
            s.variance(y)
        );
        assert!(close(f_e, f_n, 0.01), "Rice {f_e} Hz vs natural {f_n} Hz");
    }

    #[test]
    fn doubling_the_panels_changes_no_moment_by_more_than_1e_8() {
        // Required: < 1e-6; measured ≈ 1e-10. The sharper bound catches a grid regression.
        for (variant, kmh) in [
            (Variant::Spring, 40.0),
            (Variant::Electromechanical, 100.0),
            (Variant::Spring, 100.0),
        ] {
            let v = kmh / 3.6;
            let psd = paper_psd(v);
            let m = model(variant);
            let r = rails(&psd, v, 0.0);
            let (a, b) = (
                response_spectra(&m, &r).unwrap(),
                spectra_on_split_grid(&m, &r, 2, Cancel::never()).unwrap(),
            );
            for y in 0..a.n_outputs() {
                assert!(
                    close(a.variance(y), b.variance(y), 1e-8),
                    "{variant:?} {kmh} {}: m0 {} vs {}",
                    a.names()[y],
                    a.variance(y),
                    b.variance(y)
                );
                assert!(
                    close(a.derivative_variance(y), b.derivative_variance(y), 1e-8),
                    "{variant:?} {kmh} {}: m2",
                    a.names()[y]
                );
            }
        }
    }

    #[test]
    fn band_mean_square_and_cross_are_consistent_with_the_moments() {
        let v = 70.0 / 3.6;
        let psd = paper_psd(v);
        let m = model(Variant::Electromechanical);
        let s = response_spectra(&m, &rails(&psd, v, 0.3)).unwrap();
        let one = |_: f64| 1.0;
        let y = 0;
        let all = s.band_mean_square(y, (0.0, 1e4), &one);
        assert!(close(all, s.variance(y), 1e-12));
        // A band edge inside a panel: the parts add up to the whole.
        let split = 3.3;
        let parts =
            s.band_mean_square(y, (0.0, split), &one) + s.band_mean_square(y, (split, 1e4), &one);
        assert!(close(parts, all, 1e-9), "{parts} vs {all}");
        assert!(close(s.cross(y, y), s.variance(y), 1e-12));
        let (f, g) = s.psd_hz(y);
        let area: f64 = (0..f.len()).map(|k| s.weight[k] / (2.0 * PI) * g[k]).sum();
        assert!(close(area, s.variance(y), 1e-12));
    }

    #[test]
    fn bad_rail_input_names_the_field() {
        let flat = |_: f64| 1.0;
        let mut spec = RailSpectrum {
            psd: &flat,
            features: vec![],
            omega_max: 10.0,
            coherence: 1.5,
            cross_psd: None,
            speed_m_s: 10.0,
        };
        let m = model(Variant::Spring);
        let err = response_spectra(&m, &spec).unwrap_err();
        assert!(err.to_string().contains("rails.coherence"), "{err}");
        spec.coherence = 0.0;
        spec.features = vec![(1.0, 0.0)];
        let err = response_spectra(&m, &spec).unwrap_err();
        assert!(err.to_string().contains("rails.features[0]"), "{err}");
    }
}
