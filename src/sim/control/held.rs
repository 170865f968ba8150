//! The controlled car of a continuous law (`skyhook`, `groundhook`, `hybrid`; docs/control.md
//! §1): R_n,j set at each control instant and held until the next, the circuit stepped by
//! the collocated-voltage step of [`super::held_step`] over each time step, or over each half
//! of the step an instant falls in the middle of. Unlike the levels of an on-off law, a
//! continuous law's R_n takes any value, so no exact step can be cached for it: the voltage
//! −ΔR·i/L_a is a line over the step, collocated at h/3 and h (Radau IIA, L-stable in ΔR),
//! and the scheme converges to the circuit with R_n held as dt shrinks within a fixed control
//! period (docs/control.md §4 gives the measured figures). The powers are the exact integrals
//! of the scheme's own motion over the steps: over a step it is ż = M·z with
//! z = [x; η; δ; v; g].

use nalgebra::{DMatrix, Vector4};

use super::between::{HALF, Inside, PER_STEP, WHOLE};
use super::clock::{Controller, ControllerState, Instant, Since};
use super::held_step::{Collocation, Factored, Line, Reference, add_columns, line_matrix};
use super::powers::{
    self, FIRST_CURRENT, FORMS, Machine, OuterSums, PowerForms, Readings, RecordIntegrals, currents,
};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_RAIL, StateSpace};
use crate::sim::error::{InputError, SimError};
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::{AbsorberPowers, BetweenRecord, Record};

/// The whole car's step with the four load resistances set by a continuous law.
#[derive(Debug)]
pub struct HeldStepper {
    /// The collocated-voltage step over a time step and over half of one.
    whole: HeldStep,
    half: HeldStep,
    ns: usize,
    forms: PowerForms,
    /// The floor accelerations between the samples.
    inside: Inside,
    controller: Controller,
    machine: Machine,
    r_min: f64,
    dt: f64,
}

/// The step of one length h: the car at R_ref, the collocation of the voltage's line and
/// its columns Γ_v.
#[derive(Debug)]
struct HeldStep {
    reference: Reference,
    collocation: Collocation,
    /// Γ_v's columns in the reference's buffer (its coordinates, 0 on its inputs).
    gamma_v_buffer: Vec<f64>,
}

impl HeldStep {
    fn new(ss: &StateSpace, h: f64, l_a: f64) -> Result<HeldStep, SimError> {
        let reference = Reference::new(ss, h)?;
        let collocation = Collocation::new(ss, h, (FIRST_CURRENT, l_a))?;
        Ok(HeldStep {
            gamma_v_buffer: reference.columns_of(&collocation.gamma_v),
            reference,
            collocation,
        })
    }

    /// x ← the state after the step from z = [x_k; u_k] with inputs u and the resistances'
    /// excess over R_ref `extra` held (`buffer` the reference step's, holding x_k; `factored`
    /// the collocation's last factors at this length); the line of v it took.
    fn step(
        &self,
        (z, x, u): (&[f64], &mut [f64], &[f64; N_INPUT]),
        buffer: &mut [f64],
        (extra, factored): (&Vector4<f64>, &mut Factored),
    ) -> Line {
        self.reference.step(u, buffer, x);
        let line = self.collocation.line((z, x), extra, factored);
        add_columns(x, self.collocation.gamma_v.as_slice(), &line);
        // The same Γ_v·[v₀; g] in the reference's own coordinates (a reload of x cost 7 % of
        // a run).
        add_columns(buffer, &self.gamma_v_buffer, &line);
        line
    }
}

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
        let velocities = powers::velocity_rows(model);
        let readings = Readings::of(&velocities);
        let m = line_matrix(ss, FIRST_CURRENT);
        Ok(HeldStepper {
            whole: HeldStep::new(ss, dt, ab.l_a)?,
            half: HeldStep::new(ss, dt / 2.0, ab.l_a)?,
            ns: ss.n_states(),
            forms: PowerForms::new(&m, dt, &readings.with_voltage(ss.n_states() + N_INPUT))?,
            inside: Inside::new(model, &m, dt)?,
            r_min: controller.bounds.r_min,
            controller,
            machine: Machine::from(&ab),
            dt,
        })
    }
}

