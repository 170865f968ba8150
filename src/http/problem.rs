//! RFC 9457 problem details: the one shape of every error the service answers.
//!
//! Handlers return [`ApiError`]; its response carries a [`Problem`] in its extensions and
//! [`finish_problems`] (the outermost middleware) writes it with the request path as
//! `instance`. The same middleware turns every other error response (axum's plain-text
//! rejections, 405 from the router, 413 from the body limit) into problem details, so no
//! error ever leaves the service in another shape.

use axum::body::{Body, to_bytes};
use axum::extract::Request;
use axum::extract::rejection::BytesRejection;
use axum::http::response::Parts;
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use uuid::Uuid;

use crate::sim::study::StoredError;
use crate::sim::{InputError, InputKind};
use crate::store::{Scope, StoreError};

pub const PROBLEM_JSON: &str = "application/problem+json";

/// Error bodies of other layers are short texts; anything longer is not worth quoting.
const MAX_QUOTED_BODY: usize = 16 * 1024;

/// Problem details (RFC 9457) with the fields that were wrong.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "type": "urn:metrodyn:problem:invalid-study",
    "title": "The study cannot be run",
    "status": 422,
    "detail": "vehicle.overrides.body.mass: must be a finite number > 0, got -1",
    "instance": "/v1/studies",
    "errors": [{"field": "vehicle.overrides.body.mass", "reason": "must be a finite number > 0, got -1"}]
}))]
pub struct Problem {
    /// A URI naming the kind of problem (`about:blank`: only the HTTP status is known).
    #[serde(rename = "type")]
    pub kind: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// The request path, or the resource the problem belongs to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instance: Option<String>,
    /// Each offending field (`speeds_kmh[2]`; empty for the whole body) and what is wrong.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<FieldError>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"field": "speeds_kmh[2]", "reason": "must be a finite number > 0, got -5"}))]
pub struct FieldError {
    pub field: String,
    pub reason: String,
}

/// The error answer of every route addressed by a study id (for the OpenAPI document).
#[derive(utoipa::IntoResponses)]
pub enum StudyErrors {
    /// No such study
    #[response(status = 404, content_type = "application/problem+json")]
    NotFound(Problem),
}

/// The error answers of the report routes (for the OpenAPI document).
#[derive(utoipa::IntoResponses)]
pub enum ReportErrors {
    /// Unknown `format`
    #[response(status = 400, content_type = "application/problem+json")]
    BadFormat(Problem),
    /// No such study
    #[response(status = 404, content_type = "application/problem+json")]
    NotFound(Problem),
    /// Neither JSON nor CSV is acceptable
    #[response(status = 406, content_type = "application/problem+json")]
    NotAcceptable(Problem),
    /// The study was accepted by an earlier version and no longer validates
    #[response(status = 409, content_type = "application/problem+json")]
    Stale(Problem),
}

/// Why a request is not authenticated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unauthorized {
    /// No `Authorization` header, and keys exist.
    Missing,
    /// An `Authorization` header that is not `Bearer <token>`.
    Malformed,
    /// The token names no key, or not this one's secret.
    Unknown,
    Revoked,
    /// A ticket that is forged, expired, or for another study.
    BadTicket,
    /// The open mode (no key yet) reaching an admin route.
    AdminNeeded,
}

impl Unauthorized {
    pub fn detail(self) -> &'static str {
        match self {
            Unauthorized::Missing => {
                "this service needs an API key: send it as `Authorization: Bearer <token>`"
            }
            Unauthorized::Malformed => "the Authorization header must be `Bearer <token>`",
            Unauthorized::Unknown => "the token is not a key of this service",
            Unauthorized::Revoked => "the key was revoked",
            Unauthorized::BadTicket => {
                "the ticket is expired or not for this study; get a new one from \
                 /v1/studies/{id}/ticket"
            }
            Unauthorized::AdminNeeded => {
                "this route needs an admin key; create the first one with `metrodyn keys \
                 create --scopes submit,read,admin`"
            }
        }
    }
}

