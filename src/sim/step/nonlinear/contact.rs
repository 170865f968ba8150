//! The Hertz contact in series with the track (docs/nonlinear.md §1–2): a Hertz spring
//! F = C_H·δ^{3/2} (δ > 0, else 0) between the wheel and a massless rail node, the node on the
//! track's own spring k_t and damper c_t over the rail profile η.
//!
//! With s the wheel's support coordinate (r·q − η, from the static position, positive up) and
//! y the node's rise over its static position (relative to η), the contact's compression is
//! δ = δ0 − s + y and the massless node balances
//!
//!   c_t·ẏ + k_t·y = P − F(δ),
//!
//! P the static wheel load. Nothing pulls the wheel down: the wheel feels F(δ) ≥ 0 only, and
//! it is off the rail exactly when F = 0 (δ ≤ 0); the node then relaxes towards P/k_t at the
//! rate k_t/c_t. On the rail the node follows the wheel within c_t/(k_t + k_H) ≈ 0.08 ms.
//!
//! The node is stepped by the second-order backward difference (BDF2) with the contact force
//! at the step's end, from y_a (at k) and y_p (at k−1) to y_b:
//!
//!   c_t·(3·y_b − 4·y_a + y_p)/(2h) + k_t·y_b = P − F(δ_b),
//!
//! L-stable (the contact's stiffness k_H ≈ 20·k_t makes the node's mode on the rail some
//! 15 000 s⁻¹ fast: it is damped, not rung, as a trapezoidal rule would ring it) and of second
//! order (a backward Euler step would lag the track damper's force by half a step: 12 % of
//! the wheel force at 45 Hz and 1 ms); with c_t = 0 it is the node's balance at every step's
//! end (an algebraic node: the undamped car's series spring). A run starts with the node at
//! rest under the wheel (y_p = y_a). The wheel is held F̄ = F_Q + r·(F_T − F_Q) over the step
//! (`SeriesContact::mean_force_at`).

/// The spacing of a node's step: its length h and its ratio ω = h/h_prev to the step before,
/// for the BDF2 of variable step (a step refined into pieces starts its first piece at
/// ω = 1/N from the steps of the record's spacing).
///
/// It carries what every solve of a step shares, computed once a step rather than at each of
/// the step's 32 solves of its wheels' nodes: 1/h and the BDF2's coefficients of ω.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spacing {
    pub h: f64,
    /// 1/h.
    inv_h: f64,
    /// The variable-step BDF2's α = (1 + 2ω)/(1 + ω), 2β = 2·(1 + ω) and 2γ = 2ω²/(1 + ω).
    alpha: f64,
    two_beta: f64,
    two_gamma: f64,
}

impl Spacing {
    /// A step of `h` after one of h/`ratio`.
    pub fn new(h: f64, ratio: f64) -> Spacing {
        let w = ratio;
        Spacing {
            h,
            inv_h: 1.0 / h,
            alpha: (1.0 + 2.0 * w) / (1.0 + w),
            two_beta: 2.0 * (1.0 + w),
            two_gamma: 2.0 * w * w / (1.0 + w),
        }
    }

    /// Steps of `h` after steps of `h`.
    pub fn uniform(h: f64) -> Spacing {
        Spacing::new(h, 1.0)
    }
}

/// A wheel's Hertz contact in series with the track, as a deviation from the model's linear
/// support k3, c3 (which the deviation takes away whole).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeriesContact {
    /// The Hertz constant, N/m^1.5.
    pub c_h: f64,
    /// The contact's static compression (P/C_H)^{2/3}, m.
    pub delta0: f64,
    /// The static wheel load P, N.
    pub load: f64,
    /// The track's stiffness and damping under the node, N/m and N·s/m.
    pub k_t: f64,
    pub c_t: f64,
    /// The model's linear support, taken away.
    pub k3: f64,
    pub c3: f64,
}

/// Where a node's Newton starts, as the root t = √δ it iterates on: the last solve's root
/// `near` of the same step where there was one on the rail, else the step's start `delta_a`'s
/// (0 off the rail: the cold start).
fn start(near: f64, delta_a: f64) -> f64 {
    if near > 0.0 { near } else { root_of(delta_a) }
}

