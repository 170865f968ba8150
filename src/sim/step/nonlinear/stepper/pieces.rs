//! A step of the nonlinear car taken in pieces where the step whole is of low order
//! (docs/nonlinear.md §2): where a wheel flies, the held deviation cancels the linear support
//! k3 (the 45 Hz wheelset mode) only on average over the step; where it lifts or lands, its
//! force has a kink (the Hertz force ends at δ = 0) across which the held force is of first
//! order, and the next step's node history straddles it. Taken whole, those steps set the
//! time off the rail of the lifting study of `halving_the_step_changes_a_lifting_study_little`
//! 1.0 % and 1.4 % long at 1 ms. A stop's closing is taken whole: nothing cancels there, and
//! its spring is continuous in force.

use nalgebra::DVector;

use super::{CurrentLimit, Element, Held, MAX_UNKNOWNS, NonlinearStepper};
use crate::sim::car::model::N_RAIL;
use crate::sim::car::model::StateSpace;
use crate::sim::error::SimError;
use crate::sim::step::contract::N_INPUT;

/// The pieces such a step is cut into.
pub(super) const REFINE: usize = 4;

/// A run's room to start a step over from (the state, the nodes, the elements'
/// coordinates), and whether a wheel lifted or landed in the step before.
pub(super) struct Spare {
    z: Vec<f64>,
    nodes: Vec<[f64; 2]>,
    s: Vec<f64>,
    turned: bool,
}

impl Spare {
    /// Room for the run of `stepper` from `z` with `nodes`.
    pub(super) fn new(stepper: &NonlinearStepper, z: &[f64], nodes: &[[f64; 2]]) -> Spare {
        Spare {
            z: z.to_vec(),
            nodes: nodes.to_vec(),
            s: vec![0.0; stepper.elements.len()],
            turned: false,
        }
    }
}

/// η_k + t·δ_k: the rails t into a step from its inputs [η_k; δ_k] (linear through it).
pub(super) fn rails_at(inputs: &[f64], t: f64) -> [f64; N_RAIL] {
    std::array::from_fn(|w| inputs[w] + t * inputs[N_RAIL + w])
}

/// Per element: whether it is a wheel off the rail.
type Off = [bool; MAX_UNKNOWNS];

impl NonlinearStepper {
    /// The stepper of the car `ss` (of masses `mass`) with `elements` and a current `limit`:
    /// its steps whole, and where a wheel flies, lifts or lands in [`REFINE`] pieces.
    pub fn new(
        ss: &StateSpace,
        mass: &DVector<f64>,
        dt: f64,
        elements: Vec<Element>,
        limit: Option<CurrentLimit>,
    ) -> Result<NonlinearStepper, SimError> {
        let mut stepper = Self::unrefined((ss, mass), (elements.clone(), limit), dt)?;
        // Without a contact no wheel can fly: every step is whole, with nothing to check.
        if elements.iter().any(|el| el.law.is_contact()) {
            let fine = Self::unrefined((ss, mass), (elements, limit), dt / REFINE as f64)?;
            stepper.fine = Some(Box::new(fine));
        }
        Ok(stepper)
    }

    /// One step of the record from `z` (its elements at `s`), taken in [`REFINE`] pieces
    /// where a wheel is off the rail at either end (found by trying the step whole) and in
    /// the step after one in which a wheel lifted or landed; the energy each absorber's
    /// current limiter took.
    pub(super) fn advance(
        &self,
        (z, nodes): (&mut [f64], &mut [[f64; 2]]),
        s: &[f64],
        held: &mut Held,
        spare: &mut Spare,
    ) -> Result<[f64; 4], SimError> {
        let Some(fine) = self.fine.as_deref() else {
            return self.whole((z, nodes), s, held);
        };
        spare.z.copy_from_slice(z);
        spare.nodes.copy_from_slice(nodes);
        let start = self.off_at(s, nodes);
        if !spare.turned && !start.contains(&true) {
            let limiter = self.whole((z, nodes), s, held)?;
            if !self.off_at_end(z, nodes, spare).contains(&true) {
                return Ok(limiter);
            }
            z.copy_from_slice(&spare.z);
            nodes.copy_from_slice(&spare.nodes);
        }
        let limiter = fine.pieces((z, nodes), held, &mut spare.s)?;
        spare.turned = start != self.off_at_end(z, nodes, spare);
        Ok(limiter)
    }

