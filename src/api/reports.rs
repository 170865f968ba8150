//! Results and power curve of a study, as JSON or RFC 4180 CSV.
//!
//! A running study's results are assembled on read from the pieces saved so far (marked
//! `partial`); a final study's are derived once and stored ([`crate::derived`]), so reading
//! them fetches one row.

use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, header};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use serde::Deserialize;
use utoipa::IntoParams;
use uuid::Uuid;

use super::AppState;
use super::studies::{StudyPath, find_progress, not_found, parse_study_id, query_error};
use crate::auth::Caller;
use crate::derived;
use crate::http::problem::{ApiError, ReportErrors};
use crate::http::resource::PowerReport;
use crate::sim::{self, PieceResult, Study, StudyResult};
use crate::store::{DerivedPart, StudyRecord};

const CSV: &str = "text/csv; charset=utf-8; header=present";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    Json,
    Csv,
}

/// Query of the report routes.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ReportParams {
    /// `json` or `csv`; wins over the `Accept` header.
    #[param(value_type = Option<ReportFormat>, inline, example = "csv")]
    format: Option<String>,
}

/// The values of `format` (for the OpenAPI document; the text is parsed by [`negotiate`] so
/// that a bad value is reported by name).
#[derive(utoipa::ToSchema)]
#[schema(rename_all = "lowercase")]
#[allow(dead_code)]
enum ReportFormat {
    Json,
    Csv,
}

/// Every indicator per speed and variant against its limit, the allowable speed, the power
/// curve, the comparison between variants and the modal frequencies.
#[utoipa::path(
    get, path = "/v1/studies/{id}/results", tag = "results",
    params(StudyPath, ReportParams),
    responses(
        (status = 200, description = "The results (partial while the study runs)", content(
            (StudyResult = "application/json", example = json!({
                "partial": true, "pieces_total": 14, "pieces_done": 0, "pieces": [],
                "allowable_speed": {}, "comparison": null, "power_curve": null, "modal": null})),
            (String = "text/csv", example = json!("speed_kmh,variant,C1,...\r\n")),
        )),
        ReportErrors,
    )
)]
pub async fn results(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
    params: Result<Query<ReportParams>, QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let format = negotiate(params, &headers)?;
    let id = parse_study_id(&id)?;
    let served = served(&state, &caller, id, DerivedPart::Results).await?;
    Ok(match (format, served) {
        (Format::Json, Served::Stored(body)) => json_body(body),
        (Format::Json, Served::Live(live)) => Json(live.result).into_response(),
        (Format::Csv, served) => csv(sim::results_csv(&served.result()?), id, "results"),
    })
}

/// The average absorber power against speed (electromechanical variant).
#[utoipa::path(
    get, path = "/v1/studies/{id}/power", tag = "results",
    params(StudyPath, ReportParams),
    responses(
        (status = 200, description = "The power curve", content(
            (PowerReport = "application/json"),
            (String = "text/csv", example = json!("speed_kmh,power_w\r\n40,41.2\r\n")),
        )),
        ReportErrors,
    )
)]
pub async fn power(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
    params: Result<Query<ReportParams>, QueryRejection>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let format = negotiate(params, &headers)?;
    let id = parse_study_id(&id)?;
    Ok(match format {
        Format::Json => match served(&state, &caller, id, DerivedPart::Power).await? {
            Served::Stored(body) => json_body(body),
            Served::Live(live) => Json(derived::power_report(&live.result)).into_response(),
        },
        Format::Csv => {
            let result = served(&state, &caller, id, DerivedPart::Results)
                .await?
                .result()?;
            csv(sim::power_csv(&result), id, "power")
        }
    })
}

/// What a report route serves: the stored body of a final study, or the result of a study
/// still running, assembled from the pieces saved so far.
pub(super) enum Served {
    Stored(String),
    Live(Box<Live>),
}

/// A running study and its result so far.
pub(super) struct Live {
    pub record: StudyRecord,
    pub study: Study,
    pub result: StudyResult,
}

impl Served {
    /// The study result (a stored one read back: no simulation work).
    pub(super) fn result(self) -> Result<StudyResult, ApiError> {
        match self {
            Served::Stored(body) => serde_json::from_str(&body)
                .map_err(|e| ApiError::Internal(format!("stored result unreadable: {e}"))),
            Served::Live(live) => Ok(live.result),
        }
    }
}