/// √δ on the rail, 0 off it.
fn root_of(delta: f64) -> f64 {
    if delta > 0.0 { delta.sqrt() } else { 0.0 }
}

/// A node's step solved: the node y_b, the compression δ_b with its derivative in the wheel's
/// b, and √δ_b (0 off the rail), which the mean force and the next solve's start use as it is.
#[derive(Clone, Copy, Debug)]
struct NodeSolution {
    y: f64,
    delta: f64,
    d_delta: f64,
    root: f64,
}

/// Newton iterations of the node's scalar equation (it converges in a handful).
const NODE_ITERATIONS: usize = 60;

impl SeriesContact {
    /// The contact of a wheel of static load `load` on the track (k_t, c_t), replacing the
    /// model's linear support (k3, c3).
    pub fn new(c_h: f64, load: f64, (k_t, c_t): (f64, f64), (k3, c3): (f64, f64)) -> Self {
        SeriesContact {
            c_h,
            delta0: (load / c_h).powf(2.0 / 3.0),
            load,
            k_t,
            c_t,
            k3,
            c3,
        }
    }

    /// The contact force F(δ) and its stiffness dF/dδ (both 0 off the rail).
    pub fn force_of(&self, delta: f64) -> (f64, f64) {
        self.force_at(delta, root_of(delta))
    }

    /// [`Self::force_of`] with `root` = √δ already known. The node's Newton iterates on the
    /// root, and in binary floating point √ of a root's rounded square is the root to the bit,
    /// so handing it on gives the same numbers without taking the root again (a held force
    /// took seven square roots, five of them here).
    fn force_at(&self, delta: f64, root: f64) -> (f64, f64) {
        if delta <= 0.0 {
            return (0.0, 0.0);
        }
        (self.c_h * delta * root, 1.5 * self.c_h * root)
    }

    /// The compression at the wheel's coordinate `s` with the node at `y`.
    pub fn delta(&self, s: f64, y: f64) -> f64 {
        self.delta0 - s + y
    }

    /// The node at the step's end from `node` = [y_a, y_p] (at k and k−1), the wheel at `b`:
    /// y_b, δ_b, dδ_b/db and √δ_b.
    ///
    /// The step reads κ·(y_b − ŷ) = P − F(δ_b), κ = α·c_t/h + k_t, ŷ = c_t·(β·y_a − γ·y_p)/(hκ),
    /// with the variable-step BDF2's α = (1 + 2ω)/(1 + ω), β = 1 + ω, γ = ω²/(1 + ω) (3/2, 2
    /// and 1/2 at ω = 1); with y_b = b − δ0 + δ_b: κ·δ + C_H·δ^{3/2} = P − κ·(b − δ0 − ŷ),
    /// increasing in δ, one root. Off the rail (the right side ≤ 0) δ_b ≤ 0 and the node
    /// relaxes freely. Newton starts from `near`, the root √δ of a compression close to the
    /// root, where it is positive (a few iterations fewer than from the cold bounds, and no
    /// cube root); 0 is the cold start.
    fn node_solve(&self, b: f64, [y_a, y_p]: [f64; 2], step: Spacing, near: f64) -> NodeSolution {
        let damping = self.c_t * step.inv_h;
        let kappa = step.alpha * damping + self.k_t;
        let inv_kappa = 1.0 / kappa;
        let base = 0.5 * damping * (step.two_beta * y_a - step.two_gamma * y_p) * inv_kappa;
        self.node_with(b, base, (kappa, inv_kappa), near)
    }