/// A problem's slug (its `type` after `urn:metrodyn:problem:`), title, detail and fields.
type ProblemParts = (&'static str, &'static str, String, Vec<FieldError>);

/// Every way a request can fail.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("malformed request body: {0}")]
    MalformedBody(InputError),
    #[error("invalid study: {0}")]
    InvalidStudy(InputError),
    #[error("duplicate key {field}")]
    DuplicateKey { field: String },
    #[error("unsupported media type {found:?}")]
    UnsupportedMediaType { found: Option<String> },
    #[error("invalid parameter {field}: {reason}")]
    BadParameter { field: String, reason: String },
    #[error("{what} not found")]
    NotFound { what: String, field: &'static str },
    /// A resource that exists for other studies, not this one: `detail` says why, and what
    /// there is instead.
    #[error("{detail}")]
    NotApplicable { detail: String, field: &'static str },
    #[error("idempotency key reused with another request")]
    IdempotencyConflict { existing: Uuid },
    #[error("the queue is full")]
    QueueFull {
        active_pieces: u64,
        retry_after_s: u64,
    },
    #[error("{0}")]
    Conflict(String),
    #[error("cannot answer in any of the accepted media types")]
    NotAcceptable,
    #[error("request target of {length} bytes")]
    UriTooLong { length: usize, limit: usize },
    #[error("request body larger than {limit} bytes")]
    BodyTooLarge { limit: usize },
    #[error("request timed out")]
    Timeout { seconds: u64 },
    /// The database does not answer (down, restarting, unreachable): retry after
    /// [`DATABASE_RETRY_AFTER_S`].
    #[error("the database is unavailable: {0}")]
    DatabaseUnavailable(String),
    #[error("not authenticated: {0:?}")]
    Unauthorized(Unauthorized),
    #[error("the key lacks the {needed:?} scope")]
    Forbidden { needed: Scope },
    /// A tenant's quota; `quota` names it (`submission_rate`, `queued_pieces`).
    #[error("quota {quota} exceeded: {detail}")]
    QuotaExceeded {
        quota: &'static str,
        detail: String,
        retry_after_s: u64,
    },
    /// A stored study whose row cannot be read back (corrupt, or of a later version): named,
    /// since no request can mend it and an operator must find the row.
    #[error("stored study {id} cannot be read: {reason}")]
    CorruptStudy { id: Uuid, reason: String },
    /// A bug or a broken database: logged in full, answered opaquely.
    #[error("internal error: {0}")]
    Internal(String),
}

impl ApiError {
    pub fn status(&self) -> StatusCode {
        match self {
            ApiError::MalformedBody(_)
            | ApiError::DuplicateKey { .. }
            | ApiError::BadParameter { .. } => StatusCode::BAD_REQUEST,
            ApiError::InvalidStudy(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::UnsupportedMediaType { .. } => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ApiError::NotFound { .. } | ApiError::NotApplicable { .. } => StatusCode::NOT_FOUND,
            // The key is already bound to another study: a conflict with stored state, as for
            // a cancel of a finished study.
            ApiError::IdempotencyConflict { .. } | ApiError::Conflict(_) => StatusCode::CONFLICT,
            ApiError::NotAcceptable => StatusCode::NOT_ACCEPTABLE,
            ApiError::BodyTooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::UriTooLong { .. } => StatusCode::URI_TOO_LONG,
            ApiError::QueueFull { .. }
            | ApiError::Timeout { .. }
            | ApiError::DatabaseUnavailable(_) => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::Unauthorized(_) => StatusCode::UNAUTHORIZED,
            ApiError::Forbidden { .. } => StatusCode::FORBIDDEN,
            ApiError::QuotaExceeded { .. } => StatusCode::TOO_MANY_REQUESTS,
            ApiError::CorruptStudy { .. } | ApiError::Internal(_) => {
                StatusCode::INTERNAL_SERVER_ERROR
            }
        }
    }

    pub fn problem(&self) -> Problem {
        let (slug, title, detail, errors) = self.parts();
        Problem {
            kind: format!("urn:metrodyn:problem:{slug}"),
            title: title.to_string(),
            status: self.status().as_u16(),
            detail,
            instance: None,
            errors,
        }
    }

    fn parts(&self) -> ProblemParts {
        self.body_parts()
            .or_else(|| self.request_parts())
            .or_else(|| self.access_parts())
            .unwrap_or_else(|| self.service_parts())
    }

    /// The problems of the request body: not JSON, not a study, or not sent as JSON.
    fn body_parts(&self) -> Option<ProblemParts> {
        Some(match self {
            ApiError::MalformedBody(e) => (
                "malformed-body",
                "The request body is not valid JSON",
                e.reason.clone(),
                vec![field_error(e)],
            ),
            ApiError::InvalidStudy(e) => (
                "invalid-study",
                "The study cannot be run",
                if e.field.is_empty() {
                    e.reason.clone()
                } else {
                    e.to_string()
                },
                vec![field_error(e)],
            ),
            ApiError::DuplicateKey { field } => (
                "duplicate-key",
                "The request body names a key twice",
                format!("{field}: {}", crate::sim::study::strict::DUPLICATE_REASON),
                field_named(field, "appears twice in the same object"),
            ),
            ApiError::UnsupportedMediaType { found } => (
                "unsupported-media-type",
                "The request body is not JSON",
                match found {
                    Some(found) => format!("the body is {found:?}; send it as application/json"),
                    None => "the body has no Content-Type; send it as application/json".into(),
                },
                field_named("Content-Type", "must be application/json"),
            ),
            _ => return None,
        })
    }

    /// The problems of what the request names: its target, a parameter, a resource, an
    /// idempotency key, a quota of its tenant.
    fn request_parts(&self) -> Option<ProblemParts> {
        Some(match self {
            ApiError::UriTooLong { length, limit } => (
                "uri-too-long",
                "The request target is too long",
                format!("the path and query have {length} bytes; at most {limit} are read"),
                field_named("path", "too long"),
            ),
            ApiError::BadParameter { field, reason } => (
                "invalid-parameter",
                "A request parameter is invalid",
                format!("{field}: {reason}"),
                vec![FieldError {
                    field: field.clone(),
                    reason: reason.clone(),
                }],
            ),
            ApiError::NotFound { what, field } => (
                "not-found",
                "Not found",
                format!("{what} does not exist"),
                field_named(field, "no such resource"),
            ),
            ApiError::NotApplicable { detail, field } => (
                "not-found",
                "Not found",
                detail.clone(),
                field_named(field, "does not apply to this study"),
            ),
            ApiError::IdempotencyConflict { existing } => (
                "idempotency-key-reused",
                "The idempotency key was used for another request",
                format!(
                    "this Idempotency-Key already created study {existing} from a different \
                     request; use a new key for a new study"
                ),
                field_named("Idempotency-Key", "already used with another request body"),
            ),
            ApiError::QuotaExceeded { quota, detail, .. } => (
                "quota-exceeded",
                "A quota of your tenant is exhausted",
                format!("quota {quota}: {detail}"),
                field_named(quota, detail),
            ),
            _ => return None,
        })
    }

    /// The problems of authentication and authorization.
    fn access_parts(&self) -> Option<ProblemParts> {
        let (slug, title, detail, field) = match self {
            ApiError::Unauthorized(why) => (
                "unauthorized",
                "Authentication required",
                why.detail().to_string(),
                "Authorization",
            ),
            ApiError::Forbidden { needed } => (
                "forbidden",
                "The key lacks a scope",
                format!(
                    "this route needs a key with the {} scope (or admin)",
                    needed.as_str()
                ),
                "Authorization",
            ),
            _ => return None,
        };
        let errors = field_named(field, &detail);
        Some((slug, title, detail, errors))
    }

    /// `WWW-Authenticate` of a 401 or 403 (RFC 6750 §3).
    fn challenge(&self) -> Option<String> {
        const REALM: &str = "Bearer realm=\"metrodyn\"";
        match self {
            ApiError::Unauthorized(Unauthorized::Missing | Unauthorized::AdminNeeded) => {
                Some(REALM.to_string())
            }
            ApiError::Unauthorized(why) => Some(format!(
                "{REALM}, error=\"invalid_token\", error_description=\"{}\"",
                why.detail()
            )),
            ApiError::Forbidden { needed } => Some(format!(
                "{REALM}, error=\"insufficient_scope\", scope=\"{}\"",
                needed.as_str()
            )),
            _ => None,
        }
    }

    /// The problems that are about the service rather than the request.
    fn service_parts(&self) -> ProblemParts {
        let (slug, title, detail) = match self {
            ApiError::QueueFull {
                active_pieces,
                retry_after_s,
            } => (
                "queue-full",
                "The queue is full",
                format!("{active_pieces} pieces are queued or running; retry in {retry_after_s} s"),
            ),
            ApiError::Conflict(detail) => ("conflict", "Conflict", detail.clone()),
            ApiError::NotAcceptable => (
                "not-acceptable",
                "Not acceptable",
                "this resource is available as application/json or text/csv".to_string(),
            ),
            ApiError::BodyTooLarge { limit } => (
                "body-too-large",
                "The request body is too large",
                format!("the body exceeds the limit of {limit} bytes"),
            ),
            ApiError::Timeout { seconds } => (
                "timeout",
                "The request timed out",
                format!("no answer within {seconds} s; retry later"),
            ),
            ApiError::DatabaseUnavailable(detail) => (
                "database-unavailable",
                "The database is unavailable",
                format!("{detail}; retry in {DATABASE_RETRY_AFTER_S} s"),
            ),
            ApiError::CorruptStudy { id, reason } => (
                "corrupt-study",
                "A stored study cannot be read",
                format!("the stored row of study {id} cannot be read back: {reason}"),
            ),
            _ => (
                "internal",
                "Internal server error",
                "an unexpected error occurred; it has been logged".to_string(),
            ),
        };
        (slug, title, detail, Vec::new())
    }

    /// A body the service could not read: too large, or the connection broke.
    pub fn from_body(rejection: BytesRejection, limit: usize) -> ApiError {
        if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::BodyTooLarge { limit }
        } else {
            ApiError::MalformedBody(InputError::new("", rejection.body_text()))
        }
    }

    /// A study that failed to parse, by the error's kind: 400 when the body is not JSON or
    /// names a key twice, 422 when a key is unknown or a value cannot be used.
    pub fn from_input(e: InputError) -> ApiError {
        match e.kind {
            InputKind::Malformed => ApiError::MalformedBody(e),
            InputKind::DuplicateKey => ApiError::DuplicateKey { field: e.field },
            InputKind::UnknownField | InputKind::BadValue => ApiError::InvalidStudy(e),
        }
    }

    /// A stored study that cannot be read back: a row an earlier version accepted under
    /// looser bounds is a conflict (409), any other a corrupt row (500 naming the study).
    pub fn from_stored(id: Uuid, e: StoredError) -> ApiError {
        match e {
            StoredError::Outdated(e) => ApiError::Conflict(format!(
                "study {id} was accepted by an earlier version and no longer validates ({e})"
            )),
            other => ApiError::CorruptStudy {
                id,
                reason: other.to_string(),
            },
        }
    }
}

fn field_error(e: &InputError) -> FieldError {
    FieldError {
        field: e.field.clone(),
        reason: e.reason.clone(),
    }
}

fn field_named(field: &str, reason: &str) -> Vec<FieldError> {
    vec![FieldError {
        field: field.to_string(),
        reason: reason.to_string(),
    }]
}

/// Seconds a client is told to wait when the database does not answer: a restart of the
/// server takes a few.
pub const DATABASE_RETRY_AFTER_S: u64 = 3;

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> ApiError {
        if e.is_unreachable() {
            tracing::warn!(error = %e, "the database does not answer");
            return ApiError::DatabaseUnavailable(format!("the database does not answer ({e})"));
        }
        ApiError::Internal(e.to_string())
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        if let ApiError::Internal(detail) = &self {
            tracing::error!(%detail, "internal error");
        }
        if let ApiError::CorruptStudy { id, reason } = &self {
            tracing::error!(study = %id, %reason, "a stored study cannot be read");
        }
        let mut response = self.status().into_response();
        let retry_after = match &self {
            ApiError::QueueFull { retry_after_s, .. }
            | ApiError::QuotaExceeded { retry_after_s, .. } => Some(*retry_after_s),
            ApiError::DatabaseUnavailable(_) => Some(DATABASE_RETRY_AFTER_S),
            _ => None,
        };
        if let Some(seconds) = retry_after {
            response
                .headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(seconds));
        }
        if let Some(challenge) = self.challenge().and_then(|c| HeaderValue::try_from(c).ok()) {
            response
                .headers_mut()
                .insert(header::WWW_AUTHENTICATE, challenge);
        }
        response.extensions_mut().insert(self.problem());
        response
    }
}

