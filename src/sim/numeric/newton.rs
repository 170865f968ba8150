//! Newton's method on a few unknowns, without allocating: the caller owns the workspace.

use super::dense::{Singular, solve_dense};

/// Why Newton's method stopped without a root.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NewtonFailure {
    /// The Jacobian had no usable pivot.
    Singular(Singular),
    /// The steps had not shrunk below the tolerance after this many iterations.
    NotConverged(usize),
}

/// The buffers of a solve on n unknowns: the Jacobian (row-major n × n) and the step (n).
pub struct NewtonWork<'a> {
    pub jacobian: &'a mut [f64],
    pub step: &'a mut [f64],
}

/// Newton's method for F(v) = 0 from `v` (the root into `v`): each iteration asks
/// `linearize(v, jacobian, residual)` for J(v) (row-major, n × n) and F(v), solves
/// J·Δ = −F(v) and takes v ← v + Δ, until every |Δ_i| ≤ `tolerance(i, v_i)` (v_i after the
/// step), at most `iterations` times.
pub fn newton(
    v: &mut [f64],
    iterations: usize,
    work: NewtonWork<'_>,
    mut linearize: impl FnMut(&[f64], &mut [f64], &mut [f64]),
    tolerance: impl Fn(usize, f64) -> f64,
) -> Result<(), NewtonFailure> {
    let n = v.len();
    let (jacobian, step) = (&mut work.jacobian[..n * n], &mut work.step[..n]);
    let mut last = f64::NAN;
    for _ in 0..iterations {
        linearize(v, jacobian, step);
        for r in step.iter_mut() {
            *r = -*r;
        }
        solve_dense(jacobian, step, n).map_err(NewtonFailure::Singular)?;
        let size = step.iter().fold(0.0, |m: f64, d| m.max(d.abs()));
        let left = ahead(size / last);
        let mut converged = true;
        for (i, (vi, &d)) in v.iter_mut().zip(step.iter()).enumerate() {
            *vi += d;
            converged &= (left * d).abs() <= tolerance(i, *vi);
        }
        if converged {
            return Ok(());
        }
        last = size;
    }
    Err(NewtonFailure::NotConverged(iterations))
}

