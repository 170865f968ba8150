//! The eight rail inputs of a run on the time grid (docs/model.md §1, §3): every wheel reads the
//! same rail profile at its own position, so the wheelset delays come from geometry alone.

use nalgebra::DMatrix;

use crate::sim::car::model::{Model, N_RAIL};
use crate::sim::piece::sections;
use crate::sim::step::grid::RunGrid;
use crate::sim::step::rails::RailSamples;
use crate::sim::study::{Study, TrackSpec};
use crate::sim::track::random::TrackWeights;
use crate::sim::track::{
    BumpProfile, HarmonicProfile, RailDraw, RailPair, RailProfile, SampledRails, TrackSynthesizer,
};

/// Distance of each wheelset behind the leading one, m.
pub fn wheel_offsets(model: &Model) -> [f64; 4] {
    model.wheelset_x.map(|x| model.wheelset_x[0] - x)
}

/// Sample every wheel's rail at its position into `out` (its matrix reused when it has the
/// right shape): the leading wheelset is at `x_lead0 + v·t`.
pub fn sample(
    model: &Model,
    grid: &RunGrid,
    profile: &dyn RailProfile,
    x_lead0: f64,
    out: &mut RailSamples,
) {
    let dx = grid.v * grid.dt;
    sample_along(model, grid, profile, &|k| x_lead0 + dx * k as f64, out);
}

/// Sample every wheel's rail at its own position into `out`: the leading wheelset at
/// `lead(k)` at t_k, each other wheelset its distance behind it (at constant speed or along a
/// route's x(t) alike).
pub fn sample_along<P: RailProfile + ?Sized>(
    model: &Model,
    grid: &RunGrid,
    profile: &P,
    lead: &dyn Fn(usize) -> f64,
    out: &mut RailSamples,
) {
    let offsets = wheel_offsets(model);
    let eta = shaped(out, grid);
    for k in 0..eta.ncols() {
        let x_lead = lead(k);
        for (j, offset) in offsets.iter().enumerate() {
            let (left, right) = profile.heights(x_lead - offset);
            eta[(2 * j, k)] = left;
            eta[(2 * j + 1, k)] = right;
        }
    }
}

/// The matrix of `out` with N_RAIL rows and a column per sample of `grid`, kept if it has that
/// shape (its elements are then stale: the callers write every one).
fn shaped<'a>(out: &'a mut RailSamples, grid: &RunGrid) -> &'a mut DMatrix<f64> {
    let steps = grid.steps();
    out.dt = grid.dt;
    if out.eta.shape() != (N_RAIL, steps + 1) {
        out.eta = DMatrix::zeros(N_RAIL, steps + 1);
    }
    &mut out.eta
}

/// Rails generated one sample per time step, the leading wheelset over sample `behind` at
/// t = 0: each wheel reads them at a fixed fractional offset, so the linear interpolation
/// weights are computed once per wheel rather than once per sample.
fn on_grid(
    model: &Model,
    grid: &RunGrid,
    (left, right): (&[f64], &[f64]),
    behind: usize,
    out: &mut RailSamples,
) {
    let dx = grid.v * grid.dt;
    let steps = grid.steps();
    let eta = shaped(out, grid);
    let offsets = wheel_offsets(model);
    // Wheel w reads its rail from sample i0 on, at the fraction `frac` past each sample.
    let taps: [(&[f64], f64); N_RAIL] = std::array::from_fn(|w| {
        let t = behind as f64 - offsets[w / 2] / dx;
        let (i0, frac) = (t.floor() as usize, t - t.floor());
        let rail = if w % 2 == 0 { left } else { right };
        (&rail[i0..i0 + steps + 2], frac)
    });
    // Column k holds the eight rails at t_k: written in memory order, one column at a time.
    for (k, column) in eta.as_mut_slice().chunks_exact_mut(N_RAIL).enumerate() {
        for (e, (window, frac)) in column.iter_mut().zip(&taps) {
            let (a, b) = (window[k], window[k + 1]);
            *e = a + frac * (b - a);
        }
    }
}

