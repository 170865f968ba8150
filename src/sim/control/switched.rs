//! The controlled car whose law sets each R_n to one of a few levels (docs/control.md §1):
//! `skyhook-on-off` (r_min or r_max) and `constant` (one value). Between two control instants
//! the car is linear with constant coefficients, so it is stepped by the exact step of the
//! combination of resistances held, x_{k+1} = Φ_c·x_k + Γ_c·u_k, one cached per combination
//! (16 for an on-off law), over a whole step or, where an instant falls in the middle of one,
//! over each half. Its powers are the exact integrals of the step's motion (the forms of
//! [`super::powers`] of each combination).

use nalgebra::DMatrix;

use super::between::{HALF, Inside, PER_STEP, WHOLE, between_instants};
use super::clock::{Controller, ControllerState, Instant, Since};
use super::law::Sensed;
use super::powers::{
    self, FIRST_CURRENT, FORMS, Machine, OuterSums, PowerForms, Readings, RecordIntegrals,
    currents, step_matrix,
};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_RAIL};
use crate::sim::car::vehicle::Absorber;
use crate::sim::error::SimError;
use crate::sim::numeric::dense::dots_side_by_side;
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::kernel::StepKernel;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::{BetweenRecord, Record};

/// The car stepped exactly for the combination of resistances its law holds.
#[derive(Debug)]
pub struct SwitchedStepper {
    controller: Controller,
    /// The levels each absorber's R_n takes (r_min, r_max; or the one value held).
    levels: Vec<f64>,
    /// Per combination (absorber j at level c_j, index Σ_j c_j·L^j): its exact steps and forms.
    combos: Vec<Combo>,
    ns: usize,
    machine: Machine,
    dt: f64,
}

#[derive(Debug)]
struct Combo {
    whole: StepKernel,
    half: StepKernel,
    /// The sensors' readings half a step after z, as columns over z (n × 8, one column of the
    /// eight per entry of z: absorber j's body at 2j, its bogie at 2j + 1), so that the eight
    /// readings are one pass over z.
    mid_sensors: Vec<f64>,
    forms: PowerForms,
    /// The floor accelerations between the samples.
    inside: Inside,
    resistance: [f64; 4],
}

impl SwitchedStepper {
    /// The stepper of `model` (the electromechanical car; its own R_n is not used) for steps
    /// of `dt`, its R_n each at one of `levels`, set by `controller`.
    pub fn new(
        model: &Model,
        dt: f64,
        controller: Controller,
        levels: Vec<f64>,
    ) -> Result<SwitchedStepper, SimError> {
        let ab = model.central.absorber.expect("the electromechanical car");
        let velocities = powers::velocity_rows(model);
        let readings = Readings::of(&velocities);
        let sensors: Vec<Vec<(usize, f64)>> = controller
            .sensor_rows()
            .iter()
            .map(|r| r.to_vec())
            .collect();
        let n = levels.len();
        let combos = (0..n.pow(4))
            .map(|c| {
                let resistance = std::array::from_fn(|j| levels[c / n.pow(j as u32) % n]);
                combo(model, dt, resistance, (&ab, &readings, &sensors))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SwitchedStepper {
            controller,
            levels,
            combos,
            ns: model.ss.n_states(),
            machine: Machine::from(&ab),
            dt,
        })
    }

    /// The combination of the resistances held.
    fn index(&self, resistance: &[f64; 4]) -> usize {
        let n = self.levels.len();
        resistance.iter().rev().fold(0, |c, r| {
            let level = self.levels.iter().position(|l| l == r);
            c * n + level.expect("a level of the law")
        })
    }
}

/// The exact steps, the mid-step sensors and the power forms of the car with `resistance`
/// held.
fn combo(
    model: &Model,
    dt: f64,
    resistance: [f64; 4],
    (ab, readings, sensors): (&Absorber, &Readings, &[Vec<(usize, f64)>]),
) -> Result<Combo, SimError> {
    let mut held = model.ss.clone();
    for (j, r) in resistance.iter().enumerate() {
        held.a[(FIRST_CURRENT + j, FIRST_CURRENT + j)] = -(ab.r_a + r) / ab.l_a;
    }
    let kernel = |h: f64| -> Result<StepKernel, SimError> {
        let disc = Discretization::new(&held, h)?;
        Ok(StepKernel::new(&disc.phi, &disc.gamma))
    };
    let m = step_matrix(&held);
    // One exponential for the instants inside a step and, squared up to it, its middle.
    let instants = between_instants(&m, dt)?;
    let quarter = &instants * &instants;
    let middle = &quarter * &quarter;
    debug_assert_eq!(PER_STEP, 8, "the middle of a step is its fourth instant");
    let mid_sensors = transposed(&powers::rows_of(&middle, sensors), 8);
    Ok(Combo {
        whole: kernel(dt)?,
        half: kernel(dt / 2.0)?,
        mid_sensors,
        forms: PowerForms::new(&m, dt, readings)?,
        inside: Inside::of(model, &instants),
        resistance,
    })
}

/// The `rows` × n matrix `m` (row-major) as n × `rows`, row-major.
fn transposed(m: &[f64], rows: usize) -> Vec<f64> {
    let n = m.len() / rows;
    (0..n * rows)
        .map(|k| m[(k % rows) * n + k / rows])
        .collect()
}

/// What a run adds up for the record's powers: per combination the outer products of its
/// whole steps and of its half steps in the record, and the half steps at the span's ends.
struct Tally {
    whole: Vec<OuterSums>,
    halves: Vec<OuterSums>,
    integrals: RecordIntegrals,
}

impl Tally {
    fn new(combos: usize) -> Tally {
        Tally {
            whole: vec![OuterSums::default(); combos],
            halves: vec![OuterSums::default(); combos],
            integrals: RecordIntegrals::default(),
        }
    }

