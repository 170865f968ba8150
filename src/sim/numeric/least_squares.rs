//! Bounded least squares for calibration: minimise Σ r_i² over a box, r_i the relative
//! deviations of the model from its targets.
//!
//! Levenberg–Marquardt (Marquardt 1963, with the diagonal scaling of JᵀJ) in the box scaled to
//! [0, 1]ⁿ, the Jacobian by forward differences (stepping inwards at an upper bound), trial
//! points projected onto the box. With 1–4 parameters and a handful of targets the normal
//! equations are tiny and well conditioned once scaled. A parameter whose step keeps pushing
//! it against a bound stays there; the result says which ended at a bound, since a fit that
//! needs a parameter outside its plausible range is the most important thing a calibration
//! can reveal.

use nalgebra::{DMatrix, DVector};

/// The fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Fitted parameters, in the units of the bounds.
    pub x: Vec<f64>,
    /// Residuals at `x`.
    pub residuals: Vec<f64>,
    /// Σ r_i².
    pub cost: f64,
    /// Per parameter: `Some("lower")`/`Some("upper")` when it ended on that bound.
    pub at_bound: Vec<Option<&'static str>>,
    /// Every evaluation: the point and its cost, in order.
    pub trace: Vec<(Vec<f64>, f64)>,
    /// Why it stopped.
    pub stop: &'static str,
}

/// The residual function: parameters → relative deviations, or the simulator's error.
pub type Residuals<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<f64>, E> + 'a;

struct Problem<'a, 'b, E> {
    f: &'a mut Residuals<'b, E>,
    lo: &'a [f64],
    hi: &'a [f64],
    trace: Vec<(Vec<f64>, f64)>,
    budget: usize,
}

impl<E> Problem<'_, '_, E> {
    fn x(&self, u: &[f64]) -> Vec<f64> {
        u.iter()
            .zip(self.lo.iter().zip(self.hi))
            .map(|(u, (lo, hi))| {
                if *u >= 1.0 {
                    *hi
                } else {
                    lo + u.max(0.0) * (hi - lo)
                }
            })
            .collect()
    }

    fn residuals(&mut self, u: &[f64]) -> Result<Vec<f64>, E> {
        let x = self.x(u);
        let r = (self.f)(&x)?;
        self.trace.push((x, cost(&r)));
        Ok(r)
    }

    fn exhausted(&self) -> bool {
        self.trace.len() >= self.budget
    }
}

fn cost(r: &[f64]) -> f64 {
    let c: f64 = r.iter().map(|x| x * x).sum();
    if c.is_nan() { f64::INFINITY } else { c }
}

/// Fits the residual function `f` over [lo, hi] from `start` (the centre if `None`) with at
/// most `max_evaluations` evaluations of `f`.
///
/// # Panics
/// If the bounds are empty or lo ≥ hi somewhere.
pub fn fit<E>(
    f: &mut Residuals<'_, E>,
    lo: &[f64],
    hi: &[f64],
    start: Option<&[f64]>,
    max_evaluations: usize,
) -> Result<Fit, E> {
    let n = lo.len();
    assert!(n > 0 && hi.len() == n && lo.iter().zip(hi).all(|(l, h)| l < h));
    let mut p = Problem {
        f,
        lo,
        hi,
        trace: Vec::new(),
        budget: max_evaluations.max(n + 2),
    };
    let mut u = unit_start(start, lo, hi);
    let mut r = p.residuals(&u)?;
    let stop = descend(&mut p, &mut u, &mut r)?;
    let x = p.x(&u);
    let at_bound = u.iter().map(|&ui| bound_reached(ui)).collect();
    Ok(Fit {
        x,
        cost: cost(&r),
        residuals: r,
        at_bound,
        trace: p.trace,
        stop,
    })
}

/// The start in unit coordinates: `start` clamped into the box, or its centre.
fn unit_start(start: Option<&[f64]>, lo: &[f64], hi: &[f64]) -> Vec<f64> {
    match start {
        Some(x) => x
            .iter()
            .zip(lo.iter().zip(hi))
            .map(|(x, (l, h))| ((x - l) / (h - l)).clamp(0.0, 1.0))
            .collect(),
        None => vec![0.5; lo.len()],
    }
}

/// Levenberg–Marquardt steps from `u` (residuals `r`) until the cost stops falling or the
/// budget is spent; why it stopped.
fn descend<E>(
    p: &mut Problem<'_, '_, E>,
    u: &mut Vec<f64>,
    r: &mut Vec<f64>,
) -> Result<&'static str, E> {
    let mut lambda = 1e-3;
    loop {
        if cost(r) == 0.0 {
            return Ok("exact fit");
        }
        if p.exhausted() {
            return Ok("evaluation budget reached");
        }
        let Some(jac) = jacobian(p, u, r)? else {
            return Ok("evaluation budget reached");
        };
        match lm_steps(p, u, r, &jac, &mut lambda)? {
            Step::Accepted(un, rn) => {
                let gain = cost(r) - cost(&rn);
                let small = gain <= 1e-14 * cost(r).max(1e-300);
                (*u, *r) = (un, rn);
                if small {
                    return Ok("converged: the cost no longer decreases");
                }
            }
            Step::Stalled => return Ok("converged: no step lowers the cost"),
            Step::Budget => return Ok("evaluation budget reached"),
        }
    }
}

/// Which bound a unit coordinate sits on, if any.
fn bound_reached(ui: f64) -> Option<&'static str> {
    match ui {
        v if v <= 0.0 => Some("lower"),
        v if v >= 1.0 => Some("upper"),
        _ => None,
    }
}

