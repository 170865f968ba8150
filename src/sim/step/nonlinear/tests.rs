//! The checks of docs/nonlinear.md §4: elements present but never engaged give the linear car;
//! Hertz contact agrees with it to first order in small motions; the undamped nonlinear car
//! conserves its energy with the elements' stored energy counted; a wheelset dropped onto the
//! rail matches the analytic Hertz impact; halving the step changes little where wheels lift.

use nalgebra::{DMatrix, DVector};
use serde_json::{Value, json};

use super::{ElementLaw, SpringLaw, stepper_of};
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, N_RAIL, OutputKind, StateSpace, dof};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::step::contract::{Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::nonlinear::{Element, ElementRecord, Group, NonlinearStepper};
use crate::sim::step::rails::RailSamples;
use crate::sim::step::reference::recorded_states;
use crate::sim::step::simulator::{RunBuffers, Simulator};
use crate::sim::{PieceResult, parse_study, run_piece};

/// A rough profile, m, at `x` metres: harmonics of wavelengths 60 m down to 0.5 m (the
/// shortest excite the wheelsets near 45 Hz at 80 km/h) with amplitudes growing with the
/// wavelength as a track's do (σ of a few mm at `gain` 1), `seed` shifting the phases.
fn profile(x: f64, seed: f64, gain: f64) -> f64 {
    (1..=120)
        .map(|k| {
            let wavelength = 60.0 / k as f64;
            let phase = (k as f64 * 2.399 + seed).sin() * 6.0;
            gain * 4e-4 * wavelength.powf(0.7) / 6.0
                * (std::f64::consts::TAU * x / wavelength + phase).sin()
        })
        .sum()
}

/// The rails under each wheel for `steps` steps of `dt` at `v` m/s (left and right rails of
/// their own), of roughness `gain`.
fn rails(model: &Model, v: f64, dt: f64, steps: usize, gain: f64) -> RailSamples {
    let delays = model.wheel_delays(v);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let x = v * (k as f64 * dt - delays[w / 2]);
        profile(x, (w % 2) as f64, gain)
    });
    RailSamples::new(eta, dt)
}

/// The preset with the vehicle document's nonlinear fields `extra` (`contact`, `stops`) and a
/// current limit.
fn car(extra: Value, i_max_a: Option<f64>) -> VehicleParams {
    let mut doc = serde_json::to_value(VehicleParams::preset("metro-81-717").unwrap()).unwrap();
    for (k, v) in extra.as_object().unwrap() {
        doc[k] = v.clone();
    }
    doc["variants"]["electromechanical"]["i_max_a"] = json!(i_max_a);
    let params: VehicleParams = serde_json::from_value(doc).unwrap();
    params.validate().unwrap();
    params
}

/// Every output of a run of `model` on `rails`, one column per output.
fn outputs(
    model: &Model,
    sim: &Simulator,
    rails: &RailSamples,
    first: usize,
    n: usize,
) -> Vec<Vec<f64>> {
    let mut buffers = RunBuffers::default();
    let y = sim
        .run(rails, Window::new(first, n), &mut buffers, Cancel::never())
        .unwrap();
    (0..model.outputs.len())
        .map(|o| y.row(o).to_vec())
        .collect()
}

/// Largest |a − b| of each output over its range, the worst over the outputs.
fn worst_relative(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let range = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = x
                .iter()
                .zip(y)
                .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()));
            if range > 0.0 { diff / range } else { diff }
        })
        .fold(0.0, f64::max)
}

