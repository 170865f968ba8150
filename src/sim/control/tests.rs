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
use crate::sim::{PieceResult, Plan, Study, parse_study};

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

/// The study of the controlled variants `laws` and the passive electromechanical car at
/// 80 km/h on a rough measured profile (the same rails at every dt), a 12 s record after 2 s.
pub(crate) fn study_of(laws: &Value, dt: f64) -> Study {
    let spacing = 0.05;
    let left: Vec<f64> = (0..8000)
        .map(|k| profile(k as f64 * spacing, 0.0))
        .collect();
    let right: Vec<f64> = (0..8000)
        .map(|k| profile(k as f64 * spacing, 1.0))
        .collect();
    let doc = json!({"speeds_kmh": [80], "variants": ["electromechanical"], "dt_s": dt,
        "samples": (12.0 / dt).round() as usize, "warmup_s": 2.0, "control_laws": laws,
        "track": {"kind": "measured", "spacing_m": spacing, "left_m": left, "right_m": right}});
    parse_study(doc.to_string().as_bytes()).unwrap()
}

/// The pieces of [`study_of`] from piece `first` on: the passive electromechanical car
/// (piece 0), then each law's.
fn study(laws: &Value, dt: f64, first: usize) -> Vec<PieceResult> {
    let plan = Plan::new(study_of(laws, dt));
    (first..plan.pieces().len())
        .map(|k| plan.run_piece(k).unwrap())
        .collect()
}

/// The laws of the checks: skyhook and on-off over [1, 2000] Ω, the controller's period the
/// default 1 ms.
fn laws() -> Value {
    json!([{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 60000, "r_min_ohm": 1, "r_max_ohm": 2000},
        {"name": "on-off", "law": "skyhook-on-off", "r_min_ohm": 1, "r_max_ohm": 2000}])
}

/// Every indicator of `reference` is `piece`'s within `bound`, relative; the worst printed.
fn assert_every_indicator_within(piece: &PieceResult, reference: &PieceResult, bound: f64) {
    let mut worst = (0.0f64, String::new());
    for (name, exact) in &reference.indicators {
        let value = piece.indicators[name].value;
        let relative = (value - exact.value).abs() / exact.value.abs().max(1e-300);
        if relative > worst.0 {
            worst = (relative, name.clone());
        }
        assert!(relative < bound, "{name}: {value} vs {}", exact.value);
    }
    eprintln!("worst relative difference {:.2e} ({})", worst.0, worst.1);
}

/// A law that holds R_n at the passive car's 90 Ω within a wide range is the passive car,
/// through the whole controlled path (the clock, the cached exact step of its one
/// combination, the powers integrated exactly over the span the samples stand for): every
/// indicator within 10⁻⁶. What differs is how: the passive car steps its mirror halves and
/// takes its powers as the means of the samples, the midpoint rule of the same span.
#[test]
fn a_constant_law_is_the_passive_car() {
    let laws = json!([{"name": "held", "law": "constant", "r_ohm": 90, "r_min_ohm": 1, "r_max_ohm": 2000}]);
    let pieces = study(&laws, 1e-3, 0);
    let (passive, held) = (&pieces[0], &pieces[1]);
    assert_eq!(passive.variant, Variant::Electromechanical);
    assert_every_indicator_within(held, passive, 1e-6);
    assert_eq!(held.indicators[control::RN_MEAN].value, 90.0);
    assert_eq!(held.indicators[control::RN_SHARE_MIN].value, 0.0);
    let added = held.indicators.len() - passive.indicators.len();
    assert_eq!(added, 3, "rn_mean_ohm and the two shares");
}