/// The run's state: the car's, the reference step's buffer, the controller's, and what the
/// record's powers add up.
struct Run {
    x: Vec<f64>,
    buffer: Vec<f64>,
    state: ControllerState,
    /// z = [x_k; u_k; v₀; g] of the (half) step just taken.
    z: Vec<f64>,
    whole: OuterSums,
    halves: OuterSums,
    /// ∫i_j·v_j dt: −L_a times it is the load's part above r_min.
    iv: [f64; 4],
    /// The collocation's factors of the whole step and of the half step.
    factored: [Factored; 2],
    integrals: RecordIntegrals,
}

impl Run {
    /// The [`FORMS`] of a part of the span added up.
    fn add(&mut self, values: &[f64; FORMS]) {
        for j in 0..4 {
            self.integrals.i2[j] += values[j];
            self.integrals.iw[j] += values[4 + j];
            self.iv[j] += values[8 + j];
        }
    }
}

/// Which part of the record's span a (half) step is.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// Not in the span (the warm-up).
    Outside,
    /// Inside it, whole.
    Inside,
    /// Only its second half is (the step before the record's first sample).
    SecondHalf,
    /// Only its first half is (the step from the record's last sample).
    FirstHalf,
}

impl HeldStepper {
    /// One step of length `whole` (or half) from the run's x with inputs u, the resistances
    /// held, the powers it adds counted by `part`.
    fn advance(&self, run: &mut Run, u: &[f64; N_INPUT], half: bool, part: Part) {
        let ns = self.ns;
        let step = if half { &self.half } else { &self.whole };
        run.z[..ns].copy_from_slice(&run.x);
        run.z[ns..ns + N_INPUT].copy_from_slice(u);
        let extra = Vector4::from_fn(|j, _| run.state.resistance[j] - self.r_min);
        let (mut x_copy, mut buffer_copy);
        let (x, buffer) = if part == Part::FirstHalf {
            // The step from the last sample is taken on copies: half of it is the span's.
            (x_copy, buffer_copy) = (run.x.clone(), run.buffer.clone());
            (&mut x_copy, &mut buffer_copy)
        } else {
            (&mut run.x, &mut run.buffer)
        };
        let factored = &mut run.factored[usize::from(half)];
        let line = step.step((&run.z, x, u), buffer, (&extra, factored));
        if part == Part::Outside {
            return;
        }
        run.z[ns + N_INPUT..].copy_from_slice(line.as_slice());
        match part {
            Part::FirstHalf | Part::SecondHalf if !half => {
                let values = self.forms.over_half(&run.z, part == Part::FirstHalf);
                run.add(&values);
            }
            _ if half => run.halves.add(&run.z),
            _ => run.whole.add(&run.z),
        }
        match part {
            Part::SecondHalf if !half => {
                run.integrals.currents_start = self.forms.currents_at_half(&run.z)
            }
            Part::FirstHalf => run.integrals.currents_end = self.forms.currents_at_half(&run.z),
            _ => {}
        }
    }