/// (a) Stops with clearances beyond any motion, a contact that can lift on a track that does
/// not lift it, a current limit above any current: the nonlinear path gives the linear car's
/// outputs (the same exact step of the whole car, nothing engaged) to rounding.
#[test]
fn elements_never_engaged_give_the_linear_car() {
    let stop =
        json!({"clearance_up_m": 0.5, "clearance_down_m": 0.5, "k_n_m": 1e7, "k3_n_m3": 1e12});
    let elements =
        json!({"contact": {"law": "linear"}, "stops": {"central": stop, "primary": stop}});
    let nonlinear = car(elements, Some(1e4));
    let linear = car(json!({}), None);
    let (dt, v) = (1e-3, 80.0 / 3.6);
    for variant in Variant::ALL {
        let nl = Model::new(&nonlinear, variant).unwrap();
        let lin = Model::new(&linear, variant).unwrap();
        let sim = Simulator::new(&nl, dt).unwrap();
        assert!(sim.is_nonlinear());
        let whole = Simulator::whole(&lin, &Discretization::new(&lin.ss, dt).unwrap());
        let r = rails(&lin, v, dt, 6000, 0.5);
        let (a, b) = (
            outputs(&nl, &sim, &r, 1000, 5000),
            outputs(&lin, &whole, &r, 1000, 5000),
        );
        let worst = worst_relative(&a, &b);
        eprintln!("{variant:?}: never engaged against the linear whole car: {worst:.2e}");
        assert!(worst < 1e-12, "{variant:?}: {worst:.3e}");
    }
}

/// A study on a measured profile (the same rails at every dt) at 80 km/h, the car's vehicle
/// document `vehicle`, `seconds` of record.
fn study(vehicle: Value, dt: f64, gain: f64, seconds: f64) -> Vec<PieceResult> {
    let spacing = 0.05;
    let side = |seed: f64| -> Vec<f64> {
        (0..6000)
            .map(|k| profile(k as f64 * spacing, seed, gain))
            .collect()
    };
    let doc = json!({"speeds_kmh": [80], "dt_s": dt, "samples": (seconds / dt).round() as usize,
        "warmup_s": 1.0, "vehicle": vehicle,
        "track": {"kind": "measured", "spacing_m": spacing, "left_m": side(0.0), "right_m": side(1.0)}});
    let study = parse_study(doc.to_string().as_bytes()).unwrap();
    (0..study.pieces().len())
        .map(|k| run_piece(&study, k).unwrap())
        .collect()
}

/// (a) through a whole study: the indicators of a car with elements never engaged equal the
/// linear car's (which steps its mirror halves) within 1e-9 relative.
#[test]
fn a_study_with_elements_never_engaged_is_the_linear_study() {
    let overrides = json!({"preset": "metro-81-717", "overrides": {"contact.law": "linear",
        "stops.central.clearance_up_m": 0.5, "stops.central.clearance_down_m": 0.5,
        "stops.central.k_n_m": 1e7, "variants.electromechanical.i_max_a": 1e4}});
    let (nl, lin) = (
        study(overrides, 1e-3, 0.5, 4.0),
        study(json!({"preset": "metro-81-717"}), 1e-3, 0.5, 4.0),
    );
    for (a, b) in nl.iter().zip(&lin) {
        let mut worst = 0.0f64;
        for (name, x) in &b.indicators {
            let y = a.indicators[name].value;
            let rel = (y - x.value).abs() / x.value.abs().max(1e-300);
            worst = worst.max(if x.value == 0.0 { y.abs() } else { rel });
            assert!(
                rel <= 1e-9 || (x.value == 0.0 && y == 0.0),
                "{} {name}: {y} vs {}",
                a.variant.name(),
                x.value
            );
        }
        eprintln!(
            "{}: worst relative difference {worst:.2e}",
            a.variant.name()
        );
        for w in ["1L", "4R"] {
            assert_eq!(a.indicators[&format!("off_rail_s_{w}")].value, 0.0);
        }
        assert_eq!(a.indicators["central_stop_contacts"].value, 0.0);
    }
}

