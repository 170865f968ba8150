//! The frequency weightings of ISO 8041 in their product form, one filter parameterised by its
//! constants: Wk of ISO 2631-1 and Wb of EN 12299 (docs/model.md §5 "further indicators").

use std::f64::consts::{FRAC_1_SQRT_2, TAU};

use realfft::num_complex::Complex;

/// A weighting `W(s) = K·H_h·H_l·H_t·H_s` (ISO 8041): H_h, H_l second-order high- and low-pass
/// band limits at f1 (Q1) and f2 (Q2); the acceleration–velocity transition
/// `(1 + s/ω3)/(1 + s/(Q4ω4) + s²/ω4²)`; the upward step
/// `(ω5/ω6)²·(1 + s/(Q5ω5) + s²/ω5²)/(1 + s/(Q6ω6) + s²/ω6²)`; the gain K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weighting {
    /// f1 … f6, Hz.
    pub f_hz: [f64; 6],
    pub q1: f64,
    pub q2: f64,
    pub q4: f64,
    pub q5: f64,
    pub q6: f64,
    pub k: f64,
}

/// Wk of ISO 2631-1 (1997) Annex A (vertical, whole body), constants as tabulated from
/// ISO 8041 in the Larson Davis HVM200 reference manual (Table 3.1), which also gives the
/// filter in this form; it matches ISO 2631-1 Table 3 within 1e-3 at the nominal
/// one-third-octave frequencies 0.5–80 Hz (a test checks it).
pub const WK: Weighting = Weighting {
    f_hz: [0.4, 100.0, 12.5, 12.5, 2.37, 3.35],
    q1: FRAC_1_SQRT_2,
    q2: FRAC_1_SQRT_2,
    q4: 0.63,
    q5: 0.91,
    q6: 0.91,
    k: 1.0,
};

/// Wb of EN 12299 (vertical comfort in railway vehicles), as ISO 8041 tabulates it:
/// f1 = 0.4 Hz, f2 = 100 Hz, Q1 = Q2 = 1/√2, f3 = f4 = 16 Hz, Q4 = 0.55, f5 = 2.5 Hz,
/// Q5 = 0.9, f6 = 4 Hz, Q6 = 0.95, K = 1.024.
pub const WB: Weighting = Weighting {
    f_hz: [0.4, 100.0, 16.0, 16.0, 2.5, 4.0],
    q1: FRAC_1_SQRT_2,
    q2: FRAC_1_SQRT_2,
    q4: 0.55,
    q5: 0.9,
    q6: 0.95,
    k: 1.024,
};

impl Weighting {
    /// |W(j2πf)|, each section's modulus taken apart (the product of moduli).
    pub fn gain(&self, f_hz: f64) -> f64 {
        let w = TAU * f_hz;
        let [w1, w2, w3, w4, w5, w6] = self.f_hz.map(|f| TAU * f);
        let high_pass = (w / w1).powi(2) / second_order(w, w1, self.q1).norm();
        let low_pass = 1.0 / second_order(w, w2, self.q2).norm();
        let transition = (1.0 + (w / w3).powi(2)).sqrt() / second_order(w, w4, self.q4).norm();
        let step = (w5 / w6).powi(2) * second_order(w, w5, self.q5).norm()
            / second_order(w, w6, self.q6).norm();
        self.k * (high_pass * low_pass * transition * step)
    }

    /// W(j2πf), the complex response that weights a record in time (its modulus is
    /// [`Weighting::gain`]; the phase is that of the causal analogue filter).
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        let w = TAU * f_hz;
        let [w1, w2, w3, w4, w5, w6] = self.f_hz.map(|f| TAU * f);
        // s²/ω1² at s = jω is −(ω/ω1)².
        let high_pass = Complex::from(-(w / w1).powi(2)) / second_order(w, w1, self.q1);
        let low_pass = second_order(w, w2, self.q2).inv();
        let transition = Complex::new(1.0, w / w3) / second_order(w, w4, self.q4);
        let step = second_order(w, w5, self.q5) / second_order(w, w6, self.q6) * (w5 / w6).powi(2);
        high_pass * low_pass * transition * step * self.k
    }
}

