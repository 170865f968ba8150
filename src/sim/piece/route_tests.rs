//! A route's rails and run against computations of their own: a harmonic track read at a
//! linearly rising speed, each wheel at x(t) = x_0 + v_0·t + a·t²/2 − a_j written here by
//! hand, and the car integrated over it by classical Runge–Kutta (32 substeps a sample), which
//! shares nothing with the exact step (docs/routes.md).

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use crate::sim::car::model::{Model, N_RAIL};
use crate::sim::car::vehicle::Variant;
use crate::sim::piece::rails::rails_for;
use crate::sim::step::contract::Window;
use crate::sim::step::discretization::Discretization;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::reference::{states, states_rk4};
use crate::sim::study::parse_study;

#[test]
fn a_harmonic_track_at_a_rising_speed_matches_an_independent_integration() {
    let (v0_kmh, v1_kmh, span_s, wavelength, amplitude) = (20.0, 70.0, 1.5, 8.0, 0.002);
    let doc = serde_json::json!({"variants": ["electromechanical"],
        "track": {"kind": "harmonic", "amplitude_m": amplitude, "wavelength_m": wavelength},
        "route": {"profile": [{"t_s": 0, "speed_kmh": v0_kmh}, {"t_s": span_s, "speed_kmh": v1_kmh}]}});
    let study = parse_study(doc.to_string().as_bytes()).unwrap();
    let variant = Variant::Electromechanical;
    let model = Model::new(&study.car(variant), variant).unwrap();
    let grid = study.grid(study.speeds_kmh()[0]);
    let mut rails = RailSamples::empty();
    assert!(rails_for(&study, &model, &grid, None, 0, &mut rails).is_none());
    let steps = rails.steps();
    assert_eq!(steps, 1500);
    // By hand: the leading wheelset one wheelbase in, each other one its distance behind.
    let g = &model.params.geometry;
    let wheelbase = 2.0 * (g.l + g.a);
    let (v0, accel) = (v0_kmh / 3.6, (v1_kmh - v0_kmh) / 3.6 / span_s);
    let dt = grid.dt;
    let by_hand = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let t = k as f64 * dt;
        let behind = model.wheelset_x[0] - model.wheelset_x[w / 2];
        let x = wheelbase + v0 * t + 0.5 * accel * t * t - behind;
        amplitude * (TAU * x / wavelength).sin()
    });
    let worst = (&rails.eta - &by_hand).amax();
    assert!(worst < 1e-12, "rails differ by {worst} m");
    let hand = RailSamples::new(by_hand, dt);
    let x0 = model.static_state(&hand.at_start()).unwrap();
    let disc = Discretization::new(&model.ss, dt).unwrap();
    let exact = states(&disc, &x0, &rails, Window::new(0, steps + 1));
    let rk = states_rk4(&model.ss, &x0, &hand, 32);
    let mut relative = 0.0f64;
    for s in 0..model.ss.n_states() {
        let scale = rk.row(s).amax();
        if scale > 0.0 {
            let err = (exact.column(s).transpose() - rk.row(s)).amax();
            relative = relative.max(err / scale);
        }
    }
    assert!(relative < 1e-6, "exact step vs RK4: {relative:e} relative");
}

#[test]
fn a_section_lays_its_own_track_where_each_wheel_is_in_it() {
    // The line's harmonic, and a section from 20 m to 40 m with another harmonic, at 60 km/h.
    let (a1, l1, a2, l2) = (0.002, 8.0, 0.005, 3.0);
    let doc = serde_json::json!({"variants": ["spring"],
        "track": {"kind": "harmonic", "amplitude_m": a1, "wavelength_m": l1},
        "route": {"profile": [{"t_s": 0, "speed_kmh": 60}, {"t_s": 3, "speed_kmh": 60}],
            "sections": [{"from_m": 20, "to_m": 40,
                "track": {"kind": "harmonic", "amplitude_m": a2, "wavelength_m": l2}}]}});
    let study = parse_study(doc.to_string().as_bytes()).unwrap();
    let model = Model::new(&study.car(Variant::Spring), Variant::Spring).unwrap();
    let grid = study.grid(study.speeds_kmh()[0]);
    let mut rails = RailSamples::empty();
    rails_for(&study, &model, &grid, None, 0, &mut rails);
    // By hand: wheel w at x = v·t − a_w along the line; the line's profile is read one
    // wheelbase further on (where its leading wheelset starts), the section's at x itself.
    let g = &model.params.geometry;
    let wheelbase = 2.0 * (g.l + g.a);
    let v = 60.0 / 3.6;
    let mut inside = 0;
    for k in 0..=rails.steps() {
        for w in 0..N_RAIL {
            let behind = model.wheelset_x[0] - model.wheelset_x[w / 2];
            let x = v * k as f64 * grid.dt - behind;
            let want = if (20.0..40.0).contains(&x) {
                inside += 1;
                a2 * (TAU * x / l2).sin()
            } else {
                a1 * (TAU * (x + wheelbase) / l1).sin()
            };
            let got = rails.eta[(w, k)];
            assert!(
                (got - want).abs() < 1e-12,
                "k = {k}, wheel {w}: {got} vs {want}"
            );
        }
    }
    // The wheels run 15–20 m of the section each (the rearmost, a wheelbase behind, gets to
    // 35 m), 0.9–1.2 s of their 3 s.
    assert!(inside > 8 * 900, "{inside}");
}

/// A worker thread keeps each interstation's plans between pieces (`StretchWork`): a thread
/// that ran another line, with stretches of other lengths, gives a line's piece the bits a
/// fresh thread gives it.
#[test]
fn a_thread_that_ran_another_line_gives_a_line_the_same_bits() {
    use crate::sim::piece::plan::Plan;
    let line = |stations: &str| {
        let doc = format!(
            r#"{{"variants": ["electromechanical"], "route": {{"stations_m": {stations},
                "line_speed_kmh": 50}}}}"#
        );
        parse_study(doc.as_bytes()).unwrap()
    };
    let (a, b) = (line("[0, 300, 700]"), line("[0, 450, 700, 900]"));
    let bits = |study: &crate::sim::study::Study| {
        let piece = Plan::new(study.clone()).run_piece(0).unwrap();
        serde_json::to_string(&piece).unwrap()
    };
    let alone = |study| std::thread::scope(|s| s.spawn(|| bits(study)).join().unwrap());
    let (fresh_a, fresh_b) = (alone(&a), alone(&b));
    assert_ne!(fresh_a, fresh_b);
    std::thread::scope(|s| {
        s.spawn(|| {
            for (study, fresh) in [(&a, &fresh_a), (&b, &fresh_b), (&a, &fresh_a)] {
                assert!(bits(study) == *fresh, "a line's piece after another line's");
            }
        })
        .join()
        .unwrap()
    });
}
