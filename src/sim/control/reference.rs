//! An independent reference for the controlled car (docs/control.md §4): the same ODEs
//! integrated by an adaptive Dormand–Prince 5(4) method, with nothing of the stepper's
//! construction — no exponential, no Γ_v, no collocated voltage, no cached steps. The car is written
//! in its second-order form from the model's masses, stiffness, damping and kinematic rows,
//!
//! M·q̈ = −K·q − C·q̇ − Σ_j r_j·k_e·i_j + Σ_w r_w·(k3·η_w + c3·η̇_w),
//! L_a·di_j/dt = k_e·r_j·q̇ − (R_a + R_j)·i_j,
//!
//! the rails linear between their samples, the resistance R_j switched at the control instants
//! t_j = (j + ½)·T_c by the law from the sensors read at t_j (through a first-order lag
//! τ·ṁ = v − m integrated with the car), and the powers ∫R_j·i_j², ∫R_a·i_j² and ∫k_e·i_j·w_j carried as
//! three more states per absorber over the record. Each interval between two rail samples is
//! integrated on its own (the rails' slope changes there, the resistance at a control instant),
//! its steps chosen to hold the local error within the tolerances.

use nalgebra::DVector;

use super::between::{FLOOR, PER_STEP};
use super::law::{Law, LawBounds, Sensed};
use crate::sim::car::model::{Model, N_DOF, N_RAIL, OutputKind};
use crate::sim::numeric::dormand_prince::{self, Tolerance};
use crate::sim::step::contract::Window;
use crate::sim::step::rails::RailSamples;

/// What the controller of the reference is: its law (an on-off law's deadband in it) and
/// bounds, its period and its sensor lag.
#[derive(Clone, Copy, Debug)]
pub struct Controller {
    pub law: Law,
    pub bounds: LawBounds,
    pub period_s: f64,
    pub lag_s: f64,
}

/// A reference run: the outputs of the window's samples (output-major, `count` each), the
/// resistances held from each sample (absorber-major), and the powers over the span the
/// samples stand for (half a step either side of them), W.
pub struct ReferenceRun {
    pub outputs: Vec<f64>,
    pub count: usize,
    pub resistance: Vec<f64>,
    pub load_w: [f64; 4],
    pub copper_w: [f64; 4],
    pub mechanical_w: [f64; 4],
    /// (L_a/2)·(i_end² − i_start²) over the record, per absorber, over its duration: W.
    pub stored_w: [f64; 4],
    /// The floor accelerations inside each step from a sample but the last, at the instants
    /// j·dt/[`PER_STEP`], laid out as [`crate::sim::step::simulator::Between`]'s.
    pub between: Vec<f64>,
}

/// Coordinates of the reference's state vector.
const Q: usize = 0;
const V: usize = N_DOF;
const I: usize = 2 * N_DOF;
/// The sensors' lagged body and bogie velocities of each absorber.
const LAG: usize = I + 4;
/// The integrals of the load's, the copper's and the machine's power.
const LOAD: usize = LAG + 8;
const COPPER: usize = LOAD + 4;
const MECH: usize = COPPER + 4;
const N: usize = MECH + 4;

/// The car's equations with the resistances held, and the rails over one interval.
struct Equations<'a> {
    model: &'a Model,
    minv: DVector<f64>,
    /// Per absorber: its kinematic row, and its body and bogie parts (the sensors).
    rows: Vec<(DVector<f64>, DVector<f64>, DVector<f64>)>,
    k_e: f64,
    r_a: f64,
    l_a: f64,
    lag_s: f64,
}

