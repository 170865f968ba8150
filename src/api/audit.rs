//! `GET /v1/audit`: who submitted, cancelled, deleted, created or revoked what, when and from
//! where.

use axum::Json;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Query, State};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::AppState;
use super::studies::{page_limit, query_error};
use crate::http::problem::{ApiError, Problem};
use crate::store::{AuditQuery, AuditRecord, Tenant, Timestamp};

const DEFAULT_PAGE: u32 = 50;

/// One entry of the audit log.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "seq": 42, "at": "2026-10-01T09:30:00.123Z", "action": "study.submit",
    "key_name": "team-a-ci", "key_id": "3f9c2a7b1d04e685", "tenant": "team-a",
    "target": "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b", "client": "10.0.0.7:51234",
    "detail": "14 pieces"
}))]
pub struct AuditItem {
    /// Increasing with time.
    pub seq: i64,
    /// RFC 3339, UTC.
    #[schema(value_type = String)]
    pub at: Timestamp,
    /// `study.submit`, `study.cancel`, `study.delete`, `study.purge` (by `--retain-days`),
    /// `key.create` or `key.revoke`.
    pub action: String,
    /// The key that acted; `null` in the open mode or from the command line.
    pub key_name: Option<String>,
    pub key_id: Option<String>,
    #[schema(value_type = Option<String>)]
    pub tenant: Option<Tenant>,
    /// The study id or key name acted on.
    pub target: Option<String>,
    /// The peer address of the request, `cli`, or `retention` (a purge).
    pub client: String,
    pub detail: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct AuditPage {
    pub items: Vec<AuditItem>,
    /// Pass as `cursor` for the next (older) page; absent on the last page.
    pub next_cursor: Option<String>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct AuditParams {
    /// Page size, 1–100 (default 50).
    #[param(value_type = Option<u32>, minimum = 1, maximum = 100, example = 50)]
    limit: Option<String>,
    /// `next_cursor` of the previous page.
    #[param(value_type = Option<String>, pattern = "^[1-9][0-9]{0,17}$", example = "42")]
    cursor: Option<String>,
}

/// The audit log, newest first (admin).
#[utoipa::path(
    get, path = "/v1/audit", tag = "access", params(AuditParams),
    responses(
        (status = 200, description = "One page", body = AuditPage),
        (status = 400, description = "A bad parameter", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn list_audit(
    State(state): State<AppState>,
    params: Result<Query<AuditParams>, QueryRejection>,
) -> Result<Json<AuditPage>, ApiError> {
    let Query(params) = params.map_err(query_error)?;
    let bad = |field: &str, reason: &str| ApiError::BadParameter {
        field: field.into(),
        reason: reason.into(),
    };
    let limit = page_limit(params.limit.as_deref(), DEFAULT_PAGE)?;
    let before = params
        .cursor
        .as_deref()
        .map(|c| {
            c.parse::<i64>()
                .ok()
                .filter(|n| *n > 0)
                .ok_or_else(|| bad("cursor", "is not a cursor this service gave"))
        })
        .transpose()?;
    let mut records = state
        .store
        .audit(AuditQuery {
            before,
            limit: limit + 1,
        })
        .await?;
    let more = records.len() > limit as usize;
    records.truncate(limit as usize);
    let next_cursor = records.last().filter(|_| more).map(|r| r.seq.to_string());
    let items = records.into_iter().map(AuditItem::from).collect();
    Ok(Json(AuditPage { items, next_cursor }))
}

impl From<AuditRecord> for AuditItem {
    fn from(r: AuditRecord) -> AuditItem {
        let e = r.entry;
        AuditItem {
            seq: r.seq,
            at: r.at,
            action: e.action,
            key_name: e.key_name,
            key_id: e.key_id,
            tenant: e.tenant,
            target: e.target,
            client: e.client,
            detail: e.detail,
        }
    }
}
