//! The laws of the nonlinear elements (docs/nonlinear.md §1–2), each written as its deviation
//! from the linear element the model already holds: the force the step adds, its potential,
//! and the mean force over a step that makes the step conserve energy.
//!
//! An element acts along one coordinate s (the extension of its set, or of a wheel's support
//! less the rail: s = r·q − η, from the static position). Its deviation force w(s) is the true
//! force less the linear one, and derives from a potential, w = −W'. Over a step from s = a to
//! s = b the step holds the discrete gradient w̄(a, b) = −(W(b) − W(a))/(b − a): whatever the
//! linear car does over the step, the held force then does the work −ΔW exactly, so the
//! energy of the linear car plus Σ W is conserved (the linear step is exact).

//!
//! The Hertz contact in series with the track is the exception: its node has a state of its
//! own, and its step is in [`super::contact`].

use super::contact::{SeriesContact, Spacing};

/// Q(p) of a penetration p ≥ 0 (its potential) and its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Spring {
    /// Q = ½k·p² + ¼k3·p⁴ (a linear contact: k3 = 0; a stop, optionally progressive).
    Polynomial { k: f64, k3: f64 },
}

impl Spring {
    fn q(&self, p: f64) -> f64 {
        match *self {
            Spring::Polynomial { k, k3 } => 0.5 * k * p * p + 0.25 * k3 * p.powi(4),
        }
    }

    /// The force Q'(p).
    fn force(&self, p: f64) -> f64 {
        match *self {
            Spring::Polynomial { k, k3 } => k * p + k3 * p.powi(3),
        }
    }

    /// Q''(p).
    fn stiffness(&self, p: f64) -> f64 {
        match *self {
            Spring::Polynomial { k, k3 } => k + 3.0 * k3 * p * p,
        }
    }

    /// (Q(y) − Q(x))/(y − x) for x, y ≥ 0, written without the difference of nearly equal
    /// numbers (Q(x) at x = y).
    fn secant(&self, x: f64, y: f64) -> f64 {
        match *self {
            Spring::Polynomial { k, k3 } => {
                0.5 * k * (x + y) + 0.25 * k3 * (x + y) * (x * x + y * y)
            }
        }
    }

    /// The mean of Q'(p⁺) over the penetration from x to y (either may be negative: no
    /// contact), that is (Q(y⁺) − Q(x⁺))/(y − x), and its derivative in y.
    fn mean_force(&self, x: f64, y: f64) -> (f64, f64) {
        let (xp, yp) = (x.max(0.0), y.max(0.0));
        if x >= 0.0 && y >= 0.0 {
            let mean = self.secant(xp, yp);
            let gap = y - x;
            let slope = if gap.abs() <= 1e-6 * x.abs().max(y.abs()) {
                0.5 * self.stiffness(0.5 * (xp + yp))
            } else {
                (self.force(yp) - mean) / gap
            };
            return (mean, slope);
        }
        if x <= 0.0 && y <= 0.0 {
            return (0.0, 0.0);
        }
        // One end out of contact: Q of it is 0, and the difference has no cancellation.
        let gap = y - x;
        let mean = (self.q(yp) - self.q(xp)) / gap;
        let slope = (if y > 0.0 { self.force(yp) } else { 0.0 } - mean) / gap;
        (mean, slope)
    }
}

/// An element's law as the deviation from the linear element of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementLaw {
    /// A wheel on the lumped linear support that can lift: compression p = δ0 − s, contact
    /// force k3·p⁺, static load `load` = k3·δ0; the model's linear support k3, c3 is taken away
    /// while the wheel is off.
    Contact {
        delta0: f64,
        load: f64,
        k3: f64,
        /// The support's damping c3, which acts only while the wheel is on the rail.
        c3: f64,
    },
    /// A wheel on a Hertz contact in series with the track's own spring and damper (a massless
    /// rail node, [`SeriesContact`]): the one element with a state of its own, the node.
    Series(SeriesContact),
    /// A bump stop beyond the clearances, on top of the set's own spring.
    Stop { up: f64, down: f64, k: f64, k3: f64 },
}

impl ElementLaw {
    /// The linear contact of a wheel of static load `load` on the support k3, c3.
    pub fn contact(load: f64, k3: f64, c3: f64) -> ElementLaw {
        ElementLaw::Contact {
            delta0: load / k3,
            load,
            k3,
            c3,
        }
    }

    fn spring(&self) -> Spring {
        match *self {
            ElementLaw::Contact { k3, .. } => Spring::Polynomial { k: k3, k3: 0.0 },
            ElementLaw::Stop { k, k3, .. } => Spring::Polynomial { k, k3 },
            ElementLaw::Series(_) => unreachable!("a series contact has no lumped spring"),
        }
    }

    /// A force of the element's size, N: the tolerance of the step's Newton is relative to it.
    pub fn force_scale(&self) -> f64 {
        match *self {
            ElementLaw::Contact { load, .. } => load,
            ElementLaw::Series(c) => c.load,
            // The force of a millimetre into the stop.
            ElementLaw::Stop { k, k3, .. } => k * 1e-3 + k3 * 1e-9,
        }
    }

