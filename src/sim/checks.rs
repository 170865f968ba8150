//! The correctness checks of docs/model.md §8 as functions: each computes its figure against an
//! independent computation and compares it with its tolerance. `metrodyn validate` prints
//! them; the tests assert them, so the report and the suite can never disagree.

use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::indicators::registry::{self, Family};
use super::study::parse_study;
use super::track::{TrackPsd, sliding_weights, sliding_weights_direct};
use crate::sim::car::model::{Model, N_DOF, N_RAIL, OutputKind};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::step::contract::Window;
use crate::sim::step::discretization::Discretization;
use crate::sim::step::rails::RailSamples;
use crate::sim::step::reference::{states, states_rk4};
use crate::sim::step::simulator::simulate;

/// One check: `figure` must not exceed `tolerance`.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// docs/model.md section (`nl.N`: docs/nonlinear.md section N).
    pub section: &'static str,
    pub what: String,
    pub figure: f64,
    pub tolerance: f64,
    pub pass: bool,
}

impl Check {
    /// A check that passes when `figure` ≤ `tolerance`.
    pub fn new(
        section: &'static str,
        what: impl Into<String>,
        figure: f64,
        tolerance: f64,
    ) -> Self {
        Check {
            section,
            what: what.into(),
            figure,
            tolerance,
            pass: figure <= tolerance,
        }
    }
}

impl std::fmt::Display for Check {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:<5} {:<78} {:>10.3e} ≤ {:>8.1e}  {}",
            self.section,
            self.what,
            self.figure,
            self.tolerance,
            if self.pass { "pass" } else { "FAIL" }
        )
    }
}

fn preset_model(v: Variant) -> Model {
    Model::new(&VehicleParams::preset("metro-81-717").expect("preset"), v).expect("preset model")
}

/// §8.1: the fast weights against a slow direct quadrature of eq. 7, relative to max|c_j|.
pub fn weights_against_direct_quadrature() -> Check {
    let psd = TrackPsd::paper();
    let js = [0, 1, 10, 100, 1000, 4800];
    let mut worst = 0.0f64;
    for kmh in [40.0, 70.0, 100.0] {
        let v = kmh / 3.6;
        let fast = sliding_weights(&psd, v, 1e-3, 4800);
        let direct = sliding_weights_direct(&psd, v, 1e-3, &js);
        let scale = fast.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        for (&j, d) in js.iter().zip(&direct) {
            worst = worst.max((fast[j] - d).abs() / scale);
        }
    }
    Check::new(
        "8.1",
        "sliding weights: FFT/DCT vs direct quadrature, 40/70/100 km/h",
        worst,
        1e-8,
    )
}

/// §8.2: steady-state amplitude of the floor accelerations for harmonic rails against the
/// transfer function of the independent second-order solve, 0.5–20 Hz, both variants.
pub fn harmonic_against_transfer_function() -> Check {
    let dt = 1e-3;
    let mut worst = 0.0f64;
    for variant in Variant::ALL {
        let m = preset_model(variant);
        let disc = Discretization::new(&m.ss, dt).expect("discretization");
        for f_hz in [0.5, 1.0, 2.0, 5.0, 10.0, 20.0] {
            worst = worst.max(harmonic_error(&m, &disc, f_hz, 60.0 / 3.6));
        }
    }
    Check::new(
        "8.2",
        "harmonic rails: floor acceleration vs H(iω), 0.5–20 Hz, both variants",
        worst,
        5e-3,
    )
}

/// Largest relative complex error of the floor accelerations at one frequency.
fn harmonic_error(m: &Model, disc: &Discretization, f_hz: f64, v: f64) -> f64 {
    let dt = disc.dt;
    let tau = m.wheel_delays(v);
    let periods = (f_hz * 4.0).ceil().max(4.0);
    let record = (periods / f_hz / dt).round() as usize;
    let warm = 12_000;
    // Left and right out of phase by 90° so that roll is excited too.
    let phase = |w: usize| if w.is_multiple_of(2) { 0.0 } else { PI / 2.0 };
    let omega = 2.0 * PI * f_hz;
    let eta = DMatrix::from_fn(N_RAIL, warm + record + 1, |w, k| {
        1e-3 * (omega * (k as f64 * dt - tau[w / 2]) + phase(w)).sin()
    });
    let rails = RailSamples::new(eta, dt);
    let y = simulate(m, &rails, Window::new(warm, record)).expect("simulation");
    let u: [Complex<f64>; N_RAIL] =
        std::array::from_fn(|w| Complex::new(0.0, phase(w) - omega * tau[w / 2]).exp() * 1e-3);
    let h = m.frequency_response(omega, &u).expect("frequency response");
    let t0 = warm as f64 * dt;
    m.outputs_of(OutputKind::FloorAcceleration)
        .into_iter()
        .map(|k| {
            // y = Im(H·e^{iωt}) projects onto e^{iωt} as i·conj(H).
            let got = y
                .column(k)
                .iter()
                .enumerate()
                .map(|(n, &v)| Complex::new(0.0, omega * (t0 + n as f64 * dt)).exp() * v)
                .sum::<Complex<f64>>()
                * (2.0 / record as f64);
            let want = Complex::new(0.0, 1.0) * h[k].conj();
            (got - want).norm() / want.norm()
        })
        .fold(0.0, f64::max)
}

