//! The queue on PostgreSQL: claims, heartbeats and fenced writes of pieces.
//!
//! Every statement that touches a running piece names its attempt and requires
//! `status = 'running'`: a worker whose lease was taken over, or whose study was cancelled,
//! matches nothing, and its refusal is counted.
//!
//! Lock order: every transaction that writes a study and its pieces locks the study row
//! first, then the piece rows (several in `idx` order). Claims, completions, failures and
//! cancels of one study run at the same moment on different nodes; if one of them took a
//! piece before its study while another held the study and waited for that piece, PostgreSQL
//! would abort one as a deadlock.

use std::time::Duration;

use sqlx::postgres::{PgConnection, PgPool};

use crate::store::rows::{CandidateRow, failure_json, gave_up, millis};
use crate::store::{Claim, ClaimKey, Failure, MAX_ATTEMPTS, Refusal, StoreResult};

/// Transactions of one claim before it returns empty-handed: each gives a piece up (failing
/// its study) or finds that another node took the study's last claimable piece meanwhile.
const CLAIM_ROUNDS: usize = 16;

/// The lease's end: now on the database's clock plus `$n` milliseconds.
macro_rules! lease_end {
    ($n:literal) => {
        concat!(
            "clock_timestamp() + $",
            $n,
            "::float8 * interval '1 millisecond'"
        )
    };
}

pub(super) async fn claim(
    pool: &PgPool,
    owner: &str,
    lease: Duration,
) -> StoreResult<Option<Claim>> {
    for _ in 0..CLAIM_ROUNDS {
        match claim_round(pool, owner, lease).await? {
            Round::Claimed(claim) => return Ok(Some(claim)),
            Round::Empty => return Ok(None),
            Round::Again => {}
        }
    }
    Ok(None)
}

/// What one transaction of a claim found.
enum Round {
    Claimed(Claim),
    /// Nothing is claimable.
    Empty,
    /// A piece was given up, or the study's last claimable piece went to another node
    /// meanwhile: look again.
    Again,
}

/// Pick the study to serve, lock it, then lock one of its claimable pieces.
async fn claim_round(pool: &PgPool, owner: &str, lease: Duration) -> StoreResult<Round> {
    let mut tx = pool.begin().await?;
    let Some(study_id) = next_study(&mut tx).await? else {
        return Ok(Round::Empty);
    };
    let Some(row) = lock_candidate(&mut tx, &study_id).await? else {
        return Ok(Round::Again);
    };
    let key = row.key()?;
    if key.attempt >= MAX_ATTEMPTS {
        fail_in(&mut tx, key, &gave_up(key)).await?;
        tx.commit().await?;
        return Ok(Round::Again);
    }
    let key = take_lease(&mut tx, key, owner, lease).await?;
    tx.commit().await?;
    Ok(Round::Claimed(Claim {
        key,
        request_json: row.request,
    }))
}

/// The live study served least recently that has a piece to run: a queued piece, or one
/// whose worker's lease ran out. Read without a lock; [`lock_candidate`] checks it again.
async fn next_study(conn: &mut PgConnection) -> StoreResult<Option<String>> {
    let row: Option<(String,)> = sqlx::query_as(
        "SELECT s.id::text FROM studies s \
         WHERE s.status IN ('queued', 'running') AND EXISTS \
           (SELECT 1 FROM pieces p WHERE p.study_id = s.id \
              AND (p.status = 'queued' \
                   OR (p.status = 'running' AND p.lease_expires < clock_timestamp()))) \
         ORDER BY s.last_served, s.id LIMIT 1",
    )
    .fetch_optional(&mut *conn)
    .await?;
    Ok(row.map(|(id,)| id))
}