/// The synthesizer of a worker thread and the rail pair it draws into.
struct Synthesis {
    synth: TrackSynthesizer,
    pair: RailPair,
}

thread_local! {
    /// FFT plans and rail buffers per worker thread: planning costs as much as the synthesis
    /// itself, and the results do not depend on whether a plan or a buffer is fresh.
    static SYNTHESIZER: std::cell::RefCell<Synthesis> = std::cell::RefCell::new(Synthesis {
        synth: TrackSynthesizer::new(),
        pair: RailPair { left: Vec::new(), right: Vec::new() },
    });
}

/// Sliding-summation weights c_0..c_M for the random track of the study at speed v.
pub fn random_weights(study: &Study, v: f64) -> Option<TrackWeights> {
    SYNTHESIZER.with(|s| {
        TrackWeights::new(
            &mut s.borrow_mut().synth,
            &study.request().track,
            v,
            study.request().dt_s,
        )
    })
}

/// Rail inputs of realization `r` into `out` (a buffer kept between realizations) and, for
/// the random track, the sample variance of the generated irregularity (m², both rails) over
/// the stretch the car runs on. For tests, which hold no plan: a piece reads a route's
/// positions from its plan ([`rails_along`]).
#[cfg(test)]
pub fn rails_for(
    study: &Study,
    model: &Model,
    grid: &RunGrid,
    weights: Option<&TrackWeights>,
    realization: u32,
    out: &mut RailSamples,
) -> Option<f64> {
    // A route's leading wheelset runs x(t_k) along the line from its start (docs/routes.md).
    let along = study
        .route()
        .map(|r| r.running.positions(grid.dt, grid.steps()));
    rails_along(
        study,
        (model, grid),
        (weights, realization),
        along.as_deref(),
        out,
    )
}

/// The rails of realization `r` as [`rails_for`] gives them, a route's leading wheelset at
/// `along[k]` at t_k (its plan's `route_run`).
pub fn rails_along(
    study: &Study,
    (model, grid): (&Model, &RunGrid),
    (weights, realization): (Option<&TrackWeights>, u32),
    along: Option<&[f64]>,
    out: &mut RailSamples,
) -> Option<f64> {
    // The line's own rails (the study's `track`), then a route's sections over them.
    let variance = match (&study.request().track, weights) {
        (
            TrackSpec::Random {
                coherence, mean_mm, ..
            },
            Some(w),
        ) => {
            let draw = RailDraw {
                coherence: *coherence,
                eta_mean: mean_mm * 1e-3,
                seed: study.request().seed,
                stream_base: stream_base(grid.v, realization),
            };
            Some(random_rails(model, (grid, along), w, draw, out))
        }
        (TrackSpec::Random { .. }, None) => unreachable!("random track without weights"),
        (track, _) => {
            deterministic_rails(model, (grid, along), track, out);
            None
        }
    };
    if let Some(xs) = along {
        sections::overlay(study, (model, grid), (xs, realization), out);
    }
    variance
}

/// A route section's random rails: `n` samples at the route's spacing v·dt, synthesized
/// with the weights of the section's `track`.
pub(super) fn section_random(
    track: &TrackSpec,
    model: &Model,
    grid: &RunGrid,
    draw: RailDraw,
    n: usize,
) -> RailPair {
    let mut pair = RailPair {
        left: Vec::new(),
        right: Vec::new(),
    };
    SYNTHESIZER.with(|s| {
        let synth = &mut s.borrow_mut().synth;
        let w = TrackWeights::new(synth, track, grid.v, grid.dt).expect("a random track");
        synthesize(synth, (&w, model), (n, draw), &mut pair);
    });
    pair
}

/// `n` samples of rails drawn with the weights `w` into `pair`, with the roll angle's own
/// process where the track has one (a standard spectrum), for `model`'s contact spacing.
fn synthesize(
    synth: &mut TrackSynthesizer,
    (w, model): (&TrackWeights, &Model),
    (n, draw): (usize, RailDraw),
    pair: &mut RailPair,
) {
    match w.c_roll() {
        None => synth.rails_into(&w.c, n, draw, pair),
        Some(roll) => {
            let s = model.params.geometry.s;
            synth.rolled_rails_into((&w.c, roll), s, n, draw, pair)
        }
    }
}

