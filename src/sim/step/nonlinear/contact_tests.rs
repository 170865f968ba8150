//! The checks of the Hertz contact in series with the track (docs/nonlinear.md §4): a wheelset
//! dropped onto the rail through the car's own element against an adaptive Runge–Kutta
//! integration of the same equations written here, and small motions against the linear car.

use nalgebra::{DMatrix, DVector};
use serde_json::json;

use super::tests::{car, outputs, rails, run_at_rest, worst_relative};
use super::{Element, ElementLaw, Group, NonlinearStepper, SeriesContact, elements_of};
use crate::sim::car::model::{Model, N_DOF, N_RAIL, OutputKind, StateSpace, dof};
use crate::sim::car::vehicle::Variant;
use crate::sim::numeric::dormand_prince::{Tolerance, advance};
use crate::sim::step::simulator::Simulator;

/// The preset's Hertz contact in series with its track, as the car builds it.
fn preset_contact() -> SeriesContact {
    let model = Model::new(
        &car(json!({"contact": {"law": "hertz"}}), None),
        Variant::Spring,
    );
    let elements = elements_of(&model.unwrap()).unwrap();
    match elements[0].law {
        ElementLaw::Series(c) => c,
        other => panic!("{other:?}"),
    }
}

/// A lone wheelset of mass `m` on the car's contact `c`: its state space holds the linear
/// support k3, c3 the element takes away, so the wheelset feels F(δ) − P (the car's load P
/// through it and the contact).
fn lone_wheelset(m: f64, c: SeriesContact, dt: f64) -> NonlinearStepper {
    let ns = 2 * N_DOF;
    let mut a = DMatrix::zeros(ns, ns);
    for i in 0..N_DOF {
        a[(i, N_DOF + i)] = 1.0;
    }
    let w = dof::wheelset(0);
    (a[(N_DOF + w, w)], a[(N_DOF + w, N_DOF + w)]) = (-c.k3 / m, -c.c3 / m);
    let ss = StateSpace {
        a,
        b_eta: DMatrix::zeros(ns, N_RAIL),
        b_deta: DMatrix::zeros(ns, N_RAIL),
        c: DMatrix::zeros(0, ns),
        d_eta: DMatrix::zeros(0, N_RAIL),
        d_deta: DMatrix::zeros(0, N_RAIL),
        n_current: 0,
    };
    let mut mass = DVector::from_element(N_DOF, 1.0);
    mass[w] = m;
    let contact = Element {
        row: vec![(w, 1.0)],
        rail: None,
        law: ElementLaw::Series(c),
        group: Group::Wheel(0),
    };
    NonlinearStepper::new(&ss, &mass, dt, vec![contact], None).unwrap()
}

/// d/dt of (s, ṡ, y), written from the equations: m·s̈ = F(δ) − P, c_t·ẏ = P − k_t·y − F(δ),
/// δ = δ0 − s + y, F = C_H·δ^{3/2} for δ > 0.
fn rates(c: &SeriesContact, m: f64, x: [f64; 3]) -> [f64; 3] {
    let (_, f) = compression_and_force(c, x);
    [x[1], (f - c.load) / m, (c.load - c.k_t * x[2] - f) / c.c_t]
}

/// The contact's compression δ = δ0 − s + y and its Hertz force C_H·δ^{3/2} (none when
/// δ ≤ 0) at x = [s, ṡ, y], written here from the law rather than by the element's methods.
fn compression_and_force(c: &SeriesContact, x: [f64; 3]) -> (f64, f64) {
    let delta = c.delta0 - x[0] + x[2];
    let f = if delta > 0.0 {
        c.c_h * delta.powf(1.5)
    } else {
        0.0
    };
    (delta, f)
}

/// Dormand–Prince 5(4) from `x` over `span`, adaptive (each state within 1e-10 of its scale:
/// 1 mm, 0.1 m/s, 1 mm).
fn dormand_prince(c: &SeriesContact, m: f64, x: [f64; 3], span: f64) -> [f64; 3] {
    let tol = Tolerance {
        rtol: 0.0,
        atol: [1e-3, 1e-1, 1e-3].map(|scale| 1e-10 * scale).to_vec(),
    };
    let mut y = x;
    let rate = |_: f64, y: &[f64], dy: &mut [f64]| {
        dy.copy_from_slice(&rates(c, m, [y[0], y[1], y[2]]));
    };
    advance(rate, &mut y, (span, span.min(1e-6)), &tol);
    y
}

