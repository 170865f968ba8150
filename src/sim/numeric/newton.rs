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
    for _ in 0..iterations {
        linearize(v, jacobian, step);
        for r in step.iter_mut() {
            *r = -*r;
        }
        solve_dense(jacobian, step, n).map_err(NewtonFailure::Singular)?;
        let mut converged = true;
        for (i, (vi, &d)) in v.iter_mut().zip(step.iter()).enumerate() {
            *vi += d;
            converged &= d.abs() <= tolerance(i, *vi);
        }
        if converged {
            return Ok(());
        }
    }
    Err(NewtonFailure::NotConverged(iterations))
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
