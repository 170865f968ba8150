//! The durable queue and result store of the service.
//!
//! Everything the service keeps lives behind [`Store`]: the API submits, reads, cancels and
//! deletes studies; workers claim pieces under a lease, heartbeat, and save results fenced by
//! the attempt they hold. The trait is object-safe (boxed futures) so that its two backends,
//! [`SqliteStore`] (embedded, one machine) and [`PostgresStore`] (several machines sharing
//! one queue), are interchangeable behind `Arc<dyn Store>` in `api` and `worker`; [`open`]
//! picks one from a [`Location`]. The store speaks JSON text for requests and results: it
//! never needs to understand the physics.
//!
//! Each operation is written once (`flow/`), over a backend that supplies its pools and the
//! statements of its dialect (`sqlite/`, `postgres/`); `rows.rs` reads what both return.

use std::sync::Arc;
use std::time::Duration;

use futures::future::BoxFuture;
use futures::stream::BoxStream;
use serde::{Deserialize, Serialize};
use uuid::Uuid;

pub mod bucket;
mod flow;
pub mod keys;
mod location;
mod migrations;
pub mod postgres;
mod reach;
mod rows;
pub mod sqlite;
mod tenant;
mod timestamp;
pub mod webhooks;

pub use keys::{
    AuditEntry, AuditQuery, AuditRecord, CreateKeyOutcome, KeyCredential, KeyQuotas, KeyRecord,
    KeyStore, NewKey, RevokeOutcome, Scope,
};
pub use location::{Location, LocationError};
pub use postgres::PostgresStore;
pub use sqlite::SqliteStore;
pub use tenant::{NameError, Tenant, check_name};
pub use timestamp::{Timestamp, TimestampError};
pub use webhooks::{NewTarget, WebhookStore};

pub type StoreResult<T> = Result<T, StoreError>;
pub type StoreFuture<'a, T> = BoxFuture<'a, StoreResult<T>>;

/// A claim is given up (its study failed) once it has been attempted this often: a piece
/// that keeps killing the process must not kill it forever.
pub const MAX_ATTEMPTS: u32 = 3;

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("database error: {0}")]
    Database(#[from] sqlx::Error),
    #[error("database migration failed: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    /// A stored value this version cannot read (hand-edited or from a newer version).
    #[error("corrupt row in the database: {0}")]
    Corrupt(String),
}

/// Lifecycle of a study. `succeeded`, `failed` and `cancelled` are final.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum StudyStatus {
    Queued,
    Running,
    Succeeded,
    Failed,
    Cancelled,
}

impl StudyStatus {
    pub const ALL: [StudyStatus; 5] = [
        StudyStatus::Queued,
        StudyStatus::Running,
        StudyStatus::Succeeded,
        StudyStatus::Failed,
        StudyStatus::Cancelled,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            StudyStatus::Queued => "queued",
            StudyStatus::Running => "running",
            StudyStatus::Succeeded => "succeeded",
            StudyStatus::Failed => "failed",
            StudyStatus::Cancelled => "cancelled",
        }
    }

    pub fn parse(s: &str) -> Option<StudyStatus> {
        StudyStatus::ALL.into_iter().find(|st| st.as_str() == s)
    }

    pub fn is_final(self) -> bool {
        matches!(
            self,
            StudyStatus::Succeeded | StudyStatus::Failed | StudyStatus::Cancelled
        )
    }
}

/// Why a study failed; the API renders it as RFC 9457 problem details.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    pub kind: FailureKind,
    /// The piece that failed.
    pub piece: u32,
    pub detail: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The simulator returned an error (e.g. the parameters describe an unstable vehicle).
    Simulation,
    /// The simulator panicked: a bug, caught so that the worker lives on.
    Panic,
    /// The piece was claimed [`MAX_ATTEMPTS`] times without finishing (the process died).
    GaveUp,
}

/// A study to enqueue, already validated.
#[derive(Clone, Debug)]
pub struct NewStudy {
    /// The normalized request (canonical JSON: equal requests give equal text).
    pub request_json: String,
    pub pieces_total: u32,
    /// Unique per tenant.
    pub idempotency_key: Option<String>,
    /// Refuse the study when the pieces queued or running would exceed this.
    pub max_active_pieces: u64,
    /// The tenant the study belongs to.
    pub tenant: Tenant,
    /// The tenant's quotas; `None` (the open mode) checks only the global queue bound.
    pub quota: Option<TenantQuota>,
    /// Where the study's events go (its webhook), stored in the same transaction.
    pub notify: Option<NewTarget>,
    /// Whether `notify` is the request's own (its url and events are then part of what a
    /// retry with the same idempotency key must repeat), not its key's default.
    pub notify_own: bool,
}