    /// The step (or the half step, `half`) from z under combination c.
    fn add(&mut self, c: usize, z: &[f64], half: bool) {
        let sums = if half {
            &mut self.halves[c]
        } else {
            &mut self.whole[c]
        };
        sums.add(z);
    }

    /// Half of a whole step from z under `combo`, its first half or its second.
    fn add_part(&mut self, combo: &Combo, z: &[f64], first: bool) {
        let values = combo.forms.over_half(z, first);
        self.add_values(combo, &values);
    }

    fn add_values(&mut self, combo: &Combo, values: &[f64; FORMS]) {
        let t = &mut self.integrals;
        for j in 0..4 {
            t.i2[j] += values[j];
            t.iw[j] += values[4 + j];
            t.load[j] += combo.resistance[j] * values[j];
        }
    }

    /// The span ends half a step after the last sample z, under `combo`, before any instant
    /// there.
    fn end(&mut self, combo: &Combo, z: &[f64]) {
        self.add_part(combo, z, true);
        self.integrals.currents_end = combo.forms.currents_at_half(z);
    }

    /// The integrals over the span, the outer products contracted with their forms.
    fn finish(mut self, combos: &[Combo]) -> RecordIntegrals {
        let (mut whole, mut halves) = (
            std::mem::take(&mut self.whole),
            std::mem::take(&mut self.halves),
        );
        for (c, combo) in combos.iter().enumerate() {
            if !whole[c].is_empty() {
                self.add_values(combo, &combo.forms.over(&whole[c].packed()));
            }
            if !halves[c].is_empty() {
                self.add_values(combo, &combo.forms.over_halves(&halves[c].packed()));
            }
        }
        self.integrals
    }
}

/// What a step did: one exact step, or two halves around a switch in its middle (the state
/// there, with the rails' then, kept in the caller's buffer).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Stepped {
    Whole,
    Split,
}

impl SwitchedStepper {
    /// The step from z = [x_k; u_k] (x_{k+1} into z), with the law acting in its middle when
    /// an instant falls there: one exact step when the resistances stay, two halves when they
    /// change. `c` is the combination held, updated.
    fn step(
        &self,
        (z, at_mid): (&mut [f64], &mut [f64]),
        c: &mut usize,
        mid: bool,
        state: &mut ControllerState,
    ) -> Stepped {
        let ns = self.ns;
        if !mid {
            self.combos[*c].whole.step(z);
            return Stepped::Whole;
        }
        let combo = &self.combos[*c];
        let sensed: [f64; 8] = dots_side_by_side(&combo.mid_sensors, z);
        let reading: [Sensed; 4] = std::array::from_fn(|j| Sensed {
            v_body: sensed[2 * j],
            v_bogie: sensed[2 * j + 1],
        });
        self.controller.read(reading, Since::HalfStep, state);
        if !self.controller.act(state) {
            combo.whole.step(z);
            return Stepped::Whole;
        }
        let u: [f64; N_INPUT] = z[ns..].try_into().expect("the step's inputs");
        combo.half.step(z);
        for w in 0..N_RAIL {
            z[ns + w] = u[w] + self.dt / 2.0 * u[N_RAIL + w];
            z[ns + N_RAIL + w] = u[N_RAIL + w];
        }
        at_mid.copy_from_slice(z);
        *c = self.index(&state.resistance);
        self.combos[*c].half.step(z);
        Stepped::Split
    }
}

