//! A bounded, derivative-free minimiser over 1–4 parameters with constraints.
//!
//! The objective of a design study is a simulation: a few milliseconds to seconds per point,
//! no gradient, possibly a little rough (a maximum over speeds). So:
//!
//! - one parameter: a scan of the interval, then golden-section search between the neighbours
//!   of the best scan point. The scan makes the result at least as good as its own grid
//!   points, and guards against a second local optimum wider than a grid step;
//! - two to four parameters: Nelder–Mead (Lagarias et al. 1998 coefficients 1, 2, ½, ½) in the
//!   box scaled to [0, 1]ⁿ, trial points projected onto the box (so an optimum on a bound is
//!   reached, which a sine or logit transform only approaches), restarted once from the best
//!   point with a fresh simplex after it converges (the classic remedy for a collapsed simplex).
//!
//! Constraints are "every selected indicator within its limit". Points are ranked by Deb's
//! rules (Deb 2000, Comput. Methods Appl. Mech. Engrg. 186): a feasible point beats an
//! infeasible one; two feasible points compare by objective; two infeasible ones by their
//! violation. So the search walks towards the feasible region first and then optimises in it,
//! and when no point is feasible it ends at the least infeasible one, which the caller reports
//! as such.

/// What one evaluation of the problem found: the objective (minimised) and the constraint
/// violation, ≥ 0, zero exactly when the point is feasible.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub objective: f64,
    pub violation: f64,
}

/// One evaluated point.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    pub x: Vec<f64>,
    pub outcome: Outcome,
}

impl Trial {
    pub fn feasible(&self) -> bool {
        self.outcome.violation <= 0.0
    }

    /// Deb's rules; NaN objectives or violations rank last.
    pub fn better_than(&self, other: &Trial) -> bool {
        rank(&self.outcome) < rank(&other.outcome)
    }
}

/// A total order: (infeasible?, violation or objective), NaN last.
fn rank(o: &Outcome) -> (u8, f64) {
    let key = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
    if o.violation.is_nan() || o.objective.is_nan() {
        (2, 0.0)
    } else if o.violation <= 0.0 {
        (0, key(o.objective))
    } else {
        (1, key(o.violation))
    }
}

/// The box of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

impl Bounds {
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(x, (lo, hi))| ((x - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    fn at_unit(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(u, (lo, hi))| {
                let u = u.clamp(0.0, 1.0);
                // Exactly the bound at 0 and 1, so "ended at a bound" is decidable.
                if u == 1.0 { *hi } else { lo + u * (hi - lo) }
            })
            .collect()
    }

    /// The centre of the box.
    pub fn centre(&self) -> Vec<f64> {
        self.at_unit(&vec![0.5; self.dim()])
    }
}

/// When to stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Evaluations at most (every evaluation counts, the scan included).
    pub max_evaluations: usize,
    /// Converged when the simplex (or bracket) is this small, as a fraction of each range.
    pub x_tol: f64,
    /// Points of the 1-D scan, ends included.
    pub scan_points: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_evaluations: 100,
            x_tol: 1e-6,
            scan_points: 9,
        }
    }
}

/// The best point and every evaluation in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    pub best: Trial,
    pub trace: Vec<Trial>,
}

/// Counts evaluations, records the trace and stops at the budget.
struct Evaluator<'a, E> {
    f: &'a mut dyn FnMut(&[f64]) -> Result<Outcome, E>,
    bounds: &'a Bounds,
    trace: Vec<Trial>,
    budget: usize,
}

impl<E> Evaluator<'_, E> {
    fn exhausted(&self) -> bool {
        self.trace.len() >= self.budget
    }

    /// Evaluates the point at unit coordinates `u`.
    fn eval(&mut self, u: &[f64]) -> Result<Trial, E> {
        let x = self.bounds.at_unit(u);
        let outcome = (self.f)(&x)?;
        let trial = Trial { x, outcome };
        self.trace.push(trial.clone());
        Ok(trial)
    }

    fn best(&self) -> Trial {
        let mut best = self.trace[0].clone();
        for t in &self.trace[1..] {
            if t.better_than(&best) {
                best = t.clone();
            }
        }
        best
    }
}

