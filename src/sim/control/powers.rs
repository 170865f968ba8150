//! The absorbers' powers as exact integrals over the steps (docs/control.md §4).
//!
//! Over a step the controlled car moves as ż = M·z (z the state with the step's inputs, M the
//! step's matrix: the rails a line, the resistances held), so z(t) = e^{M·t}·z_k and every
//! quadratic quantity of the step integrates exactly:
//!
//! ∫₀^h zᵀ·Q·z dt = z_kᵀ·W·z_k,  W = ∫₀^h e^{Mᵀ·t}·Q·e^{M·t} dt,
//!
//! W from one exponential of twice the size (Van Loan, 1978). Over a record the sum of these
//! is ⟨W, Σ_k z_k·z_kᵀ⟩: a run keeps the sum of outer products (half of it, symmetric) and
//! contracts it with each W once, at the end. The record's powers are the integrals over the
//! span its samples stand for, half a step either side of them (n samples, n·dt; the mean of
//! the samples is the midpoint rule of that span): the half steps at its ends are integrated
//! on their own.

use nalgebra::DMatrix;

use crate::sim::car::model::{Model, N_DOF, StateSpace};
use crate::sim::car::vehicle::Absorber;
use crate::sim::error::SimError;
use crate::sim::step::contract::Window;
use crate::sim::step::record::AbsorberPowers;

/// The forms a step matrix gives: per absorber ∫i², ∫i·w and (for a continuous law's line of
/// v) ∫i·v, in that order.
pub const FORMS: usize = 12;

/// The quadratic forms of one step matrix: per absorber ∫i², ∫i·w and, where z holds a
/// voltage, ∫i·v over a whole step and over its first half, packed (upper triangle, off-diagonal terms doubled, so that a form's
/// value on a packed outer product is a dot product), and the currents at the half step.
#[derive(Clone, Debug)]
pub struct PowerForms {
    n: usize,
    /// [∫i_j²; ∫i_j·w_j; ∫i_j·v_j] for j = 0..4 over a step, then over its first half (the
    /// last four empty, so 0, where z holds no voltage).
    full: [Vec<f64>; FORMS],
    half: [Vec<f64>; FORMS],
    /// The four currents at t = h/2 as rows over z (4 × n, row-major).
    half_currents: Vec<f64>,
}

/// The index of the first absorber current in the car's state (after the N_DOF positions
/// and the N_DOF velocities).
pub const FIRST_CURRENT: usize = 2 * N_DOF;

/// The four currents of a state.
pub fn currents(x: &[f64]) -> [f64; 4] {
    std::array::from_fn(|j| x[FIRST_CURRENT + j])
}

/// Each absorber's relative velocity as a sparse row over the state's velocities.
pub fn velocity_rows(model: &Model) -> Vec<Vec<(usize, f64)>> {
    model
        .central_rows
        .iter()
        .map(|r| {
            (0..N_DOF)
                .filter(|&i| r[i] != 0.0)
                .map(|i| (N_DOF + i, r[i]))
                .collect()
        })
        .collect()
}

/// Where the forms read an absorber: its current's index in z, its velocity as a row over z,
/// and the index of the voltage on its current's row, where z holds one.
pub struct Readings<'a> {
    pub current: [usize; 4],
    pub velocity: [&'a [(usize, f64)]; 4],
    pub voltage: Option<[usize; 4]>,
}

impl<'a> Readings<'a> {
    /// The currents at their place in the state, the velocities by `rows` ([`velocity_rows`]).
    pub fn of(rows: &'a [Vec<(usize, f64)>]) -> Readings<'a> {
        Readings {
            current: std::array::from_fn(|j| FIRST_CURRENT + j),
            velocity: std::array::from_fn(|j| rows[j].as_slice()),
            voltage: None,
        }
    }

    /// The same with the four voltages at `first` and after it in z.
    pub fn with_voltage(self, first: usize) -> Readings<'a> {
        Readings {
            voltage: Some(std::array::from_fn(|j| first + j)),
            ..self
        }
    }
}

/// M of ż = M·z over a step, z = [x; η; δ]: the rails a line (η̇ = δ, δ̇ = 0).
pub fn step_matrix(ss: &StateSpace) -> DMatrix<f64> {
    let (ns, nr) = (ss.n_states(), ss.b_eta.ncols());
    let mut m = DMatrix::zeros(ns + 2 * nr, ns + 2 * nr);
    m.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
    m.view_mut((0, ns), (ns, nr)).copy_from(&ss.b_eta);
    m.view_mut((0, ns + nr), (ns, nr)).copy_from(&ss.b_deta);
    for r in 0..nr {
        m[(ns + r, ns + nr + r)] = 1.0;
    }
    m
}