impl<'a> Equations<'a> {
    fn new(model: &'a Model, lag_s: f64) -> Equations<'a> {
        let ab = model.central.absorber.expect("a car with absorbers");
        let rows = model
            .central_rows
            .iter()
            .map(|r| {
                let part = |range: std::ops::Range<usize>, sign: f64| {
                    DVector::from_fn(
                        N_DOF,
                        |i, _| if range.contains(&i) { sign * r[i] } else { 0.0 },
                    )
                };
                (r.clone(), part(0..3, 1.0), part(3..9, -1.0))
            })
            .collect();
        Equations {
            model,
            minv: model.mass.map(|m| 1.0 / m),
            rows,
            k_e: ab.k_e,
            r_a: ab.r_a,
            l_a: ab.l_a,
            lag_s,
        }
    }

    /// q̈ at state y with rails η and slopes η̇.
    fn acceleration(&self, y: &[f64], eta: &[f64], deta: &[f64]) -> DVector<f64> {
        let m = self.model;
        let q = DVector::from_column_slice(&y[Q..Q + N_DOF]);
        let v = DVector::from_column_slice(&y[V..V + N_DOF]);
        let mut force = -(&m.stiffness * &q) - (&m.damping * &v);
        for (j, (r, _, _)) in self.rows.iter().enumerate() {
            force.axpy(-self.k_e * y[I + j], r, 1.0);
        }
        let ts = &m.params.track_support;
        for (w, r) in m.wheel_rows.iter().enumerate() {
            force.axpy(ts.k3 * eta[w] + ts.c3 * deta[w], r, 1.0);
        }
        force.component_mul(&self.minv)
    }

    /// ẏ with the resistances `r` held, the record's powers counted when `counting`.
    fn rate(
        &self,
        y: &[f64],
        (eta, deta): (&[f64], &[f64]),
        r: &[f64; 4],
        counting: bool,
    ) -> Vec<f64> {
        let mut dy = vec![0.0; N];
        dy[Q..Q + N_DOF].copy_from_slice(&y[V..V + N_DOF]);
        let acc = self.acceleration(y, eta, deta);
        dy[V..V + N_DOF].copy_from_slice(acc.as_slice());
        let v = DVector::from_column_slice(&y[V..V + N_DOF]);
        for (j, (row, body, bogie)) in self.rows.iter().enumerate() {
            let (i, w) = (y[I + j], row.dot(&v));
            dy[I + j] = (self.k_e * w - (self.r_a + r[j]) * i) / self.l_a;
            if self.lag_s > 0.0 {
                dy[LAG + 2 * j] = (body.dot(&v) - y[LAG + 2 * j]) / self.lag_s;
                dy[LAG + 2 * j + 1] = (bogie.dot(&v) - y[LAG + 2 * j + 1]) / self.lag_s;
            }
            if counting {
                dy[LOAD + j] = r[j] * i * i;
                dy[COPPER + j] = self.r_a * i * i;
                dy[MECH + j] = self.k_e * i * w;
            }
        }
        dy
    }

    /// What absorber j's sensors read in state y.
    fn sensed(&self, y: &[f64], j: usize) -> Sensed {
        if self.lag_s > 0.0 {
            return Sensed {
                v_body: y[LAG + 2 * j],
                v_bogie: y[LAG + 2 * j + 1],
            };
        }
        let v = DVector::from_column_slice(&y[V..V + N_DOF]);
        let (_, body, bogie) = &self.rows[j];
        Sensed {
            v_body: body.dot(&v),
            v_bogie: bogie.dot(&v),
        }
    }

    /// Output values at state y (the rails' slope at a sample the mean of the two sides').
    fn outputs(&self, y: &[f64], eta: &[f64], deta: &[f64], out: &mut [f64]) {
        let acc = self.acceleration(y, eta, deta);
        for (o, def) in self.model.outputs.iter().enumerate() {
            let mut sum = 0.0;
            for i in 0..N_DOF {
                sum += def.q[i] * y[Q + i] + def.v[i] * y[V + i] + def.acc[i] * acc[i];
            }
            for j in 0..4 {
                sum += def.current[j] * y[I + j];
            }
            for w in 0..N_RAIL {
                sum += def.eta[w] * eta[w] + def.deta[w] * deta[w];
            }
            out[o] = sum;
        }
    }
}

/// y advanced over `h_total` by adaptive steps (the first of `h`, the last one's size
/// returned for the next interval), the rails linear over it from (η, η̇).
fn advance(
    eq: &Equations,
    y: &mut [f64],
    (eta0, deta): (&[f64], &[f64]),
    r: &[f64; 4],
    (h_total, h): (f64, f64),
    (tol, counting): (&Tolerance, bool),
) -> f64 {
    let rails_at = |s: f64| -> Vec<f64> { eta0.iter().zip(deta).map(|(e, d)| e + d * s).collect() };
    let rate = |t: f64, ys: &[f64], dy: &mut [f64]| {
        dy.copy_from_slice(&eq.rate(ys, (&rails_at(t), deta), r, counting));
    };
    dormand_prince::advance(rate, y, (h_total, h), tol)
}

/// The absolute tolerances of each kind of state: displacements, velocities, currents and
/// the sensors, the powers' integrals.
fn tolerance(rtol: f64) -> Tolerance {
    let atol = (0..N)
        .map(|n| match n {
            _ if n < V => 1e-12,
            _ if n < I => 1e-11,
            _ if n < LOAD => 1e-10,
            _ => 1e-9,
        })
        .collect();
    Tolerance { rtol, atol }
}

/// The rails' heights at sample k, and their slope over step k (over the last step past it).
fn rails_at(rails: &RailSamples, k: usize) -> (Vec<f64>, Vec<f64>) {
    let eta = (0..N_RAIL).map(|w| rails.eta[(w, k)]).collect();
    let j = k.min(rails.steps() - 1);
    let slope = (0..N_RAIL)
        .map(|w| (rails.eta[(w, j + 1)] - rails.eta[(w, j)]) / rails.dt)
        .collect();
    (eta, slope)
}

/// A reference run under way: the state, the resistances held, the next step's size.
struct Run<'a> {
    eq: Equations<'a>,
    controller: Controller,
    tol: Tolerance,
    y: Vec<f64>,
    r: [f64; 4],
    h: f64,
}

