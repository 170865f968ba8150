//! [`Store`] on an embedded SQLite file.
//!
//! One writer connection (SQLite serializes writers anyway; queueing them in the pool instead
//! of in `busy_timeout` means no "database is locked" under load) and a small pool of
//! read-only connections, which WAL lets run beside the writer. Every multi-statement write
//! is a `BEGIN IMMEDIATE` transaction so that it takes the write lock before it reads what it
//! decides on. No transaction spans a simulation: workers claim, run, then save.
//!
//! Several processes may share one file (WAL and `BEGIN IMMEDIATE` serialize them): a claim
//! takes only queued pieces or expired leases, and start-up ends only the leases of
//! processes known dead, so a second process never takes over the work of a live one.
//! Processes on one file learn of new work by polling; PostgreSQL notifies.

use std::path::Path;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use futures::future::BoxFuture;
use futures::stream::BoxStream;
use sqlx::Connection;
use sqlx::sqlite::{
    SqliteConnectOptions, SqliteConnection, SqliteJournalMode, SqlitePool, SqlitePoolOptions,
    SqliteSynchronous,
};
use uuid::Uuid;

use super::bucket::Admission;
use super::rows::{
    CandidateRow, StudyRow, failure_json, gave_up, millis, over_bound, parse_id, parse_status,
    replay, sha256_hex, to_u64,
};
use super::{
    CancelOutcome, Claim, ClaimKey, Derived, DerivedPart, Failure, ListQuery, MAX_ATTEMPTS,
    NewStudy, Refusal, Stats, Store, StoreError, StoreFuture, StoreResult, StudyRecord,
    StudyStatus, SubmitOutcome,
};

/// The current time as stored (RFC 3339, UTC, milliseconds), computed by SQLite so that every
/// timestamp of one transaction comes from the same clock.
macro_rules! now_sql {
    () => {
        "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"
    };
}

/// `SELECT` of a study with its running-piece count; `$request` is `s.request` or `NULL`
/// (listings leave out the request, which can hold megabytes of measured track).
macro_rules! select_study {
    ($request:literal, $rest:literal) => {
        concat!(
            "SELECT s.id, s.tenant, s.status, ",
            $request,
            " AS request, s.pieces_total, s.pieces_done, \
             (SELECT COUNT(*) FROM pieces p WHERE p.study_id = s.id AND p.status = 'running') \
             AS pieces_running, s.cancel_requested, s.error, s.created_at, s.started_at, \
             s.finished_at FROM studies s ",
            $rest
        )
    };
}

// After the macros, which they use.
mod derived;
mod keys;
mod quota;

const BUSY_TIMEOUT: Duration = Duration::from_secs(10);
const READERS: u32 = 4;
/// Give-ups handled in one claim before it returns (each fails a whole study).
const CLAIM_ROUNDS: usize = 16;

#[derive(Clone, Debug)]
pub struct SqliteStore {
    writer: SqlitePool,
    reader: SqlitePool,
}

impl SqliteStore {
    /// Open (creating if missing) and migrate the database at `path`.
    pub async fn open(path: &Path) -> StoreResult<SqliteStore> {
        SqliteStore::open_with(SqliteConnectOptions::new().filename(path)).await
    }

    /// Open (creating if missing) and migrate the database that `options` name (a path or a
    /// `sqlite:` URL); the journal, busy timeout and foreign keys are always set here.
    pub async fn open_with(options: SqliteConnectOptions) -> StoreResult<SqliteStore> {
        let base = options.busy_timeout(BUSY_TIMEOUT).foreign_keys(true);
        let writer_options = base
            .clone()
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(SqliteSynchronous::Normal);
        let writer = SqlitePoolOptions::new()
            .max_connections(1)
            .connect_with(writer_options)
            .await?;
        migrate(&writer).await?;
        // Readers connect after the writer so that the file exists and is already in WAL.
        let reader = SqlitePoolOptions::new()
            .max_connections(READERS)
            .connect_with(base.read_only(true))
            .await?;
        Ok(SqliteStore { writer, reader })
    }

