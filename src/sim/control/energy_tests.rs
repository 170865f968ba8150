//! The energy balance of every absorber (docs/control.md §4), with each integral over a step
//! taken exactly rather than by a rule over the samples: over the step from sample k the car
//! is ż = M·z, z = [x; η; δ; v; g] (the rails a line, v the line v₀ + g·s collocated at h/3
//! and h: docs/control.md §1), so z(t) = e^{M·t}·z_k and
//!
//! ∫₀^h zᵀ·Q·z dt = z_kᵀ·W·z_k,  W = ∫₀^h e^{Mᵀ·t}·Q·e^{M·t} dt = F₂₂ᵀ·F₁₂ of e^{[[−Mᵀ, Q], [0, M]]·h}
//!
//! (Van Loan, 1978). Summed over a record, Σ_k z_kᵀ·W·z_k = ⟨W, Σ_k z_k·z_kᵀ⟩: one sum of outer products serves
//! every quadratic form. M is assembled here from the car's matrices, independently of the
//! stepper's Φ, Γ and Γ_v, and the test finds each step's line from the record's currents and
//! its own exponential over h/3: the balance holds only if the step is the exact flow of the
//! circuit L_a·di/dt = k_e·w − (R_a + r_min)·i + L_a·v(s) with that line.

use nalgebra::{DMatrix, DVector};

use super::clock::Controller;
use super::held::HeldStepper;
use super::law::{Law, LawBounds};
use super::tests::{SKY, car, rails};
use crate::sim::car::model::{Model, N_DOF, N_RAIL};
use crate::sim::car::vehicle::Variant;
use crate::sim::step::contract::{N_INPUT, Stepper, Window};
use crate::sim::step::record::AbsorberPowers;
use crate::sim::step::reference::recorded_states;

/// The index of the first voltage in z (after the state and the rails' inputs).
fn first_voltage(model: &Model) -> usize {
    model.ss.n_states() + N_INPUT
}

/// M of the step: the car at A_ref with the rails' heights and slopes, and the line of the
/// v_j (v̇ = g, ġ = 0) on the rows of the currents.
fn step_matrix(model: &Model) -> DMatrix<f64> {
    let ss = &model.ss;
    let ns = ss.n_states();
    let v = first_voltage(model);
    let n = v + 8;
    let mut m = DMatrix::zeros(n, n);
    m.view_mut((0, 0), (ns, ns)).copy_from(&ss.a);
    m.view_mut((0, ns), (ns, N_RAIL)).copy_from(&ss.b_eta);
    m.view_mut((0, ns + N_RAIL), (ns, N_RAIL))
        .copy_from(&ss.b_deta);
    for r in 0..N_RAIL {
        m[(ns + r, ns + N_RAIL + r)] = 1.0;
    }
    for j in 0..4 {
        m[(2 * N_DOF + j, v + j)] = 1.0;
        m[(v + j, v + 4 + j)] = 1.0;
    }
    m
}

/// W = ∫₀^h e^{Mᵀt}·Q·e^{Mt} dt.
fn quadratic(m: &DMatrix<f64>, q: &DMatrix<f64>, h: f64) -> DMatrix<f64> {
    let n = m.nrows();
    let mut big = DMatrix::zeros(2 * n, 2 * n);
    big.view_mut((0, 0), (n, n)).copy_from(&(-m.transpose()));
    big.view_mut((0, n), (n, n)).copy_from(q);
    big.view_mut((n, n), (n, n)).copy_from(m);
    let e = (big * h).exp();
    e.view((n, n), (n, n)).transpose() * e.view((0, n), (n, n))
}

/// ⟨W, S⟩ = Σ W_ab·S_ab.
fn inner(w: &DMatrix<f64>, s: &DMatrix<f64>) -> f64 {
    w.iter().zip(s.iter()).map(|(a, b)| a * b).sum()
}

/// What a record gives each absorber: Σ z_k·z_kᵀ over its steps, the same weighted by ΔR_k,
/// the first and last current, the powers the stepper reports, and how far the recorded
/// states are from the exact flow of the lines found (relative to the state's size).
struct Sums {
    all: DMatrix<f64>,
    by_extra: Vec<DMatrix<f64>>,
    ends: [(f64, f64); 4],
    reported: AbsorberPowers,
    off_flow: f64,
}

