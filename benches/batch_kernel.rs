//! What stepping runs together could gain in the step kernel on AVX-512 (issue 29 item 1;
//! docs/performance.md, "The step against the machine's peak"). Run with
//! `cargo bench --bench batch_kernel`.
//!
//! The library's kernel steps one run: for each pair of columns of [Φ, Γ] it loads their
//! vectors and broadcasts two of the state's values, and each row keeps two chains of
//! multiply-adds. Here R runs are stepped by one pass over the columns, each column vector
//! loaded once for all R, each run's rows in the same two chains in the same order (so each
//! run's state is the one-run kernel's to the bit, checked before timing). Beside it, in the
//! same run, the library's kernel on the same matrices. The matrices are the sizes of the
//! electromechanical car's mirror halves (22 states, 16 states, 8 inputs each); their values
//! do not matter to the time, only that they are ordinary numbers.

use metrodyn::sim::step::kernel::StepKernel;
use nalgebra::DMatrix;

fn main() {
    divan::main();
}

/// The steps of a default run: 5 000 of warm-up and 32 768 recorded.
const STEPS: usize = 37_768;
/// The halves: (states, inputs).
const HALVES: [(usize, usize); 2] = [(22, 8), (16, 8)];
/// A run's state and inputs, at most (22 + 8).
const MAX_Z: usize = 32;

/// One AVX-512 vector's worth of rows, on its own cache line.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line([f64; 8]);

/// A half's [Φ, Γ]: the library's kernel of it and its columns as whole lines (8·C rows).
struct Half {
    ns: usize,
    n_in: usize,
    columns: Vec<Line>,
    kernel: StepKernel,
}

impl Half {
    /// A contraction of `ns` states and `n_in` inputs, as in the kernel's own tests.
    fn new((ns, n_in): (usize, usize)) -> Half {
        let entry = |i: usize, j: usize| (((i * 31 + j * 17) % 23) as f64 - 11.0) / 11.0;
        let phi = DMatrix::from_fn(ns, ns, |i, j| 0.9 * entry(i, j) / ns as f64);
        let gamma = DMatrix::from_fn(ns, n_in, |i, j| entry(i + 5, j) * 1e-2);
        let lines = ns.div_ceil(8);
        let mut columns = vec![Line([0.0; 8]); lines * (ns + n_in)];
        for (j, col) in phi.column_iter().chain(gamma.column_iter()).enumerate() {
            for (i, &v) in col.iter().enumerate() {
                columns[j * lines + i / 8].0[i % 8] = v;
            }
        }
        Half {
            ns,
            n_in,
            columns,
            kernel: StepKernel::new(&phi, &gamma),
        }
    }
}

/// R runs' z[..8·C] ← [Φ, Γ]·z, the columns loaded once for all of them.
///
/// # Safety
/// AVX-512F must be present; `columns` holds C lines for each of the `z.len()` columns, and
/// 8·C ≤ `MAX_Z`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
// The runs' two chains are indexed side by side on purpose.
#[allow(clippy::needless_range_loop)]
unsafe fn step_runs<const C: usize, const R: usize, const K: usize>(
    columns: &[Line],
    n_cols: usize,
    z: &mut [[f64; MAX_Z]; R],
) {
    use std::arch::x86_64::*;
    assert!(n_cols.is_multiple_of(K) && columns.len() >= n_cols * C && 8 * C <= MAX_Z);
    // SAFETY: every load is of a whole line of `columns` (asserted above), every store of
    // 8 values into z[r][..8·C] (8·C ≤ MAX_Z), after the last read of z[r].
    unsafe {
        let mut acc = [[[_mm512_setzero_pd(); C]; K]; R];
        for p in 0..n_cols / K {
            let load = |j: usize, c: usize| _mm512_load_pd(columns[j * C + c].0.as_ptr());
            let v: [[__m512d; C]; K] =
                std::array::from_fn(|k| std::array::from_fn(|c| load(K * p + k, c)));
            for r in 0..R {
                for k in 0..K {
                    let zk = _mm512_set1_pd(z[r][K * p + k]);
                    for c in 0..C {
                        acc[r][k][c] = _mm512_fmadd_pd(v[k][c], zk, acc[r][k][c]);
                    }
                }
            }
        }
        for r in 0..R {
            for c in 0..C {
                let mut sum = acc[r][0][c];
                for k in 1..K {
                    sum = _mm512_add_pd(sum, acc[r][k][c]);
                }
                _mm512_storeu_pd(z[r].as_mut_ptr().add(8 * c), sum);
            }
        }
    }
}