/// Q of ∫a·b: the symmetric part of e_a·bᵀ, b a sparse row over z of n values.
fn product(n: usize, a: usize, b: &[(usize, f64)]) -> DMatrix<f64> {
    let mut c = DMatrix::zeros(n, 1);
    c[(a, 0)] = 1.0;
    let mut d = DMatrix::zeros(n, 1);
    for &(i, coefficient) in b {
        d[(i, 0)] += coefficient;
    }
    (&c * d.transpose() + &d * c.transpose()) * 0.5
}

impl PowerForms {
    /// The forms of the step ż = M·z over `h`.
    pub fn new(m: &DMatrix<f64>, h: f64, at: &Readings) -> Result<PowerForms, SimError> {
        let n = m.nrows();
        let mut full: [Vec<f64>; FORMS] = Default::default();
        let mut half: [Vec<f64>; FORMS] = Default::default();
        for j in 0..4 {
            let i = at.current[j];
            let mut forms = vec![
                (j, product(n, i, &[(i, 1.0)])),
                (4 + j, product(n, i, at.velocity[j])),
            ];
            if let Some(v) = at.voltage {
                forms.push((8 + j, product(n, i, &[(v[j], 1.0)])));
            }
            for (slot, q) in forms {
                let (whole, first_half) = gramian(m, &q, h)?;
                full[slot] = packed(&whole);
                half[slot] = packed(&first_half);
            }
        }
        let e = (m * (h / 2.0)).exp();
        let half_currents = rows_of(&e, &at.current.map(|i| vec![(i, 1.0)]));
        Ok(PowerForms {
            n,
            full,
            half,
            half_currents,
        })
    }

    /// The dimension of z.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The [`FORMS`] over the steps whose outer products `sums` holds.
    pub fn over(&self, sums: &[f64]) -> [f64; FORMS] {
        std::array::from_fn(|f| dot(&self.full[f], sums))
    }

    /// The [`FORMS`] over the half steps whose outer products `sums` holds.
    pub fn over_halves(&self, sums: &[f64]) -> [f64; FORMS] {
        std::array::from_fn(|f| dot(&self.half[f], sums))
    }

    /// The same over the first half of a step from z (`first`), or over its second half.
    pub fn over_half(&self, z: &[f64], first: bool) -> [f64; FORMS] {
        let mut outer = vec![0.0; self.full[0].len()];
        add_outer(&mut outer, z);
        std::array::from_fn(|f| {
            let half = dot(&self.half[f], &outer);
            if first {
                half
            } else {
                dot(&self.full[f], &outer) - half
            }
        })
    }

    /// The four currents half a step after z.
    pub fn currents_at_half(&self, z: &[f64]) -> [f64; 4] {
        std::array::from_fn(|j| dot(&self.half_currents[j * self.n..(j + 1) * self.n], z))
    }
}

/// The functionals `rows` (each a sparse row over z) of e·z, as dense rows over z, row-major.
pub fn rows_of(e: &DMatrix<f64>, rows: &[Vec<(usize, f64)>]) -> Vec<f64> {
    let n = e.ncols();
    let mut out = vec![0.0; rows.len() * n];
    for (r, row) in rows.iter().enumerate() {
        for &(i, c) in row {
            for (o, &v) in out[r * n..(r + 1) * n].iter_mut().zip(e.row(i).iter()) {
                *o += c * v;
            }
        }
    }
    out
}

/// ∫₀^h and ∫₀^{h/2} of e^{Mᵀt}·Q·e^{Mt} dt, by Van Loan's exponential of [[−Mᵀ, Q], [0, M]]
/// over h/2, the whole step by W(h) = W(h/2) + e^{Mᵀh/2}·W(h/2)·e^{Mh/2}.
fn gramian(
    m: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), SimError> {
    let n = m.nrows();
    let mut big = DMatrix::zeros(2 * n, 2 * n);
    big.view_mut((0, 0), (n, n)).copy_from(&(-m.transpose()));
    big.view_mut((0, n), (n, n)).copy_from(q);
    big.view_mut((n, n), (n, n)).copy_from(m);
    let e = (big * (h / 2.0)).exp();
    if e.iter().any(|v| !v.is_finite()) {
        return Err(SimError::NonFinite {
            what: "the exponential of a step's power forms".into(),
        });
    }
    let phi = e.view((n, n), (n, n)).into_owned();
    let first_half = phi.transpose() * e.view((0, n), (n, n));
    let whole = &first_half + phi.transpose() * &first_half * &phi;
    Ok((whole, first_half))
}

