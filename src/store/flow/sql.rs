//! The statements a dialect supplies: what each one is given (`$1`, `$2`, … in this order on
//! both backends) and what it returns. The flows decide; these only say it in SQL.
//!
//! A timestamp column reads as RFC 3339 text in UTC with milliseconds
//! (`2026-01-02T03:04:05.678Z`) on both backends, and "now" is the database's clock, so that
//! nodes need no synchronized clocks. An `Option` slot is a step that one dialect needs and
//! the other does not (a lock that SQLite's `BEGIN IMMEDIATE` already holds, a notification
//! only PostgreSQL can send).

/// Every statement of one dialect.
pub struct Sql {
    /// Starts every write transaction. SQLite's `BEGIN IMMEDIATE` takes the database's write
    /// lock before the transaction reads what it decides on; PostgreSQL's `BEGIN` leaves the
    /// locking to the statements (`FOR UPDATE`), so that nodes write different studies at once.
    pub begin_write: &'static str,
    /// `$1` study id: lock the study row (`None`: the write transaction holds everything). Every
    /// transaction that writes a study and its pieces locks the study first, then the pieces
    /// (several in index order), so that concurrent writers on several nodes wait for each
    /// other instead of deadlocking.
    pub lock_study: Option<&'static str>,
    /// `$1` study id: lock its pieces in index order (after [`Sql::lock_study`]).
    pub lock_pieces: Option<&'static str>,
    pub studies: StudySql,
    pub derived: DerivedSql,
    pub queue: QueueSql,
    pub keys: KeySql,
    pub webhooks: WebhookSql,
}

/// Submitting, reading, listing and cancelling studies.
pub struct StudySql {
    /// First in a submission: serializes submissions on every node, since the queue bound and
    /// the quotas are counts (`None`: the write transaction already serializes them).
    pub lock_submissions: Option<&'static str>,
    /// `$1` tenant, `$2` idempotency key → `(id, request_hash)`.
    pub find_key: &'static str,
    /// `$1` id → a `StudyRow` with its request.
    pub by_id: &'static str,
    /// `$1` id → a `StudyRow` whose request is `NULL` (it can hold megabytes of measured track).
    pub progress: &'static str,
    /// `$1` status, `$2` before (an id), `$3` limit, `$4` tenant, each `NULL` for "any" →
    /// `StudyRow`s without request, newest first.
    pub list: &'static str,
    /// `$1` id, `$2` tenant, `$3` request, `$4` request hash, `$5` idempotency key, `$6` pieces:
    /// a queued study created now.
    pub insert: &'static str,
    /// `$1` id, `$2` pieces: its pieces `0..$2`, queued.
    pub insert_pieces: &'static str,
    /// → `(queued, running)` pieces of the live (queued or running) studies.
    pub active_pieces: &'static str,
    /// `$1` tenant → `(now_ms, tokens, refilled_ms, live_pieces)`: the time in milliseconds
    /// since the epoch, the tenant's stored token bucket (`NULL`s when it has none) and its
    /// pieces queued or running in live studies.
    pub quota: &'static str,
    /// Last in a submission: wake the idle workers of every node once it commits (`None`:
    /// they poll).
    pub notify_work: Option<&'static str>,
    /// `$1` id → `(result,)` of its done pieces, by index.
    pub piece_results: &'static str,
    /// `$1` id: the study cancelled now (`cancel_requested` set).
    pub cancel: &'static str,
    /// `$1` id: its queued and running pieces cancelled, their leases cleared.
    pub cancel_pieces: &'static str,
    /// `$1` id: the study deleted, and by `ON DELETE CASCADE` every row that references it:
    /// its pieces, derived figures, webhook target and deliveries, and their attempts.
    pub delete: &'static str,
    /// `$1` age in seconds (a real), `$2` limit → `(id,)` of the studies that ended
    /// (succeeded, failed, cancelled) more than `$1` before now, the longest ended first.
    pub ended_before: &'static str,
}

/// The figures derived from a study's pieces.
pub struct DerivedSql {
    /// `$1` id → `(modal,)`, `(results,)`, `(power,)`, `(report,)`: each `NULL` until stored.
    pub modal: &'static str,
    pub results: &'static str,
    pub power: &'static str,
    pub report: &'static str,
    /// `$1` id, `$2` modal: stored unless modal tables are already, or the study is gone (a
    /// delete that is committing meanwhile is waited for: PostgreSQL's `FOR KEY SHARE`).
    pub save_modal: &'static str,
    /// `$1` id, `$2` modal, `$3` results, `$4` power, `$5` report: stored, replacing any,
    /// unless the study is gone (as `save_modal`).
    pub save_all: &'static str,
}