impl Run<'_> {
    /// Sample k's outputs and resistances into `out` (the rails' slope at a sample the mean
    /// of the two sides', as the outputs of the time method take it).
    fn record(&self, rails: &RailSamples, k: usize, at: usize, out: &mut ReferenceRun) {
        let (eta, after) = rails_at(rails, k);
        let mean: Vec<f64> = match k.checked_sub(1) {
            Some(before) => rails_at(rails, before)
                .1
                .iter()
                .zip(&after)
                .map(|(a, b)| 0.5 * (a + b))
                .collect(),
            None => after,
        };
        let mut values = vec![0.0; self.eq.model.outputs.len()];
        self.eq.outputs(&self.y, &eta, &mean, &mut values);
        let count = out.count;
        for (o, v) in values.iter().enumerate() {
            out.outputs[o * count + at] = *v;
        }
        for (j, rj) in self.r.iter().enumerate() {
            out.resistance[j * count + at] = *rj;
        }
    }

    /// The floor accelerations at `offset` into step k (the rails' slope that of the step).
    fn floor(&self, rails: &RailSamples, k: usize, offset: f64) -> [f64; FLOOR] {
        let (eta, slope) = rails_at(rails, k);
        let here: Vec<f64> = eta
            .iter()
            .zip(&slope)
            .map(|(e, d)| e + d * offset)
            .collect();
        let mut values = vec![0.0; self.eq.model.outputs.len()];
        self.eq.outputs(&self.y, &here, &slope, &mut values);
        let mut floor = self.eq.model.output_indices(OutputKind::FloorAcceleration);
        std::array::from_fn(|_| values[floor.next().expect("a floor output")])
    }

    /// Half of step k (the `second` or the first), the powers counted or not, in
    /// [`PER_STEP`]/2 pieces, the floor accelerations at their ends into `between` when the
    /// step is from sample `at` of the record.
    fn half(
        &mut self,
        rails: &RailSamples,
        k: usize,
        (second, counting): (bool, bool),
        between: Option<(usize, &mut [f64])>,
    ) {
        let (pieces, dt) = (PER_STEP / 2, rails.dt);
        let piece = dt / PER_STEP as f64;
        let first_j = if second { pieces } else { 0 };
        let mut between = between;
        for i in 0..pieces {
            let j = first_j + i;
            self.go(rails, k, (j as f64 * piece, piece), counting);
            if let Some((at, values)) = between.as_mut().filter(|_| j + 1 < PER_STEP) {
                let start = (*at * (PER_STEP - 1) + j) * FLOOR;
                let floor = self.floor(rails, k, (j + 1) as f64 * piece);
                values[start..start + FLOOR].copy_from_slice(&floor);
            }
        }
    }

    /// The state over `span` of step k from `offset` into it, the powers counted or not.
    fn go(&mut self, rails: &RailSamples, k: usize, (offset, span): (f64, f64), counting: bool) {
        let (eta, slope) = rails_at(rails, k);
        let from: Vec<f64> = eta
            .iter()
            .zip(&slope)
            .map(|(e, d)| e + d * offset)
            .collect();
        let tol = (&self.tol, counting);
        self.h = advance(
            &self.eq,
            &mut self.y,
            (&from, &slope),
            &self.r,
            (span, self.h),
            tol,
        );
    }

    fn currents(&self) -> [f64; 4] {
        std::array::from_fn(|j| self.y[I + j])
    }

    /// The law sets R_n from what the sensors read now.
    fn act(&mut self) {
        let c = self.controller;
        for j in 0..4 {
            let sensed = self.eq.sensed(&self.y, j);
            self.r[j] = c.law.resistance(&sensed, &c.bounds, self.r[j]);
        }
    }
}