/// `part` of study `id`. A final study's figures are stored (by the worker that completed
/// its last piece, or here at the first read of a study that ended otherwise or was stored
/// by an earlier version), so a read fetches one row; a running study's result is
/// assembled from its pieces with the modal tables its workers stored.
pub(super) async fn served(
    state: &AppState,
    caller: &Caller,
    id: Uuid,
    part: DerivedPart,
) -> Result<Served, ApiError> {
    let progress = find_progress(state, caller, id).await?;
    // A report page stored by a version with another layout is derived again (and stored).
    if progress.status.is_final()
        && let Some(body) = state.store.derived(id, part).await?
        && (part != DerivedPart::Report || crate::report::html::is_current(&body))
    {
        return Ok(Served::Stored(body));
    }
    let (record, study, pieces) = loaded(state, id).await?;
    let stored = state.store.derived(id, DerivedPart::Modal).await?;
    let stored = stored.as_deref().and_then(derived::parse_modal);
    if !record.status.is_final() {
        let result = sim::run::result::assemble_with(&study, &pieces, stored.unwrap_or_default());
        return Ok(Served::Live(Box::new(Live {
            record,
            study,
            result,
        })));
    }
    let modal = stored.unwrap_or_else(|| sim::run::result::modal_tables(&study));
    let figures = derived::derive(&id.to_string(), record.status, &study, &pieces, modal)
        .map_err(ApiError::Internal)?;
    state.store.save_derived(id, figures.clone()).await?;
    Ok(Served::Stored(match part {
        DerivedPart::Modal => figures.modal,
        DerivedPart::Results => figures.results,
        DerivedPart::Power => figures.power,
        DerivedPart::Report => figures.report,
    }))
}

/// The stored study, its parsed request and the pieces saved so far.
async fn loaded(
    state: &AppState,
    id: Uuid,
) -> Result<(StudyRecord, Study, Vec<PieceResult>), ApiError> {
    let record = state.store.study(id).await?.ok_or_else(|| not_found(id))?;
    let request = record.request_json.clone().unwrap_or_default();
    // Accepted by an earlier version whose validation was looser: the study stays readable
    // as a resource, but its results cannot be assembled by this one.
    let study = Study::from_stored(&request).map_err(|e| {
        ApiError::Conflict(format!(
            "study {id} was accepted by an earlier version and no longer validates ({e}); \
             its results cannot be assembled"
        ))
    })?;
    let pieces = state.store.piece_results(id).await?;
    let pieces: Vec<PieceResult> = pieces
        .iter()
        .enumerate()
        .filter_map(|(k, json)| readable_piece(id, k, json))
        .collect();
    Ok((record, study, pieces))
}

/// A stored piece, or `None` (logged) when it cannot be read back: earlier versions stored
/// non-finite numbers as `null`. The study then reads as partial instead of failing every read.
fn readable_piece(id: Uuid, k: usize, json: &str) -> Option<PieceResult> {
    serde_json::from_str(json)
        .inspect_err(
            |e| tracing::warn!(study = %id, row = k, error = %e, "unreadable stored piece"),
        )
        .ok()
}

fn json_body(body: String) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/json"),
        )],
        body,
    )
        .into_response()
}

/// `?format=` wins; otherwise the first of JSON or CSV that `Accept` lists (JSON when it
/// lists neither but accepts anything).
fn negotiate(
    params: Result<Query<ReportParams>, QueryRejection>,
    headers: &HeaderMap,
) -> Result<Format, ApiError> {
    let Query(params) = params.map_err(query_error)?;
    match params.format.as_deref() {
        Some("json") => return Ok(Format::Json),
        Some("csv") => return Ok(Format::Csv),
        Some(other) => {
            return Err(ApiError::BadParameter {
                field: "format".into(),
                reason: format!("{other:?}: one of json, csv"),
            });
        }
        None => {}
    }
    let Some(accept) = headers.get(header::ACCEPT).and_then(|v| v.to_str().ok()) else {
        return Ok(Format::Json);
    };
    accept
        .split(',')
        .filter_map(|range| {
            let media = range.split(';').next().unwrap_or("").trim();
            match media {
                "application/json" | "application/*" | "*/*" => Some(Format::Json),
                "text/csv" | "text/*" => Some(Format::Csv),
                _ => None,
            }
        })
        .next()
        .ok_or(ApiError::NotAcceptable)
}

fn csv(body: String, id: Uuid, what: &str) -> Response {
    let disposition = format!("inline; filename=\"study-{id}-{what}.csv\"");
    let mut response = (
        [(header::CONTENT_TYPE, HeaderValue::from_static(CSV))],
        body,
    )
        .into_response();
    if let Ok(value) = HeaderValue::try_from(disposition) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, value);
    }
    response
}
