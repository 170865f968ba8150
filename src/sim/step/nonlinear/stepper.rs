//! The step of the nonlinear car (docs/nonlinear.md §2): the linear car's exact step with the
//! elements' deviation forces, and the current limit's correction, held over the step and
//! solved implicitly.
//!
//! With the deviation forces w̄ (one per element, along its kinematic row r_e: generalized
//! force r_e·w̄_e) and the current corrections v (on the rows of the four currents, as the
//! controlled step's, docs/control.md §1) held over a step,
//! x_{k+1} = Φ·x_k + Γ·u_k + Γ_H·[w̄; v], Γ_H = ∫₀^h e^{A·s} ds·B_H by the same augmented
//! exponential. w̄_e is the discrete gradient of the element's potential between its
//! coordinate at k and at k+1 ([`ElementLaw::held`]), so the step solves, by Newton on the few
//! coordinates y = R·x_{k+1} of the engaged elements, y = y_free + G·[w̄; v] with
//! G = R·Γ_H; a current past its limit is held at the limit (v solved for), the others have
//! v = 0. An element whose deviation is nil over the step (a wheel on the rail of a linear
//! contact, an open stop) takes no part: with nothing engaged the step is the linear one.

use nalgebra::{DMatrix, DVector};

mod pieces;
mod within;

use super::contact::Spacing;
use super::laws::ElementLaw;
use super::series::ElementSeries;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, N_RAIL, StateSpace};
use crate::sim::error::SimError;
use crate::sim::numeric::newton::{NewtonFailure, NewtonWork, newton};
use crate::sim::step::contract::{Keeps, N_INPUT, State, Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::kernel::StepKernel;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::record::Record;
use pieces::{Spare, rails_at};
use within::{engaged_share, lift_within};

/// What an element is, for what a run reports of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The contact of wheel w (1L, 1R, …, 4R).
    Wheel(usize),
    /// The bump stop of central set j (1L, 1R, 2L, 2R).
    CentralStop(usize),
    /// The bump stop of axle-box set j (1L, …, 4R).
    PrimaryStop(usize),
}

/// One nonlinear element: its coordinate s = r·q − η (η the rail under a wheel), its law.
#[derive(Clone, Debug)]
pub struct Element {
    /// The kinematic row over q, as (coordinate, coefficient).
    pub row: Vec<(usize, f64)>,
    /// The rail under a wheel, as its index in η.
    pub rail: Option<usize>,
    pub law: ElementLaw,
    pub group: Group,
}

impl Element {
    fn at(&self, x: &[f64], eta: &[f64]) -> f64 {
        let q: f64 = self.row.iter().map(|&(i, c)| c * x[i]).sum();
        q - self.rail.map_or(0.0, |w| eta[w])
    }

    /// ṡ from the velocities of x (they follow the coordinates) and the rails' slopes.
    fn rate(&self, x: &[f64], slopes: &[f64]) -> f64 {
        let v: f64 = self.row.iter().map(|&(i, c)| c * x[N_DOF + i]).sum();
        v - self.rail.map_or(0.0, |w| slopes[w])
    }
}

/// The current limit of the four absorbers, A, and the index of their first current state.
#[derive(Clone, Copy, Debug)]
pub struct CurrentLimit {
    pub i_max: f64,
    pub first_current: usize,
    /// The absorbers' inductance L_a, H: the limiter's voltage is L_a·v for the correction v
    /// of di/dt it holds.
    pub l_a: f64,
}

/// What a run's record saw of the elements: per element the samples engaged (off the rail,
/// stop closed), the engagements, the largest force of the element itself; per absorber the
/// samples its current was at the limit; the binned series of the record's start.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ElementRecord {
    pub groups: Vec<Group>,
    pub engaged: Vec<usize>,
    /// Per element the time engaged over the record, s: between two samples the share of
    /// the interval on the engaged side of the zero of its engagement, linear between them.
    pub engaged_s: Vec<f64>,
    pub engagements: Vec<usize>,
    pub max_force: Vec<f64>,
    pub at_limit: [usize; 4],
    /// Per absorber the energy the current limiter takes over the record, J: ∫ −L_a·v·i dt
    /// over each step, v held and i by the trapezoidal rule between the step's ends (the
    /// absorber's balance is then k_e·ḋ·i = (R_a + R_n)·i² + d(½L_a·i²)/dt + limiter).
    pub limiter_j: [f64; 4],
    /// Samples of the record.
    pub samples: usize,
    /// Whether the car has a current limit.
    pub limited: bool,
    /// The samples' spacing, s.
    pub dt: f64,
    /// The elements' forces and coordinates over the record's start, for the plots.
    pub series: ElementSeries,
}