/// The stepper of a car and its rails at rest (η = 0 under every wheel).
fn run_at_rest(
    stepper: &NonlinearStepper,
    x0: &[f64],
    steps: usize,
    mut each: impl FnMut(&[f64]),
) -> ElementRecord {
    let (ns, ne) = (stepper.n_states(), stepper.elements().len());
    let rails = RailSamples::new(DMatrix::zeros(N_RAIL, steps), stepper.dt());
    let window = Window::new(0, steps);
    let recorded = recorded_states(stepper, x0, &rails, window, ns + ne).unwrap();
    for k in 0..steps {
        let x: Vec<f64> = recorded.states.row(k).iter().take(ns).copied().collect();
        each(&x);
    }
    recorded.elements
}

/// (b) The undamped car (c1 = c2 = c3 = 0, the spring variant: no absorber) with Hertz
/// contact and both stops, thrown up so that a wheel lifts and the stops close, conserves
/// ½q̇ᵀMq̇ + ½qᵀKq + Σ W_e(s_e), W_e the elements' stored energy less the linear springs'
/// (2/5·C_H·δ^{5/2} and the static load's P·s for a wheel, ½k·x² + ¼k3·x⁴ for a stop).
#[test]
fn the_undamped_nonlinear_car_conserves_its_energy() {
    let stops = json!({
        "central": {"clearance_up_m": 0.004, "clearance_down_m": 0.004, "k_n_m": 2e7, "k3_n_m3": 1e12},
        "primary": {"clearance_up_m": 0.002, "clearance_down_m": 0.002, "k_n_m": 5e7}});
    let mut p = car(json!({"contact": {"law": "hertz"}, "stops": stops}), None);
    (p.primary.c1, p.track_support.c3, p.variants.spring.c2) = (0.0, 0.0, 0.0);
    let model = Model::new(&p, Variant::Spring).unwrap();
    let stepper = stepper_of(&model, 1e-3).unwrap().unwrap();
    let mut x0 = vec![0.0; model.ss.n_states()];
    x0[N_DOF + dof::BODY_Z] = 0.3;
    x0[N_DOF + dof::BODY_ROLL] = 0.05;
    x0[N_DOF + dof::bogie(1) + 1] = 0.4;
    x0[N_DOF + dof::wheelset(0)] = 0.6;
    let energy = |x: &[f64]| {
        let (q, v) = (
            DVector::from_row_slice(&x[..N_DOF]),
            DVector::from_row_slice(&x[N_DOF..2 * N_DOF]),
        );
        let kinetic: f64 = (0..N_DOF).map(|i| 0.5 * model.mass[i] * v[i] * v[i]).sum();
        let springs = 0.5 * q.dot(&(&model.stiffness * &q));
        let elements: f64 = stepper
            .elements()
            .iter()
            .map(|el| {
                el.law
                    .potential(el.row.iter().map(|&(i, c)| c * q[i]).sum())
            })
            .sum();
        kinetic + springs + elements
    };
    let e0 = energy(&x0);
    let mut worst = 0.0f64;
    let record = run_at_rest(&stepper, &x0, 5000, |x| {
        worst = worst.max((energy(x) - e0).abs() / e0);
    });
    let engaged = |g: fn(&Group) -> bool| {
        record
            .groups
            .iter()
            .zip(&record.engaged)
            .filter(|(x, _)| g(x))
            .map(|(_, n)| n)
            .sum::<usize>()
    };
    let (lifted, central, primary) = (
        engaged(|g| matches!(g, Group::Wheel(_))),
        engaged(|g| matches!(g, Group::CentralStop(_))),
        engaged(|g| matches!(g, Group::PrimaryStop(_))),
    );
    eprintln!(
        "energy {e0:.4} J, worst relative drift {worst:.2e} over 5 s; samples off the \
               rail {lifted}, central stops closed {central}, primary {primary}"
    );
    assert!(
        lifted > 0 && central > 0 && primary > 0,
        "every element must engage"
    );
    assert!(worst < 1e-5, "{worst:.3e}");
}

