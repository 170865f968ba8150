//! Expected response statistics from the transfer function, without random sampling
//! (docs/model.md §8.3).
//!
//! For each output y and rail side σ the four wheels of that side combine with their delays,
//! `H_y,σ(ω) = Σ_j H_y,jσ(ω)·e^{−iωτ_j}`, and the one-sided response PSD is
//! `G_y = (|H_L|² + |H_R|² + 2γ·Re(H_L·conj H_R))·G(ω)` for rails with the PSD G and the
//! coherence γ. The moments m0 = ∫G_y dω, m2 = ∫ω²G_y dω (Rice: f_e = sqrt(m2/m0)/2π), the
//! cross moments and band mean squares under a weighting filter follow by quadrature.
//!
//! The ω grid and its error are in `grid`, the transfer function at one frequency in
//! `response`, the response PSDs and their integrals in `statistics`; this module checks
//! the rails' input and integrates over the grid.

mod grid;
mod response;
mod statistics;

use nalgebra::Complex;

pub use grid::{GL_NODES, LOG_PANEL, TAIL_PANEL};
pub use statistics::ResponseSpectra;

use crate::sim::cancel::Cancel;
use crate::sim::car::modal::state_eigenvalues;
use crate::sim::car::model::Model;
use crate::sim::error::{InputError, SimError};
use crate::sim::numeric::quadrature::gauss_legendre;
use grid::{breakpoints, split_panels};
use response::{Evaluator, side_inputs};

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

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;
    use crate::sim::car::model::N_RAIL;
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