/// The limits on one tenant's submissions, resolved from its key and the server defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TenantQuota {
    /// Pieces of the tenant's live studies (queued or running) allowed at once.
    pub max_queued_pieces: u64,
    /// Token bucket: `burst` submissions at once, refilled at `per_minute`.
    pub per_minute: u32,
    pub burst: u32,
}

#[derive(Clone, Debug)]
pub enum SubmitOutcome {
    Created(StudyRecord),
    /// The same idempotency key with the same request: the study made the first time.
    Replayed(StudyRecord),
    /// The same idempotency key with another request.
    KeyConflict {
        existing: Uuid,
    },
    QueueFull {
        active_pieces: u64,
    },
    /// The tenant's own bound on queued pieces.
    TenantQueueFull {
        active_pieces: u64,
        limit: u64,
    },
    /// The tenant's token bucket is empty; a token is back after `retry_after_ms`.
    RateLimited {
        retry_after_ms: u64,
        per_minute: u32,
    },
}

/// A study as stored, with its progress.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyRecord {
    pub id: Uuid,
    pub tenant: Tenant,
    pub status: StudyStatus,
    /// The normalized request; `None` in listings, which leave it out.
    pub request_json: Option<String>,
    pub pieces_total: u32,
    pub pieces_done: u32,
    pub pieces_running: u32,
    pub cancel_requested: bool,
    pub failure: Option<Failure>,
    pub created_at: Timestamp,
    pub started_at: Option<Timestamp>,
    pub finished_at: Option<Timestamp>,
}

/// A page of studies, newest first, strictly older than `before`.
#[derive(Clone, Debug, Default)]
pub struct ListQuery {
    /// Only this tenant's studies; `None`: every tenant's (an admin).
    pub tenant: Option<Tenant>,
    pub status: Option<StudyStatus>,
    pub before: Option<Uuid>,
    pub limit: u32,
}

#[derive(Clone, Debug)]
pub enum CancelOutcome {
    Cancelled(StudyRecord),
    /// The study had already succeeded or failed: nothing to cancel.
    AlreadyFinal(StudyRecord),
    NotFound,
}

/// What [`Store::complete`] did with a finished piece.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Completion {
    /// The claim was lost: the result was dropped and the refusal counted.
    Refused,
    /// The result is stored. `ended`: the study is final with it (its last piece, or a piece
    /// of a study cancelled meanwhile), so its figures are derived now; the save that ends a
    /// study says so, and no other (completions of one study are counted in turn).
    Saved { ended: bool },
}

impl Completion {
    /// Whether the result is stored.
    pub fn saved(self) -> bool {
        matches!(self, Completion::Saved { .. })
    }
}

/// One piece held by one worker. Every write names the attempt: a worker whose lease was
/// taken over (it stalled, the lease expired, another worker re-ran the piece) can no
/// longer change anything.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ClaimKey {
    pub study_id: Uuid,
    pub index: u32,
    pub attempt: u32,
}

#[derive(Clone, Debug)]
pub struct Claim {
    pub key: ClaimKey,
    pub request_json: String,
}

/// Counts for `/metrics`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub studies_by_status: Vec<(StudyStatus, u64)>,
    pub pieces_queued: u64,
    pub pieces_running: u64,
    pub simulation_seconds: f64,
    /// Results refused since the database was created, by [`Refusal`].
    pub refused_writes: Vec<(Refusal, u64)>,
}

/// Why a worker's write of a piece was refused (counted, so that `/metrics` shows how much
/// work the cluster threw away).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// Another attempt holds the piece: this worker's lease expired (it stalled, or was
    /// partitioned from the database) and the piece was taken over, or it was already saved.
    LeaseLost,
    /// The study was cancelled while the piece ran, or deleted (which cancels it).
    Cancelled,
}

impl Refusal {
    pub const ALL: [Refusal; 2] = [Refusal::LeaseLost, Refusal::Cancelled];

    pub fn as_str(self) -> &'static str {
        match self {
            Refusal::LeaseLost => "lease_lost",
            Refusal::Cancelled => "cancelled",
        }
    }

    pub fn parse(s: &str) -> Option<Refusal> {
        Refusal::ALL.into_iter().find(|r| r.as_str() == s)
    }
}

/// A figure derived from a study's pieces and stored once (issue 9: a read does no
/// simulation work): the modal tables, and the bodies of the results, power and report routes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivedPart {
    Modal,
    Results,
    Power,
    Report,
}

/// Every derived figure of a final study.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Derived {
    /// The modal tables per variant (JSON).
    pub modal: String,
    /// The study result (JSON).
    pub results: String,
    /// The power report (JSON).
    pub power: String,
    /// The report page (HTML).
    pub report: String,
}