    /// Close both pools, checkpointing the WAL.
    pub async fn close(&self) {
        self.reader.close().await;
        self.writer.close().await;
    }

    /// Count a refused write of `key` (the update that would have saved it matched nothing).
    async fn refuse(&self, conn: &mut SqliteConnection, key: ClaimKey) -> StoreResult<bool> {
        let status: Option<(String,)> =
            sqlx::query_as("SELECT status FROM pieces WHERE study_id = ? AND idx = ?")
                .bind(key.study_id.to_string())
                .bind(key.index)
                .fetch_optional(&mut *conn)
                .await?;
        let reason = match status.as_ref().map(|(s,)| s.as_str()) {
            Some("cancelled") => Refusal::Cancelled,
            _ => Refusal::LeaseLost,
        };
        sqlx::query("UPDATE refused_writes SET count = count + 1 WHERE reason = ?")
            .bind(reason.as_str())
            .execute(&mut *conn)
            .await?;
        Ok(false)
    }

    async fn submit_impl(&self, new: NewStudy) -> StoreResult<SubmitOutcome> {
        let hash = sha256_hex(&new.request_json);
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        if let Some(key) = &new.idempotency_key {
            let found: Option<(String, String)> = sqlx::query_as(
                "SELECT id, request_hash FROM studies \
                 WHERE tenant = ? AND tenant_idempotency_key = ?",
            )
            .bind(&new.tenant)
            .bind(key)
            .fetch_optional(&mut *tx)
            .await?;
            if let Some((id, stored_hash)) = found {
                let id = parse_id(&id)?;
                return replay(id, &stored_hash, &hash, fetch_study(&mut tx, id).await?);
            }
        }
        let bucket = match &new.quota {
            Some(quota) => match quota::check(&mut tx, &new, quota).await? {
                Admission::Admitted(bucket) => Some(bucket),
                Admission::Refused(refused) => return Ok(refused),
            },
            None => None,
        };
        if let Some(full) = over_bound(active_pieces(&mut tx).await?, &new) {
            return Ok(full);
        }
        let id = Uuid::now_v7();
        insert_study(&mut tx, id, &new, &hash).await?;
        if let Some(bucket) = bucket {
            quota::save_bucket(&mut tx, &new.tenant, bucket).await?;
        }
        let record = fetch_study(&mut tx, id).await?;
        tx.commit().await?;
        record
            .map(SubmitOutcome::Created)
            .ok_or_else(|| StoreError::Corrupt(format!("study {id} not stored")))
    }

    async fn study_impl(&self, id: Uuid) -> StoreResult<Option<StudyRecord>> {
        let mut conn = self.reader.acquire().await?;
        fetch_study(&mut conn, id).await
    }

    async fn list_impl(&self, q: ListQuery) -> StoreResult<Vec<StudyRecord>> {
        let rows: Vec<StudyRow> = sqlx::query_as(select_study!(
            "NULL",
            "WHERE (?1 IS NULL OR s.status = ?1) AND (?2 IS NULL OR s.id < ?2) \
             AND (?4 IS NULL OR s.tenant = ?4) ORDER BY s.id DESC LIMIT ?3"
        ))
        .bind(q.status.map(StudyStatus::as_str))
        .bind(q.before.map(|id| id.to_string()))
        .bind(i64::from(q.limit))
        .bind(q.tenant)
        .fetch_all(&self.reader)
        .await?;
        rows.into_iter().map(StudyRow::into_record).collect()
    }

    async fn piece_results_impl(&self, id: Uuid) -> StoreResult<Vec<String>> {
        let rows: Vec<(String,)> = sqlx::query_as(
            "SELECT result FROM pieces WHERE study_id = ? AND status = 'done' ORDER BY idx",
        )
        .bind(id.to_string())
        .fetch_all(&self.reader)
        .await?;
        Ok(rows.into_iter().map(|(r,)| r).collect())
    }

