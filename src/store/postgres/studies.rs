//! Submitting, reading, listing and cancelling studies on PostgreSQL.

use sqlx::postgres::{PgConnection, PgPool};
use uuid::Uuid;

use super::WORK_CHANNEL;
use crate::store::rows::{StudyRow, over_bound, parse_id, replay, sha256_hex, to_u64};
use crate::store::{
    CancelOutcome, ListQuery, NewStudy, StoreError, StoreResult, StudyRecord, StudyStatus,
    SubmitOutcome,
};

/// A timestamp column as stored by the SQLite backend: RFC 3339, UTC, milliseconds.
macro_rules! rfc3339 {
    ($column:literal) => {
        concat!(
            "to_char(",
            $column,
            " AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')"
        )
    };
}

/// `SELECT` of a study with its running-piece count; `$request` is `s.request` or
/// `NULL::text` (listings leave out the request, which can hold megabytes of measured track).
macro_rules! select_study {
    ($request:literal, $rest:literal) => {
        concat!(
            "SELECT s.id::text AS id, s.status, ",
            $request,
            " AS request, s.pieces_total::int8 AS pieces_total, \
             s.pieces_done::int8 AS pieces_done, \
             (SELECT COUNT(*) FROM pieces p WHERE p.study_id = s.id AND p.status = 'running') \
             AS pieces_running, s.cancel_requested, s.error, ",
            rfc3339!("s.created_at"),
            " AS created_at, ",
            rfc3339!("s.started_at"),
            " AS started_at, ",
            rfc3339!("s.finished_at"),
            " AS finished_at FROM studies s ",
            $rest
        )
    };
}

/// The advisory lock that serializes submissions on every node ("metrodyn" in ASCII): the
/// queue bound is a count, and two nodes counting at once would both admit.
const SUBMIT_LOCK: i64 = 0x6d65_7472_6f64_796e;

pub(super) async fn submit(pool: &PgPool, new: NewStudy) -> StoreResult<SubmitOutcome> {
    let hash = sha256_hex(&new.request_json);
    let mut tx = pool.begin().await?;
    sqlx::query("SELECT pg_advisory_xact_lock($1)")
        .bind(SUBMIT_LOCK)
        .execute(&mut *tx)
        .await?;
    if let Some(key) = &new.idempotency_key {
        let found: Option<(String, String)> =
            sqlx::query_as("SELECT id::text, request_hash FROM studies WHERE idempotency_key = $1")
                .bind(key)
                .fetch_optional(&mut *tx)
                .await?;
        if let Some((id, stored_hash)) = found {
            let id = parse_id(&id)?;
            return replay(id, &stored_hash, &hash, fetch_study(&mut tx, id).await?);
        }
    }
    if let Some(full) = over_bound(active_pieces(&mut tx).await?, &new) {
        return Ok(full);
    }
    let id = Uuid::now_v7();
    insert_study(&mut tx, id, &new, &hash).await?;
    // Delivered when the transaction commits, to every listening node.
    sqlx::query("SELECT pg_notify($1, '')")
        .bind(WORK_CHANNEL)
        .execute(&mut *tx)
        .await?;
    let record = fetch_study(&mut tx, id).await?;
    tx.commit().await?;
    record
        .map(SubmitOutcome::Created)
        .ok_or_else(|| StoreError::Corrupt(format!("study {id} not stored")))
}

async fn insert_study(
    conn: &mut PgConnection,
    id: Uuid,
    new: &NewStudy,
    hash: &str,
) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO studies (id, status, request, request_hash, idempotency_key, pieces_total, \
         created_at) VALUES ($1::uuid, 'queued', $2, $3, $4, $5, now())",
    )
    .bind(id.to_string())
    .bind(&new.request_json)
    .bind(hash)
    .bind(&new.idempotency_key)
    .bind(i64::from(new.pieces_total))
    .execute(&mut *conn)
    .await?;
    sqlx::query(
        "INSERT INTO pieces (study_id, idx, status) \
         SELECT $1::uuid, i, 'queued' FROM generate_series(0, $2 - 1) AS i",
    )
    .bind(id.to_string())
    .bind(i64::from(new.pieces_total))
    .execute(&mut *conn)
    .await?;
    Ok(())
}