/// Both halves of R runs, one step, their inputs `u`.
#[cfg(target_arch = "x86_64")]
fn step_both<const R: usize, const K: usize>(
    halves: &[Half; 2],
    z: &mut [[[f64; MAX_Z]; R]; 2],
    u: f64,
    shared: bool,
) {
    for (half, z) in halves.iter().zip(z.iter_mut()) {
        for run in z.iter_mut() {
            run[half.ns..half.ns + half.n_in].fill(u);
        }
        let n_cols = half.ns + half.n_in;
        if !shared {
            for run in z.iter_mut() {
                half.kernel.step(&mut run[..n_cols]);
            }
            continue;
        }
        // SAFETY: AVX-512F was detected by the caller; a half of 22 states has 3 lines a
        // column, one of 16 states 2, and its `columns` hold them for every column.
        unsafe {
            match half.ns.div_ceil(8) {
                3 => step_runs::<3, R, K>(&half.columns, n_cols, z),
                2 => step_runs::<2, R, K>(&half.columns, n_cols, z),
                lines => unreachable!("{lines} lines"),
            }
        }
    }
}

/// Whether AVX-512F is here (the library's kernel then uses its own 8-row kernel too).
fn wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    return metrodyn::sim::step::kernel::has_avx512();
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// R runs through a default run's steps, by the library's kernel one run at a time
/// (`shared` false) or by one pass over the columns for all R; divan's items are runs.
#[cfg(target_arch = "x86_64")]
fn bench_runs<const R: usize, const K: usize>(b: divan::Bencher, shared: bool) {
    if !wide() {
        eprintln!("no AVX-512F here: nothing to measure");
        return;
    }
    let halves = HALVES.map(Half::new);
    let rail: Vec<f64> = (0..STEPS).map(|k| 1e-3 * (k as f64 * 0.01).sin()).collect();
    // With two chains a row the shared pass gives each run the library kernel's state to
    // the bit; more chains add in another order, so to rounding.
    let (mut one, mut all) = ([[[0.0; MAX_Z]; R]; 2], [[[0.0; MAX_Z]; R]; 2]);
    for &u in &rail[..500] {
        step_both::<R, K>(&halves, &mut one, u, false);
        step_both::<R, K>(&halves, &mut all, u, true);
    }
    for (h, half) in halves.iter().enumerate() {
        for r in 0..R {
            let (a, b) = (&one[h][r][..half.ns], &all[h][r][..half.ns]);
            let close = |(x, y): (&f64, &f64)| (x - y).abs() <= 1e-13 * x.abs().max(1e-9);
            let agree = if K == 2 {
                a == b
            } else {
                a.iter().zip(b).all(close)
            };
            assert!(agree, "half {h}, run {r}");
        }
    }
    assert!(
        one[0][0][..22].iter().any(|v| v.abs() > 1e-6),
        "the state vanished"
    );
    let mut z = [[[0.0; MAX_Z]; R]; 2];
    b.counter(divan::counter::ItemsCount::new(R))
        .bench_local(|| {
            for &u in &rail {
                step_both::<R, K>(&halves, &mut z, u, shared);
            }
            divan::black_box(z[0][0][0]);
        });
}

/// The library's kernel, one run after another at each step.
#[divan::bench(consts = [1, 2, 4])]
fn library_kernel<const R: usize>(b: divan::Bencher) {
    #[cfg(target_arch = "x86_64")]
    bench_runs::<R, 2>(b, false);
}

/// R runs by one pass over the columns, two chains a row as the library's kernel.
#[divan::bench(consts = [1, 2, 3, 4])]
fn shared_columns<const R: usize>(b: divan::Bencher) {
    #[cfg(target_arch = "x86_64")]
    bench_runs::<R, 2>(b, true);
}

/// One run with K chains a row instead of two: whether a run alone waits on the latency of
/// its chains (more chains would then do what more runs do, at the price of the bits).
#[divan::bench(consts = [2, 3, 6])]
fn one_run_chains<const K: usize>(b: divan::Bencher) {
    #[cfg(target_arch = "x86_64")]
    bench_runs::<1, K>(b, true);
}
