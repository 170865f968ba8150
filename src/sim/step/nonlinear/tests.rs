//! The checks of docs/nonlinear.md §4: elements present but never engaged give the linear car;
//! Hertz contact agrees with it to first order in small motions; the undamped nonlinear car
//! conserves its energy with the elements' stored energy counted; a wheelset dropped onto the
//! rail matches the analytic Hertz impact; halving the step changes little where wheels lift.

use nalgebra::{DMatrix, DVector};
use serde_json::{Value, json};

use super::stepper_of;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_DOF, N_RAIL, dof};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::step::contract::{Stepper, Window};
use crate::sim::step::discretization::Discretization;
use crate::sim::step::nonlinear::{ElementLaw, ElementRecord, Group, NonlinearStepper};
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
pub(super) fn rails(model: &Model, v: f64, dt: f64, steps: usize, gain: f64) -> RailSamples {
    let delays = model.wheel_delays(v);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let x = v * (k as f64 * dt - delays[w / 2]);
        profile(x, (w % 2) as f64, gain)
    });
    RailSamples::new(eta, dt)
}

/// The preset with the vehicle document's nonlinear fields `extra` (`contact`, `stops`) and a
/// current limit.
pub(super) fn car(extra: Value, i_max_a: Option<f64>) -> VehicleParams {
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
pub(super) fn outputs(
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
pub(super) fn worst_relative(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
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
    study_at(80.0, vehicle, dt, gain, seconds)
}

/// [`study`] at `speed` km/h.
fn study_at(speed: f64, vehicle: Value, dt: f64, gain: f64, seconds: f64) -> Vec<PieceResult> {
    let spacing = 0.05;
    let side = |seed: f64| -> Vec<f64> {
        (0..6000)
            .map(|k| profile(k as f64 * spacing, seed, gain))
            .collect()
    };
    let doc = json!({"speeds_kmh": [speed], "dt_s": dt, "samples": (seconds / dt).round() as usize,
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
pub(super) fn run_at_rest(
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

/// Q(δ) = ∫₀^δ C_H·x^{3/2} dx by Simpson's rule after x = δ·u² (which makes the integrand
/// smooth): the Hertz spring's energy from its force law alone.
fn hertz_energy(c_h: f64, delta: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    let n = 200;
    let f = |u: f64| c_h * (delta * u * u).powf(1.5) * 2.0 * delta * u;
    let h = 1.0 / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(0.0) + f(1.0) + inner) * h / 3.0
}

/// The energy of a wheel on a Hertz contact in series with an undamped track (k_t), its
/// coordinate at `s`, less the linear support's ½k3·s²: the node solves k_t·y = P − F(δ) (by
/// bisection), and the energy is Q(δ) − Q(δ0) + ½k_t·y² − P·y + P·s.
fn wheel_energy(c: &super::SeriesContact, s: f64) -> f64 {
    let force = |d: f64| if d > 0.0 { c.c_h * d.powf(1.5) } else { 0.0 };
    let (mut lo, mut hi) = (-1.0, c.load / c.k_t);
    for _ in 0..200 {
        let y = 0.5 * (lo + hi);
        if c.k_t * y - c.load + force(c.delta0 - s + y) < 0.0 {
            lo = y;
        } else {
            hi = y;
        }
    }
    let y = 0.5 * (lo + hi);
    let q = |d: f64| hertz_energy(c.c_h, d);
    q(c.delta0 - s + y) - q(c.delta0) + 0.5 * c.k_t * y * y - c.load * y + c.load * s
        - 0.5 * c.k3 * s * s
}

/// A stop's energy at s, from its parameters: ½k·x² + ¼k3·x⁴ of its penetration.
fn stop_energy((up, down, k, k3): (f64, f64, f64, f64), s: f64) -> f64 {
    let x = (s - up).max(-down - s).max(0.0);
    0.5 * k * x * x + 0.25 * k3 * x.powi(4)
}

/// The undamped car with Hertz contact and both stops, thrown up; the worst relative energy
/// drift over 5 s at `dt` and the samples engaged (wheels off, central, primary stops closed).
fn undamped_drift(dt: f64) -> (f64, [usize; 3]) {
    let stops = json!({
        "central": {"clearance_up_m": 0.004, "clearance_down_m": 0.004, "k_n_m": 2e7, "k3_n_m3": 1e12},
        "primary": {"clearance_up_m": 0.002, "clearance_down_m": 0.002, "k_n_m": 5e7}});
    let mut p = car(json!({"contact": {"law": "hertz"}, "stops": stops}), None);
    (p.primary.c1, p.track_support.c3, p.variants.spring.c2) = (0.0, 0.0, 0.0);
    let model = Model::new(&p, Variant::Spring).unwrap();
    let stepper = stepper_of(&model, dt).unwrap().unwrap();
    let mut x0 = vec![0.0; model.ss.n_states()];
    x0[N_DOF + dof::BODY_Z] = 0.3;
    x0[N_DOF + dof::BODY_ROLL] = 0.05;
    x0[N_DOF + dof::bogie(1) + 1] = 0.4;
    x0[N_DOF + dof::wheelset(0)] = 0.6;
    let (central, primary) = ((0.004, 0.004, 2e7, 1e12), (0.002, 0.002, 5e7, 0.0));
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
                let s = el.row.iter().map(|&(i, c)| c * q[i]).sum();
                match (el.group, el.law) {
                    (Group::Wheel(_), ElementLaw::Series(c)) => wheel_energy(&c, s),
                    (Group::CentralStop(_), _) => stop_energy(central, s),
                    (Group::PrimaryStop(_), _) => stop_energy(primary, s),
                    _ => unreachable!("a Hertz car's wheels are series contacts"),
                }
            })
            .sum();
        kinetic + springs + elements
    };
    let e0 = energy(&x0);
    let mut worst = 0.0f64;
    let steps = (5.0 / dt).round() as usize;
    let record = run_at_rest(&stepper, &x0, steps, |x| {
        worst = worst.max((energy(x) - e0).abs() / e0);
    });
    let engaged = |g: fn(&Group) -> bool| {
        let pairs = record.groups.iter().zip(&record.engaged);
        pairs.filter(|(x, _)| g(x)).map(|(_, n)| n).sum::<usize>()
    };
    let counts = [
        engaged(|g| matches!(g, Group::Wheel(_))),
        engaged(|g| matches!(g, Group::CentralStop(_))),
        engaged(|g| matches!(g, Group::PrimaryStop(_))),
    ];
    eprintln!(
        "dt {dt}: energy {e0:.4} J, worst relative drift {worst:.2e} over 5 s; samples engaged {counts:?}"
    );
    (worst, counts)
}

/// (b) The undamped car (c1 = c2 = c3 = 0, so c_t = 0 too: the spring variant, no absorber)
/// with Hertz contact in series with the track and both stops, thrown up so that wheels lift
/// and the stops close, conserves ½q̇ᵀMq̇ + ½qᵀKq + the elements' energy, counted here from
/// the force laws alone (the Hertz spring's by quadrature, the node solved by bisection, not
/// the scheme's): within 1e-9 over 5 s at 1 ms (the held contact force is the series spring's
/// discrete gradient on an undamped track; a trapezoidal mean drifts by 4 % here).
#[test]
fn the_undamped_nonlinear_car_conserves_its_energy() {
    let (drift, counts) = undamped_drift(1e-3);
    let engaged = counts.iter().all(|&n| n > 0);
    assert!(engaged, "every element must engage: {counts:?}");
    assert!(drift < 1e-9, "{drift:.3e}");
}

/// The lift indicators and the ride indicators a lifting study is judged by: each must be
/// there (no silent skip).
const LIFT_INDICATORS: [&str; 9] = [
    "C1",
    "zdd1",
    "kdb",
    "wheel_unloading",
    "off_rail_s",
    "lifts",
    "contact_force_max_n",
    "C2",
    "zdd2",
];

/// A named indicator of a piece; the worst k_db (over kdb*), the total time off the rail and
/// the lifts (over the eight wheels) summed; a missing name fails.
fn lift_indicator(piece: &PieceResult, name: &str) -> f64 {
    let over = |prefix: &str| -> Vec<f64> {
        let values: Vec<f64> = piece
            .indicators
            .iter()
            .filter(|(n, _)| n.starts_with(prefix))
            .map(|(_, c)| c.value)
            .collect();
        assert!(!values.is_empty(), "{}: no {prefix}*", piece.variant.name());
        values
    };
    match name {
        "kdb" => over("kdb").into_iter().fold(0.0, f64::max),
        "off_rail_s" => over("off_rail_s_").iter().sum(),
        "lifts" => over("lifts_").iter().sum(),
        _ => {
            let value = piece.indicators.get(name);
            value
                .unwrap_or_else(|| panic!("{}: no {name}", piece.variant.name()))
                .value
        }
    }
}

/// (d) Where wheels lift (Hertz contact in series with the track, the preset car at 100 km/h
/// on the measured profile scaled by 3): from dt 1 ms to 0.25 ms C1, zdd1, the worst k_db, the
/// wheel unloading and the total time off the rail change by less than 1 %, the lifts by less
/// than 10 %; C2, zdd2 and the largest contact force within 1 % too.
#[test]
fn halving_the_step_changes_a_lifting_study_little() {
    let vehicle = json!({"preset": "metro-81-717", "overrides": {"contact.law": "hertz"}});
    let (coarse, fine) = (
        study_at(100.0, vehicle.clone(), 1e-3, 3.0, 4.0),
        study_at(100.0, vehicle, 2.5e-4, 3.0, 4.0),
    );
    let mut failed = Vec::new();
    for (a, b) in coarse.iter().zip(&fine) {
        let off = lift_indicator(a, "off_rail_s");
        assert!(off > 0.0, "{}: no wheel lifts", a.variant.name());
        for name in LIFT_INDICATORS {
            let (x, y) = (lift_indicator(a, name), lift_indicator(b, name));
            let rel = ((x - y) / y).abs();
            let bound = match name {
                "lifts" => 0.1,
                // Not among the figures: the largest contact force is one extreme
                // sample (measured 0.38 % and 0.30 %); held at the 1 % of the others.
                _ => 0.01,
            };
            eprintln!(
                "{} {name}: {x} at 1 ms, {y} at 0.25 ms: {rel:.3e}",
                a.variant.name()
            );
            if rel >= bound {
                failed.push(format!("{} {name} {rel:.3e}", a.variant.name()));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}
