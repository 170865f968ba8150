//! Webhooks in the API (docs/webhooks.md): the `notify` of a submission, taken off the
//! document before the simulator reads it, and the deliveries of a study.
//!
//! `notify` is parsed here, not in `sim::study`, because a URL and its destination checks are
//! the service's business: the physics' strict reader stays closed (an unknown key is
//! refused) and never learns of URLs; the stored study is the study alone.

use std::borrow::Cow;

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::{Extension, Json};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::{IntoParams, ToSchema};

use super::AppState;
use super::studies::{find_progress, parse_study_id};
use crate::auth::Caller;
use crate::http::problem::{ApiError, Problem};
use crate::http::resource::NotifyResource;
use crate::notify::{Notify, sign, target};
use crate::sim::{InputError, StudyRequest};
use crate::store::NewTarget;
use crate::store::webhooks::DeliveryRecord;

const NOTIFY: &[u8] = b"\"notify\"";

/// The study document without its `notify`, and the `notify` if there was one. A body that
/// does not parse, or names no `notify`, goes on as it came, for the study's reader to judge.
pub fn split_notify(body: &[u8]) -> (Cow<'_, [u8]>, Option<Value>) {
    if !body.windows(NOTIFY.len()).any(|w| w == NOTIFY) {
        return (Cow::Borrowed(body), None);
    }
    let Ok(Value::Object(mut document)) = crate::sim::study::strict::parse(body) else {
        return (Cow::Borrowed(body), None);
    };
    let Some(notify) = document.remove("notify") else {
        return (Cow::Borrowed(body), None);
    };
    let rest = serde_json::to_vec(&Value::Object(document)).expect("a JSON value prints");
    // `"notify": null` is the same as no `notify` (the document's schema is nullable).
    (Cow::Owned(rest), Some(notify).filter(|n| !n.is_null()))
}

/// `notify` read (a study's, or a key's default), its URL checked as a destination (resolved
/// now; the node that delivers checks it again). An error names the field (`notify.url`).
pub async fn checked(state: &AppState, notify: &Value) -> Result<Notify, ApiError> {
    let notify = target::parse(notify).map_err(ApiError::from_input)?;
    check_destination(state, &notify.url).await?;
    Ok(notify)
}

async fn check_destination(state: &AppState, url: &str) -> Result<(), ApiError> {
    match state.settings.webhooks.check(url).await {
        Ok(_) => Ok(()),
        Err(refusal) => {
            let reason = refusal.reason().to_string();
            Err(ApiError::from_input(InputError::new("notify.url", reason)))
        }
    }
}

/// The study's own webhook target: `notify` checked, and a fresh secret.
pub async fn target(state: &AppState, notify: &Value) -> Result<NewTarget, ApiError> {
    let notify = checked(state, notify).await?;
    Ok(NewTarget {
        url: notify.url,
        events: notify.events,
        secret: sign::new_secret(),
    })
}

/// The target of a study that names no `notify`: its key's default, if the key has one,
/// with the key's secret. Its destination is checked again now: the allow-list may have
/// changed since the key was made (or the command line made it, without one).
pub async fn key_default(state: &AppState, caller: &Caller) -> Result<Option<NewTarget>, ApiError> {
    let Some(notify) = caller.key.as_ref().and_then(|k| k.notify.clone()) else {
        return Ok(None);
    };
    check_destination(state, &notify.url).await?;
    Ok(Some(notify))
}

/// A target as an answer shows it: with its secret only where it was just made.
pub fn resource(target: &NewTarget, with_secret: bool) -> NotifyResource {
    NotifyResource {
        url: target.url.clone(),
        events: target.events.clone(),
        secret: with_secret.then(|| target.secret.clone()),
    }
}

/// The body of `POST /v1/studies` in the OpenAPI document: its name, and the `notify` schema
/// it brings in; the schema itself is the study document's with `notify` beside its fields,
/// written by `openapi::with_limits`.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct Submission {
    study: StudyRequest,
    notify: Option<NotifyRequest>,
}

/// Where the study's events go (docs/webhooks.md), or, on a key, those of its studies that
/// name none. The answer to the POST carries the secret they are signed with, once.
#[derive(ToSchema)]
#[allow(dead_code)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"url": "https://hooks.example.com/metrodyn",
    "events": ["study.succeeded", "study.failed"]}))]
pub struct NotifyRequest {
    /// `https`, or `http` to a host the operator allows; never to a loopback, link-local,
    /// private or metadata address unless the operator allows it.
    #[schema(max_length = 2048, format = "uri")]
    url: String,
    /// Default (absent or `null`): `study.succeeded`, `study.failed`, `study.cancelled`.
    #[schema(min_items = 1)]
    events: Option<Vec<EventType>>,
}

#[derive(ToSchema)]
#[allow(dead_code)]
#[schema(rename_all = "snake_case")]
enum EventType {
    #[schema(rename = "study.succeeded")]
    Succeeded,
    #[schema(rename = "study.failed")]
    Failed,
    #[schema(rename = "study.cancelled")]
    Cancelled,
    #[schema(rename = "study.progress")]
    Progress,
}

/// A study's deliveries, oldest first.
#[derive(Serialize, ToSchema)]
pub struct DeliveryPage {
    pub items: Vec<DeliveryRecord>,
}

/// The study's webhook deliveries and every attempt (status, response code, latency, error,
/// next try).
#[utoipa::path(
    get, path = "/v1/studies/{id}/deliveries", tag = "studies",
    params(super::studies::StudyPath),
    responses(
        (status = 200, description = "The deliveries, oldest first", body = DeliveryPage),
        (status = 404, description = "No such study", body = Problem,
            content_type = "application/problem+json"),
    )
)]
pub async fn deliveries(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(super::studies::StudyPath { id }): Path<super::studies::StudyPath>,
) -> Result<Json<DeliveryPage>, ApiError> {
    let id = parse_study_id(&id)?;
    find_progress(&state, &caller, id).await?;
    let items = state.store.deliveries(id).await?;
    Ok(Json(DeliveryPage { items }))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Path)]
pub struct DeliveryPath {
    /// Study id.
    #[param(example = "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b")]
    pub id: String,
    /// The delivery's id (its `webhook-id`).
    #[param(example = "msg_5f0c2d7a9e314b6c8d1f2a3b4c5d6e7f")]
    pub delivery_id: String,
}

/// Queue a delivery again, due now, with a fresh retry window and the same `webhook-id`
/// (a receiver that already has it can tell).
#[utoipa::path(
    post, path = "/v1/studies/{id}/deliveries/{delivery_id}/redeliver", tag = "studies",
    params(DeliveryPath),
    responses(
        (status = 202, description = "Queued"),
        (status = 404, description = "No such study, or no such delivery of it",
            body = Problem, content_type = "application/problem+json"),
    )
)]
pub async fn redeliver(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(DeliveryPath { id, delivery_id }): Path<DeliveryPath>,
) -> Result<StatusCode, ApiError> {
    let id = parse_study_id(&id)?;
    find_progress(&state, &caller, id).await?;
    if state.store.redeliver(id, &delivery_id).await? {
        Ok(StatusCode::ACCEPTED)
    } else {
        Err(ApiError::NotFound {
            what: format!("delivery {delivery_id:?} of study {id}"),
            field: "delivery_id",
        })
    }
}