/// Outermost middleware: every error response leaves as `application/problem+json`.
pub async fn finish_problems(request: Request, next: Next) -> Response {
    let instance = request.uri().path().to_string();
    let response = next.run(request).await;
    let (parts, body) = response.into_parts();
    let problem = match parts.extensions.get::<Problem>() {
        Some(problem) => problem.clone(),
        None if needs_problem(&parts) => foreign_problem(&parts, body).await,
        None => return Response::from_parts(parts, body),
    };
    write_problem(parts, problem, instance)
}

fn needs_problem(parts: &Parts) -> bool {
    let is_problem = parts
        .headers
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    parts.status.as_u16() >= 400 && !is_problem
}

/// Problem details for an error response another layer wrote (plain text or empty).
async fn foreign_problem(parts: &Parts, body: Body) -> Problem {
    let status = parts.status;
    let text = to_bytes(body, MAX_QUOTED_BODY)
        .await
        .map(|b| String::from_utf8_lossy(&b).trim().to_string())
        .unwrap_or_default();
    let title = status.canonical_reason().unwrap_or("Error").to_string();
    let detail = match (status, parts.headers.get(header::ALLOW)) {
        (StatusCode::METHOD_NOT_ALLOWED, Some(allow)) => format!(
            "the method is not allowed on this resource; allowed: {}",
            allow.to_str().unwrap_or("")
        ),
        _ if text.is_empty() => title.clone(),
        _ => text,
    };
    Problem {
        kind: "about:blank".to_string(),
        title,
        status: status.as_u16(),
        detail,
        instance: None,
        errors: Vec::new(),
    }
}

/// Longest `instance` quoted back: a path of 60 kB is not worth echoing whole.
const MAX_INSTANCE: usize = 1024;

fn write_problem(mut parts: Parts, mut problem: Problem, mut instance: String) -> Response {
    if instance.len() > MAX_INSTANCE {
        let mut end = MAX_INSTANCE;
        while !instance.is_char_boundary(end) {
            end -= 1;
        }
        instance.truncate(end);
        instance.push('…');
    }
    problem.instance.get_or_insert(instance);
    parts.headers.remove(header::CONTENT_LENGTH);
    parts
        .headers
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
    let body = serde_json::to_vec(&problem).unwrap_or_default();
    Response::from_parts(parts, Body::from(body))
}
