//! The shapes the API answers with (besides the simulator's own result types).

use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use uuid::Uuid;

use crate::http::problem::{ApiError, Problem};
use crate::sim::run::result::PowerPoint;
use crate::sim::{Study, StudyRequest};
use crate::store::{Failure, FailureKind, StudyRecord, StudyStatus};

/// A study: its status, progress and (once it failed) the error.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "id": "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b",
    "status": "running",
    "progress": {"pieces_done": 3, "pieces_running": 2, "pieces_total": 14, "percent": 21.4},
    "cancel_requested": false,
    "created_at": "2026-10-01T09:30:00.123Z",
    "started_at": "2026-10-01T09:30:00.150Z",
    "finished_at": null,
    "links": {
        "self": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b",
        "results": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/results",
        "power": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/power",
        "events": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/events",
        "cancel": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/cancel"
    }
}))]
pub struct StudyResource {
    #[schema(value_type = String, format = "uuid")]
    pub id: Uuid,
    pub status: StudyStatus,
    pub progress: Progress,
    /// Set once the study was cancelled; pieces that were running when it was still finish.
    pub cancel_requested: bool,
    /// RFC 3339, UTC.
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
    /// Why the study failed (only when `status` is `failed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<Problem>,
    /// The request with every default filled in (left out of listings and events).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub request: Option<StudyRequest>,
    /// Where the study's events go (docs/webhooks.md); only in the answer to the POST that
    /// named it, the one answer that carries its `secret`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub notify: Option<NotifyResource>,
    pub links: Links,
}

/// A study's webhook as its submission named it (or its key's default), or a key's default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "url": "https://hooks.example.com/metrodyn",
    "events": ["study.succeeded", "study.failed", "study.cancelled"],
    "secret": "whsec_MfKQ9r8GKYqrTwjUPD8ILPZIo2LaLaSwYhm6Hl4P5Ys="
}))]
pub struct NotifyResource {
    pub url: String,
    pub events: Vec<String>,
    /// `whsec_` + base64 of the signing key (Standard Webhooks). Shown once, in the answer
    /// to the POST that made it: keep it. Absent elsewhere (a key's listing, and a study that
    /// took its key's default, whose secret came with the key).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub secret: Option<String>,
}

/// Pieces (one speed × variant each) done, running, and in all.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"pieces_done": 3, "pieces_running": 2, "pieces_total": 14, "percent": 21.4}))]
pub struct Progress {
    pub pieces_done: u32,
    pub pieces_running: u32,
    pub pieces_total: u32,
    /// 100 × done / total, rounded to 0.1.
    pub percent: f64,
}

/// Where the related resources are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "self": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b",
    "results": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/results",
    "power": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/power",
    "events": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/events",
    "cancel": "/v1/studies/019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b/cancel"
}))]
pub struct Links {
    #[serde(rename = "self")]
    pub this: String,
    pub results: String,
    pub power: String,
    pub events: String,
    pub cancel: String,
}

/// One page of studies, newest first.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"items": [], "next_cursor": "019a2b3c4d5e7f608a9b0c1d2e3f4a5b"}))]
pub struct StudyPage {
    pub items: Vec<StudyResource>,
    /// Pass as `cursor` to get the next page; absent on the last page.
    pub next_cursor: Option<String>,
}

/// The power curve of a study (possibly partial).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({
    "partial": false, "pieces_done": 14, "pieces_total": 14,
    "power_curve": [{"speed_kmh": 40.0, "power_w": 41.2}, {"speed_kmh": 50.0, "power_w": 58.9}]
}))]
pub struct PowerReport {
    pub partial: bool,
    pub pieces_done: usize,
    pub pieces_total: usize,
    /// Average absorber power against speed (electromechanical variant).
    pub power_curve: Vec<PowerPoint>,
}

/// A built-in vehicle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"name": "metro-81-717", "description": "Metro car 81-717", "href": "/v1/presets/metro-81-717"}))]
pub struct PresetSummary {
    pub name: String,
    pub description: Option<String>,
    pub href: String,
}

/// Liveness and readiness answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"status": "ok"}))]
pub struct Health {
    pub status: String,
}

/// The study a stored record holds, read back as it was stored (errors as
/// [`ApiError::from_stored`]). A record read without its request is a corrupt row.
pub fn stored_study(record: &StudyRecord) -> Result<Study, ApiError> {
    let text = record
        .request_json
        .as_deref()
        .ok_or_else(|| ApiError::CorruptStudy {
            id: record.id,
            reason: "the row has no request".into(),
        })?;
    Study::from_stored(text).map_err(|e| ApiError::from_stored(record.id, e))
}

impl StudyResource {
    /// `request` is parsed back from the stored text when the record carries it.
    pub fn from_record(record: &StudyRecord) -> Result<StudyResource, ApiError> {
        let request = record
            .request_json
            .as_deref()
            .map(Study::request_from_stored)
            .transpose()
            .map_err(|e| ApiError::from_stored(record.id, e))?;
        Ok(StudyResource {
            id: record.id,
            status: record.status,
            progress: Progress::of(record),
            cancel_requested: record.cancel_requested,
            created_at: record.created_at.to_string(),
            started_at: record.started_at.as_ref().map(ToString::to_string),
            finished_at: record.finished_at.as_ref().map(ToString::to_string),
            error: record
                .failure
                .as_ref()
                .map(|f| failure_problem(f, record.id)),
            request,
            notify: None,
            links: Links::of(record.id),
        })
    }
}

/// The problem details of a failed study, as `GET /v1/studies/{id}` shows them.
pub fn failure_problem(failure: &Failure, id: Uuid) -> Problem {
    let (slug, title, status) = match failure.kind {
        FailureKind::Simulation => (
            "simulation-failed",
            "The simulation failed",
            StatusCode::UNPROCESSABLE_ENTITY,
        ),
        FailureKind::Panic => (
            "simulator-panicked",
            "The simulator crashed",
            StatusCode::INTERNAL_SERVER_ERROR,
        ),
        FailureKind::GaveUp => (
            "gave-up",
            "The piece was given up",
            StatusCode::INTERNAL_SERVER_ERROR,
        ),
    };
    Problem {
        kind: format!("urn:metrodyn:problem:{slug}"),
        title: title.to_string(),
        status: status.as_u16(),
        detail: failure.detail.clone(),
        instance: Some(format!("/v1/studies/{id}")),
        errors: Vec::new(),
    }
}

impl Progress {
    fn of(record: &StudyRecord) -> Progress {
        let percent = 100.0 * f64::from(record.pieces_done) / f64::from(record.pieces_total.max(1));
        Progress {
            pieces_done: record.pieces_done,
            pieces_running: record.pieces_running,
            pieces_total: record.pieces_total,
            percent: (percent * 10.0).round() / 10.0,
        }
    }
}

impl Links {
    pub fn of(id: Uuid) -> Links {
        let this = study_path(id);
        Links {
            results: format!("{this}/results"),
            power: format!("{this}/power"),
            events: format!("{this}/events"),
            cancel: format!("{this}/cancel"),
            this,
        }
    }
}

pub fn study_path(id: Uuid) -> String {
    format!("/v1/studies/{id}")
}
