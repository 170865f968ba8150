//! One piece of a study (one speed × variant): simulate or evaluate spectrally, then turn the
//! responses into the indicators of docs/model.md §5, each checked against its limit.
//!
//! Both methods reduce every realization to the same [`Measures`] (means, maxima statistics,
//! weighted mean squares), so the indicators are computed by one piece of code, the
//! [`registry`], whichever method produced them.

use std::collections::BTreeMap;

use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, OutputKind};
use crate::sim::car::nonlinear::StopSet;
use crate::sim::car::vehicle::Variant;
use crate::sim::control::LawKind;
use crate::sim::error::SimError;
use crate::sim::indicators::Checked;
use crate::sim::indicators::measures::{Measures, ProcessStats};
use crate::sim::indicators::registry::{self, INDICATORS};
use crate::sim::indicators::spectra::{self, Spectra};
use crate::sim::indicators::{control, nonlinear};
use crate::sim::piece::plan::{Plan, VariantPlan};
use crate::sim::piece::result::{PieceDetails, PieceResult, PowerBalance, TrackDetails};
use crate::sim::piece::{comfort, route, spectral, time};
use crate::sim::study::{Limits, Method, Study, TrackSpec};

impl Plan {
    /// Compute piece `index` (docs/model.md §4–5) when it is not a start of an optimisation
    /// or calibration ([`Plan::run_piece_until`] dispatches those): a speed × variant, of
    /// this study, of one of its sweep's cases or of one of its load cases; stopped with [`SimError::Cancelled`] soon
    /// after `cancel` is set.
    pub fn run_plain_piece_until(
        &self,
        index: usize,
        cancel: &Cancel,
    ) -> Result<PieceResult, SimError> {
        let spec = self.piece(index)?;
        if let Some(case) = spec.case {
            // A sweep case is a plain study of its own vehicle: its models are its own, the
            // track weights those of this plan (the same at every case).
            let plain = self.case(case);
            let mut result =
                plain.run_plain_piece_until(index % self.study.pieces_per_case(), cancel)?;
            result.index = index;
            result.parameters = Some(self.study.cases()[case].0.to_json());
            return Ok(result);
        }
        if let Some(k) = spec.load_case {
            // A load case is the plain study of its loaded car, on the same rails.
            let plain = self.load_case(k);
            let per = self.study.pieces_per_load_case();
            let mut result = plain.run_plain_piece_until(index % per, cancel)?;
            let case = &self.study.load_cases()[k];
            result.index = index;
            result.load_case = Some(case.name.clone());
            result.payload_kg = Some(case.payload_kg);
            return Ok(result);
        }
        let variant = self.variant(spec.variant)?;
        let speed = self.speed(spec.speed_kmh);
        let (measures, track) = match self.study.request().method {
            Method::Time => time::measures(self, variant, speed, cancel)?,
            Method::Spectral => spectral::measures(self, variant, speed, cancel)?,
        };
        let model = &variant.model;
        let indicators = indicators_of(variant, &measures, &self.study.request().limits);
        let mut details = details(&self.study, model, &measures, track);
        details.flags.extend(stroke_flags(model, &indicators));
        comfort::describe(&mut details, &indicators, &measures, self.study.request());
        let skeleton = speed.skeleton_for(model.params.geometry.s);
        details.spectra = pooled_spectra(skeleton, &measures);
        let limits = &self.study.request().limits;
        details.route =
            (self.study.route()).map(|r| route::details(r, (variant, speed), &measures, limits));
        Ok(PieceResult {
            index,
            speed_kmh: spec.speed_kmh,
            variant: spec.variant,
            control_law: spec.variant.control_law(),
            method: self.study.request().method,
            indicators,
            details,
            load_case: None,
            payload_kg: None,
            parameters: None,
            design: None,
        })
    }
}

/// Every indicator of a piece of `variant` from its realizations' measures, each checked
/// against its limit: the registry's, a controlled variant's, a nonlinear car's.
pub fn indicators_of(
    variant: &VariantPlan,
    measures: &[Measures],
    limits: &Limits,
) -> BTreeMap<String, Checked> {
    let model = &variant.model;
    let mut indicators: BTreeMap<String, _> = INDICATORS
        .iter()
        .filter(|i| i.applies_to(model) && i.available(measures))
        .map(|i| (i.name.to_string(), i.evaluate(model, measures, limits)))
        .collect();
    if let Some(law) = &variant.law {
        let on_off = law.law == LawKind::SkyhookOnOff;
        indicators.extend(control::indicators(measures, on_off));
    } else if model.central.absorber.is_some() {
        let fraction = control::harvested_fraction(measures);
        indicators.insert(control::HARVESTED_FRACTION.to_string(), fraction);
    }
    indicators.extend(nonlinear::indicators(measures));
    indicators
}

