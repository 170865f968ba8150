//! Small dense linear systems, solved in place without allocating, or factored once and
//! solved for many right-hand sides.

/// A system whose matrix has no usable pivot in `column` (zero, or not finite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Singular {
    pub column: usize,
}

/// Solve a·x = b in place (b ← x) by Gaussian elimination with partial pivoting, `a` a
/// row-major n × n (overwritten): for the small systems of a step, solved without
/// allocating. `Err(Singular)` for a zero or non-finite pivot.
pub fn solve_dense(a: &mut [f64], b: &mut [f64], n: usize) -> Result<(), Singular> {
    // A car's eight wheels are the common size: there the elimination is compiled for n = 8
    // (its loops unrolled, the bounds known), the same operations in the same order.
    match n {
        8 => eliminate(a, b, 8),
        _ => eliminate(a, b, n),
    }
}

#[inline(always)]
fn eliminate(a: &mut [f64], b: &mut [f64], n: usize) -> Result<(), Singular> {
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    for col in 0..n {
        let pivot = pivot_row(a, n, col);
        let p = a[pivot * n + col];
        if p == 0.0 || !p.is_finite() {
            return Err(Singular { column: col });
        }
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        // Rows below the pivot's, each less f times the pivot's row from `col` on.
        let (upper, lower) = a.split_at_mut((col + 1) * n);
        let pivot_row = &upper[col * n + col..col * n + n];
        let (d, b_col) = (pivot_row[0], b[col]);
        for (r, row) in lower.chunks_exact_mut(n).enumerate() {
            let f = row[col] / d;
            if f != 0.0 {
                for (x, &y) in row[col..].iter_mut().zip(pivot_row) {
                    *x -= f * y;
                }
                b[col + 1 + r] -= f * b_col;
            }
        }
    }
    for r in (0..n).rev() {
        let tail: f64 = (r + 1..n).map(|k| a[r * n + k] * b[k]).sum();
        b[r] = (b[r] - tail) / a[r * n + r];
    }
    Ok(())
}

/// The row from `col` on with the largest |a[row][col]|, the last of equals (as
/// `Iterator::max_by` picks); a NaN ranks above every number, as `total_cmp` ranks it.
#[inline(always)]
fn pivot_row(a: &[f64], n: usize, col: usize) -> usize {
    largest_from(col, n, |i| a[i * n + col])
}

/// The index in `from..n` of the largest |entry(i)|, by [`pivot_row`]'s rule.
#[inline(always)]
fn largest_from(from: usize, n: usize, entry: impl Fn(usize) -> f64) -> usize {
    let mut best = from;
    for i in from + 1..n {
        if entry(i).abs().total_cmp(&entry(best).abs()).is_ge() {
            best = i;
        }
    }
    best
}

/// The LU factors of an N × N matrix by Gaussian elimination with partial pivoting (the
/// pivots of [`pivot_row`]), on arrays of a fixed size the compiler unrolls: for a system a
/// step solves again and again with one matrix. A zero or non-finite pivot is not refused
/// here: its solutions are not finite, for the caller to find.
#[derive(Clone, Copy, Debug)]
pub struct SmallLu<const N: usize> {
    /// U on and above the diagonal, L's multipliers below it.
    a: [[f64; N]; N],
    /// 1 / U's diagonal.
    inverse: [f64; N],
    /// The row swapped with row k at step k.
    swaps: [usize; N],
}

impl<const N: usize> SmallLu<N> {
    #[inline(always)]
    pub fn new(mut a: [[f64; N]; N]) -> SmallLu<N> {
        let mut inverse = [0.0; N];
        let mut swaps = [0; N];
        for k in 0..N {
            let pivot = largest_from(k, N, |i| a[i][k]);
            a.swap(k, pivot);
            swaps[k] = pivot;
            inverse[k] = 1.0 / a[k][k];
            let (upper, lower) = a.split_at_mut(k + 1);
            let pivot_row = &upper[k];
            for row in lower {
                let factor = row[k] * inverse[k];
                row[k] = factor;
                for (x, &y) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= factor * y;
                }
            }
        }
        SmallLu { a, inverse, swaps }
    }

    /// x of a·x = b.
    #[inline(always)]
    pub fn solve(&self, mut b: [f64; N]) -> [f64; N] {
        let a = &self.a;
        // The rows' interchanges first, in their order: L's multipliers moved with the rows.
        for (k, &swap) in self.swaps.iter().enumerate() {
            b.swap(k, swap);
        }
        for k in 0..N {
            for i in k + 1..N {
                b[i] -= a[i][k] * b[k];
            }
        }
        for k in (0..N).rev() {
            let tail: f64 = (k + 1..N).map(|j| a[k][j] * b[j]).sum();
            b[k] = (b[k] - tail) * self.inverse[k];
        }
        b
    }
}