impl Stepper for SwitchedStepper {
    fn name(&self) -> &'static str {
        "switched"
    }

    fn n_states(&self) -> usize {
        self.ns
    }

    fn output_rows(&self, model: &Model) -> DMatrix<f64> {
        model.ss.c.clone()
    }

    fn keeps(&self) -> Keeps {
        Keeps {
            resistances: true,
            between: PER_STEP,
            ..Keeps::default()
        }
    }

    /// Steps by the combination the controller holds, the record told the resistances of
    /// each sample and, at the end, the powers over the span the samples stand for.
    fn run(
        &self,
        start: &[f64],
        rails: &RailSamples,
        window: Window,
        cancel: &Cancel,
        record: &mut Record<'_>,
    ) -> Result<(), SimError> {
        let ns = self.ns;
        let inputs = rails.inputs();
        let mut z = vec![0.0; ns + N_INPUT];
        z[..ns].copy_from_slice(start);
        let mut state = self.controller.start(start);
        let mut c = self.index(&state.resistance);
        let mut since = Since::Step;
        let mut tally = Tally::new(self.combos.len());
        let before_span = window.first.checked_sub(1);
        let (mut zk, mut at_mid) = (vec![0.0; z.len()], vec![0.0; z.len()]);
        window.each_step(cancel, |k, last| {
            if k > 0 {
                self.controller.read_state(&z[..ns], since, &mut state);
            }
            let instant = self.controller.instant(k);
            if instant == Some(Instant::AtSample) && self.controller.act(&mut state) {
                c = self.index(&state.resistance);
            }
            inputs.step_into(k, &mut z[ns..]);
            let at = window.index(k);
            if let Some(at) = at {
                record.control.hold(at, &state.resistance);
                record.sample(at, State::whole(&z[..ns]), &z[ns..]);
                if at == 0 && before_span.is_none() {
                    tally.integrals.currents_start = currents(&z);
                }
            }
            if last {
                return tally.end(&self.combos[c], &z);
            }
            let counted = at.is_some() || Some(k) == before_span;
            let from = c;
            if counted {
                zk.copy_from_slice(&z);
            }
            let mid = instant == Some(Instant::MidStep);
            let stepped = self.step((&mut z, &mut at_mid), &mut c, mid, &mut state);
            since = if mid { Since::HalfStep } else { Since::Step };
            if counted {
                let parts = (from, &zk[..], &at_mid[..]);
                self.count(&mut tally, (k, before_span), parts, (c, stepped));
                if let Some(at) = at.filter(|_| record.between.wanted()) {
                    self.between(&mut record.between, at, parts, (c, stepped));
                }
            }
        })?;
        let span_s = powers::span_s(window, self.dt);
        *record.control.powers = Some(tally.finish(&self.combos).powers(self.machine, span_s));
        Ok(())
    }
}

impl SwitchedStepper {
    /// The floor accelerations inside the step from sample `at` (from z_k under `from`,
    /// through `mid` if it split, ending under `to`) into the record.
    fn between(
        &self,
        between: &mut BetweenRecord,
        at: usize,
        (from, zk, mid): (usize, &[f64], &[f64]),
        (to, stepped): (usize, Stepped),
    ) {
        debug_assert_eq!(between.per_step, PER_STEP);
        let half = PER_STEP / 2;
        if stepped == Stepped::Whole {
            let values = self.combos[from].inside.first::<WHOLE>(zk);
            return between.put(at, 1..PER_STEP, (&values, 0));
        }
        let before = self.combos[from].inside.first::<HALF>(zk);
        between.put(at, 1..half, (&before, 0));
        let after = self.combos[to].inside.first::<HALF>(mid);
        between.put(at, half..PER_STEP, (&after, half));
    }

    /// What step k (from z_k under combination `from`, through `mid` if it split, ending under
    /// `to`) adds to the record's powers: the whole step, its halves, or, before the span, its
    /// second half only.
    fn count(
        &self,
        tally: &mut Tally,
        (k, before_span): (usize, Option<usize>),
        (from, zk, mid): (usize, &[f64], &[f64]),
        (to, stepped): (usize, Stepped),
    ) {
        let entering = Some(k) == before_span;
        match stepped {
            Stepped::Whole if entering => {
                tally.add_part(&self.combos[from], zk, false);
                tally.integrals.currents_start = self.combos[from].forms.currents_at_half(zk);
            }
            Stepped::Whole => tally.add(from, zk, false),
            Stepped::Split => {
                if entering {
                    tally.integrals.currents_start = currents(mid);
                } else {
                    tally.add(from, zk, true);
                }
                tally.add(to, mid, true);
            }
        }
    }
}
