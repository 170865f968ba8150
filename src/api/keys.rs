//! `/v1/keys`: API keys through HTTP, for an admin key (the same as `metrodyn keys`).

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::{Extension, Json};
use serde::{Deserialize, Serialize};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::openapi::{ContentBuilder, OpenApi, RefOr, ResponseBuilder};
use utoipa::{Modify, ToSchema};

use super::AppState;
use super::targets::{self, NotifyRequest};
use crate::http::problem::{ApiError, PROBLEM_JSON, Problem};
use crate::http::resource::NotifyResource;
use std::sync::Arc;

use super::studies::{StudyPath, find_study, parse_study_id};
use crate::auth::keys::{self, KeyError, KeyRequest};
use crate::auth::{Authenticator, Caller};
use crate::store::{KeyQuotas, KeyRecord, RevokeOutcome, Scope, Tenant, Timestamp};

/// A key as listed: never its token.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "id": "3f9c2a7b1d04e685", "name": "team-a-ci", "tenant": "team-a",
    "scopes": ["submit", "read"],
    "quotas": {"max_queued_pieces": null, "submissions_per_minute": 30, "submission_burst": null},
    "created_at": "2026-10-01T09:30:00.123Z", "last_used_at": null, "revoked_at": null,
    "notify": {"url": "https://hooks.example.com/metrodyn", "events": ["study.succeeded"]}
}))]
pub struct KeyResource {
    /// The public part of the token (`mdk_<id>_…`).
    pub id: String,
    pub name: String,
    /// The team whose studies the key submits and sees.
    #[schema(value_type = String)]
    pub tenant: Tenant,
    pub scopes: Vec<Scope>,
    /// `null`: the server's default.
    pub quotas: KeyQuotas,
    #[schema(value_type = String)]
    pub created_at: Timestamp,
    /// Updated at most once a minute.
    #[schema(value_type = Option<String>)]
    pub last_used_at: Option<Timestamp>,
    #[schema(value_type = Option<String>)]
    pub revoked_at: Option<Timestamp>,
    /// The webhook of the studies submitted with this key that name no `notify` (its url
    /// and events; the secret was shown once, when the key was made).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notify: Option<NotifyResource>,
}

/// A new key.
#[derive(Clone, Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"name": "team-a-ci", "tenant": "team-a", "scopes": ["submit", "read"]}))]
pub struct NewKeyBody {
    /// Unique; letters, digits, `.`, `_`, `-`, at most 64.
    #[schema(pattern = "^[A-Za-z0-9._-]{1,64}$")]
    pub name: String,
    /// Default: the name.
    #[serde(default)]
    #[schema(pattern = "^[A-Za-z0-9._-]{1,64}$")]
    pub tenant: Option<String>,
    #[schema(min_items = 1)]
    pub scopes: Vec<Scope>,
    #[serde(default, deserialize_with = "up_to_2_53")]
    #[schema(minimum = 1, maximum = 9007199254740991_u64)]
    pub max_queued_pieces: Option<u64>,
    #[serde(default, deserialize_with = "up_to_2_31")]
    #[schema(minimum = 1, maximum = 2147483647_u64)]
    pub submissions_per_minute: Option<u32>,
    #[serde(default, deserialize_with = "up_to_2_31")]
    #[schema(minimum = 1, maximum = 2147483647_u64)]
    pub submission_burst: Option<u32>,
    /// The default webhook of the studies submitted with this key that name none; checked
    /// as a study's `notify` is (docs/webhooks.md). Its secret is in the answer, once.
    #[serde(default)]
    #[schema(value_type = Option<NotifyRequest>)]
    pub notify: Option<serde_json::Value>,
}

/// A quota as a whole number. JSON Schema counts `30.0` as the integer 30 (and schemathesis
/// sends such numbers), so a whole-valued number is accepted whatever its spelling; a
/// fraction or a number beyond the documented maximum is refused, naming the value.
fn whole_number<'de, D, T>(deserializer: D, max: f64) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: TryFrom<u64>,
{
    use serde::de::Error;
    let Some(value) = Option::<f64>::deserialize(deserializer)? else {
        return Ok(None);
    };
    if value.fract() != 0.0 || !(0.0..=max).contains(&value) {
        return Err(D::Error::custom(format!(
            "{value} is not a whole number 0–{max}"
        )));
    }
    T::try_from(value as u64)
        .map(Some)
        .map_err(|_| D::Error::custom(format!("{value} is out of range")))
}

