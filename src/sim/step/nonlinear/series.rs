//! The short time series a nonlinear run keeps of its elements for the plots
//! (docs/nonlinear.md §3): over the first [`WINDOW_S`] of the record, in bins of [`BIN_S`],
//! each element's smallest and largest force and coordinate.
//!
//! A bin keeps its extremes, not one sample: a wheel off the rail for 2 ms, or the peak of
//! the impact that follows, stays in the series whatever the bin (a sample every 10 ms would
//! step over both), and a curve drawn through each bin's least and greatest value covers what
//! a curve through every sample covers at the width of a chart (400 bins to ~550 pixels).
//! 10 ms is half the period of the wheelsets' 45 Hz modes on the support, the fastest motion
//! the forces show; 4 s at 80 km/h is 89 m of track, some 4 000 samples at 1 ms reduced to
//! 400 bins per series.

use super::stepper::Element;

/// The width of a bin, s (a whole number of steps, at least one).
pub const BIN_S: f64 = 0.01;
/// The length of the series from the record's start, s (the record's, when shorter).
pub const WINDOW_S: f64 = 4.0;

/// The binned extremes of every element over the window, element-major: bin b of element e
/// at `[e·bins + b]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ElementSeries {
    /// Samples per bin; the last bin may hold fewer.
    pub bin_samples: usize,
    pub bins: usize,
    /// The element's own force (a wheel's contact force, a stop's force), N.
    pub force_min: Vec<f64>,
    pub force_max: Vec<f64>,
    /// The element's coordinate s (a set's extension from the static position), m.
    pub s_min: Vec<f64>,
    pub s_max: Vec<f64>,
    /// A stop's clearances (up, down), m; `None` for a wheel.
    pub clearances: Vec<Option<(f64, f64)>>,
}

impl ElementSeries {
    /// Ready for a record of `count` samples `dt` apart.
    pub(super) fn start(&mut self, elements: &[Element], count: usize, dt: f64) {
        self.bin_samples = ((BIN_S / dt).round() as usize).max(1);
        let window = ((WINDOW_S / dt).round() as usize).clamp(1, count.max(1));
        self.bins = window.div_ceil(self.bin_samples);
        let n = elements.len() * self.bins;
        for (v, start) in [
            (&mut self.force_min, f64::INFINITY),
            (&mut self.force_max, f64::NEG_INFINITY),
            (&mut self.s_min, f64::INFINITY),
            (&mut self.s_max, f64::NEG_INFINITY),
        ] {
            v.clear();
            v.resize(n, start);
        }
        self.clearances = elements.iter().map(|e| e.law.clearances()).collect();
    }

    /// Sample `index` of the record: element e at coordinate `s` with its own `force`.
    #[inline]
    pub(super) fn sample(&mut self, index: usize, e: usize, s: f64, force: f64) {
        let b = index / self.bin_samples;
        if b >= self.bins {
            return;
        }
        let at = e * self.bins + b;
        self.force_min[at] = self.force_min[at].min(force);
        self.force_max[at] = self.force_max[at].max(force);
        self.s_min[at] = self.s_min[at].min(s);
        self.s_max[at] = self.s_max[at].max(s);
    }

    /// Bins `[e·bins, (e+1)·bins)` of `values`: element e's.
    pub fn of<'a>(&self, values: &'a [f64], e: usize) -> &'a [f64] {
        &values[e * self.bins..(e + 1) * self.bins]
    }
}
