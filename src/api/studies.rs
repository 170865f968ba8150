//! `/v1/studies`: submit, read, list and cancel studies.

use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::{BytesRejection, QueryRejection};
use axum::extract::{Path, Query, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use serde::Deserialize;
use serde_json::Value;
use utoipa::IntoParams;
use uuid::Uuid;

use super::{AppState, body, targets};
use crate::auth::Caller;
use crate::derived;
use crate::http::problem::{ApiError, Problem, StudyErrors};
use crate::http::resource::{StudyPage, StudyResource, study_path};
use crate::sim;
use crate::store::{CancelOutcome, ListQuery, NewStudy, StudyRecord, StudyStatus, SubmitOutcome};

pub const IDEMPOTENCY_KEY: &str = "idempotency-key";
pub const IDEMPOTENT_REPLAYED: &str = "idempotent-replayed";
const MAX_KEY_LEN: usize = 255;
const DEFAULT_PAGE: u32 = 20;
const MAX_PAGE: u32 = 100;

/// Submit a study.
///
/// The body is the study document of the simulator (the same JSON `metrodyn run` takes;
/// `{}` is the paper's study). It is validated in full (including the work it asks for)
/// before it is stored; the answer comes once the study is durably queued.
#[utoipa::path(
    post, path = "/v1/studies", tag = "studies",
    request_body(content = targets::Submission, content_type = "application/json",
        example = json!({"speeds_kmh": [60, 80], "samples": 4096, "warmup_s": 1})),
    params(("Idempotency-Key" = Option<String>, Header, min_length = 1, max_length = 255,
        pattern = "^[!-~]+$",
        description = "Retrying with the same key and body returns the same study; the same \
                       key with another body is refused (409). 1–255 visible ASCII characters.",
        example = "7c1e-retry-1")),
    responses(
        (status = 202, description = "Accepted and queued", body = StudyResource,
            headers(("Location" = String, description = "The study resource"),
                    ("Idempotent-Replayed" = String, description = "`true` on a replay"))),
        (status = 400, description = "Malformed JSON, a key named twice in one object, or a \
            bad header", body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "The Idempotency-Key already created another study",
            body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body over the size limit", body = Problem,
            content_type = "application/problem+json"),
        (status = 415, description = "The body is not sent as application/json", body = Problem,
            content_type = "application/problem+json"),
        (status = 422, description = "Not a study object, or a value cannot be used \
            (the problem names the field)", body = Problem,
            content_type = "application/problem+json"),
        (status = 429, description = "A quota of the tenant (`submission_rate` or \
            `queued_pieces`, named in the problem) is exhausted: retry after `Retry-After` \
            seconds", body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds to wait"))),
        (status = 503, description = "Queue full, or the database does not answer \
            (`database-unavailable`): retry after `Retry-After` seconds, with the same \
            `Idempotency-Key` (a submission whose answer was lost is then returned, not made \
            twice)",
            body = Problem, content_type = "application/problem+json",
            headers(("Retry-After" = u64, description = "Seconds to wait"))),
    )
)]
pub async fn submit(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    headers: HeaderMap,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let body = body.map_err(|e| ApiError::from_body(e, state.settings.max_body_bytes))?;
    body::require_json(&headers)?;
    let idempotency_key = idempotency_key(&headers)?;
    let (study, notify) = read_submission(&body)?;
    // The study's own `notify` wins over its key's default.
    let own = notify.is_some();
    let notify = target_of(&state, &caller, notify.as_ref()).await?;
    let new = new_study(
        &state,
        &caller,
        &study,
        idempotency_key,
        notify.clone(),
        own,
    )?;
    let pieces_total = new.pieces_total;
    match state.store.submit(new).await? {
        SubmitOutcome::Created(record) => {
            state.bell.ring();
            derived::store_modal_soon(Arc::clone(&state.store), record.id, study);
            let detail = format!("{} pieces", record.pieces_total);
            audit(&state, &caller, "study.submit", &record, detail).await;
            let resource = StudyResource {
                // The one answer that shows a study's own secret; a key's came with the key.
                notify: notify.as_ref().map(|n| targets::resource(n, own)),
                ..StudyResource::from_record(&record)?
            };
            accepted(resource, false)
        }
        SubmitOutcome::Replayed(record) => {
            audit(&state, &caller, "study.submit", &record, "replayed".into()).await;
            accepted(replayed(&state, &record, own).await?, true)
        }
        SubmitOutcome::KeyConflict { existing } => Err(ApiError::IdempotencyConflict { existing }),
        SubmitOutcome::QueueFull { active_pieces } => Err(ApiError::QueueFull {
            active_pieces,
            retry_after_s: state.settings.retry_after_s,
        }),
        SubmitOutcome::TenantQueueFull {
            active_pieces,
            limit,
        } => Err(queued_pieces_quota(
            &state,
            active_pieces,
            limit,
            pieces_total,
        )),
        SubmitOutcome::RateLimited {
            retry_after_ms,
            per_minute,
        } => Err(submission_rate_quota(retry_after_ms, per_minute)),
    }
}

