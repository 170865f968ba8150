//! The checks of a study's `control_laws` (docs/control.md): each entry alone, the names
//! unique, the car able to carry a law, and a method that can integrate one.

use super::request::{Method, StudyRequest};
use crate::sim::car::vehicle::{Variant, VehicleParams};
use crate::sim::error::InputError;

/// The controlled variants the entries add, in the order of the entries; errors name the
/// field (`control_laws[1].r_max_ohm`).
pub(super) fn controlled_variants(
    request: &StudyRequest,
    car: &VehicleParams,
) -> Result<Vec<Variant>, InputError> {
    let laws = &request.control_laws;
    if !laws.is_empty() && request.method == Method::Spectral {
        return Err(InputError::new(
            "control_laws",
            "the spectral method is linear, and a control law is not: R_n(t) follows the \
             response it shapes. Control laws need the time method (`method`: `time`)",
        ));
    }
    let mut out = Vec::with_capacity(laws.len());
    for (k, spec) in laws.iter().enumerate() {
        let within = |e: InputError| e.within(&format!("control_laws[{k}]"));
        let name = spec.check().map_err(within)?;
        if let Some(first) = laws[..k].iter().position(|s| s.name == spec.name) {
            return Err(within(InputError::new(
                "name",
                format!("{:?} names control_laws[{first}] already", spec.name),
            )));
        }
        spec.check_car(car).map_err(within)?;
        check_period(spec.control_period_ms, request.dt_s).map_err(within)?;
        out.push(Variant::Controlled(name));
    }
    if let Some(k) = request
        .variants
        .iter()
        .position(|v| matches!(v, Variant::Controlled(_)))
    {
        let v = request.variants[k];
        let reason = if out.contains(&v) {
            format!(
                "{:?} is a controlled variant: its entry in control_laws adds it",
                v.name()
            )
        } else {
            format!(
                "unknown variant {:?}; the variants are `spring`, `electromechanical` and \
                 those control_laws name",
                v.name()
            )
        };
        return Err(InputError::new(format!("variants[{k}]"), reason));
    }
    Ok(out)
}

/// The controller's period must be a whole number of time steps (docs/control.md §1): its
/// instants fall on the steps, and R_n is held over whole steps.
fn check_period(period_ms: f64, dt_s: f64) -> Result<(), InputError> {
    let steps = period_ms * 1e-3 / dt_s;
    let whole = steps.round();
    if whole < 1.0 || (steps - whole).abs() > 1e-9 * whole {
        return Err(InputError::new(
            "control_period_ms",
            format!(
                "{period_ms} ms is not a whole number of time steps (dt_s = {dt_s} s): the \
                 controller samples and sets R_n on the steps"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::check_period;

    #[test]
    fn the_period_is_a_whole_number_of_steps() {
        assert!(check_period(1.0, 1e-3).is_ok());
        assert!(check_period(1.0, 1.25e-4).is_ok());
        assert!(check_period(3.0, 1e-3).is_ok());
        for (period, dt) in [(1.0, 3e-4), (0.5, 1e-3), (1.0, 7e-4)] {
            let e = check_period(period, dt).unwrap_err();
            assert_eq!(e.field, "control_period_ms", "{period} ms at {dt} s");
        }
    }
}
