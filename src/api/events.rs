//! `GET /v1/studies/{id}/events`: Server-Sent Events with the progress of a study.
//!
//! The stream polls the study's progress (status and counts, never its request) in the store
//! rather than listening to the workers, so that it also sees
//! workers of other processes sharing the database. It sends a `progress` event whenever
//! the status or the counts change, then one `end` event once the study is final, and
//! closes. It also closes when the server shuts down, so that graceful shutdown never waits
//! on an open stream. While the database does not answer it stays open and polls on.

use std::convert::Infallible;

use axum::Extension;
use axum::extract::{Path, State};
use axum::response::sse::{Event, KeepAlive, Sse};
use futures::Stream;

use super::AppState;
use super::studies::{StudyPath, find_progress, parse_study_id};
use crate::auth::Caller;
use crate::http::problem::{ApiError, StudyErrors};
use crate::http::resource::StudyResource;
use crate::store::StudyRecord;

/// One event of the stream, as the fields of its `text/event-stream` frame.
#[derive(utoipa::ToSchema)]
#[schema(example = json!({"event": "progress", "id": "0",
    "data": "{\"id\":\"019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b\",\"status\":\"running\",…}"}))]
#[allow(dead_code)]
pub struct StudyEvent {
    /// `progress` while the study is queued or running; `end` once, when it is final.
    #[schema(pattern = "^(progress|end)$")]
    event: String,
    /// Number of the event in this stream, from 0.
    #[schema(pattern = "^[0-9]+$")]
    id: String,
    /// The study resource (`StudyResource`, without `request`) as JSON text.
    data: String,
}

/// Progress of a study until it ends.
#[utoipa::path(
    get, path = "/v1/studies/{id}/events", tag = "studies",
    params(StudyPath),
    responses(
        (status = 200, description = "`progress` events (data: the study resource) while \
            the study is queued or running, then one `end` event with its final state",
            content_type = "text/event-stream", body = StudyEvent),
        StudyErrors,
    )
)]
pub async fn events(
    State(state): State<AppState>,
    Extension(caller): Extension<Caller>,
    Path(StudyPath { id }): Path<StudyPath>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    let id = parse_study_id(&id)?;
    let first = find_progress(&state, &caller, id).await?;
    Ok(Sse::new(progress(state, first)).keep_alive(KeepAlive::default()))
}

fn progress(
    state: AppState,
    mut record: StudyRecord,
) -> impl Stream<Item = Result<Event, Infallible>> {
    async_stream::stream! {
        let mut shutdown = state.shutdown.clone();
        let mut last = None;
        for seq in 0u64.. {
            let seen = (record.status, record.pieces_done, record.pieces_running);
            if record.status.is_final() {
                yield Ok(event("end", seq, &record));
                break;
            }
            if last != Some(seen) {
                yield Ok(event("progress", seq, &record));
                last = Some(seen);
            }
            tokio::select! {
                _ = tokio::time::sleep(state.settings.events_poll) => {}
                _ = shutdown.changed() => break,
            }
            match state.store.progress(record.id).await {
                Ok(Some(next)) => record = next,
                Ok(None) => break,
                // The database is restarting: the stream stays open (its keep-alive goes on)
                // and the next poll reads the study again.
                Err(e) if e.is_unreachable() => {
                    tracing::debug!(error = %e, "events: the database does not answer");
                }
                Err(e) => {
                    tracing::warn!(error = %e, "events: reading the study failed");
                    break;
                }
            }
        }
    }
}

fn event(name: &str, seq: u64, record: &StudyRecord) -> Event {
    let data = StudyResource::from_record(&StudyRecord {
        request_json: None,
        ..record.clone()
    })
    .ok()
    .and_then(|study| serde_json::to_string(&study).ok())
    .unwrap_or_default();
    Event::default().event(name).id(seq.to_string()).data(data)
}