/// The documented `int32` range of the per-minute and burst quotas.
fn up_to_2_31<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<u32>, D::Error> {
    whole_number(d, f64::from(i32::MAX))
}

/// 2^53 − 1: beyond it a double no longer holds every whole number exactly.
fn up_to_2_53<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<u64>, D::Error> {
    whole_number(d, 9_007_199_254_740_991.0)
}

/// The key just made, with its token: shown this once, never again.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct CreatedKey {
    pub key: KeyResource,
    /// `mdk_…`: send as `Authorization: Bearer <token>`.
    pub token: String,
    /// The key's default webhook with its `secret`, which signs the deliveries of every
    /// study that takes it: shown this once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notify: Option<NotifyResource>,
}

#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
pub struct KeyList {
    pub items: Vec<KeyResource>,
}

/// A ticket opening one study's read routes for a few minutes.
#[derive(Clone, Debug, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"ticket": "3f9c2a7b1d04e685.1791000000.5e1f…", "expires_in_s": 300}))]
pub struct Ticket {
    /// Append as `?ticket=` to the study, its results, power curve, report or plots.
    pub ticket: String,
    pub expires_in_s: u64,
}

/// A short-lived ticket for what a browser opens by navigation (a report, a CSV file),
/// where it cannot send `Authorization`. It opens `GET` of this study's read routes only,
/// for five minutes, and stops working when the key is revoked.
#[utoipa::path(
    get, path = "/v1/studies/{id}/ticket", tag = "access",
    params(StudyPath),
    responses(
        (status = 200, description = "The ticket", body = Ticket),
        (status = 404, description = "No such study", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn ticket(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Extension(auth): Extension<Arc<Authenticator>>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<Json<Ticket>, ApiError> {
    let id = parse_study_id(&id)?;
    find_study(&state, &caller, id).await?;
    let (ticket, _) = auth.issue_ticket(&caller, id).await?;
    Ok(Json(Ticket {
        ticket,
        expires_in_s: crate::auth::ticket::LIFETIME_S,
    }))
}

/// Create a key (admin).
#[utoipa::path(
    post, path = "/v1/keys", tag = "access",
    request_body(content = NewKeyBody, content_type = "application/json"),
    responses(
        (status = 201, description = "Created; the token is in this answer only", body = CreatedKey),
        (status = 400, description = "A bad field, a duplicate key, or not a JSON object",
            body = Problem, content_type = "application/problem+json"),
        (status = 409, description = "A key of this name exists", body = Problem,
            content_type = "application/problem+json"),
        (status = 415, description = "The body is not `application/json`", body = Problem,
            content_type = "application/problem+json"),
        (status = 422, description = "A bad `notify` (its field named: `notify.url`, \
            `notify.events[0]`), or a destination the service refuses", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn create_key(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    headers: HeaderMap,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let body = body.map_err(|e| ApiError::from_body(e, state.settings.max_body_bytes))?;
    let body: NewKeyBody = super::body::object(&headers, &body)?;
    let notify = match &body.notify {
        Some(notify) => Some(targets::checked(&state, notify).await?),
        None => None,
    };
    let request = KeyRequest {
        name: body.name,
        tenant: body.tenant,
        scopes: body.scopes,
        quotas: KeyQuotas {
            max_queued_pieces: body.max_queued_pieces,
            submissions_per_minute: body.submissions_per_minute,
            submission_burst: body.submission_burst,
        },
        notify,
    };
    let (record, token) = keys::issue(state.store.as_ref(), request)
        .await
        .map_err(key_error)?;
    audit(&state, &caller, "key.create", &record).await;
    let created = CreatedKey {
        notify: record.notify.as_ref().map(|n| targets::resource(n, true)),
        key: KeyResource::from(record),
        token: token.expose().to_string(),
    };
    Ok((StatusCode::CREATED, Json(created)).into_response())
}

/// Every key, oldest first (admin).
#[utoipa::path(
    get, path = "/v1/keys", tag = "access",
    responses((status = 200, description = "The keys", body = KeyList))
)]
pub async fn list_keys(State(state): State<AppState>) -> Result<Json<KeyList>, ApiError> {
    let items = state
        .store
        .keys()
        .await?
        .into_iter()
        .map(KeyResource::from)
        .collect();
    Ok(Json(KeyList { items }))
}

/// Revoke a key (admin): it stops working at once and stays listed.
#[utoipa::path(
    post, path = "/v1/keys/{name}/revoke", tag = "access",
    params(("name" = String, Path, description = "The key's name", example = "team-a-ci")),
    responses(
        (status = 200, description = "Revoked (also when it already was)", body = KeyResource),
        (status = 404, description = "No such key", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn revoke_key(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(name): Path<String>,
) -> Result<Json<KeyResource>, ApiError> {
    match state.store.revoke_key(&name).await? {
        RevokeOutcome::Revoked(record) => {
            audit(&state, &caller, "key.revoke", &record).await;
            Ok(Json(record.into()))
        }
        RevokeOutcome::AlreadyRevoked(record) => Ok(Json(record.into())),
        RevokeOutcome::NotFound => Err(ApiError::NotFound {
            what: format!("key {name:?}"),
            field: "name",
        }),
    }
}

async fn audit(state: &AppState, caller: &Caller, action: &str, key: &KeyRecord) {
    let detail = format!("tenant {}, scopes {}", key.tenant, Scope::join(&key.scopes));
    let entry = caller.audit(action, Some(key.name.clone()), Some(detail));
    if let Err(e) = state.store.record_audit(entry).await {
        tracing::error!(error = %e, action, key = %key.name, "writing the audit log failed");
    }
}

fn key_error(e: KeyError) -> ApiError {
    match e {
        KeyError::Invalid { field, reason } => ApiError::BadParameter {
            field: field.into(),
            reason,
        },
        KeyError::NameTaken(_) => ApiError::Conflict(e.to_string()),
        KeyError::Random(_) | KeyError::Store(_) => ApiError::Internal(e.to_string()),
    }
}

impl From<KeyRecord> for KeyResource {
    fn from(k: KeyRecord) -> KeyResource {
        KeyResource {
            id: k.id,
            name: k.name,
            tenant: k.tenant,
            scopes: k.scopes,
            quotas: k.quotas,
            created_at: k.created_at,
            last_used_at: k.last_used_at,
            revoked_at: k.revoked_at,
            notify: k.notify.as_ref().map(|n| targets::resource(n, false)),
        }
    }
}

/// The `bearer` security scheme, and on every `/v1` operation the 401 and 403 answers the
/// authentication layer gives (the routes outside `/v1` are marked open).
pub struct BearerSecurity;

/// Operations that need no key.
const OPEN_PATHS: [&str; 3] = ["/healthz", "/readyz", "/metrics"];

impl Modify for BearerSecurity {
    fn modify(&self, openapi: &mut OpenApi) {
        let scheme = HttpBuilder::new()
            .scheme(HttpAuthScheme::Bearer)
            .bearer_format("mdk_<16 hex>_<64 hex>")
            .description(Some(
                "An API key from `metrodyn keys create` or `POST /v1/keys`. Needed on every \
                 /v1 route once any key exists (a service with no key is open, on loopback \
                 only). `/metrics` needs an admin key when the service is not on loopback.",
            ))
            .build();
        openapi
            .components
            .get_or_insert_with(Default::default)
            .add_security_scheme("bearer", SecurityScheme::Http(scheme));
        for (path, item) in openapi.paths.paths.iter_mut() {
            let open = OPEN_PATHS.contains(&path.as_str());
            for op in [&mut item.get, &mut item.post, &mut item.delete]
                .into_iter()
                .flatten()
            {
                if open {
                    op.security = Some(vec![Default::default()]);
                    continue;
                }
                for (status, text) in [
                    (
                        "401",
                        "No key, an unknown or a revoked key (with `WWW-Authenticate`)",
                    ),
                    ("403", "The key lacks the scope this route needs"),
                ] {
                    op.responses
                        .responses
                        .entry(status.into())
                        .or_insert_with(|| RefOr::T(problem_response(text)));
                }
            }
        }
    }
}

fn problem_response(description: &str) -> utoipa::openapi::Response {
    ResponseBuilder::new()
        .description(description)
        .content(
            PROBLEM_JSON,
            ContentBuilder::new()
                .schema(Some(RefOr::Ref(utoipa::openapi::Ref::from_schema_name(
                    "Problem",
                ))))
                .build(),
        )
        .build()
}
