//! The queue: claims, heartbeats and the fenced writes of pieces, and the counts of
//! `/metrics`.
//!
//! Every statement that touches a running piece names its attempt and requires
//! `status = 'running'`: a worker whose lease was taken over, or whose study was cancelled,
//! matches nothing, and its refusal is counted. Every transaction that writes a study and its
//! pieces locks the study first ([`super::Sql::lock_study`]).

use std::time::Duration;

use uuid::Uuid;

use super::conn::{Conn, args};
use super::studies::active_pieces;
use super::webhooks::enqueue_event;
use super::{Backend, Connection, SqlStore};
use crate::store::rows::{
    CandidateRow, failure_json, gave_up, millis, parse_status, refusals, to_u64,
};
use crate::store::{
    Claim, ClaimKey, Completion, Failure, MAX_ATTEMPTS, Refusal, Stats, StoreResult,
};

/// Transactions of one claim before it returns empty-handed: each gives a piece up (failing
/// its study) or finds that another node took the study's last claimable piece meanwhile.
const CLAIM_ROUNDS: usize = 16;

// Statements that read the same on both backends.
const COUNT_REFUSAL: &str = "UPDATE refused_writes SET count = count + 1 WHERE reason = $1";
const LEASE_OWNERS: &str = "SELECT DISTINCT lease_owner FROM pieces \
                            WHERE status = 'running' AND lease_owner IS NOT NULL";
/// Pieces of studies that ended while they ran will never be saved: retire them.
const RETIRE_ENDED: &str = "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, \
                            lease_expires = NULL WHERE status = 'running' AND study_id IN \
                            (SELECT id FROM studies \
                             WHERE status IN ('succeeded', 'failed', 'cancelled'))";
const STUDIES_BY_STATUS: &str = "SELECT status, COUNT(*) FROM studies GROUP BY status";
const REFUSALS: &str = "SELECT reason, count FROM refused_writes ORDER BY reason";

/// What one transaction of a claim found.
enum Round {
    Claimed(Claim),
    /// Nothing is claimable.
    Empty,
    /// A piece was given up, or the study's last claimable piece went to another node
    /// meanwhile: look again.
    Again,
}

impl<B: Backend> SqlStore<B> {
    /// Claim the next piece: of the tenant served least recently, its study served least
    /// recently (so tenants share the workers in turn whatever the size of their studies,
    /// and so do the studies of one tenant).
    pub(super) async fn claim_impl(
        &self,
        owner: &str,
        lease: Duration,
    ) -> StoreResult<Option<Claim>> {
        for _ in 0..CLAIM_ROUNDS {
            match self.claim_round(owner, lease).await? {
                Round::Claimed(claim) => return Ok(Some(claim)),
                Round::Empty => return Ok(None),
                Round::Again => {}
            }
        }
        Ok(None)
    }

    /// Pick the study to serve, lock it, then lock one of its claimable pieces.
    async fn claim_round(&self, owner: &str, lease: Duration) -> StoreResult<Round> {
        let sql = &B::SQL.queue;
        let mut tx = self.begin_write().await?;
        let Some((study_id,)) = tx.fetch_optional::<(String,)>(sql.next_study, &[]).await? else {
            return Ok(Round::Empty);
        };
        let live: Option<(String,)> = tx.fetch_optional(sql.live_study, args![&study_id]).await?;
        if live.is_none() {
            return Ok(Round::Again);
        }
        let candidate: Option<CandidateRow> =
            tx.fetch_optional(sql.candidate, args![&study_id]).await?;
        let Some(row) = candidate else {
            return Ok(Round::Again);
        };
        let key = row.key()?;
        if key.attempt >= MAX_ATTEMPTS {
            // Every attempt died with its process: fail the study rather than retry forever.
            fail_in::<B>(&mut tx, key, &gave_up(key)).await?;
            tx.commit().await?;
            return Ok(Round::Again);
        }
        let key = take_lease::<B>(&mut tx, key, owner, lease).await?;
        tx.commit().await?;
        Ok(Round::Claimed(Claim {
            key,
            request_json: row.request,
        }))
    }

    pub(super) async fn heartbeat_impl(&self, key: ClaimKey, lease: Duration) -> StoreResult<bool> {
        let mut conn = self.writer.acquire().await?;
        let lease = args![lease_ms(lease), key.study_id, key.index, key.attempt];
        let done = conn.execute(B::SQL.queue.heartbeat, lease).await?;
        Ok(done == 1)
    }