/// Most unknowns of a step: 8 wheels, 12 stops and 4 currents.
const MAX_UNKNOWNS: usize = 24;
/// Newton iterations before a step is declared unsolvable, and rounds of its active set.
const MAX_NEWTON: usize = 60;
const MAX_ROUNDS: usize = 8;

/// The unknowns a step holds and Newton's room for them, kept by a run: zeroing a Jacobian
/// of [`MAX_UNKNOWNS`]² at every solve was 8 % of a Hertz study's instructions.
pub(super) struct Held {
    /// The held unknowns [w̄; v] of the last step.
    pub(super) g: Vec<f64>,
    jacobian: Vec<f64>,
    step: Vec<f64>,
}

impl Held {
    fn new(m: usize) -> Held {
        Held {
            g: vec![0.0; m],
            jacobian: vec![0.0; m * m],
            step: vec![0.0; m],
        }
    }
}

/// The whole car's step with the nonlinear elements held implicitly.
#[derive(Debug)]
pub struct NonlinearStepper {
    kernel: StepKernel,
    dt: f64,
    elements: Vec<Element>,
    limit: Option<CurrentLimit>,
    /// Γ_H: ns × m, the response of the state to a unit of each unknown held over the step.
    gamma_h: DMatrix<f64>,
    /// G = R·Γ_H, m × m, row-major.
    g: Vec<f64>,
    /// A force (or current rate) of the size each unknown has, for Newton's tolerance.
    scale: Vec<f64>,
    /// The step of dt/[`REFINE`] that a step is taken in where a wheel flies, lifts or
    /// lands ([`pieces`]; none in that step itself).
    fine: Option<Box<NonlinearStepper>>,
}

impl NonlinearStepper {
    /// The stepper of the car `ss` (of masses `mass`) with `elements` and a current `limit`,
    /// which takes every step whole.
    fn unrefined(
        (ss, mass): (&StateSpace, &DVector<f64>),
        (elements, limit): (Vec<Element>, Option<CurrentLimit>),
        dt: f64,
    ) -> Result<NonlinearStepper, SimError> {
        let disc = Discretization::new(ss, dt)?;
        let ns = ss.n_states();
        let (ne, nc) = (elements.len(), if limit.is_some() { 4 } else { 0 });
        let m = ne + nc;
        assert!(m <= MAX_UNKNOWNS, "{m} unknowns: at most {MAX_UNKNOWNS}");
        // Γ_H by the same augmented exponential: the unknowns enter as inputs held over a step.
        let held = StateSpace {
            b_eta: held_inputs((ns, m), mass, &elements, limit),
            b_deta: DMatrix::zeros(ns, m),
            ..ss.clone()
        };
        let gamma_h = Discretization::new(&held, dt)?
            .gamma
            .columns(0, m)
            .into_owned();
        let read = |r: usize, x: &[f64]| match elements.get(r) {
            Some(el) => el.row.iter().map(|&(i, c)| c * x[i]).sum(),
            None => x[limit.expect("a current unknown").first_current + r - ne],
        };
        let mut g = vec![0.0; m * m];
        for c in 0..m {
            let column = gamma_h.column(c);
            for r in 0..m {
                g[r * m + c] = read(r, column.as_slice());
            }
        }
        let scale = (0..m)
            .map(|r| match elements.get(r) {
                Some(el) => el.law.force_scale(),
                None => limit.map_or(1.0, |l| l.i_max / dt),
            })
            .collect();
        Ok(NonlinearStepper {
            kernel: StepKernel::new(&disc.phi, &disc.gamma),
            dt,
            elements,
            limit,
            gamma_h,
            g,
            scale,
            fine: None,
        })
    }