/// The body of a submission read once: the strict reader (every key once; its error's kind
/// decides 400 or 422), then `notify` taken off (the service's, [`targets`]), and the rest
/// read into a study by the simulator.
fn read_submission(body: &[u8]) -> Result<(sim::Study, Option<Value>), ApiError> {
    let mut document = body::strict_json(body)?;
    let notify = targets::take_notify(&mut document);
    let study = sim::study::parse_study_value(document).map_err(ApiError::from_input)?;
    Ok((study, notify))
}

/// The study's webhook target: its own `notify` (checked, with a fresh secret), else its
/// key's default.
async fn target_of(
    state: &AppState,
    caller: &Caller,
    notify: Option<&Value>,
) -> Result<Option<crate::store::NewTarget>, ApiError> {
    Ok(match notify {
        Some(notify) => Some(targets::target(state, notify).await?),
        None => targets::key_default(state, caller).await?,
    })
}

/// What the store is given of a new `study`: the study in its stored form (typed, so that no
/// reader validates it again: docs `Study::to_stored`), its pieces, the caller's tenant and
/// quota, and the webhook target (`own`: the study's, not its key's default).
fn new_study(
    state: &AppState,
    caller: &Caller,
    study: &sim::Study,
    idempotency_key: Option<String>,
    notify: Option<crate::store::NewTarget>,
    own: bool,
) -> Result<NewStudy, ApiError> {
    let pieces_total = u32::try_from(study.pieces().len())
        .map_err(|_| ApiError::Internal("piece count out of range".into()))?;
    Ok(NewStudy {
        request_json: study.to_stored(),
        pieces_total,
        idempotency_key,
        max_active_pieces: state.settings.max_active_pieces,
        tenant: caller.tenant().clone(),
        quota: caller.quota(&state.settings.tenant_quota),
        notify,
        notify_own: own,
    })
}

/// The tenant's `queued_pieces` quota, which a study of `pieces_total` pieces would pass.
fn queued_pieces_quota(
    state: &AppState,
    active_pieces: u64,
    limit: u64,
    pieces_total: u32,
) -> ApiError {
    ApiError::QuotaExceeded {
        quota: "queued_pieces",
        detail: format!(
            "your tenant has {active_pieces} pieces queued or running; this study's {} \
             would pass its limit of {limit}",
            pieces_total
        ),
        retry_after_s: state.settings.retry_after_s,
    }
}

/// The tenant's `submission_rate` quota, spent for `retry_after_ms` more.
fn submission_rate_quota(retry_after_ms: u64, per_minute: u32) -> ApiError {
    ApiError::QuotaExceeded {
        quota: "submission_rate",
        detail: format!(
            "your tenant may submit {per_minute} studies a minute; retry in \
             {} s",
            retry_after_ms.div_ceil(1000)
        ),
        retry_after_s: retry_after_ms.div_ceil(1000).max(1),
    }
}

/// The same answer as the first time, whose loss is why a client retries: a study's own
/// secret again (the same url and events, or the key would have been a conflict), a key's
/// default without its secret.
async fn replayed(
    state: &AppState,
    record: &StudyRecord,
    own: bool,
) -> Result<StudyResource, ApiError> {
    let stored = state.store.target(record.id).await?;
    Ok(StudyResource {
        notify: stored.as_ref().map(|n| targets::resource(n, own)),
        ..StudyResource::from_record(record)?
    })
}

/// Record `action` on a study; a failure to record is logged, not answered (the action
/// already happened).
pub(super) async fn audit(
    state: &AppState,
    caller: &Caller,
    action: &str,
    record: &StudyRecord,
    detail: String,
) {
    let entry = caller.audit(action, Some(record.id.to_string()), Some(detail));
    if let Err(e) = state.store.record_audit(entry).await {
        tracing::error!(error = %e, action, study = %record.id, "writing the audit log failed");
    }
}

