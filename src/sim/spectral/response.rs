//! The transfer function of the spectral method at one frequency: the car's second-order
//! frequency response ([`Model::frequency_response`]) restructured for many frequencies,
//! with both rail sides solved on one factorization.

use nalgebra::Complex;

use crate::sim::car::model::{Model, N_DOF, N_RAIL, OutputDef};
use crate::sim::car::vehicle::Absorber;
use crate::sim::error::SimError;

/// The rail inputs of the two sides for one harmonic at ω: wheel (j, σ) of side σ sees
/// e^{−iωτ_j}, the other side's wheels nothing.
pub(super) fn side_inputs(omega: f64, tau: &[f64; 4]) -> [[Complex<f64>; N_RAIL]; 2] {
    let mut u = [[Complex::from(0.0); N_RAIL]; 2];
    for (j, t) in tau.iter().enumerate() {
        let phase = Complex::from_polar(1.0, -omega * t);
        u[0][2 * j] = phase;
        u[1][2 * j + 1] = phase;
    }
    u
}

/// Elimination order: wheelsets first (each couples only to its bogie), then bogies, then
/// the body, so that Gaussian elimination of the dynamic stiffness creates little fill-in.
const ORDER: [usize; N_DOF] = [9, 10, 11, 12, 13, 14, 15, 16, 3, 4, 5, 6, 7, 8, 0, 1, 2];

/// One output's terms: per coordinate (index in ORDER, q, q̇, q̈ and current coefficients;
/// the current of absorber k is g(ω)·r_k·q) and per rail (η, η̇ coefficients).
#[derive(Clone, Debug)]
struct OutputTerms {
    dofs: Vec<(usize, [f64; 4])>,
    rails: Vec<(usize, f64, f64)>,
}

/// The second-order frequency response of [`Model::frequency_response`], restructured for
/// many frequencies: the same K, C, M, absorber admittance and output definitions, in the
/// elimination order, with only the nonzero terms kept.
pub(super) struct Evaluator {
    k: Vec<f64>,
    c: Vec<f64>,
    central: Vec<f64>,
    mass: [f64; N_DOF],
    absorber: Option<Absorber>,
    k3: f64,
    c3: f64,
    /// Nonzero (row, col) of K, C and Σ r·rᵀ in the elimination order.
    pattern: Vec<(usize, usize)>,
    /// Per rail input: the wheel row's nonzero entries in the elimination order.
    wheels: Vec<Vec<(usize, f64)>>,
    outputs: Vec<OutputTerms>,
}

/// The N_DOF × N_DOF matrix m(i, j) in the elimination order, row-major.
fn reorder(m: &dyn Fn(usize, usize) -> f64) -> Vec<f64> {
    let mut v = vec![0.0; N_DOF * N_DOF];
    for a in 0..N_DOF {
        for b in 0..N_DOF {
            v[a * N_DOF + b] = m(ORDER[a], ORDER[b]);
        }
    }
    v
}

/// The nonzero terms of output `o` in the elimination order: per coordinate its
/// displacement, velocity, acceleration and current coefficients, per rail its own.
fn output_terms(model: &Model, o: &OutputDef) -> OutputTerms {
    let cur = |i: usize| -> f64 {
        (0..4)
            .map(|k| o.current[k] * model.central_rows[k][i])
            .sum()
    };
    let dofs = (0..N_DOF)
        .map(|a| {
            let i = ORDER[a];
            (a, [o.q[i], o.v[i], o.acc[i], cur(i)])
        })
        .filter(|(_, t)| t.iter().any(|x| *x != 0.0))
        .collect();
    let rails = (0..N_RAIL)
        .filter(|&w| o.eta[w] != 0.0 || o.deta[w] != 0.0)
        .map(|w| (w, o.eta[w], o.deta[w]))
        .collect();
    OutputTerms { dofs, rails }
}

impl Evaluator {
    pub(super) fn new(model: &Model) -> Self {
        let k = reorder(&|i, j| model.stiffness[(i, j)]);
        let c = reorder(&|i, j| model.damping[(i, j)]);
        let central = reorder(&|i, j| model.central_rows.iter().map(|r| r[i] * r[j]).sum());
        let pattern = (0..N_DOF * N_DOF)
            .filter(|&e| k[e] != 0.0 || c[e] != 0.0 || central[e] != 0.0 || e / N_DOF == e % N_DOF)
            .map(|e| (e / N_DOF, e % N_DOF))
            .collect();
        let sparse = |v: &dyn Fn(usize) -> f64| -> Vec<(usize, f64)> {
            (0..N_DOF)
                .map(|a| (a, v(ORDER[a])))
                .filter(|(_, x)| *x != 0.0)
                .collect()
        };
        let wheels = model.wheel_rows.iter().map(|r| sparse(&|i| r[i])).collect();
        let outputs = model
            .outputs
            .iter()
            .map(|o| output_terms(model, o))
            .collect();
        let mut mass = [0.0; N_DOF];
        for (a, m) in mass.iter_mut().enumerate() {
            *m = model.mass[ORDER[a]];
        }
        Self {
            k,
            c,
            central,
            mass,
            absorber: model.central.absorber,
            k3: model.params.track_support.k3,
            c3: model.params.track_support.c3,
            pattern,
            wheels,
            outputs,
        }
    }

