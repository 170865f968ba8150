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
use crate::notify::{Refusal, sign, target};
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

/// The study's webhook target: `notify` read, its URL checked as a destination (resolved
/// now; the delivering node checks it again), and a fresh secret.
pub async fn target(state: &AppState, notify: &Value) -> Result<NewTarget, ApiError> {
    let notify = target::parse(notify).map_err(ApiError::from_input)?;
    if let Err(refusal) = state.settings.webhooks.check(&notify.url).await {
        let reason = match refusal {
            Refusal::Refused(why) | Refusal::Unresolved(why) => why,
        };
        return Err(ApiError::from_input(InputError::new("notify.url", reason)));
    }
    Ok(NewTarget {
        url: notify.url,
        events: notify.events,
        secret: sign::new_secret(),
    })
}

pub fn resource(target: &NewTarget) -> NotifyResource {
    NotifyResource {
        url: target.url.clone(),
        events: target.events.clone(),
        secret: target.secret.clone(),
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

/// Where the study's events go (docs/webhooks.md). The answer to the POST carries the
/// secret they are signed with, once.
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
