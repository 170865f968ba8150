//! A route's series over distance (docs/routes.md), for charts along the line: the line cut
//! into bins of 50 m, and in each the time the record spends there, the mean speed and the
//! mean harvested power over that time, and the worst continuous comfort C_Cz heard there.

use crate::sim::car::model::{Model, OutputKind};
use crate::sim::indicators::measures::{ContinuousComfort, Measures};
use crate::sim::piece::result::RouteSeries;
use crate::sim::route::OnGrid;
use crate::sim::step::grid::RunGrid;
use crate::sim::step::simulator::RunOutputs;
use crate::sim::study::route::Route;

/// The bins' width, m, unless the line is longer than `MAX_BINS` of them.
const BIN_M: f64 = 50.0;
/// The most bins a series has: a longer line's bins are a whole multiple of 50 m.
const MAX_BINS: usize = 1000;

/// The bins of a route: their width, m, and how many cover the line.
fn bins(route: &Route) -> (f64, usize) {
    let length = route.running.distance_m();
    let width = BIN_M * (length / (BIN_M * MAX_BINS as f64)).ceil().max(1.0);
    (width, ((length / width).ceil() as usize).max(1))
}

/// The bin of each recorded sample: sample j is at the distance the car has run at
/// t = (warm-up + j)·dt, x(t) of the route's running profile on the grid, `run`.
fn sample_bins<'a>(
    route: &Route,
    grid: &RunGrid,
    run: &'a OnGrid,
) -> impl Iterator<Item = usize> + 'a {
    let (width, n) = bins(route);
    let record = &run.x_m[grid.warmup_steps..];
    record
        .iter()
        .map(move |&x| ((x / width) as usize).min(n - 1))
}

/// The mean harvested power Σ R_n·i_n² of record `y` in each bin of `route`, W (0 in a bin
/// without samples); None for a car without absorbers or a controlled car (`controlled`),
/// whose load changes between samples.
pub fn bin_power(
    (route, grid, run): (&Route, &RunGrid, &OnGrid),
    (model, controlled): (&Model, bool),
    y: &RunOutputs,
) -> Option<Vec<f64>> {
    let ab = model.central.absorber.filter(|_| !controlled)?;
    let currents: Vec<&[f64]> = (model.output_indices(OutputKind::Current).take(4))
        .map(|i| y.row(i))
        .collect();
    let n = bins(route).1;
    let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
    for (j, b) in sample_bins(route, grid, run).enumerate() {
        sum[b] += ab.r_n * currents.iter().map(|i| i[j] * i[j]).sum::<f64>();
        count[b] += 1;
    }
    let mean = |(s, c): (&f64, &usize)| if *c > 0 { s / *c as f64 } else { 0.0 };
    Some(sum.iter().zip(&count).map(mean).collect())
}

/// The series of a route piece from its realizations' measures: the bins the record samples,
/// each with its time, mean speed and mean harvested power (the mean over realizations).
pub fn series((route, grid, run): (&Route, &RunGrid, &OnGrid), ms: &[Measures]) -> RouteSeries {
    let (width, n) = bins(route);
    let (mut count, mut speed) = (vec![0usize; n], vec![0.0; n]);
    let bin_of: Vec<usize> = sample_bins(route, grid, run).collect();
    for (&b, &v) in bin_of.iter().zip(&run.v_m_s[grid.warmup_steps..]) {
        count[b] += 1;
        speed[b] += v;
    }
    let powers: Option<Vec<&Vec<f64>>> = ms.iter().map(|m| m.route_power_w.as_ref()).collect();
    let sampled: Vec<usize> = (0..n).filter(|&b| count[b] > 0).collect();
    let power = |b: usize| {
        let each = powers.as_ref()?;
        Some(each.iter().map(|p| p[b]).sum::<f64>() / each.len() as f64)
    };
    let comfort = ms.first().and_then(|m| m.continuous_comfort.as_ref());
    let [cc_z1, cc_z2] = [0, 1].map(|pivot| {
        let worst = bin_comfort(comfort?, pivot, (&bin_of, n), grid.dt);
        Some(sampled.iter().map(|&b| worst[b]).collect())
    });
    RouteSeries {
        cc_z1,
        cc_z2,
        bin_m: width,
        from_m: sampled.iter().map(|&b| b as f64 * width).collect(),
        time_s: sampled.iter().map(|&b| count[b] as f64 * grid.dt).collect(),
        speed_kmh: sampled
            .iter()
            .map(|&b| speed[b] / count[b] as f64 * 3.6)
            .collect(),
        power_w: powers
            .is_some()
            .then(|| sampled.iter().filter_map(|&b| power(b)).collect()),
    }
}

/// The largest continuous comfort above `pivot` (0, 1) of the windows ending in each of the
/// `n` bins, `bin_of` each record sample's bin: a window ending at record time τ ends at
/// sample round(τ/dt), where the car is in that sample's bin.
fn bin_comfort(
    cc: &ContinuousComfort,
    pivot: usize,
    (bin_of, n): (&[usize], usize),
    dt: f64,
) -> Vec<Option<f64>> {
    let values = if pivot == 0 { &cc.cc_z1 } else { &cc.cc_z2 };
    let mut worst: Vec<Option<f64>> = vec![None; n];
    for (t, &c) in cc.times().zip(values) {
        let j = ((t / dt).round() as usize).min(bin_of.len() - 1);
        let w = &mut worst[bin_of[j]];
        *w = Some(w.map_or(c, |w| w.max(c)));
    }
    worst
}
