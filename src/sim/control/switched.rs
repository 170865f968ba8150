//! The controlled car whose law sets each R_n to one of a few levels (docs/control.md §1):
//! `skyhook-on-off` (r_min or r_max) and `constant` (one value). Between two control instants
//! the car is linear with constant coefficients, so it is stepped by the exact step of the
//! combination of resistances held, x_{k+1} = Φ_c·x_k + Γ_c·u_k, one cached per combination
//! (16 for an on-off law). Its powers are the exact integrals of the step's motion (the forms
//! of [`super::powers`] of each combination).

use nalgebra::DMatrix;

use super::clock::{Controller, ControllerState};
use super::powers::{self, Machine, PowerForms, Readings, RecordIntegrals};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, StateSpace};
use crate::sim::error::SimError;
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::kernel::StepKernel;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::Record;

/// The car stepped exactly for the combination of resistances its law holds.
#[derive(Debug)]
pub struct SwitchedStepper {
    controller: Controller,
    /// The levels each absorber's R_n takes (r_min, r_max; or the one value held).
    levels: Vec<f64>,
    /// Per combination (absorber j at level c_j, index Σ_j c_j·L^j): its exact step and forms.
    combos: Vec<Combo>,
    ns: usize,
    machine: Machine,
    dt: f64,
}

#[derive(Debug)]
struct Combo {
    kernel: StepKernel,
    forms: PowerForms,
    resistance: [f64; 4],
}

/// The index of the first current state.
const FIRST_CURRENT: usize = 2 * N_DOF;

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
        let velocities: Vec<Vec<(usize, f64)>> = model
            .central_rows
            .iter()
            .map(|r| {
                (0..N_DOF)
                    .filter(|&i| r[i] != 0.0)
                    .map(|i| (N_DOF + i, r[i]))
                    .collect()
            })
            .collect();
        let readings = Readings {
            current: std::array::from_fn(|j| FIRST_CURRENT + j),
            velocity: std::array::from_fn(|j| velocities[j].as_slice()),
        };
        let n_levels = levels.len();
        let combos = (0..n_levels.pow(4))
            .map(|c| {
                let resistance =
                    std::array::from_fn(|j| levels[c / n_levels.pow(j as u32) % n_levels]);
                combo(&model.ss, dt, resistance, (&ab, &readings))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SwitchedStepper {
            controller,
            levels,
            combos,
            ns: model.ss.n_states(),
            machine: Machine {
                k_e: ab.k_e,
                r_a: ab.r_a,
                l_a: ab.l_a,
            },
            dt,
        })
    }

    /// The combination of the resistances held.
    fn index(&self, resistance: &[f64; 4]) -> usize {
        let n = self.levels.len();
        resistance.iter().rev().fold(0, |c, r| {
            let level = self
                .levels
                .iter()
                .position(|l| l == r)
                .expect("a level of the law");
            c * n + level
        })
    }
}

/// The exact step and the power forms of the car with `resistance` held.
fn combo(
    ss: &StateSpace,
    dt: f64,
    resistance: [f64; 4],
    (ab, readings): (&crate::sim::car::vehicle::Absorber, &Readings),
) -> Result<Combo, SimError> {
    let mut held = ss.clone();
    for (j, r) in resistance.iter().enumerate() {
        held.a[(FIRST_CURRENT + j, FIRST_CURRENT + j)] = -(ab.r_a + r) / ab.l_a;
    }
    let disc = Discretization::new(&held, dt)?;
    let forms = PowerForms::new(&step_matrix(&held), dt, readings)?;
    Ok(Combo {
        kernel: StepKernel::new(&disc.phi, &disc.gamma),
        forms,
        resistance,
    })
}

/// M of ż = M·z over a step, z = [x; η; δ]: the rails a line (η̇ = δ, δ̇ = 0).
fn step_matrix(ss: &StateSpace) -> DMatrix<f64> {
    let (ns, nr) = (ss.n_states(), ss.b_eta.ncols());
    let mut m = DMatrix::zeros(ns + 2 * nr, ns + 2 * nr);
    m.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
    m.view_mut((0, ns), (ns, nr)).copy_from(&ss.b_eta);
    m.view_mut((0, ns + nr), (ns, nr)).copy_from(&ss.b_deta);
    for r in 0..nr {
        m[(ns + r, ns + nr + r)] = 1.0;
    }
    m
}

/// What a run adds up for the record's powers: per combination the outer products of its
/// steps in the record, and the half steps at the span's two ends.
struct Tally {
    sums: Vec<Vec<f64>>,
    integrals: RecordIntegrals,
}

impl Tally {
    fn new(combos: usize) -> Tally {
        Tally {
            sums: vec![Vec::new(); combos],
            integrals: RecordIntegrals::default(),
        }
    }

    /// The step from z under combination c, whole.
    fn add_step(&mut self, c: usize, z: &[f64]) {
        let sums = &mut self.sums[c];
        if sums.is_empty() {
            sums.resize(powers::packed_len(z.len()), 0.0);
        }
        powers::add_outer(sums, z);
    }

    /// Half of the step from z under `combo`: the first half, or the second.
    fn add_half(&mut self, combo: &Combo, z: &[f64], first: bool) {
        let values = combo.forms.over_half(z, first);
        self.add(combo, &values);
    }

    fn add(&mut self, combo: &Combo, values: &[f64; 8]) {
        let t = &mut self.integrals;
        for j in 0..4 {
            t.i2[j] += values[j];
            t.iw[j] += values[4 + j];
            t.load[j] += combo.resistance[j] * values[j];
        }
    }

    /// The integrals over the span, the whole steps contracted with their forms.
    fn finish(mut self, combos: &[Combo]) -> RecordIntegrals {
        for (c, sums) in std::mem::take(&mut self.sums).iter().enumerate() {
            if !sums.is_empty() {
                let values = combos[c].forms.over(sums);
                self.add(&combos[c], &values);
            }
        }
        self.integrals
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
        let mut state: ControllerState = self.controller.start(start);
        let mut c = 0;
        let mut tally = Tally::new(self.combos.len());
        let before_span = window.first.checked_sub(1);
        window.each_step(cancel, |k, last| {
            // Sample 0 is an instant: the law sets every R_n there.
            if self.controller.sample(k, &z[..ns], &mut state) || k == 0 {
                c = self.index(&state.resistance);
            }
            inputs.step_into(k, &mut z[ns..]);
            let combo = &self.combos[c];
            let at = window.index(k);
            if let Some(at) = at {
                record.control.hold(at, &state.resistance);
                record.sample(at, State::whole(&z[..ns]), &z[ns..]);
                if at == 0 && before_span.is_none() {
                    tally.integrals.currents_start = std::array::from_fn(|j| z[FIRST_CURRENT + j]);
                }
            }
            if Some(k) == before_span {
                tally.add_half(combo, &z, false);
                tally.integrals.currents_start = combo.forms.currents_at_half(&z);
            } else if last {
                tally.add_half(combo, &z, true);
                tally.integrals.currents_end = combo.forms.currents_at_half(&z);
                return;
            } else if at.is_some() {
                tally.add_step(c, &z);
            }
            combo.kernel.step(&mut z);
        })?;
        let integrals = tally.finish(&self.combos);
        let span = window.count as f64 - if before_span.is_none() { 0.5 } else { 0.0 };
        *record.control.powers = Some(integrals.powers(self.machine, span * self.dt));
        Ok(())
    }
}