/// A free wheelset (nothing but its mass) on a Hertz contact with no static load: the
/// analytic impact of a sphere-like contact F = K·δ^{3/2}.
fn free_wheelset(mass: f64, c_h: f64, dt: f64) -> NonlinearStepper {
    let ns = 2 * N_DOF;
    let mut a = DMatrix::zeros(ns, ns);
    for i in 0..N_DOF {
        a[(i, N_DOF + i)] = 1.0;
    }
    let ss = StateSpace {
        a,
        b_eta: DMatrix::zeros(ns, N_RAIL),
        b_deta: DMatrix::zeros(ns, N_RAIL),
        c: DMatrix::zeros(0, ns),
        d_eta: DMatrix::zeros(0, N_RAIL),
        d_deta: DMatrix::zeros(0, N_RAIL),
        n_current: 0,
    };
    let mut m = DVector::from_element(N_DOF, 1.0);
    m[dof::wheelset(0)] = mass;
    let contact = Element {
        row: vec![(dof::wheelset(0), 1.0)],
        rail: None,
        law: ElementLaw::contact(SpringLaw::Hertz { c_h }, 0.0, 0.0, 0.0),
        group: Group::Wheel(0),
    };
    NonlinearStepper::new(&ss, &m, dt, vec![contact], None).unwrap()
}

/// ∫₀¹ dx/sqrt(1 − x^{5/2}) by the midpoint rule after x = 1 − u² (which takes the root's
/// singularity at x = 1 away): T = 2·(δ_max/v)·this.
fn impact_integral() -> f64 {
    let n = 20_000;
    (0..n)
        .map(|k| {
            let u = (k as f64 + 0.5) / n as f64;
            let x = 1.0 - u * u;
            2.0 * u / (1.0 - x.powf(2.5)).sqrt() / n as f64
        })
        .sum()
}

/// (c) A wheelset meeting the rail at v (dropped from h = v²/2g; gravity, as in the analytic
/// solution, left out of the short impact): δ_max = (5·m·v²/(4·K))^{2/5}, the contact
/// duration T = 2·∫₀^{δmax} dδ/sqrt(v² − (4K/5m)·δ^{5/2}) = 2.9433·δ_max/v, the peak force
/// K·δ_max^{3/2}; each within 1 %.
#[test]
fn a_dropped_wheelset_matches_the_hertz_impact() {
    let p = VehicleParams::preset("metro-81-717").unwrap();
    let (m, v, dt) = (p.wheelset.mass, 0.3, 1e-5);
    let load = Model::new(&p, Variant::Spring)
        .unwrap()
        .static_loads()
        .wheel;
    let k = crate::sim::car::nonlinear::hertz_constant(p.track_support.k3, load);
    let constant = 2.0 * impact_integral();
    assert!((constant - 2.943_275).abs() < 1e-5, "{constant}");
    let delta_max = (5.0 * m * v * v / (4.0 * k)).powf(0.4);
    let (duration, peak) = (constant * delta_max / v, k * delta_max.powf(1.5));
    let stepper = free_wheelset(m, k, dt);
    let mut x0 = vec![0.0; 2 * N_DOF];
    x0[dof::wheelset(0)] = 1e-4;
    x0[N_DOF + dof::wheelset(0)] = -v;
    let mut s = Vec::new();
    run_at_rest(&stepper, &x0, (2.0 * duration / dt) as usize, |x| {
        s.push(x[dof::wheelset(0)])
    });
    // The crossings of s = 0, linear between samples.
    let crossing = |k: usize| (k - 1) as f64 + s[k - 1] / (s[k - 1] - s[k]);
    let enter = (1..s.len()).find(|&k| s[k] < 0.0).unwrap();
    let leave = (enter..s.len()).find(|&k| s[k] >= 0.0).unwrap();
    let t = (crossing(leave) - crossing(enter)) * dt;
    let deepest = -s.iter().copied().fold(f64::INFINITY, f64::min);
    let force = k * deepest.powf(1.5);
    eprintln!(
        "Hertz impact at {v} m/s: δ_max {deepest:.6e} vs {delta_max:.6e} m, T {t:.6e} vs \
               {duration:.6e} s, peak {force:.1} vs {peak:.1} N; rebound at {:.6} m/s",
        (s[s.len() - 1] - s[s.len() - 2]) / dt
    );
    for (got, want, what) in [
        (deepest, delta_max, "δ_max"),
        (t, duration, "T"),
        (force, peak, "peak"),
    ] {
        assert!(
            ((got - want) / want).abs() < 0.01,
            "{what}: {got} vs {want}"
        );
    }
}