    /// Whether the deviation is nil over the whole step from a to b (both ends where the
    /// element is its linear self): the step then need not solve for it.
    pub fn free(&self, a: f64, b: f64) -> bool {
        match *self {
            ElementLaw::Contact { delta0, .. } => a < delta0 && b < delta0,
            ElementLaw::Series(_) => false,
            ElementLaw::Stop { up, down, .. } => {
                let inside = |s: f64| s <= up && s >= -down;
                inside(a) && inside(b)
            }
        }
    }

    /// How far the element is engaged at s (the node at `node`), positive when it is: the
    /// wheel's lift over the rail (−δ), a stop's penetration past its clearance. Linear
    /// between two samples, its zero is where the element engages or lets go.
    pub fn engagement(&self, s: f64, node: f64) -> f64 {
        match *self {
            ElementLaw::Contact { delta0, .. } => s - delta0,
            ElementLaw::Series(c) => -c.delta(s, node),
            ElementLaw::Stop { up, down, .. } => (s - up).max(-down - s),
        }
    }

    /// The rate of [`Self::engagement`] at s moving at `rate` (ṡ), the node at `node`.
    pub fn engagement_rate(&self, s: f64, rate: f64, node: f64) -> f64 {
        match *self {
            ElementLaw::Contact { .. } => rate,
            ElementLaw::Series(c) => c.lift_rate(s, rate, node),
            ElementLaw::Stop { up, down, .. } => {
                if s - up >= -down - s {
                    rate
                } else {
                    -rate
                }
            }
        }
    }

    /// Whether the element is engaged at s: the wheel off the rail (its contact force 0), the
    /// stop closed.
    pub fn engaged(&self, s: f64, node: f64) -> bool {
        match *self {
            ElementLaw::Contact { .. } | ElementLaw::Series(_) => self.engagement(s, node) >= 0.0,
            ElementLaw::Stop { .. } => self.engagement(s, node) > 0.0,
        }
    }

    /// Whether the element is a wheel's contact (engaged: off the rail), not a stop.
    pub fn is_contact(&self) -> bool {
        matches!(self, ElementLaw::Contact { .. } | ElementLaw::Series(_))
    }

    /// A stop's clearances (up, down), m; `None` for a contact.
    pub fn clearances(&self) -> Option<(f64, f64)> {
        match *self {
            ElementLaw::Stop { up, down, .. } => Some((up, down)),
            _ => None,
        }
    }

    /// The series contact, if the element is one (it has a node).
    pub fn series(&self) -> Option<&SeriesContact> {
        match self {
            ElementLaw::Series(c) => Some(c),
            _ => None,
        }
    }

    /// The deviation held over a step of `h` from a to b, the node at `node` (at k and k−1; the
    /// discrete gradient of the potential, and for a linear contact the support's damping
    /// taken away for the share of the step off the rail), with its derivative in b. A series
    /// contact's node is solved from `near` (the root √δ of the compression of the step's last
    /// solve, 0 for none), which it sets to the new one's.
    pub fn held(
        &self,
        a: f64,
        b: f64,
        node: [f64; 2],
        step: Spacing,
        near: &mut f64,
    ) -> (f64, f64) {
        let h = step.h;
        if self.free(a, b) {
            return (0.0, 0.0);
        }
        match *self {
            ElementLaw::Contact {
                delta0,
                load,
                k3,
                c3,
            } => {
                // p = δ0 − s: the mean force over p, the same over s; its slope in s is −.
                let (mean, slope) = self.spring().mean_force(delta0 - a, delta0 - b);
                let (pa, pb) = (delta0 - a, delta0 - b);
                let on_rail = if pa > 0.0 && pb > 0.0 {
                    1.0
                } else if pa <= 0.0 && pb <= 0.0 {
                    0.0
                } else {
                    pa.max(pb) / (pa.abs() + pb.abs())
                };
                let off = c3 * (1.0 - on_rail) / h;
                let force = mean - load + k3 * 0.5 * (a + b) + off * (b - a);
                (force, -slope + 0.5 * k3 + off)
            }
            ElementLaw::Series(c) => c.held((a, b), (node, step), near),
            ElementLaw::Stop { up, down, .. } => {
                let spring = self.spring();
                let (up_mean, up_slope) = spring.mean_force(a - up, b - up);
                let (down_mean, down_slope) = spring.mean_force(-down - a, -down - b);
                (down_mean - up_mean, -down_slope - up_slope)
            }
        }
    }

    /// The deviation force at s, moving at `rate` (ṡ), the node at `node`.
    pub fn force(&self, s: f64, rate: f64, node: f64) -> f64 {
        match *self {
            ElementLaw::Contact {
                delta0,
                load,
                k3,
                c3,
            } => {
                let p = delta0 - s;
                let lifted = if p <= 0.0 { c3 * rate } else { 0.0 };
                self.spring().force(p.max(0.0)) - load + k3 * s + lifted
            }
            ElementLaw::Series(c) => c.force(s, rate, node),
            ElementLaw::Stop { up, down, .. } => {
                let spring = self.spring();
                spring.force((-down - s).max(0.0)) - spring.force((s - up).max(0.0))
            }
        }
    }