/// Claims, leases and the fenced writes of pieces, and the counts of `/metrics`.
pub struct QueueSql {
    /// → `(id,)`: the live study to serve next. Of the tenant served least recently, the study
    /// served least recently that has a piece to run (queued, or running with an expired
    /// lease). May be read without a lock: [`QueueSql::live_study`] checks it again.
    pub next_study: &'static str,
    /// `$1` id → `(status,)` if the study is still live, locking it (PostgreSQL).
    pub live_study: &'static str,
    /// `$1` id → a `CandidateRow`: the study's first piece to run, locked, passing over pieces
    /// that another transaction holds (PostgreSQL's `SKIP LOCKED`).
    pub candidate: &'static str,
    /// `$1` attempt, `$2` owner, `$3` lease in milliseconds (a real), `$4` id, `$5` index: the
    /// piece running under a lease that ends `$3` after now.
    pub take_piece: &'static str,
    /// `$1` id: the study running (since now, if it was not), served last.
    pub serve_study: &'static str,
    /// `$1` id: the study's tenant served when its study last was.
    pub serve_tenant: &'static str,
    /// `$1` lease in milliseconds (a real), `$2` id, `$3` index, `$4` attempt: the lease of
    /// the running piece extended to `$1` after now.
    pub heartbeat: &'static str,
    /// `$1` result, `$2` simulation seconds, `$3` id, `$4` index, `$5` attempt: the running
    /// piece done now.
    pub complete_piece: &'static str,
    /// `$1` id: one more piece done; a running study whose last piece it was succeeds now.
    /// Returns the study's status after it.
    pub count_done: &'static str,
    /// `$1` id, `$2` index, `$3` attempt: the running piece failed now.
    pub fail_piece: &'static str,
    /// `$1` error (JSON), `$2` id: a live study failed now.
    pub fail_study: &'static str,
    /// `$1` id: its queued pieces cancelled.
    pub drop_queued: &'static str,
    /// `$1` id, `$2` index → `(status,)` of the piece.
    pub piece_status: &'static str,
    /// `$1` owners (a JSON array of text): the leases of their running pieces expired.
    pub expire_owners: &'static str,
    /// → `(seconds,)`: the simulation time of the done pieces (a real).
    pub simulation_seconds: &'static str,
}

/// API keys, the audit log and the secrets the nodes share.
pub struct KeySql {
    /// `$1` id, `$2` name, `$3` tenant, `$4` token hash, `$5` scopes, `$6` max queued
    /// pieces, `$7` submissions per minute, `$8` burst, `$9` notify url, `$10` notify events
    /// (`,a,b,`), `$11` notify secret: a key created now, or nothing (no error) when the name
    /// is taken.
    pub insert: &'static str,
    /// `$1` id → a `KeyRow`.
    pub by_id: &'static str,
    /// `$1` name → a `KeyRow`.
    pub by_name: &'static str,
    /// `$1` name → a `KeyRow`, locking it (a revocation on another node waits).
    pub by_name_locked: &'static str,
    /// → every `KeyRow`, oldest first.
    pub all: &'static str,
    /// `$1` name: revoked now.
    pub revoke: &'static str,
    /// `$1` id: used now.
    pub touch: &'static str,
    /// `$1` key id, `$2` key name, `$3` tenant, `$4` action, `$5` target, `$6` client,
    /// `$7` detail: an audit entry at now.
    pub insert_audit: &'static str,
    /// `$1` before (a sequence number, or `NULL`), `$2` limit → `AuditRow`s, newest first.
    pub audit: &'static str,
}

/// The outbox of webhooks. Milliseconds are since the epoch on the database's clock.
pub struct WebhookSql {
    /// `$1` study id, `$2` url, `$3` events (`,a,b,`), `$4` secret: the study's target.
    pub insert_target: &'static str,
    /// `$1` study id → `(url, events, secret)` of its target.
    pub target: &'static str,
    /// `$1` study id: a pending delivery, due now, of the event of the study's status
    /// (`running`: `study.progress` keyed by its pieces done; a final status: `study.<status>`)
    /// if its target names that event and no such event is stored yet.
    pub enqueue: &'static str,
    /// → `(id,)` of the pending delivery due first whose lease (if any) ran out, locked,
    /// passing over those another transaction holds.
    pub due: &'static str,
    /// `$1` owner, `$2` lease in milliseconds, `$3` id: one more attempt, leased.
    pub take: &'static str,
    /// `$1` id → a `DueRow`: the delivery with its target and the clock.
    pub claimed: &'static str,
    /// `$1` id, `$2` attempt, `$3` outcome, `$4` response code, `$5` latency ms, `$6` error,
    /// `$7` milliseconds until the next attempt (or `NULL`): the attempt logged at now,
    /// unless the delivery is gone with its study (as [`DerivedSql::save_modal`]).
    pub log_attempt: &'static str,
    /// `$1` status, `$2` milliseconds until the next attempt (or `NULL`), `$3` id, `$4`
    /// attempt, `$5` owner: the delivery settled and its lease ended, if the lease is still
    /// that attempt's.
    pub finish: &'static str,
    /// `$1` study id → `DeliveryRow`s, oldest first.
    pub list: &'static str,
    /// `$1` study id → `AttemptRow`s of its deliveries, by delivery and attempt.
    pub attempts: &'static str,
    /// `$1` study id, `$2` id: pending again, due now, its retry window starting now.
    pub redeliver: &'static str,
}