/// The upper triangle of a symmetric matrix, row by row, its off-diagonal terms doubled.
fn packed(w: &DMatrix<f64>) -> Vec<f64> {
    let n = w.nrows();
    let mut out = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        out.push(w[(i, i)]);
        for j in i + 1..n {
            out.push(w[(i, j)] + w[(j, i)]);
        }
    }
    out
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// sums ← sums + the upper triangle of z·zᵀ, row by row (the layout of [`packed`]).
#[inline]
pub fn add_outer(sums: &mut [f64], z: &[f64]) {
    let mut rest = sums;
    for (i, &zi) in z.iter().enumerate() {
        let (row, tail) = rest.split_at_mut(z.len() - i);
        for (s, &zj) in row.iter_mut().zip(&z[i..]) {
            *s += zi * zj;
        }
        rest = tail;
    }
}

/// The vectors [`OuterSums`] gathers before it adds them in one matrix product.
const GATHERED: usize = 32;

/// Σ z·zᵀ over the steps of a run, for the forms' contraction at its end. The z are gathered
/// [`GATHERED`] at a time and added by one matrix product Zᵀ·Z, which runs at the core's
/// multiply-add rate: the rank-one update of every step ([`add_outer`]) was 37 % of an
/// on-off run's instructions. The sums are reordered so (to rounding).
#[derive(Clone, Debug, Default)]
pub struct OuterSums {
    n: usize,
    /// The gathered z, one per row (`count` rows of n).
    pending: Vec<f64>,
    count: usize,
    /// The full square Σ z·zᵀ so far, row-major.
    sums: Vec<f64>,
}

impl OuterSums {
    /// Whether nothing was added.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// sums ← sums + z·zᵀ; the first z sets the dimension.
    #[inline]
    pub fn add(&mut self, z: &[f64]) {
        if self.n == 0 {
            self.n = z.len();
            self.pending = vec![0.0; GATHERED * z.len()];
            self.sums = vec![0.0; z.len() * z.len()];
        }
        debug_assert_eq!(z.len(), self.n);
        let n = self.n;
        self.pending[self.count * n..(self.count + 1) * n].copy_from_slice(z);
        self.count += 1;
        if self.count == GATHERED {
            self.flush();
        }
    }

    /// sums ← sums + Zᵀ·Z of the gathered rows Z.
    fn flush(&mut self) {
        let (n, k) = (self.n, self.count);
        if k == 0 {
            return;
        }
        let (row, one) = (n as isize, 1isize);
        // SAFETY: A = Zᵀ (n × k: element (i, r) at i + r·n) and B = Z (k × n: element (r, j)
        // at r·n + j) both read `pending`, of GATHERED·n ≥ k·n values; C (n × n, row-major)
        // is `sums`, n·n values, written only, and not aliased by A or B.
        unsafe {
            matrixmultiply::dgemm(
                n,
                k,
                n,
                1.0,
                self.pending.as_ptr(),
                one,
                row,
                self.pending.as_ptr(),
                row,
                one,
                1.0,
                self.sums.as_mut_ptr(),
                row,
                one,
            );
        }
        self.count = 0;
    }

    /// The sums' upper triangle in the layout of [`packed`] (that of [`add_outer`]).
    pub fn packed(&mut self) -> Vec<f64> {
        self.flush();
        let n = self.n;
        let mut out = Vec::with_capacity(packed_len(n));
        for i in 0..n {
            out.extend_from_slice(&self.sums[i * n + i..(i + 1) * n]);
        }
        out
    }
}

/// The span a record's samples stand for, s: half a step either side of each, or, for a
/// record from the run's first sample, from that sample on.
pub fn span_s(window: Window, dt: f64) -> f64 {
    let from_start = if window.first == 0 { 0.5 } else { 0.0 };
    (window.count as f64 - from_start) * dt
}

/// The length of a packed outer product of z of dimension n.
pub fn packed_len(n: usize) -> usize {
    n * (n + 1) / 2
}

