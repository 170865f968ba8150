//! The outbox of webhooks (docs/webhooks.md): where a study's events go, the events written
//! in the transaction that changes the study, and the attempts to deliver them.
//!
//! The store keeps and leases; what an attempt's answer means (retry, give up, gone) is
//! decided by the node that sent it (`crate::notify`), which reports the outcome here.

use serde::Serialize;
use uuid::Uuid;

use super::{StoreFuture, Timestamp};

/// The event types a study can be told about, in the order the documents list them.
pub const EVENT_TYPES: [&str; 4] = [
    "study.succeeded",
    "study.failed",
    "study.cancelled",
    "study.progress",
];

/// Where a study's events go, stored with it in the submission's transaction.
#[derive(Clone, Debug, PartialEq)]
pub struct NewTarget {
    pub url: String,
    /// Each one of [`EVENT_TYPES`].
    pub events: Vec<String>,
    /// `whsec_` + base64 of the signing key.
    pub secret: String,
}

/// A delivery leased to one node for one attempt.
#[derive(Clone, Debug, PartialEq)]
pub struct DueDelivery {
    /// The `webhook-id`: the same on every attempt of the event.
    pub id: String,
    pub study_id: Uuid,
    pub event_type: String,
    pub pieces_done: u32,
    pub pieces_total: u32,
    /// The attempt this lease is for (1 for the first).
    pub attempt: u32,
    /// When the event happened (the database's clock).
    pub created_at: Timestamp,
    pub url: String,
    pub secret: String,
    /// The database's clock and the start of the retry window, milliseconds since the epoch.
    pub now_ms: i64,
    pub window_start_ms: i64,
}

/// What became of an attempt.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// A 2xx answer.
    Delivered,
    /// Try again this many milliseconds after now.
    Retry { after_ms: i64 },
    /// A 4xx other than 410 or 429, a redirect, a refused destination, or retries exhausted.
    Failed,
    /// A 410: the receiver says it will never want this again.
    Gone,
}

impl Outcome {
    /// The delivery's status after this outcome.
    pub fn status(self) -> &'static str {
        match self {
            Outcome::Delivered => "delivered",
            Outcome::Retry { .. } => "pending",
            Outcome::Failed => "failed",
            Outcome::Gone => "gone",
        }
    }

    /// The attempt's outcome as logged.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Delivered => "delivered",
            Outcome::Retry { .. } => "retry",
            Outcome::Failed => "failed",
            Outcome::Gone => "gone",
        }
    }
}

/// One attempt's report, fenced by the lease it was made under.
#[derive(Clone, Debug, PartialEq)]
pub struct AttemptReport {
    pub delivery_id: String,
    pub attempt: u32,
    pub owner: String,
    pub outcome: Outcome,
    pub response_code: Option<u16>,
    pub latency_ms: u64,
    pub error: Option<String>,
}

/// One event's delivery with every attempt, as `GET /v1/studies/{id}/deliveries` shows it.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
#[schema(as = Delivery)]
pub struct DeliveryRecord {
    /// The `webhook-id` header: the same on every attempt.
    pub id: String,
    /// `study.succeeded`, `study.failed`, `study.cancelled` or `study.progress`.
    pub event_type: String,
    /// `pending` (due at `next_attempt_at`), `delivered`, `failed` or `gone` (a 410).
    pub status: String,
    pub attempts: u32,
    /// When the event happened (RFC 3339).
    #[schema(value_type = String)]
    pub created_at: Timestamp,
    #[schema(value_type = Option<String>)]
    pub next_attempt_at: Option<Timestamp>,
    /// Its attempts, first first.
    pub log: Vec<AttemptRecord>,
}

/// One attempt to deliver.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
#[schema(as = Attempt)]
pub struct AttemptRecord {
    pub attempt: u32,
    #[schema(value_type = String)]
    pub at: Timestamp,
    /// `delivered`, `retry`, `failed` or `gone`.
    pub outcome: String,
    /// The receiver's HTTP status (none: no answer, e.g. a timeout or a refused connection).
    pub response_code: Option<u16>,
    pub latency_ms: u64,
    pub error: Option<String>,
    /// When the retry this attempt scheduled is due.
    #[schema(value_type = Option<String>)]
    pub next_attempt_at: Option<Timestamp>,
}

/// The webhook operations of the store.
pub trait WebhookStore: Send + Sync {
    /// Lease the delivery due first to `owner` for one attempt, if any is due.
    fn claim_delivery<'a>(
        &'a self,
        owner: &'a str,
        lease: std::time::Duration,
    ) -> StoreFuture<'a, Option<DueDelivery>>;
    /// Log an attempt and settle its delivery; `false` when the lease was lost meanwhile
    /// (the attempt is logged, the delivery left to whoever holds it).
    fn finish_attempt(&self, report: AttemptReport) -> StoreFuture<'_, bool>;
    /// Where the study's events go, secret and all (for the replay of its submission).
    fn target(&self, study: Uuid) -> StoreFuture<'_, Option<NewTarget>>;
    /// The study's deliveries, oldest first, with their attempts.
    fn deliveries(&self, study: Uuid) -> StoreFuture<'_, Vec<DeliveryRecord>>;
    /// Queue a delivery of the study again, due now, with a fresh retry window; `false`
    /// when the study has no such delivery.
    fn redeliver<'a>(&'a self, study: Uuid, delivery: &'a str) -> StoreFuture<'a, bool>;
}