/// The reference run of `model` (its absorbers at any R_n: the controller sets it) over
/// `rails` from rest at static equilibrium, the record `window` (not from sample 0: its span
/// starts half a step before it), to the relative tolerance `rtol`.
pub fn reference_run(
    model: &Model,
    controller: Controller,
    rails: &RailSamples,
    window: Window,
    rtol: f64,
) -> ReferenceRun {
    assert!(
        window.first > 0,
        "the span starts half a step before the record"
    );
    let dt = rails.dt;
    let mut y = vec![0.0; N];
    let x0 = model.static_state(&rails.at_start()).expect("static state");
    y[..2 * N_DOF].copy_from_slice(&x0.as_slice()[..2 * N_DOF]);
    let mut run = Run {
        eq: Equations::new(model, controller.lag_s),
        controller,
        tol: tolerance(rtol),
        y,
        r: [controller.bounds.r_max; 4],
        h: dt / 16.0,
    };
    let count = window.count;
    let mut out = ReferenceRun::empty(model, count);
    let per_period = ((controller.period_s / dt).round() as usize).max(1);
    let (mut i_start, mut i_end) = ([0.0; 4], [0.0; 4]);
    run.act();
    for k in 0..window.end() {
        // The instants t_j = (j + ½)·T_c: at a sample, or in the middle of a step.
        let instant = k % per_period == per_period / 2;
        let mid = instant && per_period % 2 == 1;
        if instant && !mid {
            run.act();
        }
        if let Some(at) = window.index(k) {
            run.record(rails, k, at, &mut out);
        }
        let counted = window.index(k).is_some();
        // The span the samples stand for: half a step either side of them.
        let (first, second) = if k + 1 == window.first {
            (false, true)
        } else if k + 1 == window.end() {
            (true, false)
        } else {
            (counted, counted)
        };
        let at = window.index(k).filter(|_| k + 1 < window.end());
        run.half(
            rails,
            k,
            (false, first),
            at.map(|a| (a, &mut out.between[..])),
        );
        if k + 1 == window.first {
            i_start = run.currents();
        }
        if k + 1 == window.end() {
            i_end = run.currents();
            break;
        }
        if mid {
            run.act();
        }
        run.half(
            rails,
            k,
            (true, second),
            at.map(|a| (a, &mut out.between[..])),
        );
    }
    out.powers(&run, (i_start, i_end), count as f64 * dt);
    out
}