/// The study `id` if the caller may see it; another tenant's study is as unknown as one
/// that does not exist.
pub async fn find_study(
    state: &AppState,
    caller: &Caller,
    id: Uuid,
) -> Result<StudyRecord, ApiError> {
    visible(caller, id, state.store.study(id).await?)
}

/// Study `id`'s status and progress alone (no request), if `caller` may see it.
pub async fn find_progress(
    state: &AppState,
    caller: &Caller,
    id: Uuid,
) -> Result<StudyRecord, ApiError> {
    visible(caller, id, state.store.progress(id).await?)
}

/// `record` if it exists and `caller` may see it, else the 404 of `id`.
fn visible(
    caller: &Caller,
    id: Uuid,
    record: Option<StudyRecord>,
) -> Result<StudyRecord, ApiError> {
    record
        .filter(|record| caller.can_see(&record.tenant))
        .ok_or_else(|| not_found(id))
}

fn accepted(study: StudyResource, replayed: bool) -> Result<Response, ApiError> {
    let location = HeaderValue::try_from(study_path(study.id))
        .map_err(|e| ApiError::Internal(e.to_string()))?;
    let mut response = (StatusCode::ACCEPTED, Json(study)).into_response();
    let headers = response.headers_mut();
    headers.insert(header::LOCATION, location);
    headers.insert(
        IDEMPOTENT_REPLAYED,
        HeaderValue::from_static(if replayed { "true" } else { "false" }),
    );
    Ok(response)
}

fn idempotency_key(headers: &HeaderMap) -> Result<Option<String>, ApiError> {
    let Some(value) = headers.get(IDEMPOTENCY_KEY) else {
        return Ok(None);
    };
    let bad = |reason: &str| ApiError::BadParameter {
        field: "Idempotency-Key".into(),
        reason: reason.into(),
    };
    let key = value.as_bytes();
    if key.is_empty() || key.len() > MAX_KEY_LEN {
        return Err(bad("must be 1–255 characters"));
    }
    // As documented (pattern `^[!-~]+$`): what a client can send and read back unchanged.
    if !key.iter().all(u8::is_ascii_graphic) {
        return Err(bad("must be visible ASCII characters, without spaces"));
    }
    let key = String::from_utf8_lossy(key);
    Ok(Some(key.to_string()))
}

/// A study: status, progress, timestamps, and the error if it failed.
#[utoipa::path(
    get, path = "/v1/studies/{id}", tag = "studies",
    params(StudyPath),
    responses(
        (status = 200, description = "The study", body = StudyResource),
        StudyErrors,
    )
)]
pub async fn get_study(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<Json<StudyResource>, ApiError> {
    let id = parse_study_id(&id)?;
    let record = find_study(&state, &caller, id).await?;
    Ok(Json(StudyResource::from_record(&record)?))
}

/// Query of `GET /v1/studies`. Values arrive as text so that a bad one is reported by name.
#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ListParams {
    /// Page size, 1–100 (default 20).
    #[param(value_type = Option<u32>, minimum = 1, maximum = 100, example = 20)]
    limit: Option<String>,
    /// `next_cursor` of the previous page (opaque: 32 hexadecimal digits).
    #[param(value_type = Option<String>, pattern = "^[0-9a-fA-F]{32}$",
        example = "019a2b3c4d5e7f608a9b0c1d2e3f4a5b")]
    cursor: Option<String>,
    /// Only studies in this status.
    #[param(value_type = Option<StudyStatus>, example = "running")]
    status: Option<String>,
}

