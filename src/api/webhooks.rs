//! Webhooks in the API (docs/webhooks.md): the deliveries of a study, and a delivery queued
//! again. The `notify` a submission or a key names is read in [`super::targets`].

use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::{Extension, Json};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};

use super::AppState;
use super::studies::{find_progress, parse_study_id};
use crate::auth::Caller;
use crate::http::problem::{ApiError, Problem};
use crate::store::webhooks::DeliveryRecord;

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