impl ReferenceRun {
    /// A run of `count` samples of `model`'s outputs, nothing in it yet.
    fn empty(model: &Model, count: usize) -> ReferenceRun {
        ReferenceRun {
            outputs: vec![0.0; model.outputs.len() * count],
            count,
            resistance: vec![0.0; 4 * count],
            load_w: [0.0; 4],
            copper_w: [0.0; 4],
            mechanical_w: [0.0; 4],
            stored_w: [0.0; 4],
            between: vec![0.0; count.saturating_sub(1) * (PER_STEP - 1) * FLOOR],
        }
    }

    /// The mean powers over the `span` of `run`, the currents at its ends `i`.
    fn powers(&mut self, run: &Run, (i_start, i_end): ([f64; 4], [f64; 4]), span: f64) {
        let y = &run.y;
        for j in 0..4 {
            self.load_w[j] = y[LOAD + j] / span;
            self.copper_w[j] = y[COPPER + j] / span;
            self.mechanical_w[j] = y[MECH + j] / span;
            let l_a = run.eq.l_a;
            self.stored_w[j] = 0.5 * l_a * (i_end[j].powi(2) - i_start[j].powi(2)) / span;
        }
    }
}

#[cfg(test)]
mod agreement {
    use std::collections::BTreeMap;

    use serde_json::json;

    use super::*;
    use crate::sim::Plan;
    use crate::sim::control::tests::study_of;
    use crate::sim::indicators::Checked;
    use crate::sim::indicators::spectra::Periodograms;
    use crate::sim::numeric::lanes::lanes;
    use crate::sim::piece::rails::rails_for;
    use crate::sim::piece::run::indicators_of;
    use crate::sim::piece::time::{Weighted, measure_record};
    use crate::sim::step::record::AbsorberPowers;
    use crate::sim::step::simulator::{Between, RunOutputs};

    /// The rails of piece `k` of `plan` (a controlled variant), its first realization, and
    /// the reference's controller of its law.
    fn rails_and_controller(plan: &Plan, k: usize) -> (RailSamples, Controller) {
        let spec = plan.piece(k).unwrap();
        let variant = plan.variant(spec.variant).unwrap();
        let speed = plan.speed(spec.speed_kmh);
        let (model, law) = (&variant.model, variant.law.as_ref().unwrap());
        let mut rails = RailSamples::empty();
        let grid = &speed.grid;
        rails_for(
            &plan.study,
            model,
            grid,
            speed.weights.as_ref(),
            0,
            &mut rails,
        );
        let ab = model.central.absorber.unwrap();
        let controller = Controller {
            law: law.law(),
            bounds: LawBounds::new(&ab, law.r_min_ohm, law.r_max_ohm),
            period_s: law.period_s(),
            lag_s: law.sensor_lag_ms * 1e-3,
        };
        (rails, controller)
    }