/// Lock the study (claims of one study take turns, as its completions do), then its first
/// claimable piece if it is still live. `SKIP LOCKED` passes over a piece that another
/// transaction holds (a heartbeat, a take-over at start-up) instead of waiting for it.
async fn lock_candidate(
    conn: &mut PgConnection,
    study_id: &str,
) -> StoreResult<Option<CandidateRow>> {
    let live: Option<(String,)> = sqlx::query_as(
        "SELECT status FROM studies WHERE id = $1::uuid AND status IN ('queued', 'running') \
         FOR UPDATE",
    )
    .bind(study_id)
    .fetch_optional(&mut *conn)
    .await?;
    if live.is_none() {
        return Ok(None);
    }
    let row = sqlx::query_as(
        "SELECT p.study_id::text AS study_id, p.idx::int8 AS idx, p.attempt::int8 AS attempt, \
                s.request \
         FROM pieces p JOIN studies s ON s.id = p.study_id \
         WHERE p.study_id = $1::uuid \
           AND (p.status = 'queued' \
                OR (p.status = 'running' AND p.lease_expires < clock_timestamp())) \
         ORDER BY p.idx LIMIT 1 \
         FOR UPDATE OF p SKIP LOCKED",
    )
    .bind(study_id)
    .fetch_optional(&mut *conn)
    .await?;
    Ok(row)
}

async fn take_lease(
    conn: &mut PgConnection,
    key: ClaimKey,
    owner: &str,
    lease: Duration,
) -> StoreResult<ClaimKey> {
    let attempt = key.attempt + 1;
    sqlx::query(concat!(
        "UPDATE pieces SET status = 'running', attempt = $1, lease_owner = $2, lease_expires = ",
        lease_end!("3"),
        " WHERE study_id = $4::uuid AND idx = $5"
    ))
    .bind(i64::from(attempt))
    .bind(owner)
    .bind(millis(lease) as f64)
    .bind(key.study_id.to_string())
    .bind(i64::from(key.index))
    .execute(&mut *conn)
    .await?;
    // `served_order` instead of MAX + 1: claims on several nodes run at once.
    sqlx::query(
        "UPDATE studies SET status = CASE WHEN status = 'queued' THEN 'running' ELSE status END, \
         started_at = COALESCE(started_at, now()), last_served = nextval('served_order') \
         WHERE id = $1::uuid",
    )
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    Ok(ClaimKey { attempt, ..key })
}

pub(super) async fn heartbeat(pool: &PgPool, key: ClaimKey, lease: Duration) -> StoreResult<bool> {
    let done = sqlx::query(concat!(
        "UPDATE pieces SET lease_expires = ",
        lease_end!("1"),
        " WHERE study_id = $2::uuid AND idx = $3 AND attempt = $4 AND status = 'running'"
    ))
    .bind(millis(lease) as f64)
    .bind(key.study_id.to_string())
    .bind(i64::from(key.index))
    .bind(i64::from(key.attempt))
    .execute(pool)
    .await?;
    Ok(done.rows_affected() == 1)
}

pub(super) async fn complete(
    pool: &PgPool,
    key: ClaimKey,
    result_json: String,
    sim_seconds: f64,
) -> StoreResult<bool> {
    let mut tx = pool.begin().await?;
    lock_study(&mut tx, key).await?;
    let saved = sqlx::query(
        "UPDATE pieces SET status = 'done', result = $1, sim_seconds = $2, lease_owner = NULL, \
         lease_expires = NULL, finished_at = now() \
         WHERE study_id = $3::uuid AND idx = $4 AND attempt = $5 AND status = 'running'",
    )
    .bind(result_json)
    .bind(sim_seconds)
    .bind(key.study_id.to_string())
    .bind(i64::from(key.index))
    .bind(i64::from(key.attempt))
    .execute(&mut *tx)
    .await?;
    if saved.rows_affected() != 1 {
        refuse(&mut tx, key).await?;
        tx.commit().await?;
        return Ok(false);
    }
    // The study's row lock makes concurrent completions of one study (on several nodes)
    // count in turn: each sees the count the previous one left.
    sqlx::query(
        "UPDATE studies SET pieces_done = pieces_done + 1, \
         status = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                  THEN 'succeeded' ELSE status END, \
         finished_at = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                       THEN now() ELSE finished_at END \
         WHERE id = $1::uuid",
    )
    .bind(key.study_id.to_string())
    .execute(&mut *tx)
    .await?;
    tx.commit().await?;
    Ok(true)
}