    /// The node at the end of a step the wheel spends off the rail, from `a` to `b`: where
    /// the contact force is nil at both ends (by the step of [`Self::node_solve`]), the node's
    /// own relaxation, exact: y_b = P/k_t + (y_a − P/k_t)·e^{−h·k_t/c_t}, and the step's
    /// otherwise (an exact relaxation that would reach the wheel keeps the step's too, so
    /// the force the step held, nil, stays the node's).
    /// Newton starts from `near` where it is positive (the root √δ of the last solve), else
    /// from the step's start.
    pub fn node_after(&self, (a, b): (f64, f64), node: [f64; 2], step: Spacing, near: f64) -> f64 {
        let delta_a = self.delta(a, node[0]);
        let NodeSolution {
            y: y_b,
            delta: delta_b,
            ..
        } = self.node_solve(b, node, step, start(near, delta_a));
        let h = step.h;
        if self.c_t <= 0.0 || delta_a > 0.0 || delta_b > 0.0 {
            return y_b;
        }
        let rest = self.load / self.k_t;
        let exact = rest + (node[0] - rest) * (-h * self.k_t / self.c_t).exp();
        if self.delta(b, exact) > 0.0 {
            y_b
        } else {
            exact
        }
    }

    /// The node at rest under the wheel at `s`: k_t·y = P − F(δ) (a run's start).
    pub fn rest(&self, s: f64) -> f64 {
        self.node_with(s, 0.0, (self.k_t, 1.0 / self.k_t), 0.0).y
    }

    /// The root of κ·(y − base) = P − F(δ0 − b + y) (with 1/κ), Newton started from the root
    /// `near` = √δ where it is positive.
    fn node_with(
        &self,
        b: f64,
        base: f64,
        (kappa, inv_kappa): (f64, f64),
        near: f64,
    ) -> NodeSolution {
        let rhs = self.load - kappa * (b - self.delta0 - base);
        if rhs <= 0.0 {
            let y = base + self.load * inv_kappa;
            let delta = self.delta(b, y);
            let root = root_of(delta);
            return NodeSolution {
                y,
                delta,
                d_delta: -1.0,
                root,
            };
        }
        let mut t = self.node_start(near, rhs, inv_kappa);
        for _ in 0..NODE_ITERATIONS {
            let f = kappa * t * t + self.c_h * t * t * t - rhs;
            let next = t - f / (2.0 * kappa * t + 3.0 * self.c_h * t * t);
            // Newton's error after a step Δ is about g''/(2g')·Δ² ≤ Δ²/t here (g = κt² + C_H·t³),
            // so a step under 1e-8·t leaves t within 1e-16 of it: one iteration fewer than
            // waiting for a step of that size.
            let done = (t - next).abs() <= 1e-8 * t;
            t = next.max(0.5 * t);
            if done {
                break;
            }
        }
        let delta = t * t;
        // √(t²) = t holds where t² is a normal number; below it (a wheel a hair's breadth on
        // the rail) the root is taken from δ, as the force would take it.
        let root = if delta >= f64::MIN_POSITIVE {
            t
        } else {
            root_of(delta)
        };
        let stiffness = self.force_at(delta, root).1;
        NodeSolution {
            y: b - self.delta0 + delta,
            delta,
            d_delta: -kappa / (kappa + stiffness),
            root,
        }
    }

    /// Where the Newton of [`Self::node_with`] starts, in t = √δ, for the right side `rhs` > 0.
    ///
    /// κ·t² + C_H·t³ = rhs is convex and increasing in t; Newton from above (each term alone
    /// reaching rhs bounds the root) decreases monotonically onto it, and from below its first
    /// step lands above the root (convexity). A start `near` the root is capped by the first
    /// bound, which the cold start takes the smaller of with the second. The bound's square
    /// root is taken only where it is the start: a warm start below it (nearly every solve) is
    /// told by its square, off the chain of dependent operations a Newton iteration waits on.
    fn node_start(&self, near: f64, rhs: f64, inv_kappa: f64) -> f64 {
        let upper_squared = rhs * inv_kappa;
        if near > 0.0 && near * near <= upper_squared {
            near
        } else if near > 0.0 {
            upper_squared.sqrt()
        } else {
            upper_squared.sqrt().min((rhs / self.c_h).cbrt())
        }
    }

