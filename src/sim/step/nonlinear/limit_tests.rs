//! The checks of the current limit (docs/nonlinear.md §4): |i| ≤ i_max at every sample, the
//! absorber's force k_e·i saturating with it, and the energy the limiter takes closing the
//! absorbers' balance, the balance summed here from the recorded states alone.

use serde_json::json;

use super::stepper_of;
use super::tests::{car, rails};
use crate::sim::car::model::{Model, N_DOF};
use crate::sim::car::vehicle::Variant;
use crate::sim::step::contract::{Stepper, Window};
use crate::sim::step::nonlinear::ElementRecord;
use crate::sim::step::reference::recorded_states;

/// What a run of the electromechanical car limited to `i_max` saw: the largest |i| over the
/// four absorbers and the record, the samples at the limit, and the absorbers' energies over
/// the record, J, by the trapezoidal rule over its samples: mechanical Σ k_e·ḋ·i, electrical
/// (R_a + R_n)·i², stored ΔE_L = ½L_a·(i_end² − i_0²), and the limiter's, from the run.
struct Limited {
    largest: f64,
    at_limit: usize,
    samples: usize,
    mechanical: f64,
    electrical: f64,
    stored: f64,
    limiter: f64,
}

fn limited_run(i_max: f64, dt: f64, seconds: f64) -> Limited {
    let p = car(json!({}), Some(i_max));
    let model = Model::new(&p, Variant::Electromechanical).unwrap();
    let ab = model.central.absorber.unwrap();
    let stepper = stepper_of(&model, dt).unwrap().unwrap();
    let steps = (seconds / dt).round() as usize;
    let r = rails(&model, 80.0 / 3.6, dt, steps, 2.0);
    let x0 = model.static_state(&r.at_start()).unwrap();
    let ns = stepper.n_states();
    let width = ns + stepper.elements().len();
    let recorded = recorded_states(&stepper, x0.as_slice(), &r, Window::new(0, steps), width);
    let (x, record): (_, ElementRecord) = {
        let rec = recorded.unwrap();
        (rec.states, rec.elements)
    };
    let first = 2 * N_DOF;
    let (mut largest, mut mechanical, mut electrical) = (0.0f64, 0.0, 0.0);
    let power = |k: usize| -> (f64, f64) {
        (0..4).fold((0.0, 0.0), |(m, e), j| {
            let i = x[(k, first + j)];
            let rate: f64 = (0..N_DOF)
                .map(|c| model.central_rows[j][c] * x[(k, N_DOF + c)])
                .sum();
            (m + ab.k_e * rate * i, e + ab.resistance() * i * i)
        })
    };
    for k in 0..steps {
        for j in 0..4 {
            largest = largest.max(x[(k, first + j)].abs());
        }
        if k > 0 {
            let ((m0, e0), (m1, e1)) = (power(k - 1), power(k));
            mechanical += 0.5 * (m0 + m1) * dt;
            electrical += 0.5 * (e0 + e1) * dt;
        }
    }
    let energy_l = |k: usize| {
        (0..4)
            .map(|j| 0.5 * ab.l_a * x[(k, first + j)].powi(2))
            .sum::<f64>()
    };
    Limited {
        largest,
        at_limit: record.at_limit.iter().sum(),
        samples: 4 * steps,
        mechanical,
        electrical,
        stored: energy_l(steps - 1) - energy_l(0),
        limiter: record.limiter_j.iter().sum(),
    }
}

/// The electromechanical car at 80 km/h on a rough profile, its currents limited to a third of
/// their unlimited peak: |i| ≤ i_max at every sample (to Newton's tolerance, 1e-9 relative),
/// so the force k_e·i ≤ k_e·i_max; the limit holds a good share of the samples; and
/// mechanical = electrical + ΔE_L + limiter within 1e-5 of the mechanical energy at 0.25 ms
/// (3.8e-6 at 0.5 ms, 1.1e-6 at 0.25 ms: the trapezoidal sums' error, falling with dt), where
/// without the limiter's term the residual is its share, a third.
#[test]
fn the_current_limit_holds_and_its_energy_is_accounted() {
    let free = limited_run(1e4, 2.5e-4, 2.0);
    let free_residual = (free.mechanical - free.electrical - free.stored) / free.mechanical;
    assert!(free.at_limit == 0 && free.limiter == 0.0);
    let i_max = free.largest / 3.0;
    let mut residuals = Vec::new();
    for dt in [5e-4, 2.5e-4] {
        let run = limited_run(i_max, dt, 2.0);
        assert!(
            run.largest <= i_max * (1.0 + 1e-9),
            "{} > {i_max}",
            run.largest
        );
        let share = run.at_limit as f64 / run.samples as f64;
        let balance = run.mechanical - run.electrical - run.stored;
        let residual = (balance - run.limiter) / run.mechanical;
        eprintln!(
            "dt {dt}: i_max {i_max:.3} A (unlimited peak {:.3} A, its residual {free_residual:.2e}); \
             at the limit {:.1} % of the samples; mechanical {:.3} J = electrical {:.3} + stored \
             {:.3} + limiter {:.3} J, residual {residual:.2e} (without the limiter {:.2e})",
            free.largest,
            100.0 * share,
            run.mechanical,
            run.electrical,
            run.stored,
            run.limiter,
            balance / run.mechanical
        );
        assert!(share > 0.05, "the limit holds {share}");
        assert!(
            run.limiter > 0.01 * run.mechanical,
            "the limiter takes {}",
            run.limiter
        );
        residuals.push(residual);
    }
    assert!(residuals[1].abs() < 1e-5, "{residuals:?}");
    assert!(
        residuals[1].abs() < 0.5 * residuals[0].abs(),
        "{residuals:?}"
    );
    assert!(free_residual.abs() < 1e-5, "{free_residual}");
}