/// Minimises `f` over `bounds`, starting from `start` (the centre of the box if `None`; only
/// Nelder–Mead uses it). Errors of `f` end the search and are returned.
///
/// # Panics
/// If the bounds are empty, have 0 or more than 8 dimensions, or lo ≥ hi somewhere: the
/// caller validates them.
pub fn minimize<E>(
    f: &mut dyn FnMut(&[f64]) -> Result<Outcome, E>,
    bounds: &Bounds,
    start: Option<&[f64]>,
    settings: &Settings,
) -> Result<Search, E> {
    let n = bounds.dim();
    assert!((1..=8).contains(&n) && bounds.hi.len() == n, "bad bounds");
    assert!(bounds.lo.iter().zip(&bounds.hi).all(|(l, h)| l < h));
    let mut ev = Evaluator {
        f,
        bounds,
        trace: Vec::new(),
        budget: settings.max_evaluations.max(1),
    };
    if n == 1 {
        scan_then_golden(&mut ev, settings)?;
    } else {
        let u0 = start.map_or_else(|| vec![0.5; n], |x| bounds.to_unit(x));
        nelder_mead(&mut ev, u0, 0.25, settings)?;
        if !ev.exhausted() {
            let restart = bounds.to_unit(&ev.best().x);
            nelder_mead(&mut ev, restart, 0.05, settings)?;
        }
    }
    Ok(Search {
        best: ev.best(),
        trace: ev.trace,
    })
}

fn scan_then_golden<E>(ev: &mut Evaluator<E>, settings: &Settings) -> Result<(), E> {
    let points = settings.scan_points.clamp(3, ev.budget.max(3));
    let mut scan = Vec::with_capacity(points);
    for k in 0..points {
        if ev.exhausted() {
            return Ok(());
        }
        let u = k as f64 / (points - 1) as f64;
        scan.push(ev.eval(&[u])?);
    }
    let best = (0..points)
        .reduce(|b, k| if scan[k].better_than(&scan[b]) { k } else { b })
        .expect("at least three scan points");
    let step = 1.0 / (points - 1) as f64;
    let lo = (best as f64 - 1.0).max(0.0) * step;
    let hi = ((best + 1) as f64 * step).min(1.0);
    golden(ev, lo, hi, settings.x_tol)
}

/// Golden-section search on [a, b] (unit coordinates) by Deb's rules.
fn golden<E>(ev: &mut Evaluator<E>, mut a: f64, mut b: f64, tol: f64) -> Result<(), E> {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    if ev.exhausted() {
        return Ok(());
    }
    let mut fc = ev.eval(&[c])?;
    if ev.exhausted() {
        return Ok(());
    }
    let mut fd = ev.eval(&[d])?;
    while b - a > tol && !ev.exhausted() {
        if !fd.better_than(&fc) {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = ev.eval(&[c])?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = ev.eval(&[d])?;
        }
    }
    Ok(())
}

/// Nelder–Mead in unit coordinates with projection onto the box.
fn nelder_mead<E>(
    ev: &mut Evaluator<E>,
    start: Vec<f64>,
    size: f64,
    settings: &Settings,
) -> Result<(), E> {
    let n = start.len();
    let mut simplex = Vec::with_capacity(n + 1);
    for k in 0..=n {
        if ev.exhausted() {
            return Ok(());
        }
        let mut u = start.clone();
        if k > 0 {
            // Step inwards when the start sits on the upper half, so no vertex is clamped
            // onto another.
            let i = k - 1;
            u[i] = if u[i] + size <= 1.0 {
                u[i] + size
            } else {
                u[i] - size
            };
        }
        simplex.push((u.clone(), ev.eval(&u)?));
    }
    while !ev.exhausted() {
        simplex.sort_by(|a, b| rank(&a.1.outcome).partial_cmp(&rank(&b.1.outcome)).unwrap());
        if diameter(&simplex) <= settings.x_tol {
            return Ok(());
        }
        step(ev, &mut simplex)?;
    }
    Ok(())
}

type Vertex = (Vec<f64>, Trial);

