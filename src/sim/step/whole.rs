//! The whole car stepped by its exact step, x_{k+1} = Φ·x_k + Γ·u_k (docs/model.md §2): the
//! stepper of a car that does not split into mirror halves, and the baseline the halves are
//! measured against.

use nalgebra::DMatrix;

use super::contract::{State, Stepper, Window};
use super::discretization::Discretization;
use super::kernel::StepKernel;
use super::rails::RailSamples;
use super::record::Record;
use crate::sim::cancel::Cancel;
use crate::sim::car::model::Model;
use crate::sim::error::SimError;

/// The whole car's exact step.
#[derive(Debug)]
pub struct WholeCar {
    kernel: StepKernel,
}

impl WholeCar {
    pub fn new(disc: &Discretization) -> WholeCar {
        WholeCar {
            kernel: StepKernel::new(&disc.phi, &disc.gamma),
        }
    }
}

impl Stepper for WholeCar {
    fn name(&self) -> &'static str {
        "whole"
    }

    fn n_states(&self) -> usize {
        self.kernel.ns
    }

    fn output_rows(&self, model: &Model) -> DMatrix<f64> {
        model.ss.c.clone()
    }

    fn run(
        &self,
        start: &[f64],
        rails: &RailSamples,
        window: Window,
        cancel: &Cancel,
        record: &mut Record<'_>,
    ) -> Result<(), SimError> {
        let inputs = rails.inputs();
        self.kernel.run(
            start,
            window,
            cancel,
            |k, u| inputs.step_into(k, u),
            |k, x, u| record.sample(k, State::whole(x), u),
        )
    }
}