    /// The deviation held over a step of `h` from `a` to `b`, the node at `node` = [y_a, y_p]:
    /// the mean contact force ([`Self::mean_force_at`]) less the linear support's mean force over
    /// the step (exact for the linear spring and the damper: −k3·(a+b)/2 − c3·(b − a)/h), with
    /// its derivative in b.
    ///
    /// Its node's Newton starts from `near` where it is positive (the root √δ of a solve of the
    /// same step just before, at a b close by), else from the step's start; `near` ← the root
    /// √δ at b (0 off the rail), for the next.
    pub fn held(
        &self,
        (a, b): (f64, f64),
        (node, step): ([f64; 2], Spacing),
        near: &mut f64,
    ) -> (f64, f64) {
        let delta_a = self.delta(a, node[0]);
        let root_a = root_of(delta_a);
        let start = if *near > 0.0 { *near } else { root_a };
        let n = self.node_solve(b, node, step, start);
        *near = n.root;
        let (mean, slope) = self.mean_force_at((delta_a, root_a), (n.delta, n.root));
        let damping = self.c3 * step.inv_h;
        let held = mean - self.load + 0.5 * self.k3 * (a + b) + damping * (b - a);
        (held, slope * n.d_delta + 0.5 * self.k3 + damping)
    }

    /// The contact force held over a step from the compression `da` to `db`, and its
    /// derivative in db: F̄ = F_Q + r·(F_T − F_Q), F_Q = (Q(db) − Q(da))/(db − da) the discrete
    /// gradient of the contact's energy Q = 2/5·C_H·δ^{5/2}, F_T = (F(da) + F(db))/2, and
    /// r = k̄/(k̄ + k_t) with k̄ = (F(db) − F(da))/(db − da). On an undamped track (the node's
    /// balance at both ends, ΔF = −k_t·Δy) this is −ΔV/Δs of the series spring's energy
    /// V = Q + ½k_t·y² − P·y: the step conserves the car's energy. Both means are of second
    /// order, so F̄ is too. The roots √δ of both ends (0 off the rail) come with them, as the
    /// node's solve has them.
    fn mean_force_at(&self, (da, ra): (f64, f64), (db, rb): (f64, f64)) -> (f64, f64) {
        let ((fa, _), (fb, kb)) = (self.force_at(da, ra), self.force_at(db, rb));
        let (q_mean, k_bar) = self.secants((da, ra), (db, rb));
        let trapezoid = 0.5 * (fa + fb);
        // One division for each of the three denominators (the divisions were most of the
        // function's time).
        let inv_series = 1.0 / (k_bar + self.k_t);
        let r = k_bar * inv_series;
        let mean = q_mean + r * (trapezoid - q_mean);
        let gap = db - da;
        if gap.abs() <= 1e-6 * (da.abs() + db.abs()) {
            return (mean, 0.5 * kb);
        }
        let inv_gap = 1.0 / gap;
        let d_q = (fb - q_mean) * inv_gap;
        let d_k = (kb - k_bar) * inv_gap;
        let d_r = self.k_t * inv_series * inv_series * d_k;
        (
            mean,
            d_q + d_r * (trapezoid - q_mean) + r * (0.5 * kb - d_q),
        )
    }

    /// (Q(db) − Q(da))/(db − da) and (F(db) − F(da))/(db − da), written in t = √δ without
    /// the difference of nearly equal numbers when both are on the rail.
    fn secants(&self, (da, a): (f64, f64), (db, b): (f64, f64)) -> (f64, f64) {
        let c = self.c_h;
        match (da > 0.0, db > 0.0) {
            (true, true) => {
                let q = a.powi(4) + a.powi(3) * b + a * a * b * b + a * b.powi(3) + b.powi(4);
                let inv = 1.0 / (a + b);
                (0.4 * c * q * inv, c * (a * a + a * b + b * b) * inv)
            }
            (false, false) => (0.0, 0.0),
            _ => {
                let on = da.max(db);
                let gap = (db - da).abs();
                (0.4 * c * on.powf(2.5) / gap, c * on.powf(1.5) / gap)
            }
        }
    }

    /// The deviation at s moving at `rate`, the node at y: F(δ) − P less the linear support's
    /// −k3·s − c3·ṡ.
    pub fn force(&self, s: f64, rate: f64, y: f64) -> f64 {
        self.force_of(self.delta(s, y)).0 - self.load + self.k3 * s + self.c3 * rate
    }

