//! The checks of docs/control.md §4: the controlled step against the passive car, the energy
//! balance of every absorber, the convergence in dt, and the signs of the laws.

use nalgebra::DMatrix;
use serde_json::{Value, json};

use super::law::{Law, LawBounds};
use super::stepper::ControlledStepper;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_RAIL, OutputKind};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::indicators::control;
use crate::sim::methods::integrate::{RailSamples, RunBuffers, Simulator};
use crate::sim::{PieceResult, parse_study, run_piece};

/// A rough profile, m, at `x` metres: a sum of harmonics with amplitudes growing with the
/// wavelength as a track's do (σ of a few mm), `seed` shifting the phases.
fn profile(x: f64, seed: f64) -> f64 {
    (1..=40)
        .map(|k| {
            let wavelength = 60.0 / k as f64;
            let phase = (k as f64 * 2.399 + seed).sin() * 6.0;
            4e-4 * wavelength.powf(0.7) / 6.0
                * (std::f64::consts::TAU * x / wavelength + phase).sin()
        })
        .sum()
}

/// The rails under each wheel for `steps` steps of `dt` at `v` m/s: the leading wheelset at
/// 0 m, the others behind it, left and right rails of their own.
fn rails(model: &Model, v: f64, dt: f64, steps: usize) -> RailSamples {
    let delays = model.wheel_delays(v);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let x = v * (k as f64 * dt - delays[w / 2]);
        profile(x, (w % 2) as f64)
    });
    RailSamples { eta }
}

fn car() -> VehicleParams {
    VehicleParams::preset("metro-81-717").unwrap()
}

/// The controlled car for `law` in [r_min, r_max], its simulator, and its model.
fn controlled(law: Law, (r_min, r_max): (f64, f64), dt: f64) -> (Model, Simulator) {
    let car = car();
    let mut central = car.central(Variant::Electromechanical);
    let ab = central.absorber.as_mut().unwrap();
    ab.r_n = r_min;
    let bounds = LawBounds::new(ab, r_min, r_max);
    let model = Model::with_central(&car, Variant::Electromechanical, central).unwrap();
    let stepper = ControlledStepper::new(&model, dt, law, bounds, 0.0).unwrap();
    let simulator = Simulator::controlled(&model, dt, stepper);
    (model, simulator)
}

const SKY: Law = Law::Blend {
    sky: 60_000.0,
    ground: 0.0,
    alpha: 1.0,
};

/// rms of the body's floor acceleration above the front pivot over the record.
fn body_rms(law: Law, range: (f64, f64)) -> f64 {
    let (dt, v) = (1e-3, 80.0 / 3.6);
    let (model, sim) = controlled(law, range, dt);
    let rails = rails(&model, v, dt, 12_000);
    let mut buffers = RunBuffers::default();
    let y = sim
        .run(&rails, 2000, 10_000, &mut buffers, Cancel::never())
        .unwrap();
    let floor = model.output_of(OutputKind::FloorAcceleration, 0).unwrap();
    let row = y.row(floor);
    let mean = row.iter().sum::<f64>() / row.len() as f64;
    (row.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / row.len() as f64).sqrt()
}

#[test]
fn skyhook_smooths_the_body_and_its_wrong_sign_does_not() {
    let range = (1.0, 2000.0);
    let soft = body_rms(SKY, (2000.0, 2000.0));
    let sky = body_rms(SKY, range);
    let on_off = body_rms(Law::SkyhookOnOff, range);
    let wrong = body_rms(
        Law::Blend {
            sky: -60_000.0,
            ground: 0.0,
            alpha: 1.0,
        },
        range,
    );
    assert!(
        sky < 0.8 * soft,
        "skyhook {sky} vs the passive car at r_max {soft}"
    );
    assert!(on_off < 0.8 * soft, "on-off {on_off} vs {soft}");
    assert!(wrong > 1.2 * sky, "the wrong sign {wrong} vs skyhook {sky}");
}

/// The energy of each absorber over a record: what the machine takes from the motion
/// ∫k_e·i·w dt, what the circuit dissipates and what its inductance stores,
/// ΔE_L = L_a·(i_N² − i_0²)/2, each by the trapezoid over the sampled outputs; the largest
/// |imbalance| over the absorbers, relative, with the dissipation the step's
/// ∫(R_a + r_min)·i² + ΔR_k·i_{k+1}·∫i, and with the literal ∫(R_a + R_n(t))·i².
fn energy_imbalance(law: Law, dt: f64, seconds: f64) -> (f64, f64) {
    let v = 80.0 / 3.6;
    let (model, sim) = controlled(law, (1.0, 2000.0), dt);
    let steps = (seconds / dt) as usize;
    let rails = rails(&model, v, dt, steps);
    let mut buffers = RunBuffers::default();
    let y = sim
        .run(&rails, 0, steps + 1, &mut buffers, Cancel::never())
        .unwrap();
    let ab = model.central.absorber.unwrap();
    let r = y.resistance.unwrap();
    let currents = model.outputs_of(OutputKind::Current);
    let velocities = model.outputs_of(OutputKind::CentralVelocity);
    let (mut worst, mut literal) = (0.0f64, 0.0f64);
    for j in 0..4 {
        let (i, w) = (y.row(currents[j]), y.row(velocities[j]));
        let r = &r[j * y.count..(j + 1) * y.count];
        let (mut taken, mut lost, mut lost_literal) = (0.0, 0.0, 0.0);
        // The trapezoid over each step, R_n the one held over it.
        for k in 0..steps {
            let trapezoid = |f: &dyn Fn(usize) -> f64| (f(k) + f(k + 1)) * dt / 2.0;
            taken += ab.k_e * trapezoid(&|k| i[k] * w[k]);
            let squares = trapezoid(&|k| i[k] * i[k]);
            lost += (ab.r_a + ab.r_n) * squares + (r[k] - ab.r_n) * i[k + 1] * trapezoid(&|k| i[k]);
            lost_literal += (ab.r_a + r[k]) * squares;
        }
        let stored = ab.l_a * (i[steps].powi(2) - i[0].powi(2)) / 2.0;
        worst = worst.max(((taken - lost - stored) / taken).abs());
        literal = literal.max(((taken - lost_literal - stored) / taken).abs());
    }
    (worst, literal)
}