    /// The time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    fn unknowns(&self) -> usize {
        self.scale.len()
    }

    /// z[..ns] ← the state after one step from the element coordinates `s` (at k), and the
    /// series contacts' `nodes` (at k) ← theirs at k+1.
    fn step(
        &self,
        z: &mut [f64],
        (s, ratio): (&[f64], f64),
        nodes: &mut [[f64; 2]],
        held: &mut Held,
    ) -> Result<(), SimError> {
        let spacing = Spacing::new(self.dt, ratio);
        let ns = self.kernel.ns;
        let eta_next = rails_at(&z[ns..], self.dt);
        self.kernel.step(z);
        let x = &mut z[..ns];
        let m = self.unknowns();
        let mut y_free = [0.0; MAX_UNKNOWNS];
        for (e, el) in self.elements.iter().enumerate() {
            y_free[e] = el.at(x, &eta_next);
        }
        if let Some(l) = self.limit {
            let ne = self.elements.len();
            y_free[ne..m].copy_from_slice(&x[l.first_current..l.first_current + 4]);
        }
        // Each series contact's √ of its compression at its last solve, where its node's
        // Newton starts the next (a few iterations fewer than from the step's start).
        let mut near = [0.0; MAX_UNKNOWNS];
        self.solve((s, nodes, spacing), &y_free[..m], held, &mut near)?;
        for (c, &gc) in held.g.iter().enumerate() {
            if gc != 0.0 {
                // A column of Γ_H as its slice (contiguous, column-major): nalgebra's column
                // iterator steps by a stride and was most of this function's time.
                let column = &self.gamma_h.as_slice()[c * ns..(c + 1) * ns];
                for (xi, &h) in x.iter_mut().zip(column) {
                    *xi += h * gc;
                }
            }
        }
        // The nodes at k+1, from the wheels' coordinates the step ends at.
        for (e, el) in self.elements.iter().enumerate() {
            if let Some(c) = el.law.series() {
                let b = el.at(x, &eta_next);
                let next = c.node_after((s[e], b), nodes[e], spacing, near[e]);
                nodes[e] = [next, nodes[e][0]];
            }
        }
        Ok(())
    }

    /// The held unknowns g of a step from `s`, the free prediction `y_free`: the engaged
    /// elements and the limited currents found by rounds, each solved by Newton.
    fn solve(
        &self,
        at: (&[f64], &[[f64; 2]], Spacing),
        y_free: &[f64],
        held: &mut Held,
        near: &mut [f64; MAX_UNKNOWNS],
    ) -> Result<(), SimError> {
        let s = at.0;
        let (m, ne) = (held.g.len(), self.elements.len());
        let mut active = [false; MAX_UNKNOWNS];
        let mut sign = [0.0; MAX_UNKNOWNS];
        held.g.fill(0.0);
        let mut y = [0.0; MAX_UNKNOWNS];
        y[..m].copy_from_slice(y_free);
        for _ in 0..MAX_ROUNDS {
            let mut changed = false;
            for (e, el) in self.elements.iter().enumerate() {
                if !active[e] && !el.law.free(s[e], y[e]) {
                    (active[e], changed) = (true, true);
                }
            }
            if let Some(l) = self.limit {
                for r in ne..m {
                    if !active[r] && y[r].abs() > l.i_max {
                        (active[r], sign[r], changed) = (true, y[r].signum(), true);
                    } else if active[r] && held.g[r] * sign[r] > 0.0 {
                        // The correction would push the current outwards: within the limit.
                        (active[r], held.g[r], changed) = (false, 0.0, true);
                    }
                }
            }
            if !changed {
                return Ok(());
            }
            let limit = self.limit.map_or(0.0, |l| l.i_max);
            self.newton(at, y_free, (&active[..m], &sign[..m], limit), (held, near))?;
            self.predict(y_free, &held.g, &mut y[..m]);
        }
        Ok(())
    }

    /// y = y_free + G·g.
    fn predict(&self, y_free: &[f64], g: &[f64], y: &mut [f64]) {
        let m = g.len();
        for r in 0..m {
            let row = &self.g[r * m..(r + 1) * m];
            y[r] = y_free[r] + row.iter().zip(g).map(|(a, b)| a * b).sum::<f64>();
        }
    }

    /// Newton on the active unknowns: an element's g_e = w̄_e(s_e, y_e), a limited current's
    /// y_r = ±i_max, with y = y_free + G·g.
    fn newton(
        &self,
        (s, nodes, spacing): (&[f64], &[[f64; 2]], Spacing),
        y_free: &[f64],
        (active, sign, i_max): (&[bool], &[f64], f64),
        (held, near): (&mut Held, &mut [f64; MAX_UNKNOWNS]),
    ) -> Result<(), SimError> {
        let Held { g, jacobian, step } = held;
        let (m, ne) = (g.len(), self.elements.len());
        let mut index = [0; MAX_UNKNOWNS];
        let mut n = 0;
        for r in (0..m).filter(|&r| active[r]) {
            (index[n], n) = (r, n + 1);
        }
        let index = &index[..n];
        let mut v = [0.0; MAX_UNKNOWNS];
        for (a, &r) in index.iter().enumerate() {
            v[a] = g[r];
        }
        // Newton writes all of J and the residual it reads (n × n, n), so the room is reused as
        // the last step left it.
        let work = NewtonWork { jacobian, step };
        let mut y = [0.0; MAX_UNKNOWNS];
        let linearize = |v: &[f64], jac: &mut [f64], residual: &mut [f64]| {
            for (a, &r) in index.iter().enumerate() {
                g[r] = v[a];
            }
            self.predict(y_free, g, &mut y[..m]);
            for (a, &r) in index.iter().enumerate() {
                let row = &self.g[r * m..(r + 1) * m];
                let (value, slope) = if r < ne {
                    let law = &self.elements[r].law;
                    let (held, slope) = law.held(s[r], y[r], nodes[r], spacing, &mut near[r]);
                    (g[r] - held, slope)
                } else {
                    (y[r] - sign[r] * i_max, f64::NAN)
                };
                residual[a] = value;
                for (b, &c) in index.iter().enumerate() {
                    jac[a * n + b] = if r < ne {
                        f64::from(u8::from(r == c)) - slope * row[c]
                    } else {
                        row[c]
                    };
                }
            }
        };
        let tolerance = |a: usize, v: f64| 1e-13 * self.scale[index[a]] + 1e-12 * v.abs();
        let solved = newton(&mut v[..n], MAX_NEWTON, work, linearize, tolerance);
        for (a, &r) in index.iter().enumerate() {
            g[r] = v[a];
        }
        solved.map_err(newton_error)
    }
}

