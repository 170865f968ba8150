//! `DELETE /v1/studies/{id}`: a study and everything stored of it, on its tenant's request.

use axum::Extension;
use axum::extract::{Path, State};
use axum::http::StatusCode;

use super::AppState;
use super::studies::{StudyPath, audit, find_progress, not_found, parse_study_id};
use crate::auth::Caller;
use crate::http::problem::{ApiError, StudyErrors};
use crate::store::StudyRecord;

/// Delete a study with its pieces, results, report, charts and webhook deliveries.
///
/// A queued or running study is cancelled by its deletion: nothing more of it starts, and
/// what its running pieces compute is refused. The audit log keeps the deletion; the study's
/// `Idempotency-Key` may be used again. Asks the scope that a cancel asks (`submit`); another
/// tenant's study is a 404, as for every route.
#[utoipa::path(
    delete, path = "/v1/studies/{id}", tag = "studies",
    params(StudyPath),
    responses(
        (status = 204, description = "Deleted, with everything stored of it"),
        StudyErrors,
    )
)]
pub async fn delete_study(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<StatusCode, ApiError> {
    let id = parse_study_id(&id)?;
    // A study's tenant never changes, so the check holds for the delete that follows.
    find_progress(&state, &caller, id).await?;
    let record = state.store.delete(id).await?.ok_or_else(|| not_found(id))?;
    audit(&state, &caller, "study.delete", &record, detail(&record)).await;
    Ok(StatusCode::NO_CONTENT)
}

/// What the study was when it went: `succeeded, 12 of 12 pieces done`, or for a live one
/// `running (cancelled by the delete), 3 of 12 pieces done`.
fn detail(record: &StudyRecord) -> String {
    let status = record.status.as_str();
    let cancelled = if record.status.is_final() {
        ""
    } else {
        " (cancelled by the delete)"
    };
    format!(
        "{status}{cancelled}, {} of {} pieces done",
        record.pieces_done, record.pieces_total
    )
}