    async fn cancel_impl(&self, id: Uuid) -> StoreResult<CancelOutcome> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        let Some(record) = fetch_study(&mut tx, id).await? else {
            return Ok(CancelOutcome::NotFound);
        };
        match record.status {
            StudyStatus::Succeeded | StudyStatus::Failed => {
                return Ok(CancelOutcome::AlreadyFinal(record));
            }
            StudyStatus::Cancelled => return Ok(CancelOutcome::Cancelled(record)),
            StudyStatus::Queued | StudyStatus::Running => {}
        }
        sqlx::query(concat!(
            "UPDATE studies SET status = 'cancelled', cancel_requested = 1, finished_at = ",
            now_sql!(),
            " WHERE id = ?"
        ))
        .bind(id.to_string())
        .execute(&mut *tx)
        .await?;
        // Running pieces too: their workers' next heartbeat fails and their results are
        // refused, so nothing computed after the cancel is stored.
        sqlx::query(
            "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, lease_expires = NULL \
             WHERE study_id = ? AND status IN ('queued', 'running')",
        )
        .bind(id.to_string())
        .execute(&mut *tx)
        .await?;
        let record = fetch_study(&mut tx, id).await?;
        tx.commit().await?;
        record
            .map(CancelOutcome::Cancelled)
            .ok_or_else(|| StoreError::Corrupt(format!("study {id} vanished")))
    }

    async fn claim_impl(&self, owner: &str, lease: Duration) -> StoreResult<Option<Claim>> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        for _ in 0..CLAIM_ROUNDS {
            let Some(row) = next_candidate(&mut tx).await? else {
                break;
            };
            let key = row.key()?;
            if key.attempt >= MAX_ATTEMPTS {
                give_up(&mut tx, key).await?;
                continue;
            }
            let key = take_lease(&mut tx, key, owner, lease).await?;
            tx.commit().await?;
            return Ok(Some(Claim {
                key,
                request_json: row.request,
            }));
        }
        tx.commit().await?;
        Ok(None)
    }

    async fn heartbeat_impl(&self, key: ClaimKey, lease: Duration) -> StoreResult<bool> {
        let done = sqlx::query(
            "UPDATE pieces SET lease_expires = ? \
             WHERE study_id = ? AND idx = ? AND attempt = ? AND status = 'running'",
        )
        .bind(now_ms() + millis(lease))
        .bind(key.study_id.to_string())
        .bind(key.index)
        .bind(key.attempt)
        .execute(&self.writer)
        .await?;
        Ok(done.rows_affected() == 1)
    }

    async fn complete_impl(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreResult<bool> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        let saved = sqlx::query(concat!(
            "UPDATE pieces SET status = 'done', result = ?, sim_seconds = ?, lease_owner = NULL, \
             lease_expires = NULL, finished_at = ",
            now_sql!(),
            " WHERE study_id = ? AND idx = ? AND attempt = ? AND status = 'running'"
        ))
        .bind(result_json)
        .bind(sim_seconds)
        .bind(key.study_id.to_string())
        .bind(key.index)
        .bind(key.attempt)
        .execute(&mut *tx)
        .await?;
        if saved.rows_affected() != 1 {
            let refused = self.refuse(&mut tx, key).await?;
            tx.commit().await?;
            return Ok(refused);
        }
        // A cancelled study keeps the pieces that were already running, but stays cancelled.
        sqlx::query(concat!(
            "UPDATE studies SET pieces_done = pieces_done + 1, \
             status = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                      THEN 'succeeded' ELSE status END, \
             finished_at = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                           THEN ",
            now_sql!(),
            " ELSE finished_at END WHERE id = ?"
        ))
        .bind(key.study_id.to_string())
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(true)
    }

    async fn fail_impl(&self, key: ClaimKey, failure: Failure) -> StoreResult<bool> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        let mut failed = fail_in(&mut tx, key, &failure).await?;
        if !failed {
            failed = self.refuse(&mut tx, key).await?;
        }
        tx.commit().await?;
        Ok(failed)
    }

    async fn lease_owners_impl(&self) -> StoreResult<Vec<String>> {
        let rows: Vec<(String,)> = sqlx::query_as(
            "SELECT DISTINCT lease_owner FROM pieces \
             WHERE status = 'running' AND lease_owner IS NOT NULL",
        )
        .fetch_all(&self.reader)
        .await?;
        Ok(rows.into_iter().map(|(owner,)| owner).collect())
    }

    async fn expire_leases_of_impl(&self, owners: &[String]) -> StoreResult<u64> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        // Pieces of studies that ended while they ran will never be saved: retire them.
        sqlx::query(
            "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, lease_expires = NULL \
             WHERE status = 'running' AND study_id IN \
             (SELECT id FROM studies WHERE status IN ('succeeded', 'failed', 'cancelled'))",
        )
        .execute(&mut *tx)
        .await?;
        let mut expired = 0;
        for owner in owners {
            let done = sqlx::query(
                "UPDATE pieces SET lease_expires = 0 WHERE status = 'running' AND lease_owner = ?",
            )
            .bind(owner)
            .execute(&mut *tx)
            .await?;
            expired += done.rows_affected();
        }
        tx.commit().await?;
        Ok(expired)
    }

    async fn stats_impl(&self) -> StoreResult<Stats> {
        let mut conn = self.reader.acquire().await?;
        let rows: Vec<(String, i64)> =
            sqlx::query_as("SELECT status, COUNT(*) FROM studies GROUP BY status")
                .fetch_all(&mut *conn)
                .await?;
        let studies_by_status = rows
            .into_iter()
            .map(|(s, n)| Ok((parse_status(&s)?, to_u64(n))))
            .collect::<StoreResult<_>>()?;
        let refused: Vec<(String, i64)> =
            sqlx::query_as("SELECT reason, count FROM refused_writes ORDER BY reason")
                .fetch_all(&mut *conn)
                .await?;
        let (pieces_queued, pieces_running) = active_pieces(&mut conn).await?;
        let (simulation_seconds,): (f64,) = sqlx::query_as(
            "SELECT CAST(COALESCE(SUM(sim_seconds), 0) AS REAL) FROM pieces WHERE status = 'done'",
        )
        .fetch_one(&mut *conn)
        .await?;
        Ok(Stats {
            studies_by_status,
            pieces_queued,
            pieces_running,
            simulation_seconds,
            refused_writes: super::rows::refusals(refused),
        })
    }

    async fn ping_impl(&self) -> StoreResult<()> {
        sqlx::query("SELECT 1").execute(&self.reader).await?;
        sqlx::query("SELECT 1").execute(&self.writer).await?;
        Ok(())
    }
}