fn diameter(simplex: &[Vertex]) -> f64 {
    let best = &simplex[0].0;
    simplex[1..]
        .iter()
        .flat_map(|(u, _)| u.iter().zip(best).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

fn along(centroid: &[f64], worst: &[f64], t: f64) -> Vec<f64> {
    centroid
        .iter()
        .zip(worst)
        .map(|(c, w)| (c + t * (c - w)).clamp(0.0, 1.0))
        .collect()
}

/// One Nelder–Mead step on a sorted simplex: reflect, expand, contract or shrink.
fn step<E>(ev: &mut Evaluator<E>, simplex: &mut [Vertex]) -> Result<(), E> {
    let n = simplex.len() - 1;
    let mut centroid = vec![0.0; n];
    for (u, _) in &simplex[..n] {
        for (c, x) in centroid.iter_mut().zip(u) {
            *c += x / n as f64;
        }
    }
    let worst = simplex[n].0.clone();
    let ur = along(&centroid, &worst, 1.0);
    let r = ev.eval(&ur)?;
    if r.better_than(&simplex[0].1) {
        if ev.exhausted() {
            simplex[n] = (ur, r);
            return Ok(());
        }
        let ue = along(&centroid, &worst, 2.0);
        let e = ev.eval(&ue)?;
        simplex[n] = if e.better_than(&r) { (ue, e) } else { (ur, r) };
        return Ok(());
    }
    if r.better_than(&simplex[n - 1].1) {
        simplex[n] = (ur, r);
        return Ok(());
    }
    if ev.exhausted() {
        return Ok(());
    }
    // Outside contraction when the reflection beat the worst, inside otherwise.
    let outside = r.better_than(&simplex[n].1);
    let uc = along(&centroid, &worst, if outside { 0.5 } else { -0.5 });
    let c = ev.eval(&uc)?;
    let reference = if outside { &r } else { &simplex[n].1 };
    if c.better_than(reference) || !reference.better_than(&c) {
        simplex[n] = (uc, c);
        return Ok(());
    }
    shrink(ev, simplex)
}

fn shrink<E>(ev: &mut Evaluator<E>, simplex: &mut [Vertex]) -> Result<(), E> {
    let best = simplex[0].0.clone();
    for vertex in simplex.iter_mut().skip(1) {
        if ev.exhausted() {
            return Ok(());
        }
        let u: Vec<f64> = vertex
            .0
            .iter()
            .zip(&best)
            .map(|(x, b)| b + 0.5 * (x - b))
            .collect();
        let t = ev.eval(&u)?;
        *vertex = (u, t);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn unconstrained(
        f: impl Fn(&[f64]) -> f64,
    ) -> impl FnMut(&[f64]) -> Result<Outcome, Infallible> {
        move |x| {
            Ok(Outcome {
                objective: f(x),
                violation: 0.0,
            })
        }
    }

    fn run(
        f: &mut dyn FnMut(&[f64]) -> Result<Outcome, Infallible>,
        lo: &[f64],
        hi: &[f64],
        budget: usize,
    ) -> Search {
        let bounds = Bounds {
            lo: lo.to_vec(),
            hi: hi.to_vec(),
        };
        let settings = Settings {
            max_evaluations: budget,
            ..Settings::default()
        };
        minimize(f, &bounds, None, &settings).unwrap()
    }

    #[test]
    fn rosenbrock_in_two_dimensions() {
        let mut f = unconstrained(|x| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2));
        let s = run(&mut f, &[-2.0, -1.0], &[2.0, 3.0], 600);
        assert!(
            (s.best.x[0] - 1.0).abs() < 1e-3 && (s.best.x[1] - 1.0).abs() < 2e-3,
            "{:?}",
            s.best
        );
        assert!(s.trace.len() <= 600);
    }

    #[test]
    fn a_quadratic_in_four_dimensions() {
        let target = [0.3, -1.2, 2.5, 7.0];
        let mut f = unconstrained(|x| {
            x.iter()
                .zip(&target)
                .enumerate()
                .map(|(i, (a, b))| (i + 1) as f64 * (a - b).powi(2))
                .sum()
        });
        let s = run(&mut f, &[-5.0; 4], &[10.0; 4], 1500);
        for (x, t) in s.best.x.iter().zip(&target) {
            assert!((x - t).abs() < 1e-3, "{:?}", s.best.x);
        }
    }

    #[test]
    fn optima_on_bounds_are_reached_exactly() {
        // Minimum at (3, 3) outside the box [0,1]×[0,2]: the corner (1, 2).
        let mut f = unconstrained(|x| (x[0] - 3.0).powi(2) + (x[1] - 3.0).powi(2));
        let s = run(&mut f, &[0.0, 0.0], &[1.0, 2.0], 300);
        assert_eq!(s.best.x, vec![1.0, 2.0]);
        let mut g = unconstrained(|x| x[0]);
        let s = run(&mut g, &[2.0], &[5.0], 50);
        assert_eq!(s.best.x, vec![2.0]);
    }

    #[test]
    fn one_dimension_beats_every_point_of_a_fine_sweep() {
        // Two local minima; the global one is narrow-ish, near x = 2.2.
        let h = |x: f64| (3.0 * x).sin() + 0.1 * (x - 2.0).powi(2);
        let mut f = unconstrained(move |x| h(x[0]));
        let s = run(&mut f, &[-3.0], &[4.0], 80);
        let sweep = (0..=1000)
            .map(|k| h(-3.0 + 7.0 * k as f64 / 1000.0))
            .fold(f64::INFINITY, f64::min);
        assert!(
            s.best.outcome.objective <= sweep,
            "{} vs {sweep}",
            s.best.outcome.objective
        );
        assert!(s.trace.len() <= 80);
    }

    #[test]
    fn constraints_are_honoured_and_the_active_one_is_found() {
        // Maximise x + y (minimise its negative) subject to x² + y² ≤ 1 in [0, 2]²:
        // the optimum is (1/√2, 1/√2).
        let mut f = |x: &[f64]| -> Result<Outcome, Infallible> {
            Ok(Outcome {
                objective: -(x[0] + x[1]),
                violation: (x[0] * x[0] + x[1] * x[1] - 1.0).max(0.0),
            })
        };
        let s = run(&mut f, &[0.0, 0.0], &[2.0, 2.0], 800);
        assert!(s.best.feasible());
        let r = std::f64::consts::FRAC_1_SQRT_2;
        assert!(
            (s.best.x[0] - r).abs() < 5e-3 && (s.best.x[1] - r).abs() < 5e-3,
            "{:?}",
            s.best
        );
        // Every point ranked above the best is infeasible.
        assert!(s.trace.iter().all(|t| !t.better_than(&s.best)));
    }

    #[test]
    fn with_no_feasible_point_the_least_infeasible_is_returned() {
        // Violation |x − 0.7| + 1: never feasible, least infeasible at 0.7.
        let mut f = |x: &[f64]| -> Result<Outcome, Infallible> {
            Ok(Outcome {
                objective: x[0],
                violation: (x[0] - 0.7).abs() + 1.0,
            })
        };
        let s = run(&mut f, &[0.0], &[1.0], 60);
        assert!(!s.best.feasible());
        assert!((s.best.x[0] - 0.7).abs() < 1e-4, "{:?}", s.best);
    }

    #[test]
    fn errors_stop_the_search_and_the_budget_is_kept() {
        let mut calls = 0;
        let mut f = |_: &[f64]| -> Result<Outcome, String> {
            calls += 1;
            if calls == 5 {
                Err("boom".into())
            } else {
                Ok(Outcome {
                    objective: 1.0,
                    violation: 0.0,
                })
            }
        };
        let bounds = Bounds {
            lo: vec![0.0, 0.0],
            hi: vec![1.0, 1.0],
        };
        let err = minimize(&mut f, &bounds, None, &Settings::default()).unwrap_err();
        assert_eq!(err, "boom");
        let mut flat = unconstrained(|_| 1.0);
        let s = run(&mut flat, &[0.0, 0.0, 0.0], &[1.0, 1.0, 1.0], 17);
        assert_eq!(s.trace.len(), 17);
    }

    #[test]
    fn deb_ranking() {
        let t = |objective, violation| Trial {
            x: vec![],
            outcome: Outcome {
                objective,
                violation,
            },
        };
        assert!(t(5.0, 0.0).better_than(&t(-5.0, 0.1)));
        assert!(t(1.0, 0.0).better_than(&t(2.0, 0.0)));
        assert!(t(9.0, 0.1).better_than(&t(-9.0, 0.2)));
        assert!(t(9.0, 0.0).better_than(&t(f64::NAN, 0.0)));
    }
}
