//! A piece by the time method (docs/model.md §3–5): for each realization, the rails, the
//! exact integration and the reduction of the recorded outputs to [`Measures`].

use nalgebra::DMatrix;

use super::error::SimError;
use super::indicators::{self as ind, max_stats, periodogram};
use super::integrate::{RailSamples, simulate};
use super::measures::{Measures, ProcessStats, TrackDetails};
use super::model::{Model, OutputKind};
use super::plan::{Plan, SpeedPlan, VariantPlan, Weightings};
use super::rails::rails_for;
use super::spectra;

/// The measures of every realization of one speed × variant, and the track details.
pub fn measures(
    plan: &Plan,
    variant: &VariantPlan,
    speed: &SpeedPlan,
) -> Result<(Vec<Measures>, TrackDetails), SimError> {
    let study = &plan.study;
    let model = &variant.model;
    let disc = variant
        .discretization
        .as_ref()
        .expect("a time-method plan discretizes every variant");
    let grid = &speed.grid;
    let weightings = plan.weightings();
    let s = model.params.geometry.s;
    let mut track = TrackDetails::of(&study.request.track, speed.weights.as_ref(), s);
    let mut out = Vec::with_capacity(study.request.realizations as usize);
    for r in 0..study.request.realizations {
        let (rails, variance) = rails_for(study, model, grid, speed.weights.as_ref(), r);
        let y = simulate(model, disc, &rails, grid.warmup_steps, grid.samples)?;
        let mut m = measure_record(model, &y, grid.dt, weightings, &speed.skeleton.f_hz);
        m.track_variance_m2 = variance;
        if variance.is_some() {
            m.track_psd = Some(rail_psd(&rails, speed, &speed.skeleton.f_hz));
        }
        out.push(m);
    }
    let generated: Vec<f64> = out.iter().filter_map(|m| m.track_variance_m2).collect();
    if !generated.is_empty() {
        track.generated_variance_mm2 =
            Some(generated.iter().sum::<f64>() / generated.len() as f64 * 1e6);
    }
    Ok((out, track))
}

/// PSD of the leading wheel's left rail over the record, on the spectra's bins.
fn rail_psd(rails: &RailSamples, speed: &SpeedPlan, centres: &[f64]) -> Vec<f64> {
    let grid = &speed.grid;
    let record: Vec<f64> = (grid.warmup_steps..grid.warmup_steps + grid.samples)
        .map(|k| rails.eta[(0, k)])
        .collect();
    let (f, g) = spectra::hann_periodogram(&record, grid.dt);
    spectra::bin_periodogram(&f, &g, centres)
}

/// Reduce the recorded outputs of one realization to its measures.
fn measure_record(
    model: &Model,
    y: &DMatrix<f64>,
    dt: f64,
    w: &Weightings,
    centres: &[f64],
) -> Measures {
    let n = y.nrows();
    let row = |k: usize| -> &[f64] { &y.as_slice()[k * n..(k + 1) * n] };
    let processes = (0..y.ncols())
        .map(|k| ProcessStats::from(&max_stats(row(k), dt)))
        .collect();
    let floor = model.outputs_of(OutputKind::FloorAcceleration);
    let mut m = Measures::new(n as f64 * dt, processes);
    for (p, &k) in floor.iter().enumerate() {
        let (f, g) = periodogram(row(k), dt);
        debug_assert_eq!(f.len(), w.freqs.len());
        let (fh, gh) = spectra::hann_periodogram(row(k), dt);
        m.floor_psd[p] = spectra::bin_periodogram(&fh, &gh, centres);
        m.smoothness_ms[p] = ind::weighted_mean_square(&w.smoothness, &g, &w.freqs);
        m.sperling_ms[p] = ind::weighted_mean_square(&w.sperling, &g, &w.freqs);
        m.iso_rms[p] = ind::weighted_mean_square(&w.iso, &g, &w.freqs).sqrt();
    }
    if let Some(ab) = model.central.absorber {
        let currents = model.outputs_of(OutputKind::Current);
        let velocities = model.outputs_of(OutputKind::CentralVelocity);
        for a in 0..4 {
            let (i, w) = (row(currents[a]), row(velocities[a]));
            let i2 = i.iter().map(|x| x * x).sum::<f64>() / i.len() as f64;
            let iw = i.iter().zip(w.iter()).map(|(x, v)| x * v).sum::<f64>() / i.len() as f64;
            m.set_absorber(a, &ab, i2, iw);
        }
    }
    m
}
