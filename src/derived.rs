//! The figures a study's reads serve, derived from its pieces once (issue 9: GET of results,
//! power, a plot or the report does no simulation work).
//!
//! The modal tables are computed when a worker first compiles the study; the result, the power
//! curve and the report page when the study is final (by the worker that completes the last
//! piece, or at the first read of a study that ended otherwise or before this version). Both
//! the worker and the API derive them here, so they are the same bytes either way.

use std::collections::BTreeMap;

use crate::http::resource::PowerReport;
use crate::report::{self, ReportInput};
use crate::sim::car::modal::ModalTable;
use crate::sim::car::vehicle::Variant;
use crate::sim::run::result::{assemble_with, modal_tables};
use crate::sim::{PieceResult, Study, StudyResult};
use crate::store::{Derived, StudyStatus};

pub type Modal = BTreeMap<Variant, ModalTable>;

/// The modal tables of the study's variants, as stored.
pub fn modal_json(study: &Study) -> String {
    serde_json::to_string(&modal_tables(study)).expect("modal tables are plain numbers")
}

/// Stored modal tables, or `None` when they cannot be read back (then they are computed).
pub fn parse_modal(json: &str) -> Option<Modal> {
    serde_json::from_str(json).ok()
}

/// Every figure of the final study `id` from its pieces and modal tables.
pub fn derive(
    id: &str,
    status: StudyStatus,
    study: &Study,
    pieces: &[PieceResult],
    modal: Modal,
) -> Result<Derived, String> {
    let result = assemble_with(study, pieces, modal.clone());
    let report = report::render(&ReportInput {
        id,
        status: status.as_str(),
        request: &study.request,
        result: &result,
    })
    .map_err(|e| e.to_string())?;
    Ok(Derived {
        modal: serde_json::to_string(&modal).map_err(|e| e.to_string())?,
        results: serde_json::to_string(&result).map_err(|e| e.to_string())?,
        power: serde_json::to_string(&power_report(&result)).map_err(|e| e.to_string())?,
        report,
    })
}

/// The body of `GET …/power` (JSON).
pub fn power_report(result: &StudyResult) -> PowerReport {
    PowerReport {
        partial: result.partial,
        pieces_done: result.pieces_done,
        pieces_total: result.pieces_total,
        power_curve: result.power_curve.clone(),
    }
}