    /// The step whole, and the energy each absorber's current limiter took over it.
    fn whole(
        &self,
        (z, nodes): (&mut [f64], &mut [[f64; 2]]),
        s: &[f64],
        held: &mut Held,
    ) -> Result<[f64; 4], SimError> {
        let before = self.currents(z);
        self.step(z, (s, 1.0), nodes, held)?;
        Ok(self.limiter_over(before, z, &held.g))
    }

    /// The wheels off the rail with the elements at `s`, their nodes at `nodes`.
    fn off_at(&self, s: &[f64], nodes: &[[f64; 2]]) -> Off {
        let mut out = [false; MAX_UNKNOWNS];
        for (((el, &s), node), off) in self.elements.iter().zip(s).zip(nodes).zip(&mut out) {
            *off = el.law.is_contact() && el.law.engaged(s, node[0]);
        }
        out
    }

    /// The wheels off the rail at the end of a step from `spare.z` to `x`: the rails at its
    /// end from the step's inputs, which `spare.z` keeps (the kernel consumes them).
    fn off_at_end(&self, x: &[f64], nodes: &[[f64; 2]], spare: &mut Spare) -> Off {
        let eta = rails_at(&spare.z[self.kernel.ns..], self.dt);
        for (s, el) in spare.s.iter_mut().zip(&self.elements) {
            *s = el.at(x, &eta);
        }
        self.off_at(&spare.s, nodes)
    }

    /// [`REFINE`] steps of this (the fine) stepper through a step of the record from `z`,
    /// the rails linear through it. The first piece's node history is the record's step
    /// before (ω = 1/REFINE), and the nodes end as the record's steps take them,
    /// [y_{k+1}, y_k]. `s` is room for the elements' coordinates.
    fn pieces(
        &self,
        (z, nodes): (&mut [f64], &mut [[f64; 2]]),
        held: &mut Held,
        s: &mut [f64],
    ) -> Result<[f64; 4], SimError> {
        let ns = self.kernel.ns;
        // The kernel consumes the inputs: each piece is handed its own.
        let inputs: [f64; N_INPUT] = std::array::from_fn(|i| z[ns + i]);
        let slopes = &inputs[N_RAIL..];
        let mut at_k = [0.0; MAX_UNKNOWNS];
        for (y, node) in at_k.iter_mut().zip(nodes.iter()) {
            *y = node[0];
        }
        let mut limiter = [0.0; 4];
        for j in 0..REFINE {
            z[ns..ns + N_RAIL].copy_from_slice(&rails_at(&inputs, j as f64 * self.dt));
            z[ns + N_RAIL..].copy_from_slice(slopes);
            let (x, u) = z.split_at(ns);
            for (e, el) in self.elements.iter().enumerate() {
                s[e] = el.at(x, &u[..N_RAIL]);
            }
            let before = self.currents(z);
            let ratio = if j == 0 { 1.0 / REFINE as f64 } else { 1.0 };
            self.step(z, (s, ratio), nodes, held)?;
            for (sum, e) in limiter
                .iter_mut()
                .zip(self.limiter_over(before, z, &held.g))
            {
                *sum += e;
            }
        }
        for (node, &y) in nodes.iter_mut().zip(&at_k) {
            node[1] = y;
        }
        Ok(limiter)
    }

    /// The energy into each absorber's limiter over a step that started at the currents
    /// `before` and ended at `z`, holding the corrections of di/dt in g: −L_a·v·(i_a + i_b)/2·h.
    fn limiter_over(&self, before: Option<[f64; 4]>, z: &[f64], g: &[f64]) -> [f64; 4] {
        let (Some(l), Some(i_a), Some(i_b)) = (self.limit, before, self.currents(z)) else {
            return [0.0; 4];
        };
        let v = &g[self.elements.len()..];
        std::array::from_fn(|j| -l.l_a * v[j] * 0.5 * (i_a[j] + i_b[j]) * self.dt)
    }
}