pub(super) async fn fail(pool: &PgPool, key: ClaimKey, failure: Failure) -> StoreResult<bool> {
    let mut tx = pool.begin().await?;
    let failed = fail_in(&mut tx, key, &failure).await?;
    if !failed {
        refuse(&mut tx, key).await?;
    }
    tx.commit().await?;
    Ok(failed)
}

async fn fail_in(conn: &mut PgConnection, key: ClaimKey, failure: &Failure) -> StoreResult<bool> {
    lock_study(conn, key).await?;
    let failed = sqlx::query(
        "UPDATE pieces SET status = 'failed', lease_owner = NULL, lease_expires = NULL, \
         finished_at = now() \
         WHERE study_id = $1::uuid AND idx = $2 AND attempt = $3 AND status = 'running'",
    )
    .bind(key.study_id.to_string())
    .bind(i64::from(key.index))
    .bind(i64::from(key.attempt))
    .execute(&mut *conn)
    .await?;
    if failed.rows_affected() != 1 {
        return Ok(false);
    }
    sqlx::query(
        "UPDATE studies SET status = 'failed', error = $1, finished_at = now() \
         WHERE id = $2::uuid AND status IN ('queued', 'running')",
    )
    .bind(failure_json(failure)?)
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    sqlx::query(
        "UPDATE pieces SET status = 'cancelled' WHERE study_id = $1::uuid AND status = 'queued'",
    )
    .bind(key.study_id.to_string())
    .execute(&mut *conn)
    .await?;
    Ok(true)
}

/// Lock the study of `key`, before any of its pieces (the lock order above).
async fn lock_study(conn: &mut PgConnection, key: ClaimKey) -> StoreResult<()> {
    sqlx::query("SELECT 1 FROM studies WHERE id = $1::uuid FOR UPDATE")
        .bind(key.study_id.to_string())
        .execute(&mut *conn)
        .await?;
    Ok(())
}

/// Count a refused write of `key`, by why it was refused.
async fn refuse(conn: &mut PgConnection, key: ClaimKey) -> StoreResult<()> {
    let status: Option<(String,)> =
        sqlx::query_as("SELECT status FROM pieces WHERE study_id = $1::uuid AND idx = $2")
            .bind(key.study_id.to_string())
            .bind(i64::from(key.index))
            .fetch_optional(&mut *conn)
            .await?;
    let reason = match status.as_ref().map(|(s,)| s.as_str()) {
        Some("cancelled") => Refusal::Cancelled,
        _ => Refusal::LeaseLost,
    };
    sqlx::query("UPDATE refused_writes SET count = count + 1 WHERE reason = $1")
        .bind(reason.as_str())
        .execute(&mut *conn)
        .await?;
    Ok(())
}

pub(super) async fn lease_owners(pool: &PgPool) -> StoreResult<Vec<String>> {
    let rows: Vec<(String,)> = sqlx::query_as(
        "SELECT DISTINCT lease_owner FROM pieces \
         WHERE status = 'running' AND lease_owner IS NOT NULL",
    )
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(|(owner,)| owner).collect())
}

pub(super) async fn expire_leases_of(pool: &PgPool, owners: &[String]) -> StoreResult<u64> {
    let mut tx = pool.begin().await?;
    // Pieces of studies that ended while they ran will never be saved: retire them.
    sqlx::query(
        "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, lease_expires = NULL \
         WHERE status = 'running' AND study_id IN \
         (SELECT id FROM studies WHERE status IN ('succeeded', 'failed', 'cancelled'))",
    )
    .execute(&mut *tx)
    .await?;
    // The pieces are locked in (study, idx) order, the order a cancel locks them in.
    let expired = sqlx::query(
        "UPDATE pieces SET lease_expires = '-infinity' WHERE (study_id, idx) IN \
         (SELECT study_id, idx FROM pieces WHERE status = 'running' AND lease_owner = ANY($1) \
          ORDER BY study_id, idx FOR UPDATE)",
    )
    .bind(owners)
    .execute(&mut *tx)
    .await?;
    tx.commit().await?;
    Ok(expired.rows_affected())
}