/// §8.2: the exact discretization against RK4 with 32 substeps per sample on a short random
/// input; the error of every state relative to its largest value.
pub fn exact_against_runge_kutta() -> Check {
    let dt = 1e-3;
    let mut worst = 0.0f64;
    for variant in Variant::ALL {
        let m = preset_model(variant);
        let disc = Discretization::new(&m.ss, dt).expect("discretization");
        let steps = 400;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-3
        };
        let rails = RailSamples::new(DMatrix::from_fn(N_RAIL, steps + 1, |_, _| rnd()), dt);
        let eta0: [f64; N_RAIL] = std::array::from_fn(|w| rails.eta[(w, 0)]);
        let x0 = m.static_state(&eta0).expect("static state");
        let exact = states(&disc, &x0, &rails, Window::new(0, steps + 1));
        let rk = states_rk4(&m.ss, &x0, &rails, 32);
        for s in 0..m.ss.n_states() {
            let scale = rk.row(s).amax();
            let err = (exact.column(s).transpose() - rk.row(s)).amax();
            worst = worst.max(err / scale);
        }
    }
    Check::new(
        "8.2",
        "exact discretization vs RK4 (32 substeps), 0.4 s random input",
        worst,
        1e-6,
    )
}

/// Energy flows of a time-domain run, W (docs/model.md §8.4).
#[derive(Clone, Debug)]
pub struct PowerBalance {
    /// Mean power the rails feed in: Σ (force on the support from the rail) × rail velocity.
    pub input_w: f64,
    /// Mean power dissipated in every damper and in the absorbers' R_a + R_n.
    pub dissipated_w: f64,
    /// Per absorber: mechanical power k_e·i·w against electrical (R_a+R_n)·i² + dE_L/dt.
    pub absorber_residual: f64,
}

/// Mean energy flows of a run on the paper's random track (record of `samples`).
pub fn power_balance(variant: Variant, speed_kmh: f64, samples: usize) -> PowerBalance {
    let m = preset_model(variant);
    let dt = 1e-3;
    let v = speed_kmh / 3.6;
    let c = sliding_weights(&TrackPsd::paper(), v, dt, 4800);
    let warm = 5000;
    let steps = warm + samples;
    let offsets = m.wheelset_x.map(|x| (m.wheelset_x[0] - x) / (v * dt));
    let behind = offsets[3].ceil() as usize + 1;
    let pair = super::track::random_rails(&c, steps + behind + 2, 0.0, 0.0, 7, 0);
    let eta = DMatrix::from_fn(N_RAIL, steps + 1, |w, k| {
        let rail = if w % 2 == 0 { &pair.left } else { &pair.right };
        let t = (k + behind) as f64 - offsets[w / 2];
        let i = t.floor() as usize;
        rail[i] + (t - i as f64) * (rail[i + 1] - rail[i])
    });
    let rails = RailSamples::new(eta, dt);
    let disc = Discretization::new(&m.ss, dt).expect("discretization");
    let x0 = m.static_state(&[0.0; N_RAIL]).expect("static state");
    let x = states(&disc, &x0, &rails, Window::new(0, steps + 1));
    balance_of(&m, &x, &rails, warm, dt)
}