/// Forward differences in unit coordinates, h = 1e-6 (inwards at the upper bound); `None` when
/// the budget runs out.
fn jacobian<E>(
    p: &mut Problem<'_, '_, E>,
    u: &[f64],
    r: &[f64],
) -> Result<Option<DMatrix<f64>>, E> {
    const H: f64 = 1e-6;
    let mut jac = DMatrix::zeros(r.len(), u.len());
    for j in 0..u.len() {
        if p.exhausted() {
            return Ok(None);
        }
        let h = if u[j] + H <= 1.0 { H } else { -H };
        let mut up = u.to_vec();
        up[j] += h;
        let rp = p.residuals(&up)?;
        for i in 0..r.len() {
            jac[(i, j)] = (rp[i] - r[i]) / h;
        }
    }
    Ok(Some(jac))
}

enum Step {
    Accepted(Vec<f64>, Vec<f64>),
    Stalled,
    Budget,
}

/// Raise λ until a projected step lowers the cost; lower it after success.
fn lm_steps<E>(
    p: &mut Problem<'_, '_, E>,
    u: &[f64],
    r: &[f64],
    jac: &DMatrix<f64>,
    lambda: &mut f64,
) -> Result<Step, E> {
    // Parameters on a bound that the gradient pushes outwards are held there (the active
    // set); the step is solved for the others, so a clamped coordinate cannot spoil it.
    let g_full = jac.transpose() * DVector::from_column_slice(r);
    let free: Vec<usize> = (0..u.len())
        .filter(|&i| !((u[i] >= 1.0 && g_full[i] < 0.0) || (u[i] <= 0.0 && g_full[i] > 0.0)))
        .collect();
    if free.is_empty() {
        return Ok(Step::Stalled);
    }
    let jf = jac.select_columns(&free);
    let jtj = jf.transpose() * &jf;
    let g = jf.transpose() * DVector::from_column_slice(r);
    let c0 = cost(r);
    while *lambda < 1e12 {
        if p.exhausted() {
            return Ok(Step::Budget);
        }
        let mut a = jtj.clone();
        for i in 0..free.len() {
            a[(i, i)] += *lambda * jtj[(i, i)].max(1e-12);
        }
        let Some(delta) = a.lu().solve(&(-&g)) else {
            *lambda *= 10.0;
            continue;
        };
        let mut un = u.to_vec();
        for (k, &i) in free.iter().enumerate() {
            un[i] = (u[i] + delta[k]).clamp(0.0, 1.0);
        }
        if un == u {
            return Ok(Step::Stalled);
        }
        let rn = p.residuals(&un)?;
        if cost(&rn) < c0 {
            *lambda = (*lambda / 3.0).max(1e-12);
            return Ok(Step::Accepted(un, rn));
        }
        *lambda *= 4.0;
    }
    Ok(Step::Stalled)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// Relative deviations of y = a·exp(b·t) from targets at t = 0, 1, 2.
    fn exponential(targets: [f64; 3]) -> impl FnMut(&[f64]) -> Result<Vec<f64>, Infallible> {
        move |x| {
            Ok((0..3)
                .map(|k| (x[0] * (x[1] * k as f64).exp() - targets[k]) / targets[k])
                .collect())
        }
    }

    #[test]
    fn reachable_targets_are_fitted_exactly() {
        let truth = [2.5, 0.4];
        let t = [0, 1, 2].map(|k| truth[0] * (truth[1] * k as f64).exp());
        let fit = fit(&mut exponential(t), &[0.1, -1.0], &[10.0, 1.0], None, 200).unwrap();
        assert!(
            (fit.x[0] - 2.5).abs() < 1e-6 && (fit.x[1] - 0.4).abs() < 1e-6,
            "{fit:?}"
        );
        assert!(fit.residuals.iter().all(|r| r.abs() < 1e-7));
        assert_eq!(fit.at_bound, vec![None, None]);
        assert!(fit.trace.len() <= 200);
    }

    #[test]
    fn a_parameter_held_by_its_bound_is_reported() {
        // Truth b = 0.4 but b ≤ 0.2: b ends at its upper bound, the residuals stay.
        let t = [0, 1, 2].map(|k| 2.5 * (0.4 * k as f64).exp());
        let fit = fit(&mut exponential(t), &[0.1, -1.0], &[10.0, 0.2], None, 300).unwrap();
        assert_eq!(fit.at_bound, vec![None, Some("upper")]);
        assert_eq!(fit.x[1], 0.2);
        assert!(fit.cost > 1e-3);
        // At the bound, a is the best a for b = 0.2: the cost is stationary in a.
        let c = |a: f64| {
            let r = exponential(t)(&[a, 0.2]).unwrap();
            r.iter().map(|x| x * x).sum::<f64>()
        };
        let h = 1e-4 * fit.x[0];
        assert!(c(fit.x[0]) <= c(fit.x[0] + h) && c(fit.x[0]) <= c(fit.x[0] - h));
    }

    #[test]
    fn inconsistent_targets_end_at_the_least_squares_compromise() {
        // One parameter, two targets 1 and 3 for the same value, residuals (a−1)/1 and
        // (a−3)/3: d/da of their squares vanishes at (a−1) + (a−3)/9 = 0, a = 1.2.
        let mut f = |x: &[f64]| -> Result<Vec<f64>, Infallible> {
            Ok(vec![x[0] - 1.0, (x[0] - 3.0) / 3.0])
        };
        let fit = fit(&mut f, &[0.0], &[10.0], None, 100).unwrap();
        assert!((fit.x[0] - 1.2).abs() < 1e-6, "{fit:?}");
    }
}
