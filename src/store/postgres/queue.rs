//! The queue on PostgreSQL: claims, heartbeats and fenced writes of pieces.
//!
//! Every statement that touches a running piece names its attempt and requires
//! `status = 'running'`: a worker whose lease was taken over, or whose study was cancelled,
//! matches nothing, and its refusal is counted.

use std::time::Duration;

use sqlx::postgres::{PgConnection, PgPool};

use crate::store::rows::{CandidateRow, failure_json, gave_up, millis};
use crate::store::{Claim, ClaimKey, Failure, MAX_ATTEMPTS, Refusal, StoreResult};

/// Give-ups handled in one claim before it returns (each fails a whole study).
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
    let mut tx = pool.begin().await?;
    for _ in 0..CLAIM_ROUNDS {
        let Some(row) = next_candidate(&mut tx).await? else {
            break;
        };
        let key = row.key()?;
        if key.attempt >= MAX_ATTEMPTS {
            fail_in(&mut tx, key, &gave_up(key)).await?;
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

/// The next piece to run: a queued piece, or one whose worker's lease ran out, of the
/// tenant served least recently, and of its live studies the one served least recently (so
/// tenants share the workers in turn, whatever the size of their studies). `SKIP LOCKED` passes over the pieces that claims on other
/// nodes are taking at this moment, so concurrent claims neither wait nor collide.
async fn next_candidate(conn: &mut PgConnection) -> StoreResult<Option<CandidateRow>> {
    let row = sqlx::query_as(
        "SELECT p.study_id::text AS study_id, p.idx::int8 AS idx, p.attempt::int8 AS attempt, \
                s.request \
         FROM pieces p JOIN studies s ON s.id = p.study_id \
         LEFT JOIN tenant_turns t ON t.tenant = s.tenant \
         WHERE s.status IN ('queued', 'running') \
           AND (p.status = 'queued' \
                OR (p.status = 'running' AND p.lease_expires < clock_timestamp())) \
         ORDER BY COALESCE(t.last_served, 0), s.last_served, s.id, p.idx LIMIT 1 \
         FOR UPDATE OF p SKIP LOCKED",
    )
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
    // The tenant's turn is its study's; GREATEST, since claims on other nodes of the same
    // tenant commit in any order.
    sqlx::query(
        "INSERT INTO tenant_turns (tenant, last_served) \
         SELECT tenant, last_served FROM studies WHERE id = $1::uuid \
         ON CONFLICT (tenant) DO UPDATE \
         SET last_served = GREATEST(tenant_turns.last_served, excluded.last_served)",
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
    // The row lock makes concurrent completions of one study (on several nodes) count in
    // turn: each sees the count the previous one left.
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
    let expired = sqlx::query(
        "UPDATE pieces SET lease_expires = '-infinity' \
         WHERE status = 'running' AND lease_owner = ANY($1)",
    )
    .bind(owners)
    .execute(&mut *tx)
    .await?;
    tx.commit().await?;
    Ok(expired.rows_affected())
}