impl Store for SqliteStore {
    fn submit(&self, new: NewStudy) -> StoreFuture<'_, SubmitOutcome> {
        Box::pin(self.submit_impl(new))
    }
    fn progress(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(self.progress_impl(id))
    }
    fn derived(&self, id: Uuid, part: DerivedPart) -> StoreFuture<'_, Option<String>> {
        Box::pin(self.derived_impl(id, part))
    }
    fn save_modal(&self, id: Uuid, modal_json: String) -> StoreFuture<'_, ()> {
        Box::pin(self.save_modal_impl(id, modal_json))
    }
    fn save_derived(&self, id: Uuid, figures: Derived) -> StoreFuture<'_, ()> {
        Box::pin(self.save_derived_impl(id, figures))
    }
    fn study(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(self.study_impl(id))
    }
    fn list(&self, query: ListQuery) -> StoreFuture<'_, Vec<StudyRecord>> {
        Box::pin(self.list_impl(query))
    }
    fn piece_results(&self, id: Uuid) -> StoreFuture<'_, Vec<String>> {
        Box::pin(self.piece_results_impl(id))
    }
    fn cancel(&self, id: Uuid) -> StoreFuture<'_, CancelOutcome> {
        Box::pin(self.cancel_impl(id))
    }
    fn claim<'a>(&'a self, owner: &'a str, lease: Duration) -> StoreFuture<'a, Option<Claim>> {
        Box::pin(self.claim_impl(owner, lease))
    }
    fn heartbeat(&self, key: ClaimKey, lease: Duration) -> StoreFuture<'_, bool> {
        Box::pin(self.heartbeat_impl(key, lease))
    }
    fn complete(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreFuture<'_, bool> {
        Box::pin(self.complete_impl(key, result_json, sim_seconds))
    }
    fn fail(&self, key: ClaimKey, failure: Failure) -> StoreFuture<'_, bool> {
        Box::pin(self.fail_impl(key, failure))
    }
    fn lease_owners(&self) -> StoreFuture<'_, Vec<String>> {
        Box::pin(self.lease_owners_impl())
    }
    fn expire_leases_of<'a>(&'a self, owners: &'a [String]) -> StoreFuture<'a, u64> {
        Box::pin(self.expire_leases_of_impl(owners))
    }
    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>> {
        Box::pin(async { Ok(None) })
    }
    fn stats(&self) -> StoreFuture<'_, Stats> {
        Box::pin(self.stats_impl())
    }
    fn ping(&self) -> StoreFuture<'_, ()> {
        Box::pin(self.ping_impl())
    }
    fn close(&self) -> BoxFuture<'_, ()> {
        Box::pin(SqliteStore::close(self))
    }
}