/// How far the root still is after a step, over the step, from θ = |Δ_k|/|Δ_{k−1}| (the
/// largest entries), where the steps contract (θ ≤ 1/2): θ/(1 − θ), the sum of the steps to
/// come were each θ times the last (a bound for a linear contraction, which Newton's quadratic
/// one beats); 1 otherwise, and at the first step (θ NaN), where the step is the only measure.
/// Stopping on it saves the iteration that would only confirm a root already within the
/// tolerance (E. Hairer, G. Wanner, Solving ordinary differential equations II, §IV.8).
fn ahead(theta: f64) -> f64 {
    if theta <= 0.5 {
        theta / (1.0 - theta)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x² + y² = 4, x·y = 1 from (2, 0.3): the root near (1.932, 0.518), quadratically.
    #[test]
    fn newton_finds_the_root_of_a_small_system() {
        let mut v = [2.0, 0.3];
        let (mut jac, mut step) = ([0.0; 4], [0.0; 2]);
        let work = NewtonWork {
            jacobian: &mut jac,
            step: &mut step,
        };
        let mut calls = 0;
        let system = |v: &[f64], j: &mut [f64], f: &mut [f64]| {
            calls += 1;
            let (x, y) = (v[0], v[1]);
            f[0] = x * x + y * y - 4.0;
            f[1] = x * y - 1.0;
            j.copy_from_slice(&[2.0 * x, 2.0 * y, y, x]);
        };
        newton(&mut v, 20, work, system, |_, _| 1e-14).unwrap();
        let x = (2.0 + 3f64.sqrt()).sqrt();
        assert!(
            (v[0] - x).abs() < 1e-13 && (v[1] - 1.0 / x).abs() < 1e-13,
            "{v:?}"
        );
        assert!(calls <= 7, "{calls} iterations: not quadratic");
    }

    /// x² + y² = 4, x·y = 1 from (2, 0.3) at the tolerance `tol`: the root found, and the
    /// iterations taken.
    fn circle_and_hyperbola(tol: f64) -> ([f64; 2], usize) {
        let (mut jac, mut step) = ([0.0; 4], [0.0; 2]);
        let mut v = [2.0, 0.3];
        let mut calls = 0;
        let system = |v: &[f64], j: &mut [f64], f: &mut [f64]| {
            calls += 1;
            f[0] = v[0] * v[0] + v[1] * v[1] - 4.0;
            f[1] = v[0] * v[1] - 1.0;
            j.copy_from_slice(&[2.0 * v[0], 2.0 * v[1], v[1], v[0]]);
        };
        let work = NewtonWork {
            jacobian: &mut jac,
            step: &mut step,
        };
        newton(&mut v, 20, work, system, |_, _| tol).unwrap();
        (v, calls)
    }

    /// Stopping where the contraction says the root is within the tolerance keeps the
    /// promise: the root found is within the tolerance of the exact one, for the quadratic
    /// convergence of a simple root and the linear one (θ = 1/2) of a double root, x² = 0
    /// shifted to x = 1; and the simple root is found without the iteration that would only
    /// confirm it.
    #[test]
    fn newton_stops_within_its_tolerance() {
        let x = (2.0 + 3f64.sqrt()).sqrt();
        for tol in [1e-4, 1e-8, 1e-12] {
            let (v, calls) = circle_and_hyperbola(tol);
            let error = (v[0] - x).abs().max((v[1] - 1.0 / x).abs());
            assert!(
                error <= tol,
                "tolerance {tol}: {error:.1e} in {calls} calls"
            );
            let (mut jac, mut step) = ([0.0; 1], [0.0; 1]);
            let mut u = [3.0];
            let double = |v: &[f64], j: &mut [f64], f: &mut [f64]| {
                f[0] = (v[0] - 1.0) * (v[0] - 1.0);
                j[0] = 2.0 * (v[0] - 1.0);
            };
            let work = NewtonWork {
                jacobian: &mut jac,
                step: &mut step,
            };
            newton(&mut u, 200, work, double, |_, _| tol).unwrap();
            assert!((u[0] - 1.0).abs() <= tol, "tolerance {tol}: {}", u[0] - 1.0);
        }
        // The steps are 2.1e-1, 1.4e-2, 1.0e-4, 7.1e-9 and 6.2e-17: the fourth leaves at most
        // θ/(1 − θ)·|Δ| = 4.9e-13 to go, within 1e-12, so no fifth is taken.
        assert_eq!(circle_and_hyperbola(1e-12).1, 4);
    }

    #[test]
    fn newton_says_why_it_stopped() {
        let (mut jac, mut step) = ([0.0; 1], [0.0; 1]);
        let mut v = [1.0];
        let flat = |_: &[f64], j: &mut [f64], f: &mut [f64]| {
            j[0] = 0.0;
            f[0] = 1.0;
        };
        let work = NewtonWork {
            jacobian: &mut jac,
            step: &mut step,
        };
        let err = newton(&mut v, 5, work, flat, |_, _| 1e-12).unwrap_err();
        assert_eq!(err, NewtonFailure::Singular(Singular { column: 0 }));
        let mut v = [1.0];
        // |x| + 1 = 0 has no root: the steps never settle.
        let rootless = |v: &[f64], j: &mut [f64], f: &mut [f64]| {
            j[0] = v[0].signum();
            f[0] = v[0].abs() + 1.0;
        };
        let work = NewtonWork {
            jacobian: &mut jac,
            step: &mut step,
        };
        let err = newton(&mut v, 5, work, rootless, |_, _| 1e-12).unwrap_err();
        assert_eq!(err, NewtonFailure::NotConverged(5));
    }
}