pub(super) async fn study(pool: &PgPool, id: Uuid) -> StoreResult<Option<StudyRecord>> {
    let mut conn = pool.acquire().await?;
    fetch_study(&mut conn, id).await
}

/// The study without its request: its status and counts.
pub(super) async fn progress(pool: &PgPool, id: Uuid) -> StoreResult<Option<StudyRecord>> {
    let row: Option<StudyRow> =
        sqlx::query_as(select_study!("NULL::text", "WHERE s.id = $1::uuid"))
            .bind(id.to_string())
            .fetch_optional(pool)
            .await?;
    row.map(StudyRow::into_record).transpose()
}

pub(super) async fn list(pool: &PgPool, q: ListQuery) -> StoreResult<Vec<StudyRecord>> {
    let rows: Vec<StudyRow> = sqlx::query_as(select_study!(
        "NULL::text",
        "WHERE ($1::text IS NULL OR s.status = $1) AND ($2::uuid IS NULL OR s.id < $2::uuid) \
         ORDER BY s.id DESC LIMIT $3"
    ))
    .bind(q.status.map(StudyStatus::as_str))
    .bind(q.before.map(|id| id.to_string()))
    .bind(i64::from(q.limit))
    .fetch_all(pool)
    .await?;
    rows.into_iter().map(StudyRow::into_record).collect()
}

pub(super) async fn piece_results(pool: &PgPool, id: Uuid) -> StoreResult<Vec<String>> {
    let rows: Vec<(String,)> = sqlx::query_as(
        "SELECT result FROM pieces WHERE study_id = $1::uuid AND status = 'done' ORDER BY idx",
    )
    .bind(id.to_string())
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(r,)| r).collect())
}

pub(super) async fn cancel(pool: &PgPool, id: Uuid) -> StoreResult<CancelOutcome> {
    let mut tx = pool.begin().await?;
    // Lock the study, then its pieces in `idx` order: the order of every write path
    // (queue.rs), so that a claim, completion or failure on another node waits for this
    // cancel, or this for it, and never both for each other.
    sqlx::query("SELECT 1 FROM studies WHERE id = $1::uuid FOR UPDATE")
        .bind(id.to_string())
        .execute(&mut *tx)
        .await?;
    sqlx::query("SELECT 1 FROM pieces WHERE study_id = $1::uuid ORDER BY idx FOR UPDATE")
        .bind(id.to_string())
        .execute(&mut *tx)
        .await?;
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
    sqlx::query(
        "UPDATE studies SET status = 'cancelled', cancel_requested = TRUE, finished_at = now() \
         WHERE id = $1::uuid",
    )
    .bind(id.to_string())
    .execute(&mut *tx)
    .await?;
    // Running pieces too: their workers' next heartbeat fails and their results are refused,
    // so nothing computed after the cancel is stored.
    sqlx::query(
        "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, lease_expires = NULL \
         WHERE study_id = $1::uuid AND status IN ('queued', 'running')",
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

pub(super) async fn fetch_study(
    conn: &mut PgConnection,
    id: Uuid,
) -> StoreResult<Option<StudyRecord>> {
    let row: Option<StudyRow> = sqlx::query_as(select_study!("s.request", "WHERE s.id = $1::uuid"))
        .bind(id.to_string())
        .fetch_optional(&mut *conn)
        .await?;
    row.map(StudyRow::into_record).transpose()
}

/// Pieces (queued, running) of studies that are still live: the queue depth.
pub(super) async fn active_pieces(conn: &mut PgConnection) -> StoreResult<(u64, u64)> {
    let (queued, running): (i64, i64) = sqlx::query_as(
        "SELECT COUNT(*) FILTER (WHERE p.status = 'queued'), \
                COUNT(*) FILTER (WHERE p.status = 'running') \
         FROM pieces p JOIN studies s ON s.id = p.study_id \
         WHERE s.status IN ('queued', 'running') AND p.status IN ('queued', 'running')",
    )
    .fetch_one(&mut *conn)
    .await?;
    Ok((to_u64(queued), to_u64(running)))
}