/// B_H: ns × m, how each unknown held over a step enters the state's rates (an element's
/// force along its row over the masses, a current correction on its current's rate).
fn held_inputs(
    (ns, m): (usize, usize),
    mass: &DVector<f64>,
    elements: &[Element],
    limit: Option<CurrentLimit>,
) -> DMatrix<f64> {
    let mut b_held = DMatrix::zeros(ns, m);
    for (e, el) in elements.iter().enumerate() {
        for &(i, c) in &el.row {
            b_held[(N_DOF + i, e)] = c / mass[i];
        }
    }
    if let Some(l) = limit {
        for j in 0..4 {
            b_held[(l.first_current + j, elements.len() + j)] = 1.0;
        }
    }
    b_held
}

/// A step Newton could not solve, as the run's error.
fn newton_error(failure: NewtonFailure) -> SimError {
    match failure {
        NewtonFailure::Singular(_) => SimError::Singular {
            what: "the nonlinear step's Newton matrix".into(),
        },
        NewtonFailure::NotConverged(_) => SimError::NonFinite {
            what: "the nonlinear step (Newton on the element forces did not converge)".into(),
        },
    }
}

impl NonlinearStepper {
    /// The series contacts' rail nodes at rest under the wheels at the start (the static
    /// position from the static state), [y_k, y_{k−1}] each.
    fn start_nodes(&self, start: &[f64], rails: &RailSamples) -> Vec<[f64; 2]> {
        let eta0 = rails.at_start();
        let node = |el: &Element| el.law.series().map_or(0.0, |c| c.rest(el.at(start, &eta0)));
        self.elements.iter().map(|el| [node(el); 2]).collect()
    }

    /// The four absorbers' currents in the state `z`, with a current limit.
    fn currents(&self, z: &[f64]) -> Option<[f64; 4]> {
        self.limit
            .map(|l| std::array::from_fn(|j| z[l.first_current + j]))
    }
}

