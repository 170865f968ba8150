//! Quadrature rules: the one Gauss–Legendre rule of the crate and a globally adaptive
//! Gauss–Kronrod 7/15 for reference integrals.

use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [−1, 1]: Newton's method on P_n from
/// Tricomi's first guesses, which converges for every root.
pub(crate) fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre_with_derivative(n, z);
            let step = p / dp;
            z -= step;
            if step.abs() <= 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre_with_derivative(n, z);
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

pub(crate) fn legendre_with_derivative(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    (p1, n as f64 * (z * p1 - p0) / (z * z - 1.0))
}

// Gauss–Kronrod 7/15 (QUADPACK's QK15), published digits kept.
#[allow(clippy::excessive_precision)]
pub(crate) const GK15_X: [f64; 8] = [
    0.991455371120812639206854697526329,
    0.949107912342758524526189684047851,
    0.864864423359769072789712788640926,
    0.741531185599394439863864773280788,
    0.586087235467691130294144845693013,
    0.405845151377397166906606412076961,
    0.207784955007898467600689403773245,
    0.000000000000000000000000000000000,
];
#[allow(clippy::excessive_precision)]
pub(crate) const GK15_WK: [f64; 8] = [
    0.022935322010529224963732008058970,
    0.063092092629978553290700663189204,
    0.104790010322250183839876322541518,
    0.140653259715525918745189590510238,
    0.169004726639267902826583426598550,
    0.190350578064785409913256402421014,
    0.204432940075298892414161999234649,
    0.209482141084727828012999174891714,
];
/// Gauss weights for the nodes GK15_X[1], [3], [5], [7].
#[allow(clippy::excessive_precision)]
pub(crate) const GK15_WG: [f64; 4] = [
    0.129484966168869693270611432679082,
    0.279705391489276667901467771423780,
    0.381830050505118944950369775488975,
    0.417959183673469387755102040816327,
];

/// (Kronrod estimate, |Kronrod − Gauss|) of ∫_a^b f.
pub(crate) fn gk15<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut kron = GK15_WK[7] * fc;
    let mut gauss = GK15_WG[3] * fc;
    for i in 0..7 {
        let pair = f(c - h * GK15_X[i]) + f(c + h * GK15_X[i]);
        kron += GK15_WK[i] * pair;
        if i % 2 == 1 {
            gauss += GK15_WG[i / 2] * pair;
        }
    }
    (kron * h, ((kron - gauss) * h).abs())
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Interval {
    a: f64,
    b: f64,
    value: f64,
    err: f64,
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.err.total_cmp(&other.err).is_eq()
    }
}
impl Eq for Interval {}
impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Interval {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.err.total_cmp(&other.err)
    }
}

/// Globally adaptive Gauss–Kronrod 7/15 over the sorted `breaks`: bisects
/// the interval with the largest error estimate until the summed estimate
/// is below `abs_tol` (or `max_intervals` is reached).
pub(crate) fn adaptive_gk15<F: Fn(f64) -> f64>(
    f: &F,
    breaks: &[f64],
    abs_tol: f64,
    max_intervals: usize,
) -> f64 {
    let mut heap = std::collections::BinaryHeap::new();
    let mut total_err = 0.0;
    for w in breaks.windows(2) {
        let (value, err) = gk15(f, w[0], w[1]);
        total_err += err;
        heap.push(Interval {
            a: w[0],
            b: w[1],
            value,
            err,
        });
    }
    while total_err > abs_tol && heap.len() < max_intervals {
        let Some(worst) = heap.pop() else { break };
        let mid = 0.5 * (worst.a + worst.b);
        if worst.err <= 0.0 {
            // Every interval is exact or cannot be split: what is left of `total_err` is the
            // rounding of its running sum, which no bisection can remove.
            heap.push(worst);
            break;
        }
        if mid <= worst.a || mid >= worst.b {
            // Cannot split further: accept it as it is.
            total_err -= worst.err;
            heap.push(Interval { err: 0.0, ..worst });
            continue;
        }
        total_err -= worst.err;
        for (a, b) in [(worst.a, mid), (mid, worst.b)] {
            let (value, err) = gk15(f, a, b);
            total_err += err;
            heap.push(Interval { a, b, value, err });
        }
    }
    let mut parts: Vec<Interval> = heap.into_vec();
    // Sum in a fixed order so the result does not depend on heap layout.
    parts.sort_by(|x, y| x.a.total_cmp(&y.a));
    parts.iter().map(|p| p.value).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    /// The panel rule of the track weights.
    const PANEL_POINTS: usize = 16;

    /// A tolerance below what rounding allows still gives the integral (the loop stops at
    /// the interval limit or when nothing is left to refine; the FRA variances, which once
    /// looped for ever, are checked in `track::catalogue`).
    #[test]
    fn adaptive_quadrature_ends_when_the_tolerance_is_below_rounding() {
        let f = |x: f64| 1.0 / (1.0 + x * x);
        let breaks: Vec<f64> = (0..=60).map(|k| k as f64 * 0.5).collect();
        let got = adaptive_gk15(&f, &breaks, 1e-300, 1 << 14);
        assert!((got - 30f64.atan()).abs() < 1e-14, "{got}");
    }

    #[test]
    fn quadrature_rules_integrate_polynomials_exactly() {
        let exact = |d: i32| {
            if d % 2 == 0 {
                2.0 / (d + 1) as f64
            } else {
                0.0
            }
        };
        let (x, w) = gauss_legendre(PANEL_POINTS);
        for d in 0..(2 * PANEL_POINTS as i32) {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d)).sum();
            assert!((q - exact(d)).abs() < 1e-15, "GL{PANEL_POINTS}, degree {d}");
        }
        for d in 0..=22 {
            let (k, _) = gk15(&|x: f64| x.powi(d), -1.0, 1.0);
            assert!((k - exact(d)).abs() < 1e-15, "Kronrod 15, degree {d}");
        }
        // Gauss 7 alone is exact to degree 13: its error estimate vanishes there.
        for d in 0..=13 {
            let (_, err) = gk15(&|x: f64| x.powi(d), -1.0, 1.0);
            assert!(err < 1e-15, "Gauss 7, degree {d}");
        }
        let (_, err) = gk15(&|x: f64| x.powi(14), -1.0, 1.0);
        assert!(err > 1e-6);
    }
}
