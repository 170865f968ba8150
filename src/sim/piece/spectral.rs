//! A piece by the spectral method (docs/model.md §8.3): the expected indicators from the response
//! PSDs, with no random sampling. Produces the same [`Measures`] as one time-domain record of
//! the study's length, so the indicators are computed by the same code.

use std::f64::consts::PI;

use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, OutputKind};
use crate::sim::error::SimError;
use crate::sim::indicators::measures::{Measures, ProcessStats};
use crate::sim::indicators::spectra::interpolate;
use crate::sim::indicators::{self as ind, expected_max, smoothness_filter, sperling_weight};
use crate::sim::piece::plan::{Plan, SpeedPlan, VariantPlan};
use crate::sim::piece::result::TrackDetails;
use crate::sim::spectral::{RailSpectrum, ResponseSpectra, response_spectra_until};
use crate::sim::study::{SpectralPsd, TrackSpec};

/// The one set of measures of the spectral evaluation, and the track details.
pub fn measures(
    plan: &Plan,
    variant: &VariantPlan,
    speed: &SpeedPlan,
    cancel: &Cancel,
) -> Result<(Vec<Measures>, TrackDetails), SimError> {
    let study = &plan.study;
    let TrackSpec::Random {
        coherence,
        spectral_psd,
        ..
    } = &study.request().track
    else {
        unreachable!("Study::new admits the spectral method only with the random track")
    };
    let (model, grid) = (&variant.model, &speed.grid);
    let weights = speed.weights.as_ref().expect("random track has weights");
    let (v, dt, s) = (grid.v, grid.dt, model.params.geometry.s);
    let rail = |w: f64| match spectral_psd {
        SpectralPsd::Ideal => weights.target(w, v, s),
        SpectralPsd::Truncated => weights.filtered(w, dt, s),
    };
    let direct = |w: f64| rail(w).direct;
    let cross = |w: f64| rail(w).cross;
    let standard = weights.c_roll().is_some();
    let rails = RailSpectrum {
        psd: &direct,
        // The paper's rails have a constant coherence; a standard spectrum's S_LR/S_LL varies.
        cross_psd: standard.then_some(&cross as &dyn Fn(f64) -> f64),
        features: weights.features(v),
        omega_max: PI / dt,
        coherence: if standard { 0.0 } else { *coherence },
        speed_m_s: v,
    };
    let spectra = response_spectra_until(model, &rails, cancel)?;
    let mut m = from_spectra(model, &spectra, grid.record_s(), study.band());
    for (p, y) in model
        .output_indices(OutputKind::FloorAcceleration)
        .enumerate()
    {
        let (f, g) = spectra.psd_hz(y);
        m.floor_psd[p] = interpolate(&f, &g, &speed.skeleton.f_hz);
    }
    let track = TrackDetails::of(&study.request().track, Some(weights), s);
    Ok((vec![m], track))
}

fn from_spectra(model: &Model, s: &ResponseSpectra, t_p: f64, band: (f64, f64)) -> Measures {
    let processes = (0..model.outputs.len())
        .map(|y| rice_stats(s.variance(y), s.derivative_variance(y), t_p))
        .collect();
    let floor = model.output_indices(OutputKind::FloorAcceleration);
    let mut m = Measures::new(t_p, processes);
    for (p, y) in floor.enumerate() {
        m.smoothness_ms[p] = s.band_mean_square(y, band, &smoothness_filter);
        m.sperling_ms[p] = s.band_mean_square(y, ind::SPERLING_BAND_HZ, &sperling_weight);
        m.iso_rms[p] = s
            .band_mean_square(y, (0.0, f64::INFINITY), &ind::iso2631_wk)
            .sqrt();
        // Without a time history there are no 5 s windows: the percentile terms stay absent.
        m.en12299[p].awz = s
            .band_mean_square(y, (0.0, f64::INFINITY), &ind::en12299_wb)
            .sqrt();
    }
    if let Some(ab) = model.central.absorber {
        let currents = model.output_indices(OutputKind::Current);
        let velocities = model.output_indices(OutputKind::CentralVelocity);
        for (a, (i, w)) in currents.zip(velocities).enumerate().take(4) {
            m.set_absorber(a, &ab, s.variance(i), s.cross(i, w));
        }
    }
    m
}

/// S_q = √m0, f_e by Rice = √(m2/m0)/2π, H of eq. 11 for a record of length t_p.
fn rice_stats(m0: f64, m2: f64, t_p: f64) -> ProcessStats {
    let s_q = m0.sqrt();
    let f_e_hz = if m0 > 0.0 {
        (m2 / m0).sqrt() / (2.0 * PI)
    } else {
        0.0
    };
    let (h, valid) = expected_max(s_q, f_e_hz, t_p);
    ProcessStats {
        s_q,
        f_e_hz,
        // Without a record there is no observed maximum: 3σ is the conventional stand-in.
        expected_max: if valid { h } else { 3.0 * s_q },
        observed_max: None,
        formula_valid: valid,
    }
}