/// The K dot products of `z` with K columns laid out side by side (entry i of each at
/// `columns[K·i..K·(i + 1)]`, over the first `columns.len() / K` entries of z): one pass over
/// z, the K sums in vector registers in two chains (z's even entries and its odd) so that a
/// sum does not wait on the one before it.
#[inline]
pub fn dots_side_by_side<const K: usize>(columns: &[f64], z: &[f64]) -> [f64; K] {
    let known = columns.len() / K;
    let mut acc = [[0.0; K]; 2];
    for (column, pair) in columns.chunks_exact(2 * K).zip(z[..known].chunks_exact(2)) {
        for r in 0..K {
            acc[0][r] += column[r] * pair[0];
            acc[1][r] += column[K + r] * pair[1];
        }
    }
    if known % 2 == 1 {
        let (column, last) = (&columns[K * (known - 1)..], z[known - 1]);
        for r in 0..K {
            acc[0][r] += column[r] * last;
        }
    }
    std::array::from_fn(|r| acc[0][r] + acc[1][r])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Side by side, the sums are each column's dot product with z, for an odd and an even
    /// number of entries, and z's entries past the columns' are not read.
    #[test]
    fn side_by_side_dots_are_the_dot_products() {
        for n in [5, 6] {
            let column =
                |r: usize| -> Vec<f64> { (0..n).map(|i| ((i * 3 + r) as f64).sin()).collect() };
            let columns: Vec<f64> = (0..n)
                .flat_map(|i| (0..3).map(move |r| ((i * 3 + r) as f64).sin()))
                .collect();
            let z: Vec<f64> = (0..n + 2).map(|i| 1.0 + i as f64 * 0.25).collect();
            let dots: [f64; 3] = dots_side_by_side(&columns, &z);
            for (r, dot) in dots.iter().enumerate() {
                let want: f64 = column(r).iter().zip(&z).map(|(a, b)| a * b).sum();
                assert!(
                    (dot - want).abs() < 1e-14 * want.abs().max(1.0),
                    "{n}, {r}: {dot} vs {want}"
                );
            }
        }
    }

    /// The factors solve what the in-place solve does, to rounding, for a matrix whose first
    /// pivot must be swapped (a zero on its diagonal), for two right-hand sides; a singular
    /// matrix's solution is not finite.
    #[test]
    fn the_factors_solve_as_the_in_place_solve() {
        let a: [[f64; 4]; 4] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                if r == c && r == 0 {
                    0.0
                } else {
                    ((r * 5 + c * 3) % 7) as f64 - 2.5
                }
            })
        });
        let lu = SmallLu::new(a);
        for b in [[1.0, -2.0, 0.5, 3.0], [0.0, 0.0, 1.0, 0.0]] {
            let mut flat: Vec<f64> = a.iter().flatten().copied().collect();
            let mut want = b;
            solve_dense(&mut flat, &mut want, 4).unwrap();
            for (x, y) in lu.solve(b).iter().zip(want) {
                assert!((x - y).abs() < 1e-13 * y.abs().max(1.0), "{x} vs {y}");
            }
        }
        // Each column's largest entry below its diagonal: a swap at every step.
        let a8: [[f64; 8]; 8] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let big = if r == (c + 1) % 8 { 10.0 } else { 0.0 };
                ((r * 8 + c) as f64 * 0.37).sin() + big
            })
        });
        let b8 = std::array::from_fn(|r| (r as f64 * 0.7).sin());
        let mut flat: Vec<f64> = a8.iter().flatten().copied().collect();
        let mut want = b8;
        solve_dense(&mut flat, &mut want, 8).unwrap();
        for (x, y) in SmallLu::new(a8).solve(b8).iter().zip(want) {
            assert!((x - y).abs() < 1e-12 * y.abs().max(1.0), "{x} vs {y}");
        }
        let singular = SmallLu::new([[1.0, 2.0], [2.0, 4.0]]);
        assert!(singular.solve([1.0, 1.0]).iter().any(|x| !x.is_finite()));
    }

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
