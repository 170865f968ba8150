//! The car's frequency response solved in the second-order form (docs/model.md §8.2):
//! independent of the state-space matrices, which is what makes it a check on them.

use nalgebra::{Complex, DMatrix, DVector};

use super::outputs::OutputDef;
use super::{Model, N_DOF, N_RAIL};
use crate::sim::error::SimError;

impl Model {
    /// Complex amplitudes of every output for harmonic rail inputs `u·e^{iωt}` (8 rails),
    /// solved in the second-order form `(K − ω²M + iωC + absorbers)·Q = F`: independent of
    /// the state-space matrices, which is what makes it a check on them (docs/model.md §8.2).
    pub fn frequency_response(
        &self,
        omega: f64,
        u: &[Complex<f64>; N_RAIL],
    ) -> Result<Vec<Complex<f64>>, SimError> {
        let jw = Complex::new(0.0, omega);
        let dyn_stiffness = self.dynamic_stiffness(omega);
        let ts = &self.params.track_support;
        let mut f = DVector::<Complex<f64>>::zeros(N_DOF);
        for (w, row) in self.wheel_rows.iter().enumerate() {
            let fw = (Complex::from(ts.k3) + jw * ts.c3) * u[w];
            for (fi, ri) in f.iter_mut().zip(row.iter()) {
                *fi += fw * *ri;
            }
        }
        let q = dyn_stiffness
            .lu()
            .solve(&f)
            .ok_or_else(|| SimError::Singular {
                what: format!("the dynamic stiffness at {omega} rad/s"),
            })?;
        let currents = self.currents_for(omega, &q);
        Ok(self
            .outputs
            .iter()
            .map(|o| output_amplitude(o, omega, &q, &currents, u))
            .collect())
    }

    /// K − ω²M + iω(C + absorber admittance) for the 17 coordinates.
    fn dynamic_stiffness(&self, omega: f64) -> DMatrix<Complex<f64>> {
        let jw = Complex::new(0.0, omega);
        let mut d = DMatrix::<Complex<f64>>::from_fn(N_DOF, N_DOF, |i, j| {
            Complex::from(self.stiffness[(i, j)]) + jw * self.damping[(i, j)]
        });
        for i in 0..N_DOF {
            d[(i, i)] -= Complex::from(omega * omega * self.mass[i]);
        }
        if let Some(ab) = self.central.absorber {
            // F = k_e·i with (R + iωL)·i = k_e·iω·d: a frequency-dependent damper.
            let c = Complex::from(ab.k_e * ab.k_e) * jw
                / (Complex::new(ab.resistance(), omega * ab.l_a));
            for r in &self.central_rows {
                let rr = r * r.transpose();
                d.zip_apply(&rr, |dij, rij| *dij += c * rij);
            }
        }
        d
    }

    fn currents_for(&self, omega: f64, q: &DVector<Complex<f64>>) -> [Complex<f64>; 4] {
        let mut out = [Complex::from(0.0); 4];
        if let Some(ab) = self.central.absorber {
            let jw = Complex::new(0.0, omega);
            for (k, r) in self.central_rows.iter().enumerate() {
                let d: Complex<f64> = r.iter().zip(q.iter()).map(|(ri, qi)| *qi * *ri).sum();
                out[k] =
                    Complex::from(ab.k_e) * jw * d / Complex::new(ab.resistance(), omega * ab.l_a);
            }
        }
        out
    }
}

fn output_amplitude(
    o: &OutputDef,
    omega: f64,
    q: &DVector<Complex<f64>>,
    currents: &[Complex<f64>; 4],
    u: &[Complex<f64>; N_RAIL],
) -> Complex<f64> {
    let jw = Complex::new(0.0, omega);
    let mut y = Complex::from(0.0);
    for i in 0..N_DOF {
        y += q[i] * (Complex::from(o.q[i]) + jw * o.v[i] - Complex::from(omega * omega * o.acc[i]));
    }
    for (i, c) in currents.iter().zip(o.current) {
        y += *i * c;
    }
    for (w, uw) in u.iter().enumerate() {
        y += *uw * (Complex::from(o.eta[w]) + jw * o.deta[w]);
    }
    y
}
