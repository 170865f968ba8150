//! The figures a study's reads serve, derived from its pieces once (issue 9: GET of results,
//! power, a plot or the report does no simulation work).
//!
//! The modal tables are computed and stored by one function, [`modal::ensure_stored`], which the
//! API calls as the study is queued ([`store_modal_soon`]). The
//! result, the power curve and the report page are derived when the study is final, by
//! [`finish`] and only there: the worker that completes the last piece calls it
//! ([`after_piece`]), and so does the first read of a study that ended otherwise (cancelled,
//! failed) or was stored by a version without these figures, with a report of another
//! layout or a result of an earlier form ([`figure`]). The bytes served are the same either way.

pub mod modal;

use std::borrow::Cow;

use uuid::Uuid;

use crate::http::resource::PowerReport;
use crate::report::{self, ReportInput};
use crate::sim::run::result::assemble_with;
use crate::sim::study::StoredError;
use crate::sim::{PieceResult, Study, StudyResult};
use crate::store::{Derived, DerivedPart, Store, StoreError, StudyRecord, StudyStatus};

pub use modal::Modal;

/// Why a study's figures cannot be served.
#[derive(Debug, thiserror::Error)]
pub enum DeriveError {
    #[error("study {0} not found")]
    NotFound(Uuid),
    /// Accepted by an earlier version whose validation was looser: the study stays readable
    /// as a resource, but its results cannot be assembled by this one.
    #[error(
        "study {id} was accepted by an earlier version and no longer validates ({reason}); \
         its results cannot be assembled"
    )]
    NoLongerValid { id: Uuid, reason: String },
    /// The stored row cannot be read back (corrupt, or of a later version).
    #[error("stored study {id} cannot be read: {reason}")]
    CorruptStudy { id: Uuid, reason: String },
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The report page could not be drawn, or a figure written (a bug).
    #[error("{0}")]
    Render(String),
}

/// What a read of one part serves: the stored body of a final study, or a running study's
/// figures so far.
pub enum Figure {
    Stored(String),
    Live(Box<Live>),
}

/// A running study and its result so far, assembled from the pieces saved and the modal
/// tables stored.
pub struct Live {
    pub record: StudyRecord,
    pub study: Study,
    pub result: StudyResult,
}

impl Figure {
    /// The study result (a stored one read back: no simulation work).
    pub fn result(self) -> Result<StudyResult, DeriveError> {
        match self {
            Figure::Stored(body) => serde_json::from_str(&body)
                .map_err(|e| DeriveError::Render(format!("stored result unreadable: {e}"))),
            Figure::Live(live) => Ok(live.result),
        }
    }
}

impl Live {
    /// The report page of the study as it stands.
    pub fn report_page(&self) -> Result<String, DeriveError> {
        page(
            self.record.id,
            self.record.status,
            &self.study,
            &self.result,
        )
    }
}

/// `part` of study `id`, whose status a read just found to be `status`. A final study's part
/// is served as stored, unless it is missing or is a report page of another layout: then
/// every figure is derived and stored again ([`finish`]).
pub async fn figure(
    store: &dyn Store,
    id: Uuid,
    status: StudyStatus,
    part: DerivedPart,
) -> Result<Figure, DeriveError> {
    if status.is_final()
        && let Some(body) = store.derived(id, part).await?
        && is_current(part, &body)
    {
        return Ok(Figure::Stored(body));
    }
    let (record, study) = study(store, id).await?;
    if record.status.is_final() {
        let figures = finish(store, &record, &study).await?;
        return Ok(Figure::Stored(part_of(figures, part)));
    }
    let pieces = pieces(store, id).await?;
    let modal = modal::stored(store, id).await?.unwrap_or_default();
    let result = assemble_with(&study, &pieces, modal);
    Ok(Figure::Live(Box::new(Live {
        record,
        study,
        result,
    })))
}

/// Whether a stored figure has this version's form: a report page of this layout, a result
/// with the fields of this version (one stored before `control_law` may name a law in a
/// piece's `variant`, which the released answer does not allow). Another is derived again.
fn is_current(part: DerivedPart, body: &str) -> bool {
    match part {
        DerivedPart::Report => report::html::is_current(body),
        DerivedPart::Results => crate::sim::run::result::is_current_json(body),
        DerivedPart::Modal | DerivedPart::Power => true,
    }
}