/// Run the migrations inside one `BEGIN IMMEDIATE` transaction. sqlx's migrator takes no
/// lock on SQLite, so two processes starting at once on a new file would both try to create
/// the tables; under the write lock the second waits (busy timeout), then finds them applied.
/// The migrator's own per-migration transactions become savepoints inside this one.
async fn migrate(writer: &SqlitePool) -> StoreResult<()> {
    let mut conn = writer.acquire().await?;
    let mut tx = conn.begin_with("BEGIN IMMEDIATE").await?;
    super::migrations::sqlite().run(&mut *tx).await?;
    tx.commit().await?;
    Ok(())
}

async fn insert_study(
    conn: &mut SqliteConnection,
    id: Uuid,
    new: &NewStudy,
    hash: &str,
) -> StoreResult<()> {
    sqlx::query(concat!(
        "INSERT INTO studies (id, tenant, status, request, request_hash, \
         tenant_idempotency_key, pieces_total, created_at) VALUES (?, ?, 'queued', ?, ?, ?, ?, ",
        now_sql!(),
        ")"
    ))
    .bind(id.to_string())
    .bind(&new.tenant)
    .bind(&new.request_json)
    .bind(hash)
    .bind(&new.idempotency_key)
    .bind(new.pieces_total)
    .execute(&mut *conn)
    .await?;
    sqlx::query(
        "WITH RECURSIVE seq(i) AS (SELECT 0 UNION ALL SELECT i + 1 FROM seq WHERE i + 1 < ?1) \
         INSERT INTO pieces (study_id, idx, status) SELECT ?2, i, 'queued' FROM seq",
    )
    .bind(new.pieces_total)
    .bind(id.to_string())
    .execute(&mut *conn)
    .await?;
    Ok(())
}

async fn fetch_study(conn: &mut SqliteConnection, id: Uuid) -> StoreResult<Option<StudyRecord>> {
    let row: Option<StudyRow> = sqlx::query_as(select_study!("s.request", "WHERE s.id = ?"))
        .bind(id.to_string())
        .fetch_optional(&mut *conn)
        .await?;
    row.map(StudyRow::into_record).transpose()
}

/// Pieces (queued, running) of studies that are still live: the queue depth.
async fn active_pieces(conn: &mut SqliteConnection) -> StoreResult<(u64, u64)> {
    let (queued, running): (i64, i64) = sqlx::query_as(
        "SELECT COALESCE(SUM(p.status = 'queued'), 0), COALESCE(SUM(p.status = 'running'), 0) \
         FROM pieces p JOIN studies s ON s.id = p.study_id \
         WHERE s.status IN ('queued', 'running') AND p.status IN ('queued', 'running')",
    )
    .fetch_one(&mut *conn)
    .await?;
    Ok((queued as u64, running as u64))
}