    /// The element's own force at s, N: a wheel's contact force, a stop's force (0 open).
    pub fn element_force(&self, s: f64, node: f64) -> f64 {
        match *self {
            ElementLaw::Contact { delta0, .. } => self.spring().force((delta0 - s).max(0.0)),
            ElementLaw::Series(c) => c.force_of(c.delta(s, node)).0,
            ElementLaw::Stop { up, down, .. } => {
                let spring = self.spring();
                spring.force((-down - s).max(0.0)) + spring.force((s - up).max(0.0))
            }
        }
    }

    /// The deviation's potential W(s), W(0) = 0, of a lumped element (the series contact's
    /// energy is in its node too: `None`): the element's stored energy less the linear
    /// element's ½k3·s² (a contact's includes the static load's P·s: the coordinates are
    /// measured from the static position, where gravity and the preload cancel).
    pub fn potential(&self, s: f64) -> Option<f64> {
        Some(match *self {
            ElementLaw::Contact {
                delta0, load, k3, ..
            } => {
                let spring = self.spring();
                spring.q((delta0 - s).max(0.0)) - spring.q(delta0) + load * s - 0.5 * k3 * s * s
            }
            ElementLaw::Series(_) => return None,
            ElementLaw::Stop { up, down, .. } => {
                let spring = self.spring();
                spring.q((s - up).max(0.0)) + spring.q((-down - s).max(0.0))
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laws() -> [ElementLaw; 2] {
        let (load, k3) = (66_955.0, 65.1e6);
        [
            ElementLaw::contact(load, k3, 0.0),
            ElementLaw::Stop {
                up: 0.01,
                down: 0.02,
                k: 5e6,
                k3: 3e10,
            },
        ]
    }

    /// The held force is the discrete gradient of the potential, and the point force its
    /// negative derivative, on both sides of every kink (contact lost, stop closed).
    #[test]
    fn the_held_force_is_the_discrete_gradient_of_the_potential() {
        let pairs = [
            (-3e-4, 2e-4),
            (1e-3, 1.9e-3),
            (1.2e-3, 2.5e-3),
            (0.009, 0.013),
            (-0.025, -0.015),
            (0.011, 0.0115),
            (2e-3, 2e-3 + 1e-9),
        ];
        for law in laws() {
            let w = |s: f64| law.potential(s).unwrap();
            for (a, b) in pairs {
                let (held, _) = law.held(a, b, [0.0; 2], Spacing::uniform(1e-3), &mut 0.0);
                let want = -(w(b) - w(a)) / (b - a);
                // The differences of the potential round: a hundredth of a newton absolutely.
                let scale = law.force(a, 0.0, 0.0).abs() + law.force(b, 0.0, 0.0).abs() + 1e4;
                assert!(
                    (held - want).abs() <= 1e-6 * scale,
                    "{law:?} [{a}, {b}]: {held} vs {want}"
                );
                let h = 1e-7;
                let derivative = -(w(a + h) - w(a - h)) / (2.0 * h);
                assert!(
                    (law.force(a, 0.0, 0.0) - derivative).abs() <= 1e-4 * scale,
                    "{law:?} at {a}: {} vs {derivative}",
                    law.force(a, 0.0, 0.0)
                );
            }
        }
    }

    /// The Newton slope is the derivative of the held force in its end b.
    #[test]
    fn the_slope_is_the_derivative_of_the_held_force() {
        for law in laws() {
            for (a, b) in [
                (-3e-4, 2e-4),
                (1e-3, 1.9e-3),
                (0.009, 0.013),
                (1e-3, 1.00001e-3),
            ] {
                let (_, slope) = law.held(a, b, [0.0; 2], Spacing::uniform(1e-3), &mut 0.0);
                let h = 1e-10;
                let held = |b: f64| law.held(a, b, [0.0; 2], Spacing::uniform(1e-3), &mut 0.0).0;
                let fd = (held(b + h) - held(b - h)) / (2.0 * h);
                assert!(
                    (slope - fd).abs() <= 1e-3 * fd.abs() + 1e-3,
                    "{law:?} [{a}, {b}]: {slope} vs {fd}"
                );
            }
        }
    }

    /// Where the element is its linear self the deviation is exactly nil.
    #[test]
    fn the_deviation_vanishes_where_the_element_is_linear() {
        let [linear, stop] = laws();
        assert_eq!(
            linear.held(-1e-3, 5e-4, [0.0; 2], Spacing::uniform(1e-3), &mut 0.0),
            (0.0, 0.0)
        );
        assert_eq!(
            stop.held(-0.015, 0.009, [0.0; 2], Spacing::uniform(1e-3), &mut 0.0),
            (0.0, 0.0)
        );
    }
}
