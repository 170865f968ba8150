//! The controlled car of a continuous law (`skyhook`, `groundhook`, `hybrid`; docs/control.md
//! §1): R_n,j set at each control instant and held until the next, the circuit stepped by
//! the held-voltage step of [`super::held_step`] at every time step. Unlike the levels of an
//! on-off law, a continuous law's R_n takes any value, so no exact step can be cached for it:
//! the held voltage ΔR_k·i_{k+1} is the implicit (L-stable) part of the step, and the scheme
//! converges to the circuit with R_n held as dt shrinks within a fixed control period
//! (docs/control.md §4 gives the measured figures). The powers are the exact integrals of the
//! scheme's own motion over the steps: over a step it is ż = M·z with z = [x; η; δ; v].

use nalgebra::{DMatrix, Matrix4, Vector4};

use super::clock::Controller;
use super::held_step::{CurrentIntegral, Held, Reference, add_columns, held_input};
use super::powers::{self, Machine, PowerForms, Readings, RecordIntegrals};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, StateSpace};
use crate::sim::error::{InputError, SimError};
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::Record;

/// The whole car's step with the four load resistances set by a continuous law.
#[derive(Debug)]
pub struct HeldStepper {
    reference: Reference,
    /// Γ_E's columns in the reference's buffer (its coordinates, 0 on its inputs).
    gamma_e_buffer: Vec<f64>,
    ns: usize,
    /// Γ_E: ns × 4, column j the response of the state to a unit v_j held over the step.
    gamma_e: DMatrix<f64>,
    /// Γ_E's rows of the currents, over L_a: the 4 × 4 of the implicit solve.
    coupling: Matrix4<f64>,
    /// ∫ i_j dt over a step and over its first half, as rows over [x_k; u_k] and over v.
    current_integral: [CurrentIntegral; 2],
    forms: PowerForms,
    controller: Controller,
    machine: Machine,
    r_min: f64,
    dt: f64,
}

const FIRST_CURRENT: usize = 2 * N_DOF;

impl HeldStepper {
    /// The stepper of `model` (assembled with R_n = r_min: its A is A_ref) for steps of `dt`.
    pub fn new(model: &Model, dt: f64, controller: Controller) -> Result<HeldStepper, SimError> {
        let ss = &model.ss;
        let ab = model
            .central
            .absorber
            .filter(|_| ss.n_current == 4)
            .ok_or_else(|| {
                InputError::new(
                    "control_laws",
                    "a controlled variant needs absorbers with L_a > 0",
                )
            })?;
        debug_assert_eq!(
            ab.r_n, controller.bounds.r_min,
            "the model is assembled at R_ref = r_min"
        );
        let reference = Reference::new(ss, dt)?;
        let (gamma_e, whole) = held_input(ss, dt, FIRST_CURRENT)?;
        let (_, half) = held_input(ss, dt / 2.0, FIRST_CURRENT)?;
        let coupling = Matrix4::from_fn(|r, c| gamma_e[(FIRST_CURRENT + r, c)] / ab.l_a);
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
        let forms = PowerForms::new(&held_matrix(ss), dt, &readings)?;
        Ok(HeldStepper {
            gamma_e_buffer: reference.columns_of(&gamma_e),
            reference,
            ns: ss.n_states(),
            gamma_e,
            coupling,
            current_integral: [whole, half],
            forms,
            r_min: controller.bounds.r_min,
            controller,
            machine: Machine {
                k_e: ab.k_e,
                r_a: ab.r_a,
                l_a: ab.l_a,
            },
            dt,
        })
    }

    /// ∫ i_j dt over the step (`part` 0) or its first half (1) from z = [x_k; u_k; v].
    fn current_integral(&self, part: usize, z: &[f64]) -> Vector4<f64> {
        let (over_state, over_v) = &self.current_integral[part];
        let (state, v) = z.split_at(self.ns + N_INPUT);
        let mut sum = over_v * Vector4::from_column_slice(v);
        for (column, &value) in over_state.as_slice().chunks_exact(4).zip(state) {
            for (s, &g) in sum.iter_mut().zip(column) {
                *s += g * value;
            }
        }
        sum
    }

    /// x ← the state after one step from x with inputs u and the resistances held (`buffer`
    /// the reference step's, holding x); the v it held.
    fn step(
        &self,
        (x, u): (&mut [f64], &[f64; N_INPUT]),
        buffer: &mut [f64],
        resistance: &[f64; 4],
    ) -> Vector4<f64> {
        self.reference.step(u, buffer, x);
        let extra = Vector4::from_fn(|j, _| resistance[j] - self.r_min);
        let held = Held {
            gamma_e: &self.gamma_e,
            coupling: &self.coupling,
            first_current: FIRST_CURRENT,
            l_a: self.machine.l_a,
        };
        let v = held.apply(x, &extra);
        // The same Γ_E·v in the reference's own coordinates (a reload of x cost 7 % of a run).
        add_columns(buffer, &self.gamma_e_buffer, &v);
        v
    }
}