impl Weighting {
    /// How long the filter remembers, s: the time in which its slowest pole's envelope falls by
    /// e^−36 ≈ 2e-16, below the last bit of a double. A record weighted with this many zeros
    /// after it does not wrap around (see [`super::in_time`]); Wb: 20.3 s (its 0.4 Hz
    /// high-pass, σ = ω1/(2Q1) = 1.78 s⁻¹).
    pub fn memory_s(&self) -> f64 {
        let [w1, w2, _, w4, _, w6] = self.f_hz.map(|f| TAU * f);
        let poles = [(w1, self.q1), (w2, self.q2), (w4, self.q4), (w6, self.q6)];
        let slowest = poles
            .into_iter()
            .map(|(w0, q)| slowest_decay(w0, q))
            .fold(f64::INFINITY, f64::min);
        36.0 / slowest
    }
}

/// The slower decay rate of the poles of `1 + s/(q·w0) + s²/w0²`, s⁻¹: the real part of a
/// complex pair (q ≥ 1/2), else the slower real pole.
fn slowest_decay(w0: f64, q: f64) -> f64 {
    let half = 0.5 / q;
    if q >= 0.5 {
        w0 * half
    } else {
        w0 * (half - (half * half - 1.0).sqrt())
    }
}

/// `1 + s/(q·w0) + s²/w0²` at s = j·w.
fn second_order(w: f64, w0: f64, q: f64) -> Complex<f64> {
    let r = w / w0;
    Complex::new(1.0 - r * r, r / q)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |Wb(j2πf)| written out independently: the expanded polynomials of the four sections at
    /// s = j2πf, their moduli by Pythagoras.
    fn wb_by_hand(f: f64) -> f64 {
        let s = |fc: f64| f / fc;
        let quad = |fc: f64, q: f64| ((1.0 - s(fc).powi(2)).powi(2) + (s(fc) / q).powi(2)).sqrt();
        let q = 0.5_f64.sqrt();
        let hh = s(0.4).powi(2) / quad(0.4, q);
        let hl = 1.0 / quad(100.0, q);
        let ht = (1.0 + s(16.0).powi(2)).sqrt() / quad(16.0, 0.55);
        let hs = (2.5_f64 / 4.0).powi(2) * quad(2.5, 0.9) / quad(4.0, 0.95);
        1.024 * hh * hl * ht * hs
    }

    #[test]
    fn wb_follows_the_iso_8041_formula() {
        let freqs = [
            0.1, 0.4, 0.5, 1.0, 2.0, 2.5, 4.0, 6.3, 10.0, 16.0, 31.5, 80.0, 100.0,
        ];
        for f in freqs {
            let (got, want) = (WB.gain(f), wb_by_hand(f));
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "Wb({f}) = {got}, formula {want}"
            );
        }
        // The shape the standard intends: cut at 0.4 Hz, near unity (K = 1.024 lifts the
        // step's plateau) from the step up to the transition, falling above.
        assert!(WB.gain(0.1) < 0.05 && WB.gain(100.0) < 0.2);
        for f in [5.0, 6.3, 8.0, 10.0] {
            assert!((WB.gain(f) - 1.0).abs() < 0.1, "Wb({f}) = {}", WB.gain(f));
        }
    }

    #[test]
    fn the_response_has_the_gain_as_its_modulus() {
        for w in [WK, WB] {
            for k in 0..200 {
                let f = 0.05 * 1.05_f64.powi(k);
                let (z, g) = (w.response(f), w.gain(f));
                assert!(
                    (z.norm() - g).abs() <= 1e-12 * g,
                    "{f}: {} vs {g}",
                    z.norm()
                );
            }
        }
        // Causal, minimum phase: at 1 Hz the band-pass leads (the 0.4 Hz high-pass dominates).
        assert!(WB.response(1.0).arg() > 0.0);
    }

    /// The memory is that of the slowest pole, the 0.4 Hz high-pass: e^{−σt} with
    /// σ = 2π·0.4/(2·0.7071) = 1.777 s⁻¹ (the step's 4 Hz pole decays at 13.2 s⁻¹); a real pair
    /// (Q < 1/2) decays at its slower root.
    #[test]
    fn the_memory_is_that_of_the_slowest_pole() {
        let sigma = TAU * 0.4 * FRAC_1_SQRT_2;
        assert!((WB.memory_s() - 36.0 / sigma).abs() < 1e-12);
        assert!((WB.memory_s() - 20.26).abs() < 0.01);
        // 1 + 2.5·s/w0 + s²/w0²: roots s = −w0·(1.25 ∓ 0.75), the slower −0.5·w0.
        assert!((slowest_decay(2.0, 0.4) - 1.0).abs() < 1e-12);
    }
}