/// Step-averaged flows over steps first..end: the rail velocity is the step's slope, the
/// other quantities the mean of the step's two ends (trapezoid rule).
fn balance_of(
    m: &Model,
    x: &DMatrix<f64>,
    rails: &RailSamples,
    first: usize,
    dt: f64,
) -> PowerBalance {
    let n = N_DOF;
    let end = x.nrows() - 1;
    let mut flows = Flows::default();
    for k in first..end {
        flows.add_step(m, x, rails, k, dt);
    }
    let steps = (end - first) as f64;
    let stored_l = m.central.absorber.map_or(0.0, |ab| {
        (0..4)
            .map(|a| 0.5 * ab.l_a * (x[(end, 2 * n + a)].powi(2) - x[(first, 2 * n + a)].powi(2)))
            .sum::<f64>()
    });
    let Flows {
        input,
        dissipated,
        mech,
        elec,
    } = flows;
    PowerBalance {
        input_w: input / steps,
        dissipated_w: dissipated / steps,
        absorber_residual: if mech == 0.0 {
            0.0
        } else {
            ((mech - elec) * dt - stored_l).abs() / (mech * dt)
        },
    }
}

/// The energy flows summed over steps, per step (J/dt): into the car from the rails,
/// dissipated in every damper and resistance, and the absorbers' mechanical and electrical.
#[derive(Default)]
struct Flows {
    input: f64,
    dissipated: f64,
    mech: f64,
    elec: f64,
}

impl Flows {
    /// The flows of step k of the states `x` (one row a sample).
    fn add_step(&mut self, m: &Model, x: &DMatrix<f64>, rails: &RailSamples, k: usize, dt: f64) {
        let p = &m.params;
        let (k3, c3) = (p.track_support.k3, p.track_support.c3);
        let n = N_DOF;
        let row = |k: usize, r: &nalgebra::DVector<f64>, off: usize| -> f64 {
            (0..n).map(|i| r[i] * x[(k, off + i)]).sum()
        };
        for (w, r) in m.wheel_rows.iter().enumerate() {
            let slope = (rails.eta[(w, k + 1)] - rails.eta[(w, k)]) / dt;
            let force = |kk: usize| {
                -(k3 * (row(kk, r, 0) - rails.eta[(w, kk)]) + c3 * (row(kk, r, n) - slope))
            };
            self.input += 0.5 * (force(k) + force(k + 1)) * slope;
            let rel = |kk: usize| row(kk, r, n) - slope;
            self.dissipated += c3 * 0.5 * (rel(k).powi(2) + rel(k + 1).powi(2));
        }
        let groups = [
            (&m.axle_rows, p.primary.c1),
            (&m.central_rows, m.central.c2),
        ];
        for (rows, c) in groups {
            for r in rows {
                self.dissipated += c * 0.5 * (row(k, r, n).powi(2) + row(k + 1, r, n).powi(2));
            }
        }
        if let Some(ab) = m.central.absorber {
            for (a, r) in m.central_rows.iter().enumerate() {
                let cur = |kk: usize| x[(kk, 2 * n + a)];
                let e = ab.resistance() * 0.5 * (cur(k).powi(2) + cur(k + 1).powi(2));
                self.dissipated += e;
                self.elec += e;
                self.mech += ab.k_e * 0.5 * (cur(k) * row(k, r, n) + cur(k + 1) * row(k + 1, r, n));
            }
        }
    }
}

/// §8.4: rail input power against the dissipated power over a long record, both variants.
pub fn power_balance_checks() -> Vec<Check> {
    let mut out = Vec::new();
    let mut worst_absorber = 0.0f64;
    for variant in Variant::ALL {
        let b = power_balance(variant, 60.0, 32768);
        let rel = (b.input_w - b.dissipated_w).abs() / b.input_w;
        out.push(Check::new(
            "8.4",
            format!(
                "power balance, {} at 60 km/h: rails feed {:.0} W, dampers take {:.0} W",
                variant.name(),
                b.input_w,
                b.dissipated_w
            ),
            rel,
            0.01,
        ));
        worst_absorber = worst_absorber.max(b.absorber_residual);
    }
    out.push(Check::new(
        "8.4",
        "per absorber: ∫k_e·i·w dt = ∫(R_a+R_n)·i² dt + ΔE_L",
        worst_absorber,
        1e-3,
    ));
    out
}