    /// Outputs for the two rail-input vectors `u` (each 8 complex amplitudes), written to
    /// `out[y] = [y for u[0], y for u[1]]`. Two right-hand sides, one factorization.
    pub(super) fn evaluate(
        &self,
        omega: f64,
        u: &[[Complex<f64>; N_RAIL]; 2],
        out: &mut [[Complex<f64>; 2]],
    ) -> Result<(), SimError> {
        let jw = Complex::new(0.0, omega);
        // Absorber: F = k_e·i, (R + iωL)·i = k_e·iω·d (docs/model.md §2).
        let (g, c_em) = match self.absorber {
            Some(ab) => {
                let z = Complex::new(ab.resistance(), omega * ab.l_a);
                (jw * ab.k_e / z, jw * ab.k_e * ab.k_e / z)
            }
            None => (Complex::from(0.0), Complex::from(0.0)),
        };
        let mut d = [Complex::from(0.0); N_DOF * N_DOF];
        for &(a, b) in &self.pattern {
            let e = a * N_DOF + b;
            d[e] = Complex::new(self.k[e], omega * self.c[e]) + c_em * self.central[e];
        }
        for a in 0..N_DOF {
            d[a * N_DOF + a] -= omega * omega * self.mass[a];
        }
        let support = Complex::new(self.k3, omega * self.c3);
        let mut q = [[Complex::from(0.0); 2]; N_DOF];
        for (s, us) in u.iter().enumerate() {
            for (row, uw) in self.wheels.iter().zip(us) {
                for &(a, r) in row {
                    q[a][s] += support * *uw * r;
                }
            }
        }
        if !solve_two(&mut d, &mut q) {
            return Err(SimError::Singular {
                what: format!("the dynamic stiffness at {omega} rad/s"),
            });
        }
        for (o, y) in self.outputs.iter().zip(out.iter_mut()) {
            *y = [Complex::from(0.0); 2];
            for &(a, [cq, cv, ca, ci]) in &o.dofs {
                let coef = Complex::new(cq - omega * omega * ca, omega * cv) + g * ci;
                y[0] += coef * q[a][0];
                y[1] += coef * q[a][1];
            }
            for &(w, ce, cd) in &o.rails {
                let coef = Complex::new(ce, omega * cd);
                y[0] += coef * u[0][w];
                y[1] += coef * u[1][w];
            }
        }
        Ok(())
    }
}

/// Solve D·X = B in place for two right-hand sides (Gaussian elimination with partial
/// pivoting; zero multipliers skipped, which is where the elimination order pays).
/// Returns false if D is singular.
fn solve_two(d: &mut [Complex<f64>; N_DOF * N_DOF], b: &mut [[Complex<f64>; 2]; N_DOF]) -> bool {
    const N: usize = N_DOF;
    for col in 0..N {
        let pivot = (col..N)
            .max_by(|&i, &j| {
                d[i * N + col]
                    .norm_sqr()
                    .total_cmp(&d[j * N + col].norm_sqr())
            })
            .unwrap_or(col);
        if d[pivot * N + col].norm_sqr() == 0.0 {
            return false;
        }
        if pivot != col {
            for j in col..N {
                d.swap(pivot * N + j, col * N + j);
            }
            b.swap(pivot, col);
        }
        let inv = d[col * N + col].inv();
        for i in col + 1..N {
            let f = d[i * N + col] * inv;
            if f.re == 0.0 && f.im == 0.0 {
                continue;
            }
            for j in col + 1..N {
                let p = d[col * N + j];
                if p.re != 0.0 || p.im != 0.0 {
                    d[i * N + j] -= f * p;
                }
            }
            let (b0, b1) = (b[col][0], b[col][1]);
            b[i][0] -= f * b0;
            b[i][1] -= f * b1;
        }
    }
    for col in (0..N).rev() {
        let inv = d[col * N + col].inv();
        let (mut s0, mut s1) = (b[col][0], b[col][1]);
        for j in col + 1..N {
            let p = d[col * N + j];
            s0 -= p * b[j][0];
            s1 -= p * b[j][1];
        }
        b[col] = [s0 * inv, s1 * inv];
    }
    true
}