/// M of the held-voltage step, ż = M·z over z = [x; η; δ; v]: the rails a line and v held, on
/// the rows of the currents.
fn held_matrix(ss: &StateSpace) -> DMatrix<f64> {
    let (ns, nr) = (ss.n_states(), ss.b_eta.ncols());
    let n = ns + 2 * nr + 4;
    let mut m = DMatrix::zeros(n, n);
    m.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
    m.view_mut((0, ns), (ns, nr)).copy_from(&ss.b_eta);
    m.view_mut((0, ns + nr), (ns, nr)).copy_from(&ss.b_deta);
    for r in 0..nr {
        m[(ns + r, ns + nr + r)] = 1.0;
    }
    for j in 0..4 {
        m[(FIRST_CURRENT + j, ns + 2 * nr + j)] = 1.0;
    }
    m
}

/// What a run adds up for the record's powers: the outer products of its whole steps, the
/// held part of the loads, and the half steps at the span's ends.
struct Tally {
    sums: Vec<f64>,
    /// Σ ΔR_j·i_{j,k+1}·∫i_j dt: the load's part above r_min (its voltage held over a step).
    held: [f64; 4],
    integrals: RecordIntegrals,
}

impl Tally {
    fn add(&mut self, values: &[f64; 8]) {
        for j in 0..4 {
            self.integrals.i2[j] += values[j];
            self.integrals.iw[j] += values[4 + j];
        }
    }

    fn add_held(&mut self, extra: &[f64; 4], i_next: &[f64], integral: &Vector4<f64>) {
        for j in 0..4 {
            self.held[j] += extra[j] * i_next[j] * integral[j];
        }
    }
}

impl Stepper for HeldStepper {
    fn name(&self) -> &'static str {
        "held-voltage"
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

    /// Advances as the passive car's step does, the record told the resistances of each
    /// sample and, at the end, the powers over the span its samples stand for.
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
        let mut x = start.to_vec();
        let mut u = [0.0; N_INPUT];
        let mut buffer = vec![0.0; self.reference.buffer_len()];
        self.reference.load(&x, &mut buffer);
        let mut state = self.controller.start(start);
        let mut z = vec![0.0; self.forms.n()];
        let mut tally = Tally {
            sums: vec![0.0; powers::packed_len(self.forms.n())],
            held: [0.0; 4],
            integrals: RecordIntegrals::default(),
        };
        let before_span = window.first.checked_sub(1);
        window.each_step(cancel, |k, last| {
            self.controller.sample(k, &x, &mut state);
            inputs.step_into(k, &mut u);
            let at = window.index(k);
            if let Some(at) = at {
                record.control.hold(at, &state.resistance);
                record.sample(at, State::whole(&x), &u);
                if at == 0 && before_span.is_none() {
                    tally.integrals.currents_start = std::array::from_fn(|j| x[FIRST_CURRENT + j]);
                }
            }
            let counted = at.is_some() || Some(k) == before_span;
            z[..ns].copy_from_slice(&x);
            z[ns..ns + N_INPUT].copy_from_slice(&u);
            let extra = state.resistance.map(|r| r - self.r_min);
            // The step after the last sample is solved on copies: half of it is the span's.
            let (mut x_copy, mut buffer_copy);
            let (x_next, buffer_next) = if last {
                (x_copy, buffer_copy) = (x.clone(), buffer.clone());
                (&mut x_copy, &mut buffer_copy)
            } else {
                (&mut x, &mut buffer)
            };
            let v = self.step((x_next, &u), buffer_next, &state.resistance);
            if !counted {
                return;
            }
            z[ns + N_INPUT..].copy_from_slice(v.as_slice());
            let i_next = &x_next[FIRST_CURRENT..FIRST_CURRENT + 4];
            let (whole, half) = (self.current_integral(0, &z), self.current_integral(1, &z));
            if Some(k) == before_span {
                tally.add(&self.forms.over_half(&z, false));
                tally.add_held(&extra, i_next, &(whole - half));
                tally.integrals.currents_start = self.forms.currents_at_half(&z);
            } else if last {
                tally.add(&self.forms.over_half(&z, true));
                tally.add_held(&extra, i_next, &half);
                tally.integrals.currents_end = self.forms.currents_at_half(&z);
            } else {
                powers::add_outer(&mut tally.sums, &z);
                tally.add_held(&extra, i_next, &whole);
            }
        })?;
        let whole = self.forms.over(&tally.sums);
        tally.add(&whole);
        let mut integrals = tally.integrals;
        integrals.load = std::array::from_fn(|j| self.r_min * integrals.i2[j] + tally.held[j]);
        let span = window.count as f64 - if before_span.is_none() { 0.5 } else { 0.0 };
        *record.control.powers = Some(integrals.powers(self.machine, span * self.dt));
        Ok(())
    }
}
