//! The checks of docs/control.md §4: the controlled step against the passive car, the
//! convergence in dt, and the signs of the laws (the energy balance: [`super::energy_tests`]).

use nalgebra::DMatrix;
use serde_json::{Value, json};

use super::clock::Controller;
use super::law::{Law, LawBounds};
use super::law_stepper;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::{Model, N_RAIL, OutputKind};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::indicators::control;
use crate::sim::step::contract::Window;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::simulator::{RunBuffers, Simulator};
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
pub(crate) fn rails(model: &Model, v: f64, dt: f64, steps: usize) -> RailSamples {
    let delays = model.wheel_delays(v);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let x = v * (k as f64 * dt - delays[w / 2]);
        profile(x, (w % 2) as f64)
    });
    RailSamples::new(eta, dt)
}

pub(crate) fn car() -> VehicleParams {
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
    let controller = Controller::new(&model, law, bounds, dt, dt, 0.0);
    let simulator = Simulator::with(&model, dt, law_stepper(&model, dt, controller).unwrap());
    (model, simulator)
}

pub(crate) const SKY: Law = Law::Blend {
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
        .run(
            &rails,
            Window::new(2000, 10_000),
            &mut buffers,
            Cancel::never(),
        )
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
    let on_off = body_rms(Law::SkyhookOnOff { deadband: 0.0 }, range);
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
            passive.indicators.len() + 3 + usize::from(controlled.variant.name() == "on-off")
        );
    }
}

/// Halving dt from 1 ms moves the ride of both laws and skyhook's power within what is
/// asked (0.5 % skyhook, 1 % on-off). On-off's power, whose every switch moves the held
/// part of the load, moves 1.2 % from 1 ms and less than 1 % from 0.5 ms (docs/control.md §4):
/// it is asserted there.
#[test]
fn halving_the_step_changes_the_ride_and_the_power_little() {
    let laws = json!([{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000},
        {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000}]);
    let runs = [1e-3, 5e-4, 2.5e-4].map(|dt| study(laws.clone(), dt));
    let change = |from: usize, piece: usize, name: &str| {
        let (x, y) = (
            runs[from][piece].indicators[name].value,
            runs[from + 1][piece].indicators[name].value,
        );
        (x - y) / y
    };
    for (piece, controlled) in runs[0].iter().enumerate().skip(1) {
        let law = controlled.variant.name();
        let bound = if law == "sky" { 0.005 } else { 0.01 };
        for name in ["C1", "C2", "zdd1", "zdd2", "power_total"] {
            let (coarse, fine) = (change(0, piece, name), change(1, piece, name));
            eprintln!("{law} {name}: halving 1 ms {coarse:.3e}, halving 0.5 ms {fine:.3e}");
            let from = if law == "on-off" && name == "power_total" {
                fine
            } else {
                coarse
            };
            assert!(from.abs() < bound, "{law} {name}: {from:.3e}");
        }
    }
}