    /// The indicators of piece `k` of `plan` (a controlled variant) from the reference run of
    /// its first realization, reduced as the time method reduces its own outputs.
    fn by_reference(plan: &Plan, k: usize) -> BTreeMap<String, Checked> {
        let spec = plan.piece(k).unwrap();
        let variant = plan.variant(spec.variant).unwrap();
        let speed = plan.speed(spec.speed_kmh);
        let (model, law) = (&variant.model, variant.law.as_ref().unwrap());
        let grid = &speed.grid;
        let (rails, controller) = rails_and_controller(plan, k);
        let run = reference_run(model, controller, &rails, grid.window(), 1e-9);
        let n = run.count;
        let sums: Vec<f64> = run.outputs.chunks_exact(n).flat_map(lanes).collect();
        let powers = AbsorberPowers {
            load_w: run.load_w,
            copper_w: run.copper_w,
            mechanical_w: run.mechanical_w,
            stored_w: run.stored_w,
        };
        let between = Between {
            per_step: PER_STEP,
            outputs: FLOOR,
            values: &run.between,
        };
        let outputs = RunOutputs::of(
            (&run.outputs, n, &sums),
            (Some(&run.resistance), Some(&powers)),
            Some(between),
        );
        let bounds = (law.r_min_ohm, law.r_max_ohm);
        let mut periodograms = Periodograms::new(n, grid.dt);
        // The floor accelerations of the warm-up, which the Wb weighting hears before the
        // record as the default run's does (docs/model.md §5): the reference over the warm-up
        // but its first sample (its span starts half a step before its first sample; the car
        // at rest 5 s before the record, which the filter has long forgotten).
        let warm = reference_run(
            model,
            controller,
            &rails,
            Window::new(1, grid.warmup_steps - 1),
            1e-9,
        );
        let prelude: Vec<f64> = model
            .output_indices(crate::sim::car::model::OutputKind::FloorAcceleration)
            .flat_map(|k| warm.outputs[k * warm.count..(k + 1) * warm.count].to_vec())
            .collect();
        let measures = measure_record(
            (model, Some(bounds)),
            (&outputs, grid.dt),
            plan.weightings(),
            &speed.skeleton.f_hz,
            (
                &mut periodograms,
                Weighted::Here {
                    prelude: &prelude,
                    keep: None,
                },
            ),
            crate::sim::piece::time::Kept::First,
        );
        indicators_of(variant, &[measures], &plan.study.request().limits)
    }