/// Open (creating if missing, migrating) the database at `location`.
pub async fn open(location: &Location) -> StoreResult<Arc<dyn Store>> {
    Ok(match location {
        Location::Sqlite(options) => {
            Arc::new(SqliteStore::open_with(options.as_ref().clone()).await?)
        }
        Location::Postgres(url) => Arc::new(PostgresStore::open(url).await?),
    })
}

/// The operations of the service on its database; every query lives in an implementation.
pub trait Store: KeyStore + WebhookStore + Send + Sync + 'static {
    /// Enqueue a study and its pieces atomically, or explain why not.
    fn submit(&self, new: NewStudy) -> StoreFuture<'_, SubmitOutcome>;
    fn study(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>>;
    /// The study without its request (which can hold megabytes of measured track): the
    /// status and counts the event stream polls.
    fn progress(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>>;
    /// One derived figure of the study, if it was stored.
    fn derived(&self, id: Uuid, part: DerivedPart) -> StoreFuture<'_, Option<String>>;
    /// Store the modal tables of a study (those stored first are kept: they are equal).
    fn save_modal(&self, id: Uuid, modal_json: String) -> StoreFuture<'_, ()>;
    /// Store every derived figure of a final study.
    fn save_derived(&self, id: Uuid, figures: Derived) -> StoreFuture<'_, ()>;
    fn list(&self, query: ListQuery) -> StoreFuture<'_, Vec<StudyRecord>>;
    /// The results (JSON) of the pieces finished so far, by index.
    fn piece_results(&self, id: Uuid) -> StoreFuture<'_, Vec<String>>;
    /// Cancel a queued or running study: nothing more is claimed, the leases of its running
    /// pieces end (their workers learn it at their next heartbeat) and their results are
    /// refused.
    fn cancel(&self, id: Uuid) -> StoreFuture<'_, CancelOutcome>;
    /// Delete the study and everything stored of it (its pieces and their results, its derived
    /// figures, its webhook target, deliveries and their attempts, its idempotency key) in one
    /// transaction; the study as it was just before, or `None` when there is none. A queued or
    /// running study is cancelled by its deletion: nothing more of it is claimed, and the
    /// heartbeats and writes of its running pieces find no piece (refused, counted as
    /// [`Refusal::Cancelled`]). The audit log keeps its entries.
    fn delete(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>>;
    /// Delete, as [`Store::delete`] does, at most `limit` of the studies that ended
    /// (succeeded, failed or cancelled) more than `age` ago on the database's clock, oldest
    /// first, each in a transaction of its own; never a queued or running one. The studies
    /// deleted (another node purging at once deletes each study once).
    fn purge_ended(&self, age: Duration, limit: u32) -> StoreFuture<'_, Vec<StudyRecord>>;

    /// Claim the next piece for `lease`: of the tenant served least recently, its study
    /// served least recently (so tenants, then their studies, take turns).
    fn claim<'a>(&'a self, owner: &'a str, lease: Duration) -> StoreFuture<'a, Option<Claim>>;
    /// Extend a lease; `false` when the claim was lost.
    fn heartbeat(&self, key: ClaimKey, lease: Duration) -> StoreFuture<'_, bool>;
    /// Save a finished piece, and say whether the study has ended with it; `Refused` when the
    /// claim was lost (the result is dropped and the refusal counted). Saving again what this
    /// attempt already saved (the answer of the first save was lost with its connection)
    /// counts nothing and answers `Saved { ended: true }`: whether it ended is not known then.
    fn complete(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreFuture<'_, Completion>;
    /// Fail the piece and its study; `false` when the claim was lost.
    fn fail(&self, key: ClaimKey, failure: Failure) -> StoreFuture<'_, bool>;
    /// The distinct owners of the leases held now (expired or not): a starting node looks
    /// among them for previous incarnations of itself.
    fn lease_owners(&self) -> StoreFuture<'_, Vec<String>>;
    /// End the leases of `owners` (known dead) so their pieces are claimed again at once, and
    /// retire running pieces of studies that have ended. Returns the leases ended.
    fn expire_leases_of<'a>(&'a self, owners: &'a [String]) -> StoreFuture<'a, u64>;

    /// A stream that yields whenever new work may be claimable, posted by any process, or
    /// `None` when the backend has no such channel (workers then rely on their in-process
    /// doorbell and polling). Notifications can be missed (a reconnect): it is a hint.
    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>>;

    fn stats(&self) -> StoreFuture<'_, Stats>;
    /// Whether the database answers.
    fn ping(&self) -> StoreFuture<'_, ()>;
    /// Close the connections (SQLite checkpoints its WAL).
    fn close(&self) -> BoxFuture<'_, ()>;
}