impl Stepper for NonlinearStepper {
    fn name(&self) -> &'static str {
        "nonlinear"
    }

    fn n_states(&self) -> usize {
        self.kernel.ns
    }

    /// The car's output rows over its state, and D_W over the elements' deviation forces,
    /// which the record reads as states past the car's.
    fn output_rows(&self, model: &Model) -> DMatrix<f64> {
        let ss = &model.ss;
        let forces = super::output_rows(model, &self.elements);
        let mut c =
            ss.c.clone()
                .resize_horizontally(ss.n_states() + forces.ncols(), 0.0);
        c.columns_mut(ss.n_states(), forces.ncols())
            .copy_from(&forces);
        c
    }

    fn keeps(&self) -> Keeps {
        Keeps {
            elements: true,
            ..Keeps::default()
        }
    }

    /// Advances as the linear car's step does, handing the record each sample's state and
    /// the elements' deviation forces at it (for the outputs), and keeping in the record's
    /// elements what the window saw of them.
    fn run(
        &self,
        start: &[f64],
        rails: &RailSamples,
        window: Window,
        cancel: &Cancel,
        record: &mut Record<'_>,
    ) -> Result<(), SimError> {
        let (ns, ne) = (self.kernel.ns, self.elements.len());
        let mut z = vec![0.0; ns + N_INPUT];
        z[..ns].copy_from_slice(start);
        let (mut s, mut forces, mut rates) = (vec![0.0; ne], vec![0.0; ne], vec![0.0; ne]);
        let mut nodes = self.start_nodes(start, rails);
        let mut held = Held::new(self.unknowns());
        let mut spare = Spare::new(self, &z, &nodes);
        let inputs = rails.inputs();
        record
            .elements
            .start(&self.elements, self.limit.is_some(), window.count, self.dt);
        let mut was = vec![(false, 0.0, 0.0); ne];
        let mut failed = None;
        window.each_step(cancel, |k, last| {
            if failed.is_some() {
                return;
            }
            inputs.step_into(k, &mut z[ns..]);
            let (x, u) = z.split_at(ns);
            let (eta, slopes) = u.split_at(N_RAIL);
            for (e, el) in self.elements.iter().enumerate() {
                s[e] = el.at(x, eta);
                rates[e] = el.rate(x, slopes);
                forces[e] = el.law.force(s[e], rates[e], nodes[e][0]);
            }
            if let Some(at) = window.index(k) {
                let seen = &mut *record.elements;
                seen.sample(&self.elements, (&s, &rates, &nodes), &mut was, at);
                if let Some(l) = self.limit {
                    seen.currents(&x[l.first_current..l.first_current + 4], l.i_max);
                }
                record.sample(at, State::parts(x, &forces), u);
            }
            if last {
                return;
            }
            match self.advance((&mut z, &mut nodes), &s, &mut held, &mut spare) {
                Ok(limiter) if window.index(k).is_some() => record.elements.limiter(&limiter),
                Ok(_) => {}
                Err(e) => failed = Some(e),
            }
        })?;
        failed.map_or(Ok(()), Err)
    }
}

impl ElementRecord {
    fn start(&mut self, elements: &[Element], limited: bool, count: usize, dt: f64) {
        let n = elements.len();
        self.groups = elements.iter().map(|e| e.group).collect();
        self.engaged = vec![0; n];
        self.engaged_s = vec![0.0; n];
        self.engagements = vec![0; n];
        self.max_force = vec![0.0; n];
        self.at_limit = [0; 4];
        self.limiter_j = [0.0; 4];
        self.samples = count;
        self.limited = limited;
        self.dt = dt;
        self.series.start(elements, count, dt);
    }

    /// Sample `index` of the record, the elements at `s` moving at `rates` (their nodes at
    /// `nodes`); `was` is each element's (engaged, engagement, its rate) at the sample before.
    /// An element engaged at its first sample counts as engaging. A wheel's time off the rail
    /// and its lifts are found within each interval ([`lift_within`]), a stop's closings at
    /// the samples.
    fn sample(
        &mut self,
        elements: &[Element],
        (s, rates, nodes): (&[f64], &[f64], &[[f64; 2]]),
        was: &mut [(bool, f64, f64)],
        index: usize,
    ) {
        let first = index == 0;
        for (e, el) in elements.iter().enumerate() {
            let node = nodes[e][0];
            let (now, measure) = (el.law.engaged(s[e], node), el.law.engagement(s[e], node));
            let rate = el.law.engagement_rate(s[e], rates[e], node);
            if now {
                self.engaged[e] += 1;
            }
            match (first, el.law.series().is_some()) {
                (true, _) => self.engagements[e] += usize::from(now),
                (false, true) => {
                    let (share, lifts) =
                        lift_within((was[e].1, was[e].2), (measure, rate), self.dt);
                    self.engaged_s[e] += self.dt * share;
                    self.engagements[e] += lifts;
                }
                (false, false) => {
                    self.engaged_s[e] += self.dt * engaged_share(was[e].1, measure);
                    self.engagements[e] += usize::from(now && !was[e].0);
                }
            }
            was[e] = (now, measure, rate);
            let f = el.law.element_force(s[e], node);
            self.max_force[e] = self.max_force[e].max(f);
            self.series.sample(index, e, s[e], f);
        }
    }

    /// A step's `energy` into each absorber's current limiter, J.
    fn limiter(&mut self, energy: &[f64; 4]) {
        for (sum, e) in self.limiter_j.iter_mut().zip(energy) {
            *sum += e;
        }
    }

    fn currents(&mut self, i: &[f64], i_max: f64) {
        for (n, &c) in self.at_limit.iter_mut().zip(i) {
            // The step holds a limited current at the limit to Newton's tolerance.
            if c.abs() >= i_max * (1.0 - 1e-9) {
                *n += 1;
            }
        }
    }
}