/// Skyhook with no gain wants no force, so it holds R_n at r_max, 1999 Ω above its R_ref:
/// the stiffest case of the collocated voltage (L_a/(R_a + r_max) = 43 µs against half steps
/// of 0.5 ms). A `constant` law at r_max steps the same car by the exact step of its one
/// combination, sharing nothing of the collocation: every indicator within 10⁻⁴ (measured
/// 3.4·10⁻⁵, the copper loss). The voltage held at the step's end (the scheme before
/// 2026-12-25) was 2.4·10⁻³ off (kdc4).
#[test]
fn a_continuous_law_at_its_bound_is_the_exact_step_of_that_resistance() {
    let laws = json!([{"name": "sky", "law": "skyhook", "c_sky_n_s_m": 0, "r_min_ohm": 1, "r_max_ohm": 2000},
        {"name": "held", "law": "constant", "r_ohm": 2000, "r_min_ohm": 1, "r_max_ohm": 2000}]);
    let pieces = study(&laws, 1e-3, 1);
    let by_name = |name: &str| {
        pieces
            .iter()
            .find(|p| p.control_law.map(|c| c.as_str().to_string()).as_deref() == Some(name))
            .expect("the law's piece")
    };
    let (sky, held) = (by_name("sky"), by_name("held"));
    assert_eq!(sky.indicators[control::RN_MEAN].value, 2000.0);
    assert_every_indicator_within(sky, held, 1e-4);
}

/// With the controller's period fixed at 1 ms, halving the time step from 1 ms to 0.125 ms
/// moves C1, C2, zdd1, zdd2, en12299_awz1 and the power of skyhook and on-off by less than
/// 0.5 %, the switchings by less than 5 %, and the floor accelerations' S_q by less than
/// 0.5 %: the step integrates the circuit the controller holds, and a shorter step is the same
/// controller. An on-off law's step is exact for the resistances held (what moves is the
/// rails' and the outputs' sampling); a continuous law's collocated-voltage step converges to it.
/// zdd1 and zdd2 hold because their f_e counts the zero crossings of the floor accelerations
/// between the samples too (docs/control.md §4): counted at the samples, the ripple of the
/// resistance's changes crossed zero between those of a coarse record, and on-off's zdd moved
/// −1.5 % and −2.2 %.
#[test]
fn the_controllers_clock_makes_the_results_independent_of_the_step() {
    // The laws' pieces only: the passive car is not compared here.
    let runs = [1e-3, 5e-4, 2.5e-4, 1.25e-4].map(|dt| study(&laws(), dt, 1));
    for (piece, law) in [(0, "on-off"), (1, "sky")] {
        let name_of = |p: &PieceResult| p.control_law.map(|c| c.as_str().to_string());
        assert_eq!(name_of(&runs[0][piece]), Some(law.into()));
        let mut names = vec!["C1", "C2", "en12299_awz1", "power_total", "zdd1", "zdd2"];
        if law == "on-off" {
            names.push(control::SWITCHINGS);
        }
        for name in names {
            let value = |run: &Vec<PieceResult>| run[piece].indicators[name].value;
            let series: Vec<f64> = runs.iter().map(value).collect();
            let change = series[0] / series[3] - 1.0;
            let bound = if name == control::SWITCHINGS {
                0.05
            } else {
                0.005
            };
            eprintln!("{law} {name}: {series:?}, 1 ms against 0.125 ms {change:+.3e}");
            assert!(change.abs() < bound, "{law} {name}: {change:+.3e}");
        }
        for output in ["floor_acc_1", "floor_acc_2"] {
            let s_q = |run: &Vec<PieceResult>| run[piece].details.processes[output].s_q;
            let change = s_q(&runs[0]) / s_q(&runs[3]) - 1.0;
            eprintln!("{law} {output} S_q: 1 ms {change:+.3e}");
            assert!(change.abs() < 0.005, "{law} {output} S_q: {change:+.3e}");
        }
    }
}

/// Every controlled result's powers balance, absorber by absorber, as the step's exact
/// integrals must: mechanical = load + copper + the change of the inductance's energy.
#[test]
fn a_controlled_pieces_powers_balance() {
    for piece in &study(&laws(), 1e-3, 1) {
        let balance = piece
            .details
            .power_balance
            .as_ref()
            .expect("a controlled piece's balance");
        eprintln!("{:?}: {balance:?}", piece.control_law);
        assert!(balance.residual.abs() < 1e-9, "{:?}", balance);
        let power = piece.indicators["power_total"].value;
        assert!((balance.load_w - power).abs() <= 1e-12 * power);
    }
}
