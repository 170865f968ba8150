//! Small dense linear systems, solved in place without allocating.

/// A system whose matrix has no usable pivot in `column` (zero, or not finite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Singular {
    pub column: usize,
}

/// Solve a·x = b in place (b ← x) by Gaussian elimination with partial pivoting, `a` a
/// row-major n × n (overwritten): for the small systems of a step, solved without
/// allocating. `Err(Singular)` for a zero or non-finite pivot.
pub fn solve_dense(a: &mut [f64], b: &mut [f64], n: usize) -> Result<(), Singular> {
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .expect("a column");
        if a[pivot * n + col] == 0.0 || !a[pivot * n + col].is_finite() {
            return Err(Singular { column: col });
        }
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        let d = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f != 0.0 {
                for k in col..n {
                    a[r * n + k] -= f * a[col * n + k];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..n).rev() {
        let tail: f64 = (r + 1..n).map(|k| a[r * n + k] * b[k]).sum();
        b[r] = (b[r] - tail) / a[r * n + r];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dense_solve_solves() {
        let a0 = [4.0, 1.0, 0.0, 2.0, 0.0, 3.0, 1.0, 1.0, 5.0];
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| a0[r * 3 + c] * x[c]).sum())
            .collect();
        let mut a = a0;
        solve_dense(&mut a, &mut b, 3).unwrap();
        for (u, v) in b.iter().zip(x) {
            assert!((u - v).abs() < 1e-14, "{u} vs {v}");
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(solve_dense(&mut singular, &mut [1.0, 1.0], 2).is_err());
    }
}