/// The line [v₀; g] of the step from z_k (its state and inputs; 0 after them) to a step whose
/// currents end at `end`, ΔR/L_a `d`: v(s) = −d·i(s) at s = h (the recorded currents) and at
/// s = h/3 (the currents by `third`, e^{M·h/3}).
fn line(
    third: &DMatrix<f64>,
    z: &DVector<f64>,
    (end, d): ([f64; 4], [f64; 4]),
    h: f64,
) -> [f64; 8] {
    let v = z.len() - 8;
    let mut lhs = DMatrix::zeros(8, 8);
    let mut rhs = DVector::zeros(8);
    for j in 0..4 {
        let row = third.row(2 * N_DOF + j);
        lhs[(j, j)] = 1.0;
        lhs[(j, 4 + j)] = h / 3.0;
        for c in 0..8 {
            lhs[(j, c)] += d[j] * row[v + c];
        }
        rhs[j] = -d[j] * (row.columns(0, v) * z.rows(0, v))[0];
        lhs[(4 + j, j)] = 1.0;
        lhs[(4 + j, 4 + j)] = h;
        rhs[4 + j] = -d[j] * end[j];
    }
    let y = lhs.lu().solve(&rhs).expect("a regular collocation");
    std::array::from_fn(|c| y[c])
}

/// Run the controlled car for `steps` steps of `dt` from rest and sum what the balance needs.
fn record(model: &Model, stepper: &HeldStepper, dt: f64, steps: usize) -> Sums {
    let ns = stepper.n_states();
    let v = first_voltage(model);
    let n = v + 8;
    let l_a = model.central.absorber.unwrap().l_a;
    let r_min = model.central.absorber.unwrap().r_n;
    let m = step_matrix(model);
    let (flow, third) = ((&m * dt).exp(), (&m * (dt / 3.0)).exp());
    let mut sums = Sums {
        all: DMatrix::zeros(n, n),
        by_extra: vec![DMatrix::zeros(n, n); 4],
        ends: [(0.0, 0.0); 4],
        reported: AbsorberPowers::default(),
        off_flow: 0.0,
    };
    let current = |x: &[f64], j: usize| x[2 * N_DOF + j];
    let rails = rails(model, 80.0 / 3.6, dt, steps);
    let window = Window::new(0, steps + 1);
    let recorded = recorded_states(stepper, &vec![0.0; ns], &rails, window, ns).unwrap();
    let inputs = rails.inputs();
    // z_k is complete once i_{k+1} is known: the previous sample waits for it.
    let mut previous: Option<(DVector<f64>, [f64; 4])> = None;
    for k in 0..=steps {
        let x: Vec<f64> = recorded.states.row(k).iter().copied().collect();
        let x = x.as_slice();
        let r: [f64; 4] = std::array::from_fn(|j| recorded.resistance[j * (steps + 1) + k]);
        if let Some((mut z, extra)) = previous.take() {
            let end = std::array::from_fn(|j| current(x, j));
            let y = line(&third, &z, (end, extra.map(|e| e / l_a)), dt);
            z.rows_mut(v, 8).copy_from_slice(&y);
            let exact = flow.rows(0, ns) * &z;
            let size = exact.amax().max(f64::MIN_POSITIVE);
            let off = exact
                .iter()
                .zip(x)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            sums.off_flow = sums.off_flow.max(off / size);
            let outer = &z * z.transpose();
            sums.all += &outer;
            for (j, &extra) in extra.iter().enumerate() {
                sums.by_extra[j] += &outer * extra;
            }
        }
        for j in 0..4 {
            let i = current(x, j);
            sums.ends[j] = if k == 0 { (i, i) } else { (sums.ends[j].0, i) };
        }
        let mut z = DVector::zeros(n);
        z.rows_mut(0, ns).copy_from_slice(x);
        let mut u = [0.0; N_INPUT];
        inputs.step_into(k, &mut u);
        z.rows_mut(ns, N_INPUT).copy_from_slice(&u);
        previous = Some((z, r.map(|r| r - r_min)));
    }
    sums.reported = recorded
        .powers
        .expect("a controlled run reports its powers");
    sums
}

/// What the balance of one absorber gives, each relative to ∫k_e·i·w dt (exact).
struct Balance {
    /// The imbalance with the load's dissipation as the step has it (r_min·i² and −L_a·v·i).
    scheme: f64,
    /// With the piecewise-constant reading (R_a + R_n,k)·i² instead.
    literal: f64,
    /// The powers the stepper reports: mechanical against load + copper + stored.
    reported: f64,
    /// The recorded states against the exact flow of the lines found.
    off_flow: f64,
}

