//! A piece of a study dispatched to its kind: a start of an optimisation or calibration runs
//! its search ([`crate::sim::design::job`]), any other piece is a plain one
//! ([`Plan::run_plain_piece_until`]). This is the entry point the command line, the worker and
//! the benches call.

use crate::sim::cancel::Cancel;
use crate::sim::design::job;
use crate::sim::error::{InputError, SimError};
use crate::sim::piece::plan::Plan;
use crate::sim::piece::result::PieceResult;
use crate::sim::study::Study;
use crate::sim::study::design::spec::Design;

/// Compute piece `index` of `study` (docs/model.md §4–5), compiling a plan for it alone. To
/// run several pieces of one study, compile the [`Plan`] once and call [`Plan::run_piece`].
pub fn run_piece(study: &Study, index: usize) -> Result<PieceResult, SimError> {
    Plan::new(study.clone()).run_piece(index)
}

// The dispatch is a method of the plan, as its callers hold one; it is written here, above
// the design studies it dispatches to, which themselves run the plan's plain pieces.
impl Plan {
    /// Compute piece `index` (docs/model.md §4–5).
    pub fn run_piece(&self, index: usize) -> Result<PieceResult, SimError> {
        self.run_piece_until(index, Cancel::never())
    }

    /// [`Plan::run_piece`], stopped with [`SimError::Cancelled`] soon after `cancel` is set.
    pub fn run_piece_until(&self, index: usize, cancel: &Cancel) -> Result<PieceResult, SimError> {
        let spec = self.piece(index)?;
        match (spec.start, self.study.design()) {
            (Some(start), Some(design)) => design_piece(self, design, index, start, cancel),
            _ => self.run_plain_piece_until(index, cancel),
        }
    }
}

/// A start of an optimisation or calibration: its search, reported with the indicators of
/// its best point at the highest design speed.
fn design_piece(
    plan: &Plan,
    design: &Design,
    index: usize,
    start: usize,
    cancel: &Cancel,
) -> Result<PieceResult, SimError> {
    let run = job::run_start(plan, design, start, cancel)?;
    let top = run.pieces.last().cloned().ok_or_else(|| {
        InputError::new(
            "optimize",
            format!(
                "start {start} found no point that can be simulated: {}",
                run.best.error.clone().unwrap_or_default()
            ),
        )
    })?;
    Ok(PieceResult {
        index,
        design: Some(Box::new(run)),
        ..top
    })
}