    pub(super) async fn complete_impl(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreResult<Completion> {
        let sql = &B::SQL.queue;
        let mut tx = self.begin_write().await?;
        lock_study::<B>(&mut tx, key.study_id).await?;
        let piece = args![
            &result_json,
            sim_seconds,
            key.study_id,
            key.index,
            key.attempt
        ];
        if tx.execute(sql.complete_piece, piece).await? != 1 {
            let refused = refuse::<B>(&mut tx, key, "done").await?;
            tx.commit().await?;
            return Ok(match refused {
                true => Completion::Refused,
                false => Completion::Saved { ended: true },
            });
        }
        // Under the study's lock, concurrent completions of one study count in turn, so only
        // the one that ends it reads a final status. A cancelled study keeps the pieces that
        // were already running, but stays cancelled.
        let (status,): (String,) = tx.fetch_one(sql.count_done, args![key.study_id]).await?;
        // Its end, or a piece done: written with the change it announces.
        enqueue_event::<B>(&mut tx, key.study_id).await?;
        tx.commit().await?;
        Ok(Completion::Saved {
            ended: parse_status(&status)?.is_final(),
        })
    }

    pub(super) async fn fail_impl(&self, key: ClaimKey, failure: Failure) -> StoreResult<bool> {
        let mut tx = self.begin_write().await?;
        let failed = fail_in::<B>(&mut tx, key, &failure).await?
            || !refuse::<B>(&mut tx, key, "failed").await?;
        tx.commit().await?;
        Ok(failed)
    }

    pub(super) async fn lease_owners_impl(&self) -> StoreResult<Vec<String>> {
        let mut conn = self.reader.acquire().await?;
        let rows: Vec<(String,)> = conn.fetch_all(LEASE_OWNERS, &[]).await?;
        Ok(rows.into_iter().map(|(owner,)| owner).collect())
    }

    pub(super) async fn expire_leases_of_impl(&self, owners: &[String]) -> StoreResult<u64> {
        let sql = &B::SQL.queue;
        let owners = serde_json::to_string(owners).expect("a list of text is JSON");
        let mut tx = self.begin_write().await?;
        tx.execute(RETIRE_ENDED, &[]).await?;
        let expired = tx.execute(sql.expire_owners, args![&owners]).await?;
        tx.commit().await?;
        Ok(expired)
    }

    pub(super) async fn stats_impl(&self) -> StoreResult<Stats> {
        let sql = &B::SQL.queue;
        let mut conn = self.reader.acquire().await?;
        let rows: Vec<(String, i64)> = conn.fetch_all(STUDIES_BY_STATUS, &[]).await?;
        let studies_by_status = rows
            .into_iter()
            .map(|(s, n)| Ok((parse_status(&s)?, to_u64(n))))
            .collect::<StoreResult<_>>()?;
        let refused: Vec<(String, i64)> = conn.fetch_all(REFUSALS, &[]).await?;
        let (pieces_queued, pieces_running) = active_pieces::<B>(&mut conn).await?;
        let (simulation_seconds,): (f64,) = conn.fetch_one(sql.simulation_seconds, &[]).await?;
        Ok(Stats {
            studies_by_status,
            pieces_queued,
            pieces_running,
            simulation_seconds,
            refused_writes: refusals(refused),
        })
    }
}

/// The lease as the statements take it: milliseconds, as a real.
fn lease_ms(lease: Duration) -> f64 {
    millis(lease) as f64
}

async fn lock_study<B: Backend>(conn: &mut Connection<B>, id: Uuid) -> StoreResult<()> {
    if let Some(lock) = B::SQL.lock_study {
        conn.execute(lock, args![id]).await?;
    }
    Ok(())
}

async fn take_lease<B: Backend>(
    conn: &mut Connection<B>,
    key: ClaimKey,
    owner: &str,
    lease: Duration,
) -> StoreResult<ClaimKey> {
    let sql = &B::SQL.queue;
    let attempt = key.attempt + 1;
    let piece = args![attempt, owner, lease_ms(lease), key.study_id, key.index];
    conn.execute(sql.take_piece, piece).await?;
    conn.execute(sql.serve_study, args![key.study_id]).await?;
    conn.execute(sql.serve_tenant, args![key.study_id]).await?;
    Ok(ClaimKey { attempt, ..key })
}

/// Fail the running piece of `key` and its study; `false` when the claim was lost.
async fn fail_in<B: Backend>(
    conn: &mut Connection<B>,
    key: ClaimKey,
    failure: &Failure,
) -> StoreResult<bool> {
    let sql = &B::SQL.queue;
    lock_study::<B>(conn, key.study_id).await?;
    let piece = args![key.study_id, key.index, key.attempt];
    if conn.execute(sql.fail_piece, piece).await? != 1 {
        return Ok(false);
    }
    let error = failure_json(failure)?;
    // A study that another piece failed first is announced once, by that piece.
    if conn
        .execute(sql.fail_study, args![&error, key.study_id])
        .await?
        == 1
    {
        enqueue_event::<B>(conn, key.study_id).await?;
    }
    conn.execute(sql.drop_queued, args![key.study_id]).await?;
    Ok(true)
}

/// Why a write of `key` (setting the piece to `status`) matched no running piece: counted as
/// refused (`true`), or not at all (`false`) when this very attempt already wrote it so.
/// That is an earlier run of the same write whose commit reached the database while its
/// answer was lost with the connection; the worker wrote again once the database answered.
async fn refuse<B: Backend>(
    conn: &mut Connection<B>,
    key: ClaimKey,
    status: &str,
) -> StoreResult<bool> {
    let sql = &B::SQL.queue;
    let row: Option<(String, i64)> = conn
        .fetch_optional(sql.piece_status, args![key.study_id, key.index])
        .await?;
    let reason = match row.as_ref().map(|(s, attempt)| (s.as_str(), *attempt)) {
        Some((now, attempt)) if now == status && attempt == i64::from(key.attempt) => {
            return Ok(false);
        }
        // No piece at all: its study was deleted, which cancels it.
        Some(("cancelled", _)) | None => Refusal::Cancelled,
        _ => Refusal::LeaseLost,
    };
    conn.execute(COUNT_REFUSAL, args![reason.as_str()]).await?;
    Ok(true)
}