/// (a) for Hertz contact, which is always engaged: small motions agree with the linear car to
/// first order in the amplitude (the tangent at the static load is k3), so the difference,
/// relative to the response, halves with the amplitude.
#[test]
fn hertz_contact_agrees_with_the_linear_car_in_small_motions() {
    let hertz = car(json!({"contact": {"law": "hertz"}}), None);
    let linear = car(json!({}), None);
    let (dt, v) = (1e-3, 80.0 / 3.6);
    let nl = Model::new(&hertz, Variant::Electromechanical).unwrap();
    let lin = Model::new(&linear, Variant::Electromechanical).unwrap();
    let (sim_nl, sim_lin) = (
        Simulator::new(&nl, dt).unwrap(),
        Simulator::new(&lin, dt).unwrap(),
    );
    let wheel = lin.output_of(OutputKind::WheelForce, 0).unwrap();
    let relative = |gain: f64| {
        let r = rails(&lin, v, dt, 5000, gain);
        let (a, b) = (
            outputs(&nl, &sim_nl, &r, 1000, 4000),
            outputs(&lin, &sim_lin, &r, 1000, 4000),
        );
        worst_relative(&a[wheel..wheel + 1], &b[wheel..wheel + 1])
    };
    let (small, smaller) = (relative(0.02), relative(0.01));
    eprintln!(
        "Hertz against linear, wheel force 1L: {small:.3e} at gain 0.02, {smaller:.3e} at 0.01"
    );
    assert!(small < 0.05, "{small}");
    let ratio = small / smaller;
    assert!((1.7..2.3).contains(&ratio), "ratio {ratio}");
}

/// (d) A study where wheels lift (Hertz contact on a rough profile): halving dt changes the
/// indicators little.
#[test]
fn halving_the_step_changes_a_lifting_study_little() {
    let vehicle = json!({"preset": "metro-81-717", "overrides": {"contact.law": "hertz"}});
    let (coarse, fine) = (
        study(vehicle.clone(), 1e-3, 2.0, 4.0),
        study(vehicle, 5e-4, 2.0, 4.0),
    );
    for (a, b) in coarse.iter().zip(&fine) {
        let off: f64 = a
            .indicators
            .iter()
            .filter(|(n, _)| n.starts_with("off_rail_s_"))
            .map(|(_, c)| c.value)
            .sum();
        eprintln!("{}: {off:.4} s off the rail in all", a.variant.name());
        assert!(off > 0.0, "{}: no wheel lifts", a.variant.name());
        let mut worst = (0.0f64, String::new());
        for name in [
            "C1",
            "C2",
            "zdd1",
            "zdd2",
            "kdc1",
            "kdb1",
            "coupler_front",
            "power_total",
        ] {
            let (Some(x), Some(y)) = (a.indicators.get(name), b.indicators.get(name)) else {
                continue;
            };
            let rel = ((x.value - y.value) / y.value).abs();
            eprintln!(
                "  {name}: {} at 1 ms, {} at 0.5 ms: {rel:.3e}",
                x.value, y.value
            );
            if rel > worst.0 {
                worst = (rel, name.to_string());
            }
        }
        assert!(
            worst.0 < 0.005,
            "{}: {} changes by {:.3e}",
            a.variant.name(),
            worst.1,
            worst.0
        );
    }
}
