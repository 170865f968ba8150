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

use super::studies::{StudyPath, find_progress, not_found, parse_study_id, query_error};
use super::{AppState, caching};
use crate::auth::Caller;
use crate::derived::{self, DeriveError, Figure};
use crate::http::problem::{ApiError, ReportErrors};
use crate::http::resource::PowerReport;
use crate::sim::{self, StudyResult};
use crate::store::DerivedPart;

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
    params(StudyPath, ReportParams, caching::Conditional),
    responses(
        (status = 200, description = "The results (partial while the study runs)",
            headers(("ETag" = String, description = "A strong tag of these bytes, once the study has ended (then they never change)"),
                ("Cache-Control" = String, description = "`private, no-cache` once the study has ended (revalidate with `If-None-Match`), `no-store` while it runs")), content(
            (StudyResult = "application/json", example = json!({
                "partial": true, "pieces_total": 14, "pieces_done": 0, "pieces": [],
                "allowable_speed": {}, "comparison": null, "power_curve": null, "modal": null})),
            (String = "text/csv", example = json!("speed_kmh,variant,control_law,C1,...\r\n")),
        )),
        (status = 304, description = "Not modified: `If-None-Match` names the current `ETag` of the ended study's figure (no body)",
            headers(("ETag" = String, description = "The current tag"), ("Cache-Control" = String, description = "`private, no-cache`"))),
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
    let ended = matches!(served, Figure::Stored(_));
    let response = match (format, served) {
        (Format::Json, Figure::Stored(body)) => json_body(body),
        (Format::Json, Figure::Live(live)) => Json(live.result).into_response(),
        (Format::Csv, served) => csv(sim::results_csv(&served.result()?), id, "results"),
    };
    Ok(if ended {
        caching::ended(response)
    } else {
        response
    })
}

/// The average absorber power against speed (electromechanical variant).
#[utoipa::path(
    get, path = "/v1/studies/{id}/power", tag = "results",
    params(StudyPath, ReportParams, caching::Conditional),
    responses(
        (status = 200, description = "The power curve", headers(("ETag" = String, description = "A strong tag of these bytes, once the study has ended (then they never change)"),
                ("Cache-Control" = String, description = "`private, no-cache` once the study has ended (revalidate with `If-None-Match`), `no-store` while it runs")), content(
            (PowerReport = "application/json"),
            (String = "text/csv", example = json!("speed_kmh,power_w\r\n40,41.2\r\n")),
        )),
        (status = 304, description = "Not modified: `If-None-Match` names the current `ETag` of the ended study's figure (no body)",
            headers(("ETag" = String, description = "The current tag"), ("Cache-Control" = String, description = "`private, no-cache`"))),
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
            Figure::Stored(body) => caching::ended(json_body(body)),
            Figure::Live(live) => Json(derived::power_report(&live.result)).into_response(),
        },
        Format::Csv => {
            let served = served(&state, &caller, id, DerivedPart::Results).await?;
            let ended = matches!(served, Figure::Stored(_));
            let response = csv(sim::power_csv(&served.result()?), id, "power");
            if ended {
                caching::ended(response)
            } else {
                response
            }
        }
    })
}

/// `part` of study `id` for `caller`: stored once the study is final, assembled from the
/// pieces saved so far while it runs ([`derived::figure`]).
pub(super) async fn served(
    state: &AppState,
    caller: &Caller,
    id: Uuid,
    part: DerivedPart,
) -> Result<Figure, ApiError> {
    let progress = find_progress(state, caller, id).await?;
    Ok(derived::figure(state.store.as_ref(), id, progress.status, part).await?)
}

impl From<DeriveError> for ApiError {
    fn from(e: DeriveError) -> ApiError {
        match e {
            DeriveError::NotFound(id) => not_found(id),
            DeriveError::NoLongerValid { .. } => ApiError::Conflict(e.to_string()),
            DeriveError::CorruptStudy { id, reason } => ApiError::CorruptStudy { id, reason },
            DeriveError::Store(e) => e.into(),
            DeriveError::Render(detail) => ApiError::Internal(detail),
        }
    }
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
