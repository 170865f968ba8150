//! Rows as both backends read them, and their conversion to the store's types. The queries
//! differ (dialects); what comes back is the same shape, so it is turned into records once.

use std::str::FromStr;

use sha2::{Digest, Sha256};
use uuid::Uuid;

use super::{
    AuditEntry, AuditRecord, ClaimKey, Failure, FailureKind, KeyCredential, KeyQuotas, KeyRecord,
    NewStudy, NewTarget, Scope, StoreError, StoreResult, StudyRecord, StudyStatus, SubmitOutcome,
    Tenant, Timestamp,
};

/// A study with its running-piece count. Timestamps are RFC 3339 text on both backends.
pub(super) struct StudyRow {
    pub id: String,
    pub tenant: String,
    pub status: String,
    pub request: Option<String>,
    pub pieces_total: i64,
    pub pieces_done: i64,
    pub pieces_running: i64,
    pub cancel_requested: bool,
    pub error: Option<String>,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

/// A piece that a claim may take, with the request its worker will simulate.
pub(super) struct CandidateRow {
    pub study_id: String,
    pub idx: i64,
    pub attempt: i64,
    pub request: String,
}

/// Reading a row by column name, on either backend: what `#[derive(sqlx::FromRow)]` would
/// write, by hand because the derive needs sqlx's `macros` feature (see build.rs).
macro_rules! from_row {
    ($row_type:ident { $($field:ident),* $(,)? }) => {
        impl<'r, R> sqlx::FromRow<'r, R> for $row_type
        where
            R: sqlx::Row,
            &'r str: sqlx::ColumnIndex<R>,
            String: sqlx::Decode<'r, R::Database> + sqlx::Type<R::Database>,
            Option<String>: sqlx::Decode<'r, R::Database> + sqlx::Type<R::Database>,
            i64: sqlx::Decode<'r, R::Database> + sqlx::Type<R::Database>,
            Option<i64>: sqlx::Decode<'r, R::Database> + sqlx::Type<R::Database>,
            bool: sqlx::Decode<'r, R::Database> + sqlx::Type<R::Database>,
        {
            fn from_row(row: &'r R) -> Result<Self, sqlx::Error> {
                Ok($row_type { $($field: row.try_get(stringify!($field))?),* })
            }
        }
    };
}

pub(super) use from_row;

from_row!(StudyRow {
    id,
    tenant,
    status,
    request,
    pieces_total,
    pieces_done,
    pieces_running,
    cancel_requested,
    error,
    created_at,
    started_at,
    finished_at,
});
from_row!(CandidateRow {
    study_id,
    idx,
    attempt,
    request
});

impl StudyRow {
    pub fn into_record(self) -> StoreResult<StudyRecord> {
        let failure = self
            .error
            .map(|e| serde_json::from_str(&e))
            .transpose()
            .map_err(|e| StoreError::Corrupt(format!("error of study {}: {e}", self.id)))?;
        let id = parse_id(&self.id)?;
        let what = format!("study {id}");
        let stamp = |text: String| parse_timestamp(&what, text);
        Ok(StudyRecord {
            id,
            tenant: parse_tenant(&what, self.tenant)?,
            status: parse_status(&self.status)?,
            request_json: self.request,
            pieces_total: to_u32(self.pieces_total)?,
            pieces_done: to_u32(self.pieces_done)?,
            pieces_running: to_u32(self.pieces_running)?,
            cancel_requested: self.cancel_requested,
            failure,
            created_at: stamp(self.created_at)?,
            started_at: self.started_at.map(stamp).transpose()?,
            finished_at: self.finished_at.map(stamp).transpose()?,
        })
    }
}

impl CandidateRow {
    pub fn key(&self) -> StoreResult<ClaimKey> {
        Ok(ClaimKey {
            study_id: parse_id(&self.study_id)?,
            index: to_u32(self.idx)?,
            attempt: to_u32(self.attempt)?,
        })
    }
}

/// The failure recorded when a piece's every attempt died with its process.
pub(super) fn gave_up(key: ClaimKey) -> Failure {
    Failure {
        kind: FailureKind::GaveUp,
        piece: key.index,
        detail: format!(
            "piece {} gave up after {} attempts: each one ended without a result (the \
             process running it died or stalled)",
            key.index, key.attempt
        ),
    }
}

pub(super) fn failure_json(failure: &Failure) -> StoreResult<String> {
    serde_json::to_string(failure).map_err(|e| StoreError::Corrupt(e.to_string()))
}

pub(super) fn parse_id(s: &str) -> StoreResult<Uuid> {
    Uuid::from_str(s).map_err(|e| StoreError::Corrupt(format!("study id {s:?}: {e}")))
}

/// A timestamp of the row of `what` (`study 0191…`), in the form both backends write.
pub(super) fn parse_timestamp(what: &str, text: String) -> StoreResult<Timestamp> {
    Timestamp::parse(&text).map_err(|e| StoreError::Corrupt(format!("{what}: {e}")))
}

/// The tenant of the row of `what`: a name [`Tenant::new`] allows, as every one stored was.
pub(super) fn parse_tenant(what: &str, text: String) -> StoreResult<Tenant> {
    Tenant::new(text).map_err(|e| StoreError::Corrupt(format!("{what}: tenant {e}")))
}

pub(super) fn parse_status(s: &str) -> StoreResult<StudyStatus> {
    StudyStatus::parse(s).ok_or_else(|| StoreError::Corrupt(format!("study status {s:?}")))
}

pub(super) fn to_u32(v: i64) -> StoreResult<u32> {
    u32::try_from(v).map_err(|_| StoreError::Corrupt(format!("count {v} out of range")))
}

pub(super) fn to_u64(v: i64) -> u64 {
    u64::try_from(v).unwrap_or(0)
}

/// What a retry with the same idempotency key must repeat to be the same request: the study
/// document and, when the request names its own `notify`, its url and events (a secret is
/// drawn anew each time, and a key's default is the key's, not the request's). Without a
/// `notify` the hash is that of the document alone, as it was before webhooks.
pub(super) fn request_hash(new: &super::NewStudy) -> String {
    match new.notify.as_ref().filter(|_| new.notify_own) {
        Some(t) => {
            // The events as a set: their order asks nothing.
            let mut events = t.events.clone();
            events.sort();
            let asked = format!(
                "{}\0notify\0{}\0{}",
                new.request_json,
                t.url,
                events.join(",")
            );
            sha256_hex(&asked)
        }
        None => sha256_hex(&new.request_json),
    }
}

pub(super) fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

pub(super) fn millis(d: std::time::Duration) -> i64 {
    i64::try_from(d.as_millis()).unwrap_or(i64::MAX)
}

/// `(reason, count)` rows of the refusal counters, in [`Refusal::ALL`] order; unknown reasons
/// (a newer version's) are left out.
pub(super) fn refusals(rows: Vec<(String, i64)>) -> Vec<(super::Refusal, u64)> {
    super::Refusal::ALL
        .into_iter()
        .map(|reason| {
            let n = rows
                .iter()
                .find(|(r, _)| super::Refusal::parse(r) == Some(reason))
                .map_or(0, |(_, n)| to_u64(*n));
            (reason, n)
        })
        .collect()
}

/// The answer to a retried submission whose idempotency key is stored: the same request
/// replays the study, another is a conflict.
pub(super) fn replay(
    id: Uuid,
    stored_hash: &str,
    hash: &str,
    record: Option<StudyRecord>,
) -> StoreResult<SubmitOutcome> {
    if stored_hash != hash {
        return Ok(SubmitOutcome::KeyConflict { existing: id });
    }
    record
        .map(SubmitOutcome::Replayed)
        .ok_or_else(|| StoreError::Corrupt(format!("study {id} vanished")))
}

/// `QueueFull` when `new` would take the pieces queued and running past its bound.
pub(super) fn over_bound((queued, running): (u64, u64), new: &NewStudy) -> Option<SubmitOutcome> {
    let active_pieces = queued + running;
    (active_pieces + u64::from(new.pieces_total) > new.max_active_pieces)
        .then_some(SubmitOutcome::QueueFull { active_pieces })
}

/// An API key as both backends read it (timestamps as RFC 3339 text).
pub(super) struct KeyRow {
    pub id: String,
    pub name: String,
    pub tenant: String,
    pub token_hash: String,
    pub scopes: String,
    pub max_queued_pieces: Option<i64>,
    pub submissions_per_minute: Option<i64>,
    pub submission_burst: Option<i64>,
    pub created_at: String,
    pub last_used_at: Option<String>,
    pub revoked_at: Option<String>,
    pub notify_url: Option<String>,
    pub notify_events: Option<String>,
    pub notify_secret: Option<String>,
}

from_row!(KeyRow {
    id,
    name,
    tenant,
    token_hash,
    scopes,
    max_queued_pieces,
    submissions_per_minute,
    submission_burst,
    created_at,
    last_used_at,
    revoked_at,
    notify_url,
    notify_events,
    notify_secret,
});

/// An audit log entry as both backends read it.
pub(super) struct AuditRow {
    pub seq: i64,
    pub at: String,
    pub key_id: Option<String>,
    pub key_name: Option<String>,
    pub tenant: Option<String>,
    pub action: String,
    pub target: Option<String>,
    pub client: String,
    pub detail: Option<String>,
}

from_row!(AuditRow {
    seq,
    at,
    key_id,
    key_name,
    tenant,
    action,
    target,
    client,
    detail
});

impl KeyRow {
    pub fn into_credential(self) -> StoreResult<KeyCredential> {
        let scopes = Scope::parse_list(&self.scopes)
            .map_err(|e| StoreError::Corrupt(format!("scopes of key {}: {e}", self.name)))?;
        let count = |v: Option<i64>| v.map(|n| u32::try_from(n).unwrap_or(u32::MAX));
        let what = format!("key {}", self.name);
        let stamp = |text: String| parse_timestamp(&what, text);
        let notify = match (self.notify_url, self.notify_events, self.notify_secret) {
            (Some(url), Some(events), Some(secret)) => Some(NewTarget {
                url,
                events: stored_events(&events),
                secret,
            }),
            (None, None, None) => None,
            _ => {
                let name = &self.name;
                return Err(StoreError::Corrupt(format!(
                    "notify of key {name} is partial"
                )));
            }
        };
        Ok(KeyCredential {
            token_hash: self.token_hash,
            record: KeyRecord {
                id: self.id,
                tenant: parse_tenant(&what, self.tenant)?,
                name: self.name,
                scopes,
                quotas: KeyQuotas {
                    max_queued_pieces: self.max_queued_pieces.map(|n| n.max(0) as u64),
                    submissions_per_minute: count(self.submissions_per_minute),
                    submission_burst: count(self.submission_burst),
                },
                created_at: stamp(self.created_at)?,
                last_used_at: self.last_used_at.map(stamp).transpose()?,
                revoked_at: self.revoked_at.map(stamp).transpose()?,
                notify,
            },
        })
    }
}

impl AuditRow {
    pub fn into_record(self) -> StoreResult<AuditRecord> {
        let what = format!("audit entry {}", self.seq);
        Ok(AuditRecord {
            seq: self.seq,
            at: parse_timestamp(&what, self.at)?,
            entry: AuditEntry {
                key_id: self.key_id,
                key_name: self.key_name,
                tenant: self.tenant.map(|t| parse_tenant(&what, t)).transpose()?,
                action: self.action,
                target: self.target,
                client: self.client,
                detail: self.detail,
            },
        })
    }
}

/// The events of a target as stored (`,a,b,`), one by one.
pub(super) fn stored_events(text: &str) -> Vec<String> {
    text.split(',')
        .filter(|e| !e.is_empty())
        .map(String::from)
        .collect()
}

pub(super) fn clamp_i64(n: u64) -> i64 {
    i64::try_from(n).unwrap_or(i64::MAX)
}