/// Synthesize a random rail pair long enough for the whole car and put it on the grid; the
/// sample variance of the irregularity (m², both rails) is returned.
fn random_rails(
    model: &Model,
    (grid, along): (&RunGrid, Option<&[f64]>),
    w: &TrackWeights,
    draw: RailDraw,
    out: &mut RailSamples,
) -> f64 {
    let dx = grid.v * grid.dt;
    let behind = (wheelbase(model) / dx).ceil() as usize + 1;
    // A route's rails cover the line at the top speed's spacing, read by distance.
    let length = |xs: &[f64]| (xs[xs.len() - 1] / dx).ceil() as usize;
    let n = along.map_or(grid.steps(), length) + behind + 2;
    SYNTHESIZER.with(|s| {
        let Synthesis { synth, pair } = &mut *s.borrow_mut();
        synthesize(synth, (w, model), (n, draw), pair);
        match along {
            None => on_grid(model, grid, (&pair.left, &pair.right), behind, out),
            Some(xs) => {
                let p = SampledRails {
                    x0_m: 0.0,
                    dx_m: dx,
                    left: &pair.left,
                    right: &pair.right,
                };
                let start = behind as f64 * dx;
                sample_along(model, grid, &p, &|k| start + xs[k], out);
            }
        }
        (sample_variance(&pair.left) + sample_variance(&pair.right)) / 2.0
    })
}

/// Sample a harmonic, bump or measured track (a profile read at each wheel's position) into
/// `out`; the leading wheelset starts one wheelbase in unless the study says otherwise.
fn deterministic_rails(
    model: &Model,
    (grid, along): (&RunGrid, Option<&[f64]>),
    track: &TrackSpec,
    out: &mut RailSamples,
) {
    let wheelbase = wheelbase(model);
    let dx = grid.v * grid.dt;
    // The leading wheelset from `start`: at constant speed, or along a route's x(t_k).
    let run = |start: f64| {
        move |k: usize| match along {
            None => start + dx * k as f64,
            Some(xs) => start + xs[k],
        }
    };
    match track {
        TrackSpec::Harmonic {
            amplitude_m,
            wavelength_m,
            right_phase_rad,
        } => {
            let p = HarmonicProfile {
                amplitude_m: *amplitude_m,
                wavelength_m: *wavelength_m,
                right_phase_rad: *right_phase_rad,
            };
            sample_along(model, grid, &p, &run(wheelbase), out);
        }
        TrackSpec::Bump {
            height_m,
            length_m,
            start_m,
        } => {
            // By default the leading wheelset meets the bump as the record starts.
            let record_start = run(wheelbase)(grid.warmup_steps);
            let p = BumpProfile {
                height_m: *height_m,
                length_m: *length_m,
                start_m: start_m.unwrap_or(record_start),
            };
            sample_along(model, grid, &p, &run(wheelbase), out);
        }
        TrackSpec::Measured {
            spacing_m,
            left_m,
            right_m,
            start_m,
        } => {
            let p = SampledRails {
                x0_m: 0.0,
                dx_m: *spacing_m,
                left: left_m,
                right: right_m,
            };
            sample_along(model, grid, &p, &run(start_m.unwrap_or(wheelbase)), out);
        }
        TrackSpec::Random { .. } => unreachable!("a random track is synthesized, not sampled"),
    }
}

/// Distance from the leading wheelset to the trailing one, m.
fn wheelbase(model: &Model) -> f64 {
    let g = &model.params.geometry;
    2.0 * (g.l + g.a)
}

/// Noise stream of a realization: depends on the speed and the realization only, so both
/// variants run on the same irregularity (as the paper compares them) and adding a speed to a
/// study leaves the other speeds' tracks unchanged.
pub(super) fn stream_base(v: f64, realization: u32) -> u64 {
    let mm_per_s = (v * 1000.0).round() as u64;
    (mm_per_s << 24) | realization as u64
}

fn sample_variance(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n
}