/// Studies, newest first, a page at a time.
#[utoipa::path(
    get, path = "/v1/studies", tag = "studies", params(ListParams),
    responses(
        (status = 200, description = "One page", body = StudyPage),
        (status = 400, description = "A bad parameter", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn list_studies(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    params: Result<Query<ListParams>, QueryRejection>,
) -> Result<Json<StudyPage>, ApiError> {
    let Query(params) = params.map_err(query_error)?;
    let query = ListQuery {
        tenant: caller.tenant_filter(),
        ..list_query(&params)?
    };
    let limit = query.limit as usize;
    // One more than asked tells whether another page follows.
    let mut records = state
        .store
        .list(ListQuery {
            limit: query.limit + 1,
            ..query.clone()
        })
        .await?;
    let more = records.len() > limit;
    records.truncate(limit);
    // The cursor is the last id of the page; ids are time-ordered, so the next page starts
    // strictly before it whatever is submitted meanwhile.
    let next_cursor = records
        .last()
        .filter(|_| more)
        .map(|r| r.id.simple().to_string());
    let items = records
        .iter()
        .map(StudyResource::from_record)
        .collect::<Result<_, _>>()?;
    Ok(Json(StudyPage { items, next_cursor }))
}

/// The `limit` of a paged list (studies, the audit log): 1–100, `default` when absent.
pub(super) fn page_limit(text: Option<&str>, default: u32) -> Result<u32, ApiError> {
    let Some(text) = text else {
        return Ok(default);
    };
    text.parse::<u32>()
        .ok()
        .filter(|n| (1..=MAX_PAGE).contains(n))
        .ok_or_else(|| ApiError::BadParameter {
            field: "limit".into(),
            reason: format!("{text:?} is not a whole number 1–{MAX_PAGE}"),
        })
}

fn list_query(params: &ListParams) -> Result<ListQuery, ApiError> {
    let bad = |field: &str, reason: String| ApiError::BadParameter {
        field: field.into(),
        reason,
    };
    let limit = page_limit(params.limit.as_deref(), DEFAULT_PAGE)?;
    let before = params
        .cursor
        .as_deref()
        .map(|c| {
            // Only the form `next_cursor` takes (the documented pattern), not every UUID
            // spelling the parser knows.
            let simple = c.len() == 32 && c.bytes().all(|b| b.is_ascii_hexdigit());
            simple
                .then(|| Uuid::try_parse(c).ok())
                .flatten()
                .ok_or_else(|| bad("cursor", "is not a cursor this service gave".into()))
        })
        .transpose()?;
    let status = params
        .status
        .as_deref()
        .map(|s| {
            StudyStatus::parse(s).ok_or_else(|| {
                bad(
                    "status",
                    format!("{s:?}: one of queued, running, succeeded, failed, cancelled"),
                )
            })
        })
        .transpose()?;
    Ok(ListQuery {
        tenant: None,
        status,
        before,
        limit,
    })
}

/// Cancel a queued or running study: nothing more of it is started; pieces running now
/// finish and stay in its (partial) results.
#[utoipa::path(
    post, path = "/v1/studies/{id}/cancel", tag = "studies",
    params(StudyPath),
    responses(
        (status = 202, description = "Cancelled (also when it already was)", body = StudyResource),
        StudyErrors,
        (status = 409, description = "The study already succeeded or failed", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn cancel_study(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<Response, ApiError> {
    let id = parse_study_id(&id)?;
    // A study's tenant never changes, so the check holds for the cancel that follows.
    find_study(&state, &caller, id).await?;
    match state.store.cancel(id).await? {
        CancelOutcome::Cancelled(record) => {
            audit(
                &state,
                &caller,
                "study.cancel",
                &record,
                record.status.as_str().into(),
            )
            .await;
            let study = StudyResource::from_record(&record)?;
            Ok((StatusCode::ACCEPTED, Json(study)).into_response())
        }
        CancelOutcome::AlreadyFinal(record) => Err(ApiError::Conflict(format!(
            "study {id} already {}; there is nothing to cancel",
            record.status.as_str()
        ))),
        CancelOutcome::NotFound => Err(not_found(id)),
    }
}

/// The path of the routes addressed by study id.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Path)]
pub struct StudyPath {
    /// Study id (UUID v7, as `POST /v1/studies` answered).
    #[param(example = "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b")]
    pub id: String,
}

/// Ids are UUIDs; anything else names no study (404, not 400: the path is simply unknown).
pub fn parse_study_id(text: &str) -> Result<Uuid, ApiError> {
    Uuid::try_parse(text).map_err(|_| ApiError::NotFound {
        what: format!("study {text:?}"),
        field: "id",
    })
}

pub fn not_found(id: Uuid) -> ApiError {
    ApiError::NotFound {
        what: format!("study {id}"),
        field: "id",
    }
}

pub fn query_error(rejection: QueryRejection) -> ApiError {
    ApiError::BadParameter {
        field: "query".into(),
        reason: rejection.body_text(),
    }
}
