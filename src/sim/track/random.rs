//! The random track as a piece sees it (docs/model.md §3), whichever spectrum it is drawn from:
//!
//! - the paper's eq. 5 (`"spectrum": "paper-table-2"`, the default): each rail has the PSD G,
//!   the right rail coherent with the left by γ;
//! - a standard spectrum of [`catalogue`](crate::sim::track::catalogue): a vertical profile z
//!   and a track roll angle θ, independent, under the rails η_L = z + s·θ and η_R = z − s·θ, so
//!   S_LL = S_RR = S_z + s²S_θ and S_LR = S_z − s²S_θ (s the car's half contact spacing).
//!
//! The sliding-summation weights depend on the speed and the track only, so a plan computes
//! them once per speed and every car of a sweep or an optimisation reuses them; s enters where
//! the rails are combined (the time method's samples, the spectral method's 2×2 PSD).

use crate::sim::track::catalogue::{RailPsd, StandardSpectrum};
use crate::sim::track::spec::TrackSpec;
use crate::sim::track::{TrackPsd, TrackSynthesizer, filter_psd, filter_variance};

/// What the random track's weights were computed from.
#[derive(Clone, Debug, PartialEq)]
pub enum RandomTrack {
    Paper {
        psd: TrackPsd,
        coherence: f64,
    },
    /// With the roll angle's weights (the window of the vertical profile's) and the
    /// variances ∫_0^∞ S_z dΩ and ∫_0^∞ S_θ dΩ (m², rad²).
    Standard {
        spectrum: StandardSpectrum,
        c_roll: Vec<f64>,
        variances: (f64, f64),
    },
}

/// The weights c_j of eq. 7 at one speed, with what they describe.
#[derive(Debug)]
pub struct TrackWeights {
    pub track: RandomTrack,
    /// The paper: each rail's weights; a standard spectrum: the vertical profile's.
    pub c: Vec<f64>,
}

impl TrackWeights {
    /// The weights of the random track `spec` at `v` m/s with the time step `dt`; `None` for
    /// a deterministic track.
    pub fn new(
        synth: &mut TrackSynthesizer,
        spec: &TrackSpec,
        v: f64,
        dt: f64,
    ) -> Option<TrackWeights> {
        let TrackSpec::Random {
            variance_mm2,
            components,
            weights,
            coherence,
            spectrum,
            ..
        } = spec
        else {
            return None;
        };
        let m = weights / 2;
        Some(match spectrum.standard() {
            None => {
                let psd = TrackPsd {
                    variance_m2: variance_mm2 * 1e-6,
                    components: components.clone(),
                };
                let c = synth.weights(&psd, v, dt, m);
                TrackWeights {
                    track: RandomTrack::Paper {
                        psd,
                        coherence: *coherence,
                    },
                    c,
                }
            }
            Some(s) => {
                let scale = v * s.scales().iter().copied().fold(f64::INFINITY, f64::min);
                let z = |w: f64| s.vertical(w.abs() / v) / v;
                let theta = |w: f64| s.cross_level_angle(w.abs() / v) / v;
                TrackWeights {
                    c: synth.shaped_weights(&z, scale, dt, m),
                    track: RandomTrack::Standard {
                        spectrum: s,
                        c_roll: synth.shaped_weights(&theta, scale, dt, m),
                        variances: (s.vertical_variance(), s.cross_level_variance()),
                    },
                }
            }
        })
    }

    /// The rails' one-sided PSD matrix at ω (rad/s) as the spectrum states it, for a car of
    /// half contact spacing `s` m.
    pub fn target(&self, omega: f64, v: f64, s: f64) -> RailPsd {
        match &self.track {
            RandomTrack::Paper { psd, coherence } => {
                let g = psd.g(omega, v);
                RailPsd {
                    direct: g,
                    cross: coherence * g,
                }
            }
            RandomTrack::Standard { spectrum, .. } => spectrum.rails(omega, v, s),
        }
    }

    /// The rails' PSD matrix the truncated sliding summation produces (what the time
    /// method's rails have).
    pub fn filtered(&self, omega: f64, dt: f64, s: f64) -> RailPsd {
        let z = filter_psd(&self.c, dt, omega);
        match &self.track {
            RandomTrack::Standard { c_roll, .. } => {
                let roll = s * s * filter_psd(c_roll, dt, omega);
                RailPsd {
                    direct: z + roll,
                    cross: z - roll,
                }
            }
            RandomTrack::Paper { coherence, .. } => RailPsd {
                direct: z,
                cross: coherence * z,
            },
        }
    }

