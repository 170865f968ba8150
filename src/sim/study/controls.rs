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
        spec.check_period(request.dt_s).map_err(within)?;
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