/// The next piece to run: a queued piece, or one whose worker's lease ran out, of the
/// tenant served least recently, and of its live studies the one served least recently (so
/// tenants share the workers in turn, whatever the size of their studies, and so do the
/// studies of one tenant).
async fn next_candidate(conn: &mut SqliteConnection) -> StoreResult<Option<CandidateRow>> {
    let row = sqlx::query_as(
        "SELECT p.study_id, p.idx, p.attempt, s.request \
         FROM pieces p JOIN studies s ON s.id = p.study_id \
         LEFT JOIN tenant_turns t ON t.tenant = s.tenant \
         WHERE s.status IN ('queued', 'running') \
           AND (p.status = 'queued' OR (p.status = 'running' AND p.lease_expires < ?)) \
         ORDER BY COALESCE(t.last_served, 0), s.last_served, s.id, p.idx LIMIT 1",
    )
    .bind(now_ms())
    .fetch_optional(&mut *conn)
    .await?;
    Ok(row)
}

async fn take_lease(
    conn: &mut SqliteConnection,
    key: ClaimKey,
    owner: &str,
    lease: Duration,
) -> StoreResult<ClaimKey> {
    let attempt = key.attempt + 1;
    sqlx::query(
        "UPDATE pieces SET status = 'running', attempt = ?, lease_owner = ?, lease_expires = ? \
         WHERE study_id = ? AND idx = ?",
    )
    .bind(attempt)
    .bind(owner)
    .bind(now_ms() + millis(lease))
    .bind(key.study_id.to_string())
    .bind(key.index)
    .execute(&mut *conn)
    .await?;
    sqlx::query(concat!(
        "UPDATE studies SET status = 'running', started_at = COALESCE(started_at, ",
        now_sql!(),
        "), last_served = (SELECT MAX(last_served) + 1 FROM studies) WHERE id = ?"
    ))
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    // Turns are numbered from the studies' counter, which only grows.
    sqlx::query(
        "INSERT INTO tenant_turns (tenant, last_served) \
         SELECT tenant, last_served FROM studies WHERE id = ?1 \
         ON CONFLICT (tenant) DO UPDATE SET last_served = excluded.last_served",
    )
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    Ok(ClaimKey { attempt, ..key })
}

/// A piece whose every attempt died with its process: fail the study rather than retry forever.
async fn give_up(conn: &mut SqliteConnection, key: ClaimKey) -> StoreResult<()> {
    fail_in(conn, key, &gave_up(key)).await?;
    Ok(())
}

async fn fail_in(
    conn: &mut SqliteConnection,
    key: ClaimKey,
    failure: &Failure,
) -> StoreResult<bool> {
    let failed = sqlx::query(concat!(
        "UPDATE pieces SET status = 'failed', lease_owner = NULL, lease_expires = NULL, \
         finished_at = ",
        now_sql!(),
        " WHERE study_id = ? AND idx = ? AND attempt = ? AND status = 'running'"
    ))
    .bind(key.study_id.to_string())
    .bind(key.index)
    .bind(key.attempt)
    .execute(&mut *conn)
    .await?;
    if failed.rows_affected() != 1 {
        return Ok(false);
    }
    let error = failure_json(failure)?;
    sqlx::query(concat!(
        "UPDATE studies SET status = 'failed', error = ?, finished_at = ",
        now_sql!(),
        " WHERE id = ? AND status IN ('queued', 'running')"
    ))
    .bind(error)
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    drop_queued_pieces(conn, key.study_id).await?;
    Ok(true)
}

async fn drop_queued_pieces(conn: &mut SqliteConnection, id: Uuid) -> StoreResult<()> {
    sqlx::query("UPDATE pieces SET status = 'cancelled' WHERE study_id = ? AND status = 'queued'")
        .bind(id.to_string())
        .execute(&mut *conn)
        .await?;
    Ok(())
}

fn now_ms() -> i64 {
    let since = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    millis(since)
}