    /// (centre, width) in rad/s where the PSD varies fastest: the spectral method's grid is
    /// refined there (eq. 5: its peaks; a rational spectrum: its pole scales about ω = 0).
    pub fn features(&self, v: f64) -> Vec<(f64, f64)> {
        match &self.track {
            RandomTrack::Paper { psd, .. } => psd
                .components
                .iter()
                .map(|c| (c.omega_rad_m * v, 2.0 * c.alpha_rad_m * v))
                .collect(),
            RandomTrack::Standard { spectrum, .. } => {
                spectrum.scales().iter().map(|o| (0.0, o * v)).collect()
            }
        }
    }

    /// Variance of one rail the spectrum states, m² (eq. 5: S², as the paper gives it).
    pub fn target_variance_m2(&self, s: f64) -> f64 {
        match &self.track {
            RandomTrack::Paper { psd, .. } => psd.variance_m2,
            RandomTrack::Standard { variances, .. } => variances.0 + s * s * variances.1,
        }
    }

    /// Variance of one rail the truncated filter produces, m².
    pub fn filter_variance_m2(&self, s: f64) -> f64 {
        filter_variance(&self.c) + self.c_roll().map_or(0.0, |c| s * s * filter_variance(c))
    }

    /// A standard spectrum's roll-angle weights; `None` for the paper's rails.
    pub fn c_roll(&self) -> Option<&[f64]> {
        match &self.track {
            RandomTrack::Standard { c_roll, .. } => Some(c_roll),
            RandomTrack::Paper { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::catalogue::SpectrumName;
    use std::f64::consts::PI;

    fn standard(name: SpectrumName, v: f64, dt: f64, two_m: usize) -> TrackWeights {
        let spec: TrackSpec = serde_json::from_value(serde_json::json!(
            {"kind": "random", "spectrum": name, "weights": two_m}))
        .unwrap();
        TrackWeights::new(&mut TrackSynthesizer::new(), &spec, v, dt).unwrap()
    }

    #[test]
    fn a_long_window_reproduces_the_standard_spectrum_and_its_variance() {
        // ORE B176 low at 60 km/h: correlations last ≈ 1/(Ω_r·v) = 2.9 s, so a window of
        // 2M·Δt = 60 s (Δt = 10 ms) holds nearly all of the variance.
        let (v, dt, s) = (60.0 / 3.6, 0.01, 0.8);
        let w = standard(SpectrumName::OreB176Low, v, dt, 6000);
        let (target, filter) = (w.target_variance_m2(s), w.filter_variance_m2(s));
        assert!((filter / target - 1.0).abs() < 0.02, "{filter} vs {target}");
        // Away from the window's resolution 2π/(MΔt), |H|² follows the target closely.
        for omega in [2.0, 5.0, 20.0, 100.0] {
            let (t, f) = (w.target(omega, v, s), w.filtered(omega, dt, s));
            assert!(
                (f.direct / t.direct - 1.0).abs() < 0.03,
                "{omega}: {f:?} vs {t:?}"
            );
            assert!(
                (f.cross - t.cross).abs() < 0.03 * t.direct,
                "{omega}: {f:?} vs {t:?}"
            );
        }
        let limit = PI / dt;
        assert!(w.target(limit, v, s).direct > 0.0);
    }

    #[test]
    fn the_paper_spectrum_keeps_its_weights_and_coherence() {
        let spec: TrackSpec =
            serde_json::from_value(serde_json::json!({"kind": "random", "coherence": 0.5}))
                .unwrap();
        let v = 20.0;
        let w = TrackWeights::new(&mut TrackSynthesizer::new(), &spec, v, 1e-3).unwrap();
        // S² as the study gives it: 13.01 mm² · 1e-6 (not the literal 13.01e-6 m²).
        let psd = TrackPsd {
            variance_m2: 13.01 * 1e-6,
            ..TrackPsd::paper()
        };
        let paper = crate::sim::track::sliding_weights(&psd, v, 1e-3, 4800);
        assert!(w.c == paper, "the weights of eq. 7 as before");
        let r = w.target(3.0, v, 0.8);
        assert_eq!(r.direct, psd.g(3.0, v));
        assert_eq!(r.cross, 0.5 * r.direct);
        assert!(w.c_roll().is_none());
    }
}
