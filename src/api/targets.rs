//! A study's webhook target as the API reads and shows it (docs/webhooks.md): the `notify`
//! of a submission, taken off the document before the simulator reads it, or a key's
//! default, its URL checked as a destination; and the schema of both in the OpenAPI document.
//!
//! `notify` is read here, not in `sim::study`, because a URL and its destination checks are
//! the service's business: the physics' strict reader stays closed (an unknown key is
//! refused) and never learns of URLs; the stored study is the study alone.

use serde_json::Value;
use utoipa::ToSchema;

use super::AppState;
use crate::auth::Caller;
use crate::http::problem::ApiError;
use crate::http::resource::NotifyResource;
use crate::notify::{Notify, sign, target};
use crate::sim::{InputError, StudyRequest};
use crate::store::NewTarget;

/// Take `notify` off a study document (read once, by the strict reader), leaving the study
/// for the simulator's reader to judge; `"notify": null` is the same as no `notify` (the
/// document's schema is nullable). A document that is not an object has none.
pub fn take_notify(document: &mut Value) -> Option<Value> {
    let notify = document.as_object_mut()?.remove("notify")?;
    Some(notify).filter(|n| !n.is_null())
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