    /// The default run (dt = T_c = 1 ms) of each law against the reference, which shares
    /// nothing of the stepper's construction: every indicator within the 0.5 % asked. An
    /// on-off law's exact step agrees to the reference's tolerance; a continuous law's
    /// collocated voltage to its error at 1 ms (docs/control.md §4 has the figures: skyhook
    /// within 4.6·10⁻⁵; groundhook's zdd1 4.98·10⁻³ off, its f_e two crossings short of the
    /// reference's at a near-tangency, where a pair is 0.5 % of its H, the rest within 10⁻⁴).
    #[test]
    fn the_default_run_agrees_with_an_independent_reference() {
        let laws = json!([
            {"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000},
            {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000},
            {"name": "ground", "law": "groundhook", "c_ground_n_s_m": 20000, "r_min_ohm": 1, "r_max_ohm": 2000},
            {"name": "lagged", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000,
             "sensor_lag_ms": 2, "deadband_m_s": 0.02, "control_period_ms": 2}]);
        let plan = Plan::new(study_of(&laws, 1e-3));
        for k in 1..plan.pieces().len() {
            let default = plan.run_piece(k).unwrap();
            let reference = by_reference(&plan, k);
            let law = default.control_law.unwrap();
            // An on-off law is stepped exactly: it agrees to the reference's own tolerance; a
            // continuous law to the collocated voltage's error at 1 ms.
            let bound = match law.as_str() {
                "on-off" | "lagged" => 1e-8,
                _ => 5e-3,
            };
            let mut worst = (0.0f64, String::new());
            for (name, c) in &default.indicators {
                let r = reference[name].value;
                let scale = c.value.abs().max(r.abs());
                let relative = if scale == 0.0 {
                    0.0
                } else {
                    (c.value - r).abs() / scale
                };
                if relative > worst.0 {
                    worst = (relative, name.clone());
                }
                assert!(relative < bound, "{law:?} {name}: {} against {r}", c.value);
            }
            assert_eq!(default.indicators.len(), reference.len());
            eprintln!(
                "{law:?}: worst relative difference {:.2e} ({})",
                worst.0, worst.1
            );
        }
    }

    /// The floor accelerations an on-off run keeps between its samples (from its cached rows
    /// of e^{M·s}, through the switches in the middle of its steps) are the reference's at the
    /// same instants, which it integrates to: within 10⁻⁷ of their rms at every instant.
    #[test]
    fn the_floor_between_the_samples_is_the_references() {
        let laws =
            json!([{"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000}]);
        let plan = Plan::new(study_of(&laws, 1e-3));
        let variant = plan.variant(plan.piece(1).unwrap().variant).unwrap();
        let grid = &plan.speed(80.0).grid;
        let (rails, controller) = rails_and_controller(&plan, 1);
        let simulator = variant.simulator.as_ref().unwrap();
        let mut buffers = crate::sim::step::simulator::RunBuffers::default();
        let cancel = crate::sim::cancel::Cancel::never();
        let run = simulator
            .run(&rails, grid.window(), &mut buffers, cancel)
            .unwrap();
        let between = run.between.expect("a controlled run keeps them");
        let reference = reference_run(&variant.model, controller, &rails, grid.window(), 1e-10);
        assert_eq!(between.values.len(), reference.between.len());
        assert_eq!(
            between.values.len(),
            (grid.samples - 1) * (PER_STEP - 1) * FLOOR
        );
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let scale = rms(&reference.between);
        let worst = between
            .values
            .iter()
            .zip(&reference.between)
            .map(|(a, b)| (a - b).abs() / scale)
            .fold(0.0, f64::max);
        eprintln!("worst difference {worst:.2e} of the rms {scale:.3e} m/s²");
        assert!(worst < 1e-7, "{worst:.2e}");
    }
}

#[cfg(test)]
mod passive {
    use super::*;
    use crate::sim::cancel::Cancel;
    use crate::sim::car::model::OutputKind;
    use crate::sim::car::vehicle::Variant;
    use crate::sim::control::tests::{car, rails};
    use crate::sim::step::simulator::{RunBuffers, Simulator};

    /// A passive car's powers are the means of its samples (eq. 1), the midpoint rule of the
    /// span they stand for: against the reference's exact integrals over that span they agree
    /// within 10⁻⁶ at 1 ms (and balance with the exact change of the stored energy), so a law
    /// held at the passive R_n and the passive car give the same powers.
    #[test]
    fn a_passive_cars_sample_means_are_the_exact_powers_to_1e_6() {
        let dt = 1e-3;
        let car = car();
        let model = Model::new(&car, Variant::Electromechanical).unwrap();
        let ab = model.central.absorber.unwrap();
        let steps = (8.0 / dt) as usize;
        let rails = rails(&model, 80.0 / 3.6, dt, steps);
        let window = Window::new((2.0 / dt) as usize, steps - (2.0 / dt) as usize);
        let sim = Simulator::new(&model, dt).unwrap();
        let mut buffers = RunBuffers::default();
        let y = sim
            .run(&rails, window, &mut buffers, Cancel::never())
            .unwrap();
        let controller = Controller {
            law: Law::Constant { r: ab.r_n },
            bounds: LawBounds::new(&ab, ab.r_n, ab.r_n),
            period_s: dt,
            lag_s: 0.0,
        };
        let r = reference_run(&model, controller, &rails, window, 1e-10);
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        for j in 0..4 {
            let i = y.row(model.output_of(OutputKind::Current, j).unwrap());
            let w = y.row(model.output_of(OutputKind::CentralVelocity, j).unwrap());
            let i2 = mean(&i.iter().map(|x| x * x).collect::<Vec<_>>());
            let iw = mean(&i.iter().zip(w).map(|(a, b)| a * b).collect::<Vec<_>>());
            let (load, copper, mech) = (ab.r_n * i2, ab.r_a * i2, ab.k_e * iw);
            let load_error = load / r.load_w[j] - 1.0;
            let mech_error = mech / r.mechanical_w[j] - 1.0;
            let balance = (mech - load - copper - r.stored_w[j]) / mech;
            eprintln!(
                "absorber {j}: load {load_error:+.2e}, mechanical {mech_error:+.2e}, \
                 balance {balance:+.2e}"
            );
            assert!(
                load_error.abs() < 1e-6 && mech_error.abs() < 1e-6,
                "absorber {j}"
            );
            assert!(balance.abs() < 1e-6, "absorber {j}: {balance:+.2e}");
        }
    }
}