/// (c) The preset's wheelset (its static load P through it, the contact in series with the
/// track as the car builds it) dropped onto the rail from 1 mm at 0.3 m/s, bouncing and
/// settling over 80 ms: the stepper at 0.1 ms against the adaptive Runge–Kutta integration,
/// within 1 % of the motion's range in s, 1 % in the largest contact force and in the time
/// off the rail; at 1 ms the same figures are shown.
#[test]
fn a_dropped_wheelset_matches_an_independent_integration() {
    let (c, m) = (
        preset_contact(),
        crate::sim::car::vehicle::VehicleParams::preset("metro-81-717")
            .unwrap()
            .wheelset
            .mass,
    );
    let y0 = c.load / c.k_t;
    let s0 = c.delta0 + y0 + 1e-3;
    for dt in [1e-4f64, 1e-3] {
        let steps = (0.08 / dt).round() as usize;
        let stepper = lone_wheelset(m, c, dt);
        let mut x0 = vec![0.0; 2 * N_DOF];
        (x0[dof::wheelset(0)], x0[N_DOF + dof::wheelset(0)]) = (s0, -0.3);
        let mut s = Vec::new();
        let record = run_at_rest(&stepper, &x0, steps, |x| s.push(x[dof::wheelset(0)]));
        // The reference, sampled at the same instants (and finer for its off-rail time).
        let (mut x, mut reference, mut peak, mut off) = ([s0, -0.3, y0], vec![s0], 0.0f64, 0.0);
        let fine = 20;
        let mut was = compression_and_force(&c, x).0;
        for _ in 1..steps {
            for _ in 0..fine {
                x = dormand_prince(&c, m, x, dt / fine as f64);
                let (delta, force) = compression_and_force(&c, x);
                peak = peak.max(force);
                off += dt / fine as f64 * share_off(was, delta);
                was = delta;
            }
            reference.push(x[0]);
        }
        let range = reference
            .iter()
            .fold(0.0f64, |r, v| r.max((v - reference[0]).abs()));
        let worst = s
            .iter()
            .zip(&reference)
            .fold(0.0f64, |w, (a, b)| w.max((a - b).abs()));
        let (f, t) = (record.max_force[0], record.engaged_s[0]);
        eprintln!(
            "dt {dt}: s within {:.2e} of its range; peak {f:.1} vs {peak:.1} N; off the rail \
             {t:.6} vs {off:.6} s; lifts {}",
            worst / range,
            record.engagements[0]
        );
        if dt <= 1e-4 {
            assert!(worst < 0.01 * range, "{worst} of {range}");
            assert!((f / peak - 1.0).abs() < 0.01, "peak {f} vs {peak}");
            assert!((t / off - 1.0).abs() < 0.01, "off {t} vs {off}");
        }
    }
}

/// The share of an interval off the rail, δ linear between its ends `a` and `b`.
fn share_off(a: f64, b: f64) -> f64 {
    match (a <= 0.0, b <= 0.0) {
        (true, true) => 1.0,
        (false, false) => 0.0,
        (true, false) => a / (a - b),
        (false, true) => b / (b - a),
    }
}

/// (a) for Hertz contact in series with the track, always engaged: small motions agree with
/// the linear car (the series stiffness at the static load is k3, the low-frequency damping
/// c3). What remains does not depend on the amplitude (it stays as the amplitude halves): the
/// series' dynamic stiffness at the wheelsets' modes (about 1 % at 45 Hz) and the node's
/// second-order step, which is not exact as the linear car's is (the wheel force within
/// 3.7 % of its range at 1 ms, 1.7 % at 0.5 ms, 1.0 % at 0.25 ms; the floor within 0.12 %).
#[test]
fn hertz_contact_agrees_with_the_linear_car_in_small_motions() {
    let hertz = car(json!({"contact": {"law": "hertz"}}), None);
    let linear = car(json!({}), None);
    let (dt, v, n) = (1e-3, 80.0 / 3.6, 1);
    let nl = Model::new(&hertz, Variant::Electromechanical).unwrap();
    let lin = Model::new(&linear, Variant::Electromechanical).unwrap();
    let (sim_nl, sim_lin) = (
        Simulator::new(&nl, dt).unwrap(),
        Simulator::new(&lin, dt).unwrap(),
    );
    let wheel = lin.output_of(OutputKind::WheelForce, 0).unwrap();
    let body = lin.output_of(OutputKind::FloorAcceleration, 0).unwrap();
    let relative = |gain: f64| {
        let r = rails(&lin, v, dt, 5000 * n, gain);
        let (a, b) = (
            outputs(&nl, &sim_nl, &r, 1000 * n, 4000 * n),
            outputs(&lin, &sim_lin, &r, 1000 * n, 4000 * n),
        );
        (
            worst_relative(&a[wheel..wheel + 1], &b[wheel..wheel + 1]),
            worst_relative(&a[body..body + 1], &b[body..body + 1]),
        )
    };
    let (small, smaller) = (relative(0.02), relative(0.01));
    eprintln!(
        "Hertz in series against linear, (wheel 1L, body): {small:.3?} at gain 0.02, {smaller:.3?} at 0.01"
    );
    for (w, b) in [small, smaller] {
        assert!(w < 0.05 && b < 0.005, "wheel {w}, body {b}");
    }
    assert!(
        (small.0 - smaller.0).abs() < 0.2 * small.0,
        "{small:?} vs {smaller:?}"
    );
}
