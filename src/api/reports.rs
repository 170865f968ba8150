//! Results and power curve of a study, as JSON or RFC 4180 CSV.
//!
//! Results are assembled on read from the pieces saved so far, so a running study shows
//! its partial results (marked `partial`), and the stored rows stay the single source.

use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, header};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use serde::Deserialize;
use utoipa::IntoParams;
use uuid::Uuid;

use super::AppState;
use super::problem::{ApiError, ReportErrors};
use super::resource::PowerReport;
use super::studies::{StudyPath, find_study, parse_study_id, query_error};
use crate::auth::Caller;
use crate::sim::{self, PieceResult, Study, StudyResult};
use crate::store::StudyRecord;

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
    let (id, format, result) = report(&state, &caller, &id, params, &headers).await?;
    Ok(match format {
        Format::Json => Json(result).into_response(),
        Format::Csv => csv(sim::results_csv(&result), id, "results"),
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
    let (id, format, result) = report(&state, &caller, &id, params, &headers).await?;
    Ok(match format {
        Format::Json => Json(PowerReport {
            partial: result.partial,
            pieces_done: result.pieces_done,
            pieces_total: result.pieces_total,
            power_curve: result.power_curve,
        })
        .into_response(),
        Format::Csv => csv(sim::power_csv(&result), id, "power"),
    })
}

/// What both report routes start from: the study, the format asked for, the result.
async fn report(
    state: &AppState,
    caller: &Caller,
    id: &str,
    params: Result<Query<ReportParams>, QueryRejection>,
    headers: &HeaderMap,
) -> Result<(Uuid, Format, StudyResult), ApiError> {
    let format = negotiate(params, headers)?;
    let id = parse_study_id(id)?;
    Ok((id, format, loaded(state, caller, id).await?.2))
}

/// The stored study, its parsed request and its result from the pieces saved so far.
pub(super) async fn loaded(
    state: &AppState,
    caller: &Caller,
    id: Uuid,
) -> Result<(StudyRecord, Study, StudyResult), ApiError> {
    let record = find_study(state, caller, id).await?;
    let request = record.request_json.clone().unwrap_or_default();
    // Accepted by an earlier version whose validation was looser: the study stays readable
    // as a resource, but its results cannot be assembled by this one.
    let study = Study::from_stored(&request).map_err(|e| {
        ApiError::Conflict(format!(
            "study {id} was accepted by an earlier version and no longer validates ({e});              its results cannot be assembled"
        ))
    })?;
    let pieces = state.store.piece_results(id).await?;
    let pieces: Vec<PieceResult> = pieces
        .iter()
        .enumerate()
        .filter_map(|(k, json)| readable_piece(id, k, json))
        .collect();
    let result = sim::assemble(&study, &pieces);
    Ok((record, study, result))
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