/// §8.3: the time method averaged over `realizations` seeds against the spectral method on
/// the truncated-filter PSD (what the time method sees), electromechanical at 60 km/h: the
/// weighted mean square under C and the power within 3 %, C itself within 0.5 %.
pub fn spectral_against_time(realizations: u32) -> Vec<Check> {
    let base = r#""speeds_kmh":[60],"variants":["electromechanical"],"track":{"spectral_psd":"truncated"}"#;
    let time = format!(r#"{{{base},"realizations":{realizations},"seed":2}}"#);
    let spectral = format!(r#"{{{base},"method":"spectral"}}"#);
    let run = |doc: &str| {
        let study = parse_study(doc.as_bytes()).expect("valid study");
        super::run_piece(&study, 0).expect("piece runs").indicators
    };
    let (t, s) = (run(&time), run(&spectral));
    let rel = |name: &str, power: f64| {
        let (a, b) = (t[name].value, s[name].value);
        ((a / b).powf(power) - 1.0).abs()
    };
    let what =
        |x: &str| format!("time ({realizations} seeds) vs spectral (truncated PSD), 60 km/h: {x}");
    let mut out = Vec::new();
    for c in registry::names(Family::Smoothness) {
        out.push(Check::new(
            "8.3",
            what(&format!("weighted mean square under {c}")),
            rel(c, 6.67),
            0.03,
        ));
        out.push(Check::new("8.3", what(c), rel(c, 1.0), 0.005));
    }
    out.push(Check::new(
        "8.3",
        what("absorber power"),
        rel(registry::POWER_TOTAL, 1.0),
        0.03,
    ));
    out
}

/// §8.5: the preset's natural frequencies against Table 3, both variants (largest |Δ|/f).
pub fn table3() -> Check {
    let fit: serde_json::Value =
        serde_json::from_str(crate::sim::car::vehicle::PRESET_81_717).expect("preset JSON");
    let mut worst = 0.0f64;
    for variant in Variant::ALL {
        let table =
            crate::sim::car::modal::modal_analysis(&preset_model(variant), &[]).expect("modal");
        for k in &table.by_kind {
            let paper = fit["fit"]["table3_paper_hz"][variant.name()][k.kind.label()].as_f64();
            if let Some(paper) = paper {
                worst = worst.max((k.mean_hz / paper - 1.0).abs());
            }
        }
    }
    Check::new(
        "8.5",
        "natural frequencies vs Table 3, both variants",
        worst,
        0.05,
    )
}

/// §8.6: in a study result, the electromechanical variant has lower C1, C2, z̈1, z̈2 and every
/// k_dc than the spring variant at every speed; the figure counts the violations.
pub fn em_lowers_ride_indicators(result: &super::StudyResult, label: &str) -> Check {
    let names: Vec<&str> = [
        Family::Smoothness,
        Family::Acceleration,
        Family::CentralDynamic,
    ]
    .into_iter()
    .flat_map(registry::names)
    .collect();
    let violations = result
        .comparison
        .iter()
        .flat_map(|c| {
            names
                .iter()
                .filter(|n| c.percent_change.get(**n).is_none_or(|p| *p >= 0.0))
        })
        .count();
    Check::new(
        "8.6",
        format!("electromechanical lowers C, z'' and k_dc at every speed ({label}): violations"),
        violations as f64,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_pass(c: &Check) {
        assert!(c.pass, "{c}");
    }

    #[test]
    fn harmonic_response_matches_the_transfer_function() {
        assert_pass(&harmonic_against_transfer_function());
    }

    #[test]
    fn exact_steps_agree_with_tight_runge_kutta() {
        assert_pass(&exact_against_runge_kutta());
    }

    #[test]
    fn rail_power_equals_dissipated_power() {
        power_balance_checks().iter().for_each(assert_pass);
    }

    #[test]
    fn preset_reproduces_table_3() {
        assert_pass(&table3());
    }

    #[test]
    fn time_method_averages_to_the_spectral_method() {
        // 120 seeds: the per-record scatter of the weighted mean square is ≈ 8 %, so its
        // standard error is ≈ 0.75 % and the 3 % tolerance is 4 of them.
        spectral_against_time(120).iter().for_each(assert_pass);
    }

    #[test]
    fn electromechanical_variant_lowers_the_ride_indicators() {
        for doc in [&b"{}"[..], br#"{"method":"spectral"}"#] {
            let study = parse_study(doc).unwrap();
            let plan = super::super::Plan::new(study.clone());
            let pieces: Vec<_> = (0..study.pieces().len())
                .map(|k| plan.run_piece(k).unwrap())
                .collect();
            let result = super::super::assemble(&study, &pieces);
            assert_pass(&em_lowers_ride_indicators(
                &result,
                std::str::from_utf8(doc).unwrap(),
            ));
        }
    }
}