    /// The step from sample k: whole, or two halves around an instant in its middle (the
    /// sensors read there, the law acting), each counted as `part` says; the floor
    /// accelerations inside it into `between` (with the record's index of sample k).
    fn step_from(
        &self,
        run: &mut Run,
        (u, mid, part): (&[f64; N_INPUT], bool, Part),
        mut between: Option<(&mut BetweenRecord, usize)>,
    ) -> Since {
        let half = PER_STEP / 2;
        let mut put = |run: &Run, instants: std::ops::Range<usize>, first: usize| {
            if let Some((record, at)) = between.as_mut() {
                if instants.end - first > PER_STEP / 2 {
                    record.put(*at, instants, (&self.inside.first::<WHOLE>(&run.z), first));
                } else {
                    record.put(*at, instants, (&self.inside.first::<HALF>(&run.z), first));
                }
            }
        };
        if !mid {
            self.advance(run, u, false, part);
            put(run, 1..PER_STEP, 0);
            return Since::Step;
        }
        let first = match part {
            Part::SecondHalf => Part::Outside,
            other => other,
        };
        self.advance(run, u, true, first);
        put(run, 1..half, 0);
        if part == Part::FirstHalf {
            return Since::Step;
        }
        if part == Part::SecondHalf {
            run.integrals.currents_start = currents(&run.x);
        }
        self.controller
            .read_state(&run.x, Since::HalfStep, &mut run.state);
        self.controller.act(&mut run.state);
        let mut u_mid = *u;
        for w in 0..N_RAIL {
            u_mid[w] += self.dt / 2.0 * u[N_RAIL + w];
        }
        let second = if part == Part::SecondHalf {
            Part::Inside
        } else {
            part
        };
        self.advance(run, &u_mid, true, second);
        put(run, half..PER_STEP, half);
        Since::HalfStep
    }
}

impl Stepper for HeldStepper {
    fn name(&self) -> &'static str {
        "collocated-voltage"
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
        let inputs = rails.inputs();
        let mut u = [0.0; N_INPUT];
        let mut run = self.start(start);
        let before_span = window.first.checked_sub(1);
        let mut since = Since::Step;
        window.each_step(cancel, |k, last| {
            if k > 0 {
                self.controller.read_state(&run.x, since, &mut run.state);
            }
            let instant = self.controller.instant(k);
            if instant == Some(Instant::AtSample) {
                self.controller.act(&mut run.state);
            }
            inputs.step_into(k, &mut u);
            let at = window.index(k);
            if let Some(at) = at {
                record.control.hold(at, &run.state.resistance);
                record.sample(at, State::whole(&run.x), &u);
                if at == 0 && before_span.is_none() {
                    run.integrals.currents_start = currents(&run.x);
                }
            }
            let part = match (at, last) {
                (Some(_), true) => Part::FirstHalf,
                (Some(_), false) => Part::Inside,
                (None, _) if Some(k) == before_span => Part::SecondHalf,
                (None, _) => Part::Outside,
            };
            let between = match at {
                Some(at) if !last && record.between.wanted() => Some((&mut record.between, at)),
                _ => None,
            };
            let mid = instant == Some(Instant::MidStep);
            since = self.step_from(&mut run, (&u, mid, part), between);
        })?;
        *record.control.powers = Some(self.powers(&mut run, window));
        Ok(())
    }
}

impl HeldStepper {
    /// A run from the physical state `start`, nothing added up yet.
    fn start(&self, start: &[f64]) -> Run {
        let n = self.forms.n();
        let mut run = Run {
            x: start.to_vec(),
            buffer: vec![0.0; self.whole.reference.buffer_len()],
            state: self.controller.start(start),
            z: vec![0.0; n],
            whole: OuterSums::default(),
            halves: OuterSums::default(),
            iv: [0.0; 4],
            factored: Default::default(),
            integrals: RecordIntegrals::default(),
        };
        self.whole.reference.load(&run.x, &mut run.buffer);
        run
    }

    /// The record's powers from what the run added up, over the span its samples stand for.
    fn powers(&self, run: &mut Run, window: Window) -> AbsorberPowers {
        let whole = self.forms.over(&run.whole.packed());
        run.add(&whole);
        let halves = self.forms.over_halves(&run.halves.packed());
        run.add(&halves);
        let mut integrals = run.integrals;
        for j in 0..4 {
            integrals.load[j] = self.r_min * integrals.i2[j] - self.machine.l_a * run.iv[j];
        }
        integrals.powers(self.machine, powers::span_s(window, self.dt))
    }
}
