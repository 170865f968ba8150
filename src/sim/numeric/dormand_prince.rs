//! The adaptive Dormand–Prince 5(4) method, for the tests' references: an integrator of the
//! equations as written, sharing nothing with the exact steps and the implicit steps they
//! check.

/// The stages' times, as fractions of a step.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
/// The stages' weights; the last row is the fifth-order solution's.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// The fifth-order weights (the last stage's row) less the fourth-order ones: the error.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// A step is taken when every component's error is within atol_n + rtol·max(|y_n|, |y'_n|).
pub struct Tolerance {
    pub rtol: f64,
    pub atol: Vec<f64>,
}

/// `y` advanced over `span` by adaptive steps, the first of size `h`; `rate(t, y, ẏ)` writes
/// ẏ at the time t into the span. Returns the size proposed for the step after the last.
pub fn advance(
    mut rate: impl FnMut(f64, &[f64], &mut [f64]),
    y: &mut [f64],
    (span, mut h): (f64, f64),
    tol: &Tolerance,
) -> f64 {
    let n = y.len();
    let mut k = vec![vec![0.0; n]; 7];
    let (mut ys, mut next) = (vec![0.0; n], vec![0.0; n]);
    let mut t = 0.0;
    while t < span {
        let step = h.min(span - t);
        for s in 0..7 {
            ys.copy_from_slice(y);
            let (done, rest) = k.split_at_mut(s);
            for (prev, a) in done.iter().zip(&A[s]) {
                for (v, kv) in ys.iter_mut().zip(prev) {
                    *v += step * a * kv;
                }
            }
            rate(t + C[s] * step, &ys, &mut rest[0]);
        }
        let mut worst = 0.0f64;
        for i in 0..n {
            let fifth: f64 = (0..6).map(|s| A[6][s] * k[s][i]).sum();
            next[i] = y[i] + step * fifth;
            let err: f64 = step * (0..7).map(|s| E[s] * k[s][i]).sum::<f64>();
            let scale = tol.atol[i] + tol.rtol * y[i].abs().max(next[i].abs());
            worst = worst.max((err / scale).abs());
        }
        if worst <= 1.0 {
            y.copy_from_slice(&next);
            t += step;
        }
        h = step * (0.9 * worst.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator ẍ + 2ζω·ẋ + ω²·x = 0 from x = 1 against its closed form.
    #[test]
    fn it_integrates_a_damped_oscillator_to_its_tolerance() {
        let (w, zeta) = (2.0 * std::f64::consts::PI * 3.0, 0.05);
        let mut y = [1.0, 0.0];
        let tol = Tolerance {
            rtol: 1e-10,
            atol: vec![1e-12; 2],
        };
        let rate = |_: f64, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -2.0 * zeta * w * y[1] - w * w * y[0];
        };
        advance(rate, &mut y, (1.0, 1e-4), &tol);
        let wd = w * (1.0 - zeta * zeta).sqrt();
        let exact = (-zeta * w).exp() * (wd.cos() + zeta * w / wd * wd.sin());
        assert!((y[0] - exact).abs() < 1e-8, "{} against {exact}", y[0]);
    }
}