    /// The rate of the wheel's lift −δ at s moving at `rate`, the node at y: ṡ − ẏ, the node's
    /// ẏ = (P − k_t·y − F(δ))/c_t (on an undamped track, from its balance: F'·ṡ/(k_t + F')).
    pub fn lift_rate(&self, s: f64, rate: f64, y: f64) -> f64 {
        let (f, k) = self.force_of(self.delta(s, y));
        let node = if self.c_t > 0.0 {
            (self.load - self.k_t * y - f) / self.c_t
        } else {
            k * rate / (self.k_t + k)
        };
        rate - node
    }

    /// The series stiffness at the static load: 1/(1/k_H + 1/k_t), k_H = 3/2·C_H·δ0^{1/2}.
    pub fn static_stiffness(&self) -> f64 {
        let k_h = self.force_of(self.delta0).1;
        1.0 / (1.0 / k_h + 1.0 / self.k_t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The node's step from the compression `near` (0: the cold start): (y_b, δ_b, dδ_b/db).
    fn node_step(
        c: &SeriesContact,
        b: f64,
        node: [f64; 2],
        step: Spacing,
        near: f64,
    ) -> (f64, f64, f64) {
        let n = c.node_solve(b, node, step, root_of(near));
        (n.y, n.delta, n.d_delta)
    }

    /// The mean force between two compressions.
    fn mean_force(c: &SeriesContact, da: f64, db: f64) -> (f64, f64) {
        c.mean_force_at((da, root_of(da)), (db, root_of(db)))
    }
    use crate::sim::car::nonlinear::track_in_series;

    fn contact(c_t: f64) -> SeriesContact {
        let (load, k3, c3, c_h) = (66_955.0, 65.1e6, 1e5, 9e10);
        let (k_t, c) = track_in_series(c_h, load, k3, c3).unwrap();
        SeriesContact::new(c_h, load, (k_t, c_t.min(c)), (k3, c3))
    }

    /// The mean force's derivative is its derivative; on an undamped track it is −ΔV/Δs.
    #[test]
    fn the_mean_force_is_the_series_springs_discrete_gradient() {
        let c = contact(0.0);
        let energy = |s: f64| {
            let y = c.rest(s);
            let d = c.delta(s, y).max(0.0);
            0.4 * c.c_h * d.powf(2.5) + 0.5 * c.k_t * y * y - c.load * y + c.load * s
        };
        for (a, b) in [
            (0.0, 1e-4),
            (5e-4, 1.3e-3),
            (1.0e-3, 1.2e-3),
            (-2e-4, -1e-4),
        ] {
            let (da, db) = (c.delta(a, c.rest(a)), c.delta(b, c.rest(b)));
            let (mean, slope) = mean_force(&c, da, db);
            // V counts the static load's P·s: the force it gives is F̄ − P.
            let want = c.load - (energy(b) - energy(a)) / (b - a);
            assert!(
                (mean - want).abs() < 1e-6 * c.load,
                "[{a}, {b}]: {mean} vs {want}"
            );
            let d = 1e-12;
            let fd = (mean_force(&c, da, db + d).0 - mean_force(&c, da, db - d).0) / (2.0 * d);
            assert!(
                (slope - fd).abs() <= 1e-5 * fd.abs() + 1.0,
                "{slope} vs {fd}"
            );
        }
    }

    /// A step after a step four times longer (a step's first piece) solves the node's
    /// equation with ẏ_b the derivative at t_b of the parabola through the three points
    /// (t_b − h − h/ω, y_p), (t_b − h, y_a), (t_b, y_b), written here as Lagrange's.
    #[test]
    fn the_node_steps_at_a_change_of_spacing() {
        let c = contact(1e9);
        let (h, w) = (2.5e-4, 0.25);
        let (tb, ta, tp) = (0.0, -h, -h - h / w);
        for (b, y_a, y_p) in [(2e-4, 1e-4, 0.2e-4), (-1e-3, 0.0, 1e-5), (3e-3, 5e-4, 4e-4)] {
            let (y_b, delta, _) = node_step(&c, b, [y_a, y_p], Spacing::new(h, w), 0.0);
            let rate = y_b * (1.0 / (tb - ta) + 1.0 / (tb - tp))
                + y_a * (tb - tp) / ((ta - tb) * (ta - tp))
                + y_p * (tb - ta) / ((tp - tb) * (tp - ta));
            let f = c.force_of(delta).0;
            let residual = (c.c_t * rate + c.k_t * y_b - c.load + f) / c.load;
            assert!(residual.abs() < 1e-11, "{b} {y_a}: {residual}");
        }
    }

    /// What [`SeriesContact::force_at`] relies on, checked on the arithmetic the tests run
    /// on: √ of a root's rounded square is the root to the bit, over the roots a compression
    /// has (10⁻⁷ to 1 m^½) and far beyond. That handing the root on changed no result was
    /// checked on whole studies, byte for byte (docs/performance.md).
    #[test]
    fn the_root_of_a_rounded_square_is_the_root() {
        let mut t: f64 = 1e-12;
        let mut checked = 0;
        while t < 1e3 {
            for k in 0..997u64 {
                let r = f64::from_bits(t.to_bits() + k * 7919);
                assert_eq!((r * r).sqrt(), r, "{r:e}");
                checked += 1;
            }
            t *= 1.013;
        }
        assert!(checked > 1_000_000, "{checked}");
    }

    /// The node's root does not depend on where its Newton starts: from far below, just
    /// below, just above and far above it, the compression is the cold start's to rounding.
    #[test]
    fn the_node_finds_its_root_from_any_start() {
        for c_t in [0.0, 1e9] {
            let c = contact(c_t);
            let step = Spacing::uniform(1e-3);
            for b in [-2e-3, -1e-4, 0.0, 0.5 * c.delta0, 0.95 * c.delta0] {
                let node = [1e-5, 0.0];
                let (_, cold, _) = node_step(&c, b, node, step, 0.0);
                assert!(cold > 0.0, "b {b}: the wheel is on the rail");
                for factor in [1e-6, 0.01, 0.5, 0.999, 1.001, 2.0, 100.0] {
                    let (_, warm, _) = node_step(&c, b, node, step, factor * cold);
                    assert!(
                        (warm - cold).abs() <= 4.0 * f64::EPSILON * cold,
                        "c_t {c_t}, b {b}, start {factor}·δ: {warm} vs {cold}"
                    );
                }
            }
        }
    }

    /// The node's step solves its equation, the static point is its fixed point, the series
    /// stiffness is k3, and the held force's slope is its derivative.
    #[test]
    fn the_node_solves_its_step_and_the_slope_is_the_derivative() {
        for c_t in [0.0, 1e9] {
            let c = contact(c_t);
            assert!((c.static_stiffness() - c.k3).abs() < 1e-9 * c.k3);
            let (y, delta, _) = node_step(&c, 0.0, [0.0; 2], Spacing::uniform(1e-3), 0.0);
            assert!(
                y.abs() < 1e-15 && (delta - c.delta0).abs() < 1e-15,
                "{y} {delta}"
            );
            assert!(c.rest(0.0).abs() < 1e-15);
            let h = 1e-3;
            for (b, y_a) in [(2e-4, 1e-4), (-1e-3, 0.0), (3e-3, 5e-4), (1.1e-3, 1.0e-3)] {
                let node = [y_a, 0.5 * y_a];
                let (y_b, delta, _) = node_step(&c, b, node, Spacing::uniform(h), 0.0);
                let f = c.force_of(delta).0;
                let rate = (3.0 * y_b - 4.0 * node[0] + node[1]) / (2.0 * h);
                let residual = (c.c_t * rate + c.k_t * y_b - c.load + f) / c.load;
                assert!(residual.abs() < 1e-12, "{b} {y_a}: {residual}");
                let d = 1e-10;
                let held = |b: f64| c.held((0.0, b), (node, Spacing::uniform(h)), &mut 0.0).0;
                let fd = (held(b + d) - held(b - d)) / (2.0 * d);
                let (_, slope) = c.held((0.0, b), (node, Spacing::uniform(h)), &mut 0.0);
                assert!(
                    (slope - fd).abs() <= 1e-4 * fd.abs(),
                    "{b}: {slope} vs {fd}"
                );
            }
        }
    }
}