fn imbalance(law: Law, dt: f64, seconds: f64) -> Vec<Balance> {
    let car = car();
    let mut central = car.central(Variant::Electromechanical);
    let ab = central.absorber.as_mut().unwrap();
    ab.r_n = 1.0;
    let bounds = LawBounds::new(ab, 1.0, 2000.0);
    let ab = *ab;
    let model = Model::with_central(&car, Variant::Electromechanical, central).unwrap();
    // A period of two steps puts the instants on the samples: each step holds one R_n and one
    // v, the motion the test integrates (a period of one step splits every step in halves,
    // each the same scheme at h/2).
    let controller = Controller::new(&model, law, bounds, dt, 2.0 * dt, 0.0);
    let stepper = HeldStepper::new(&model, dt, controller).unwrap();
    let sums = record(&model, &stepper, dt, (seconds / dt) as usize);
    let m = step_matrix(&model);
    let n = m.nrows();
    let v = first_voltage(&model);
    (0..4)
        .map(|j| {
            let i = DVector::from_fn(n, |r, _| f64::from(r == 2 * N_DOF + j));
            let mut w = DVector::zeros(n);
            for (r, &c) in model.central_rows[j].iter().enumerate() {
                w[N_DOF + r] = c;
            }
            let power = (&i * w.transpose() + &w * i.transpose()) * (ab.k_e / 2.0);
            let taken = inner(&quadratic(&m, &power, dt), &sums.all);
            let squares_w = quadratic(&m, &(&i * i.transpose()), dt);
            let squares = inner(&squares_w, &sums.all);
            let in_extra = inner(&squares_w, &sums.by_extra[j]);
            let e_v = DVector::from_fn(n, |r, _| f64::from(r == v + j));
            let iv = (&i * e_v.transpose() + &e_v * i.transpose()) * 0.5;
            let held = -ab.l_a * inner(&quadratic(&m, &iv, dt), &sums.all);
            let (i0, i_n) = sums.ends[j];
            let stored = ab.l_a * (i_n * i_n - i0 * i0) / 2.0;
            let load = ab.r_n * squares + held;
            let p = &sums.reported;
            let reported = p.mechanical_w[j] - p.load_w[j] - p.copper_w[j] - p.stored_w[j];
            Balance {
                scheme: (taken - ab.r_a * squares - load - stored) / taken,
                literal: (taken - (ab.r_a + ab.r_n) * squares - in_extra - stored) / taken,
                reported: reported / p.mechanical_w[j],
                off_flow: sums.off_flow,
            }
        })
        .collect()
}

/// The balance the step holds is exact (to rounding) at any step, for every law: each
/// recorded step is the exact flow of its circuit with the line collocated at h/3 and h (a
/// wrong Γ_v, or a line collocated elsewhere, would put the states off that flow and leave an
/// imbalance of the order of dt). The piecewise-constant reading of R_n(t) is
/// not what the step's circuit dissipates within a step; it is reported, not asserted
/// (docs/control.md §4).
#[test]
fn every_absorber_balances_its_energy_exactly() {
    let ground = Law::Blend {
        sky: 0.0,
        ground: 60_000.0,
        alpha: 0.0,
    };
    for (law, name) in [(SKY, "skyhook"), (ground, "groundhook")] {
        for dt in [1e-3, 2.5e-4] {
            let per_absorber = imbalance(law, dt, 5.0);
            let worst = |f: fn(&Balance) -> f64| {
                per_absorber
                    .iter()
                    .map(f)
                    .fold(0.0f64, |a, b| a.max(b.abs()))
            };
            let scheme = worst(|b| b.scheme);
            let reported = worst(|b| b.reported);
            let off_flow = worst(|b| b.off_flow);
            eprintln!(
                "{name} at dt = {dt}: imbalance {scheme:.3e}, literal {:.3e}; the reported \
                 powers' {reported:.3e}; off the flow {off_flow:.3e}",
                worst(|b| b.literal),
            );
            assert!(
                off_flow < 1e-9,
                "{name} at {dt}: off the flow {off_flow:.3e}"
            );
            assert!(scheme < 1e-9, "{name} at {dt}: {scheme:.3e}");
            assert!(reported < 1e-9, "{name} at {dt}: reported {reported:.3e}");
        }
    }
}