/// A flag per set whose expected largest stroke passes its declared clearance (docs/nonlinear.md
/// §5), as the wheel unloading past 1 is flagged.
fn stroke_flags(model: &Model, indicators: &BTreeMap<String, Checked>) -> Vec<String> {
    StopSet::ALL
        .into_iter()
        .filter_map(|set| {
            let clearance = model.params.declared_clearance(set)?;
            let name = set.stroke_indicator();
            (indicators.get(name)?.value > clearance).then(|| {
                format!(
                    "{name} > {clearance} m, the declared clearance of {}: the stop would \
                     close; the linear model no longer holds there",
                    set.field()
                )
            })
        })
        .collect()
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn details(study: &Study, model: &Model, ms: &[Measures], track: TrackDetails) -> PieceDetails {
    let mut processes = BTreeMap::new();
    let mut flags = Vec::new();
    for (k, o) in model.outputs.iter().enumerate() {
        if matches!(o.kind, OutputKind::Current | OutputKind::CentralVelocity)
            && model.variant == Variant::Spring
        {
            continue;
        }
        let all: Vec<&ProcessStats> = ms.iter().map(|m| &m.processes[k]).collect();
        let stats = mean_stats(&all);
        if !stats.formula_valid {
            flags.push(format!(
                "{}: f_e·t_p ≤ e^0.5, the maximum formula (eq. 11) is meaningless; the observed maximum (time method) or 3·S_q (spectral method) is reported",
                o.name
            ));
        }
        processes.insert(o.name.clone(), stats);
    }
    // The mean over realizations of each wheel's unloading, summed in realization order.
    let wheels = ms
        .first()
        .map_or(0, |m| registry::wheel_unloading(model, m).count());
    let wheel_unloading: Vec<f64> = (0..wheels)
        .map(|w| {
            let of = |m| {
                registry::wheel_unloading(model, m)
                    .nth(w)
                    .expect("every wheel")
            };
            ms.iter().map(of).sum::<f64>() / ms.len() as f64
        })
        .collect();
    if wheel_unloading.iter().any(|&u| u > 1.0) {
        flags.push(
            "wheel_unloading > 1: a wheel would lift off; the linear model no longer holds there"
                .into(),
        );
    }
    if !matches!(study.request().track, TrackSpec::Random { .. }) {
        flags.push(
            "deterministic input: eq. 11 assumes a Gaussian process, compare H with the observed maximum in `processes`".into(),
        );
    }
    PieceDetails {
        realizations: ms.len() as u32,
        record_s: ms.first().map_or(0.0, |m| m.duration_s),
        track,
        processes,
        wheel_unloading,
        flags,
        spectra: Spectra::default(),
        en12299: None,
        power_balance: PowerBalance::of(ms),
        nonlinear_series: ms.first().and_then(|m| m.nonlinear_series.clone()),
        route: None,
    }
}

/// The spectra skeleton completed with the mean PSDs over realizations (read in place: the
/// realizations' curves are not copied).
fn pooled_spectra(mut s: Spectra, ms: &[Measures]) -> Spectra {
    s.floor_psd = (0..2)
        .map(|p| spectra::mean_curve(ms.iter().map(|m| m.floor_psd[p].as_slice())))
        .collect();
    let rails = ms.iter().filter_map(|m| m.track_psd.as_deref());
    s.track_generated = rails
        .clone()
        .next()
        .is_some()
        .then(|| spectra::mean_curve(rails));
    s
}

fn mean_stats(all: &[&ProcessStats]) -> ProcessStats {
    let avg = |f: fn(&ProcessStats) -> f64| mean(&all.iter().map(|s| f(s)).collect::<Vec<_>>());
    let observed = || all.iter().filter_map(|s| s.observed_max);
    ProcessStats {
        s_q: avg(|s| s.s_q),
        f_e_hz: avg(|s| s.f_e_hz),
        expected_max: avg(|s| s.expected_max),
        observed_max: observed()
            .next()
            .is_some()
            .then(|| observed().sum::<f64>() / observed().count() as f64),
        formula_valid: all.iter().all(|s| s.formula_valid),
    }
}