/// The balance holds to the trapezoid's error, O(dt²), where the law varies R_n smoothly:
/// 2.1e-4 at 1 ms, 1.2e-5 at 0.25 ms and below 1e-5 at 0.1 ms for skyhook (measured). An
/// on-off law switches to r_max, where L_a/(R_a + r_max) = 43 µs is far below the step and
/// the current of a switching step is no line: 1.5e-2 at 1 ms, 3.2e-3 at 0.25 ms. The literal
/// ∫R_n(t)·i² (the current before a switch counted at the new resistance) is 3.2e-3 and
/// 0.48 at 1 ms: not what the step dissipates (docs/control.md §4).
#[test]
fn every_absorber_balances_its_energy() {
    let sky = [(1e-3, 4e-4), (2.5e-4, 3e-5), (1e-4, 1e-5)];
    let on_off = [(1e-3, 3e-2), (2.5e-4, 6e-3)];
    for (law, name, cases) in [
        (SKY, "skyhook", &sky[..]),
        (Law::SkyhookOnOff, "on-off", &on_off[..]),
    ] {
        let mut last = f64::INFINITY;
        for &(dt, bound) in cases {
            let (scheme, literal) = energy_imbalance(law, dt, 10.0);
            eprintln!(
                "{name} at dt = {dt}: relative imbalance {scheme:.3e}, literal {literal:.3e}"
            );
            assert!(
                scheme < bound && scheme < last / 3.0,
                "{name} at {dt}: {scheme:.3e}"
            );
            last = scheme;
        }
    }
}

/// A study of the controlled variants `laws` and the passive electromechanical car at
/// 80 km/h on a measured profile (the same rails at every dt), `steps_per_s` steps a second.
fn study(laws: Value, dt: f64) -> Vec<PieceResult> {
    let spacing = 0.05;
    let left: Vec<f64> = (0..8000)
        .map(|k| profile(k as f64 * spacing, 0.0))
        .collect();
    let right: Vec<f64> = (0..8000)
        .map(|k| profile(k as f64 * spacing, 1.0))
        .collect();
    let doc = json!({"speeds_kmh": [80], "variants": ["electromechanical"], "dt_s": dt,
        "samples": (12.0 / dt) as usize, "warmup_s": 2.0, "control_laws": laws,
        "track": {"kind": "measured", "spacing_m": spacing, "left_m": left, "right_m": right}});
    let study = parse_study(doc.to_string().as_bytes()).unwrap();
    (0..study.pieces().len())
        .map(|k| run_piece(&study, k).unwrap())
        .collect()
}

#[test]
fn a_constant_resistance_is_the_passive_car_through_the_laws_code() {
    let laws = json!([{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 90, "r_max_ohm": 90},
        {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 90, "r_max_ohm": 90}]);
    let pieces = study(laws, 1e-3);
    let passive = &pieces[0];
    assert_eq!(passive.variant, Variant::Electromechanical);
    for controlled in &pieces[1..] {
        let extra = [
            control::HARVESTED_FRACTION,
            control::RN_MEAN,
            control::RN_SHARE_MIN,
            control::RN_SHARE_MAX,
            control::SWITCHINGS,
        ];
        for (name, c) in &controlled.indicators {
            if extra.contains(&name.as_str()) {
                continue;
            }
            let p = passive.indicators[name].value;
            assert!(
                (c.value - p).abs() <= 1e-4 * p.abs() + 1e-12,
                "{name}: {} vs {p}",
                c.value
            );
        }
        assert_eq!(
            controlled.indicators.len(),
            passive.indicators.len() + 4 + usize::from(controlled.variant.name() == "on-off")
        );
    }
}

#[test]
fn halving_the_step_changes_the_ride_and_the_power_little() {
    let laws = json!([{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000},
        {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000}]);
    let (coarse, fine) = (study(laws.clone(), 1e-3), study(laws, 5e-4));
    for (a, b) in coarse.iter().zip(&fine).skip(1) {
        let bound = if a.variant.name() == "sky" {
            0.005
        } else {
            0.01
        };
        for name in ["C1", "C2", "zdd1", "zdd2", "power_total"] {
            let (x, y) = (a.indicators[name].value, b.indicators[name].value);
            eprintln!(
                "{} {name}: {x} at 1 ms, {y} at 0.5 ms: {:.3e}",
                a.variant.name(),
                (x - y) / y
            );
            assert!(
                ((x - y) / y).abs() < bound,
                "{} {name}: {x} vs {y}",
                a.variant.name()
            );
        }
    }
}