/// After a worker completed a piece of study `id` (whose document it holds): if that ended
/// the study, derive and store its figures now, so that no read computes them.
pub async fn after_piece(store: &dyn Store, id: Uuid, study: &Study) -> Result<(), DeriveError> {
    match store.progress(id).await? {
        Some(record) if record.status.is_final() => finish(store, &record, study).await.map(drop),
        _ => Ok(()),
    }
}

/// Every figure of the final study `record` (whose document is `study`): its modal tables,
/// result, power curve and report page, derived from the pieces and tables stored, stored
/// in turn, and returned.
async fn finish(
    store: &dyn Store,
    record: &StudyRecord,
    study: &Study,
) -> Result<Derived, DeriveError> {
    let id = record.id;
    let pieces = pieces(store, id).await?;
    let modal = modal::ensure_stored(store, id, Cow::Borrowed(study)).await?;
    let modal_json = modal::to_json(&modal);
    let result = assemble_with(study, &pieces, modal);
    let figures = Derived {
        modal: modal_json,
        results: to_json(&result)?,
        power: to_json(&power_report(&result))?,
        report: page(id, record.status, study, &result)?,
    };
    store.save_derived(id, figures.clone()).await?;
    Ok(figures)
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

/// The modal tables of a study just queued, computed and stored soon
/// ([`modal::ensure_stored`]) on a task of their own, so that the request that queued it does
/// not wait for them.
pub fn store_modal_soon(store: std::sync::Arc<dyn Store>, id: Uuid, study: Study) {
    tokio::spawn(async move {
        if let Err(e) = modal::ensure_stored(&*store, id, Cow::Owned(study)).await {
            tracing::warn!(study = %id, error = %e, "deriving the modal tables failed");
        }
    });
}

fn page(
    id: Uuid,
    status: StudyStatus,
    study: &Study,
    result: &StudyResult,
) -> Result<String, DeriveError> {
    report::render(&ReportInput {
        id: &id.to_string(),
        status: status.as_str(),
        request: study.request(),
        result,
    })
    .map_err(|e| DeriveError::Render(e.to_string()))
}

fn to_json(value: &impl serde::Serialize) -> Result<String, DeriveError> {
    serde_json::to_string(value).map_err(|e| DeriveError::Render(e.to_string()))
}

fn part_of(figures: Derived, part: DerivedPart) -> String {
    match part {
        DerivedPart::Modal => figures.modal,
        DerivedPart::Results => figures.results,
        DerivedPart::Power => figures.power,
        DerivedPart::Report => figures.report,
    }
}

/// The stored study and its document.
async fn study(store: &dyn Store, id: Uuid) -> Result<(StudyRecord, Study), DeriveError> {
    let record = store.study(id).await?.ok_or(DeriveError::NotFound(id))?;
    let corrupt = |reason: String| DeriveError::CorruptStudy { id, reason };
    let request = record.request_json.as_deref();
    let request = request.ok_or_else(|| corrupt("the row has no request".into()))?;
    let study = Study::from_stored(request).map_err(|e| match e {
        StoredError::Outdated(e) => DeriveError::NoLongerValid {
            id,
            reason: e.to_string(),
        },
        other => corrupt(other.to_string()),
    })?;
    Ok((record, study))
}

/// The pieces of study `id` saved so far, leaving out (logged) those that cannot be read
/// back: earlier versions stored non-finite numbers as `null`. The study then reads as
/// partial instead of failing every read.
async fn pieces(store: &dyn Store, id: Uuid) -> Result<Vec<PieceResult>, DeriveError> {
    let rows = store.piece_results(id).await?;
    Ok(rows
        .iter()
        .enumerate()
        .filter_map(|(k, json)| {
            serde_json::from_str(json)
                .inspect_err(
                    |e| tracing::warn!(study = %id, row = k, error = %e, "unreadable stored piece"),
                )
                .ok()
        })
        .collect())
}