/// The powers of a record from its integrals: per absorber ∫i², ∫i·w and the load's ∫R·i²
/// over the span, and the currents at its two ends.
#[derive(Clone, Copy, Debug, Default)]
pub struct RecordIntegrals {
    pub i2: [f64; 4],
    pub iw: [f64; 4],
    pub load: [f64; 4],
    pub currents_start: [f64; 4],
    pub currents_end: [f64; 4],
}

/// The machine's constants a record's powers need.
#[derive(Clone, Copy, Debug)]
pub struct Machine {
    pub k_e: f64,
    pub r_a: f64,
    pub l_a: f64,
}

impl From<&Absorber> for Machine {
    fn from(ab: &Absorber) -> Machine {
        Machine {
            k_e: ab.k_e,
            r_a: ab.r_a,
            l_a: ab.l_a,
        }
    }
}

impl RecordIntegrals {
    /// The mean powers over a span of `span_s` seconds.
    pub fn powers(&self, machine: Machine, span_s: f64) -> AbsorberPowers {
        let per = |x: f64| x / span_s;
        AbsorberPowers {
            load_w: self.load.map(per),
            copper_w: self.i2.map(|x| per(machine.r_a * x)),
            mechanical_w: self.iw.map(|x| per(machine.k_e * x)),
            stored_w: std::array::from_fn(|j| {
                let (a, b) = (self.currents_start[j], self.currents_end[j]);
                per(0.5 * machine.l_a * (b * b - a * a))
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scalar ẋ = −a·x: ∫₀^h x² dt from x_0 is x_0²·(1 − e^{−2ah})/(2a), and the packed
    /// accumulation of two steps gives the sum of their integrals.
    #[test]
    fn the_forms_integrate_a_decay_exactly() {
        let (a, h) = (2300.0, 1e-3);
        let m = DMatrix::from_element(1, 1, -a);
        let q = DMatrix::from_element(1, 1, 1.0);
        let (whole, first_half) = gramian(&m, &q, h).unwrap();
        let exact = |t: f64| (1.0 - (-2.0 * a * t).exp()) / (2.0 * a);
        assert!(
            (whole[(0, 0)] / exact(h) - 1.0).abs() < 1e-13,
            "{}",
            whole[(0, 0)]
        );
        assert!((first_half[(0, 0)] / exact(h / 2.0) - 1.0).abs() < 1e-13);
        let mut sums = vec![0.0; packed_len(1)];
        add_outer(&mut sums, &[0.3]);
        add_outer(&mut sums, &[-0.2]);
        let value = dot(&packed(&whole), &sums);
        assert!((value / ((0.09 + 0.04) * exact(h)) - 1.0).abs() < 1e-13);
    }

    /// Gathered and added by blocks, the sums are the rank-one updates' to rounding, across a
    /// block's end and with a partial block left at the end.
    #[test]
    fn outer_sums_by_blocks_are_the_sums_of_outer_products() {
        let n = 7;
        let mut by_blocks = OuterSums::default();
        let mut one_by_one = vec![0.0; packed_len(n)];
        for k in 0..(2 * GATHERED + 5) {
            let z: Vec<f64> = (0..n).map(|i| ((k * n + i) as f64 * 0.37).sin()).collect();
            by_blocks.add(&z);
            add_outer(&mut one_by_one, &z);
        }
        let packed = by_blocks.packed();
        assert_eq!(packed.len(), one_by_one.len());
        for (a, b) in packed.iter().zip(&one_by_one) {
            assert!((a - b).abs() <= 1e-13 * b.abs().max(1.0), "{a} against {b}");
        }
    }

    /// The packed layout: ⟨W, z·zᵀ⟩ = zᵀ·W·z for a symmetric W.
    #[test]
    fn a_packed_form_on_a_packed_outer_product_is_the_quadratic_form() {
        let w = DMatrix::from_fn(3, 3, |i, j| 1.0 + (i * j) as f64 + (i + j) as f64 * 0.5);
        let z = [0.7, -1.3, 2.1];
        let mut outer = vec![0.0; packed_len(3)];
        add_outer(&mut outer, &z);
        let zv = nalgebra::DVector::from_column_slice(&z);
        let quadratic = (zv.transpose() * &w * &zv)[(0, 0)];
        assert!((dot(&packed(&w), &outer) - quadratic).abs() < 1e-12);
    }
}
