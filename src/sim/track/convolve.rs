//! The sliding summation of eq. 6 as a convolution: FFT overlap-save and the direct loop.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealToComplex};

use crate::sim::numeric::fft::FftPlans;

use super::TrackSynthesizer;
use super::weights::smooth_at_least;

/// FFT linear convolution with the symmetric filter h_k = c_|k−M|
/// (k = 0..2M) by overlap-save: each block of `n_fft` inputs yields
/// `n_fft − 2M` full sums. The block buffers and the FFT scratch are kept, so
/// the realizations of a piece convolve without allocating.
pub(super) struct Convolver {
    pub(super) half: usize,
    pub(super) n_fft: usize,
    pub(super) fwd: Arc<dyn RealToComplex<f64>>,
    pub(super) inv: Arc<dyn ComplexToReal<f64>>,
    pub(super) filter: Vec<Complex<f64>>,
    block: Block,
}

/// One block's input, spectrum, result and the scratch of both transforms.
struct Block {
    input: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    result: Vec<f64>,
    scratch: Vec<Complex<f64>>,
}

impl Convolver {
    pub(super) fn new(plans: &mut FftPlans, c: &[f64], input_len: usize) -> Self {
        assert!(!c.is_empty(), "at least one weight c_0 is needed");
        let half = c.len() - 1;
        let taps = 2 * half + 1;
        // Blocks of ≈ 8 filter lengths keep the overlap cost small; a
        // shorter input needs only one block.
        let block = smooth_even((8 * taps).max(1 << 15));
        let n_fft = block.min(smooth_even(input_len.max(taps + 1)));
        let fwd = plans.forward(n_fft);
        let inv = plans.inverse(n_fft);
        let mut h = vec![0.0; n_fft];
        for (k, hk) in h.iter_mut().take(taps).enumerate() {
            *hk = c[k.abs_diff(half)] / n_fft as f64;
        }
        let mut filter = fwd.make_output_vec();
        fwd.process(&mut h, &mut filter)
            .expect("buffer lengths come from the plan");
        let scratch_len = fwd.get_scratch_len().max(inv.get_scratch_len());
        let block = Block {
            input: fwd.make_input_vec(),
            spectrum: fwd.make_output_vec(),
            result: inv.make_output_vec(),
            scratch: vec![Complex::default(); scratch_len],
        };
        Self {
            half,
            n_fft,
            fwd,
            inv,
            filter,
            block,
        }
    }

    /// The full sums of `eps` as a new vector.
    pub(super) fn apply(&mut self, eps: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        self.apply_into(eps, &mut out);
        out
    }

    /// The full sums of `eps` into `out` (cleared first; its capacity is reused).
    pub(super) fn apply_into(&mut self, eps: &[f64], out: &mut Vec<f64>) {
        let m2 = 2 * self.half;
        let out_len = eps.len().saturating_sub(m2);
        let valid = self.n_fft - m2;
        out.clear();
        out.reserve(out_len);
        let Block {
            input: buf,
            spectrum: spec,
            result: res,
            scratch,
        } = &mut self.block;
        // Each transform is handed exactly the scratch it asks for.
        let fwd_scratch = self.fwd.get_scratch_len();
        let inv_scratch = self.inv.get_scratch_len();
        let mut start = 0;
        while start < out_len {
            let end = (start + self.n_fft).min(eps.len());
            buf[..end - start].copy_from_slice(&eps[start..end]);
            buf[end - start..].fill(0.0);
            self.fwd
                .process_with_scratch(buf, spec, &mut scratch[..fwd_scratch])
                .expect("buffer lengths come from the plan");
            for (s, f) in spec.iter_mut().zip(&self.filter) {
                *s *= f;
            }
            // Both spectra are of real signals: these parts are zero but for rounding.
            spec[0].im = 0.0;
            if let Some(last) = spec.last_mut() {
                last.im = 0.0;
            }
            self.inv
                .process_with_scratch(spec, res, &mut scratch[..inv_scratch])
                .expect("buffer lengths come from the plan");
            let count = valid.min(out_len - start);
            out.extend_from_slice(&res[m2..m2 + count]);
            start += count;
        }
    }
}

pub(super) fn smooth_even(n: usize) -> usize {
    2 * smooth_at_least(n.div_ceil(2))
}

/// Eq. 6 by FFT (overlap-save with realfft):
/// `out[i] = Σ_{j=−M..M} c_|j|·eps[i + M − j]` for i in 0..eps.len()−2M, so the
/// output has eps.len() − 2M samples (none if shorter), all of them full sums.
///
/// # Panics
/// If `c` is empty.
pub fn convolve_fft(c: &[f64], eps: &[f64]) -> Vec<f64> {
    TrackSynthesizer::new().convolve(c, eps)
}

/// Eq. 6 by the direct 2M+1-tap loop (the benchmark baseline and the test
/// reference for [`convolve_fft`]).
///
/// # Panics
/// If `c` is empty.
pub fn convolve_direct(c: &[f64], eps: &[f64]) -> Vec<f64> {
    assert!(!c.is_empty(), "at least one weight c_0 is needed");
    let m = c.len() - 1;
    let out_len = eps.len().saturating_sub(2 * m);
    (0..out_len)
        .map(|i| {
            let centre = i + m;
            let side: f64 = (1..=m)
                .map(|j| c[j] * (eps[centre - j] + eps[centre + j]))
                .sum();
            c[0] * eps[centre] + side
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::track::test_support::*;
    use crate::sim::track::*;

    #[test]
    fn fft_convolution_equals_direct_loop() {
        let c = sliding_weights(&TrackPsd::paper(), 70.0 * KMH, DT, PAPER_HALF_WINDOW);
        let eps = white_noise(3, 30_000);
        let fast = convolve_fft(&c, &eps);
        assert_eq!(fast.len(), 30_000 - 2 * PAPER_HALF_WINDOW);
        assert_close_rel(&fast, &convolve_direct(&c, &eps), 1e-12);
        // A short filter on a long input: several overlap-save blocks.
        let short: Vec<f64> = (0..=50).map(|j| 1.0 / (1.0 + j as f64)).collect();
        let eps = white_noise(4, 150_000);
        assert_close_rel(
            &convolve_fft(&short, &eps),
            &convolve_direct(&short, &eps),
            1e-12,
        );
    }

    #[test]
    fn convolution_edge_cases() {
        let eps = white_noise(5, 101);
        assert!(convolve_fft(&[1.0; 51], &eps).len() == 1);
        assert!(convolve_fft(&[1.0; 52], &eps).is_empty());
        assert!(convolve_direct(&[1.0; 52], &eps).is_empty());
        let scaled = convolve_fft(&[2.0], &eps);
        assert_close_rel(
            &scaled,
            &eps.iter().map(|x| 2.0 * x).collect::<Vec<_>>(),
            1e-15,
        );
        // The index convention of eq. 6: out[i] = Σ_j c_|j|·eps[i + M − j].
        let mut unit = vec![0.0; 9];
        unit[4] = 1.0;
        let out = convolve_fft(&[3.0, 2.0, 1.0], &unit);
        let want = [0.0, 0.0, 1.0, 2.0, 3.0, 2.0, 1.0][2..7].to_vec();
        assert_close_rel(&out, &want, 1e-15);
    }
}
