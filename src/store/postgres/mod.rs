//! [`Store`] on a PostgreSQL server shared by several nodes (HTTP nodes and worker hosts).
//!
//! - Claims are `SELECT … FOR UPDATE SKIP LOCKED` in a short transaction: concurrent
//!   claimers on any host skip each other's rows instead of waiting or taking the same piece
//!   ([`queue`]).
//! - Lease expiry is the database's clock (`clock_timestamp()`), so worker hosts need no
//!   synchronized clocks; every write of a piece is fenced by its attempt.
//! - Submissions are serialized by a transaction-scoped advisory lock, so that the queue
//!   bound and idempotency keys hold across HTTP nodes ([`studies`]).
//! - A submission `NOTIFY`s the work channel on commit; idle workers on every host `LISTEN`
//!   ([`notify`]).
//! - Migrations (migrations/postgres/) run on start; sqlx's migrator holds an advisory lock
//!   while it runs, so nodes starting together apply them once.

mod derived;
mod notify;
mod queue;
mod retry;
mod studies;

use futures::future::BoxFuture;
use futures::stream::BoxStream;
use sqlx::postgres::{PgPool, PgPoolOptions};
use std::time::Duration;
use uuid::Uuid;

use super::rows::{parse_status, refusals, to_u64};
use super::{
    CancelOutcome, Claim, ClaimKey, Derived, DerivedPart, Failure, ListQuery, NewStudy, Stats,
    Store, StoreFuture, StoreResult, StudyRecord, SubmitOutcome,
};
use retry::retrying;

/// Connections per node: one per worker thread at most is busy at a time, plus the
/// heartbeats and the API's reads; the listener has its own.
const CONNECTIONS: u32 = 12;
/// How long a request waits for a free connection before it fails (rather than hangs).
const ACQUIRE_TIMEOUT: Duration = Duration::from_secs(10);

/// The channel a submission notifies and idle workers listen on.
const WORK_CHANNEL: &str = "metrodyn_work";

#[derive(Clone, Debug)]
pub struct PostgresStore {
    pool: PgPool,
    url: String,
}

impl PostgresStore {
    /// Connect to `url` and migrate the database.
    pub async fn open(url: &str) -> StoreResult<PostgresStore> {
        let pool = PgPoolOptions::new()
            .max_connections(CONNECTIONS)
            .acquire_timeout(ACQUIRE_TIMEOUT)
            .connect(url)
            .await?;
        crate::store::migrations::postgres().run(&pool).await?;
        Ok(PostgresStore {
            pool,
            url: url.to_string(),
        })
    }

    pub async fn close(&self) {
        self.pool.close().await;
    }

    async fn stats_impl(&self) -> StoreResult<Stats> {
        let mut conn = self.pool.acquire().await?;
        let rows: Vec<(String, i64)> =
            sqlx::query_as("SELECT status, COUNT(*) FROM studies GROUP BY status")
                .fetch_all(&mut *conn)
                .await?;
        let studies_by_status = rows
            .into_iter()
            .map(|(s, n)| Ok((parse_status(&s)?, to_u64(n))))
            .collect::<StoreResult<_>>()?;
        let (pieces_queued, pieces_running) = studies::active_pieces(&mut conn).await?;
        let (simulation_seconds,): (f64,) = sqlx::query_as(
            "SELECT COALESCE(SUM(sim_seconds), 0)::float8 FROM pieces WHERE status = 'done'",
        )
        .fetch_one(&mut *conn)
        .await?;
        let refused: Vec<(String, i64)> =
            sqlx::query_as("SELECT reason, count FROM refused_writes ORDER BY reason")
                .fetch_all(&mut *conn)
                .await?;
        Ok(Stats {
            studies_by_status,
            pieces_queued,
            pieces_running,
            simulation_seconds,
            refused_writes: refusals(refused),
        })
    }

    async fn ping_impl(&self) -> StoreResult<()> {
        sqlx::query("SELECT 1").execute(&self.pool).await?;
        Ok(())
    }
}

impl Store for PostgresStore {
    fn submit(&self, new: NewStudy) -> StoreFuture<'_, SubmitOutcome> {
        Box::pin(studies::submit(&self.pool, new))
    }
    fn progress(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(studies::progress(&self.pool, id))
    }
    fn derived(&self, id: Uuid, part: DerivedPart) -> StoreFuture<'_, Option<String>> {
        Box::pin(derived::derived(&self.pool, id, part))
    }
    fn save_modal(&self, id: Uuid, modal_json: String) -> StoreFuture<'_, ()> {
        Box::pin(derived::save_modal(&self.pool, id, modal_json))
    }
    fn save_derived(&self, id: Uuid, figures: Derived) -> StoreFuture<'_, ()> {
        Box::pin(derived::save_derived(&self.pool, id, figures))
    }
    fn study(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(studies::study(&self.pool, id))
    }
    fn list(&self, query: ListQuery) -> StoreFuture<'_, Vec<StudyRecord>> {
        Box::pin(studies::list(&self.pool, query))
    }
    fn piece_results(&self, id: Uuid) -> StoreFuture<'_, Vec<String>> {
        Box::pin(studies::piece_results(&self.pool, id))
    }
    fn cancel(&self, id: Uuid) -> StoreFuture<'_, CancelOutcome> {
        Box::pin(retrying("cancel", move || studies::cancel(&self.pool, id)))
    }
    fn claim<'a>(&'a self, owner: &'a str, lease: Duration) -> StoreFuture<'a, Option<Claim>> {
        Box::pin(retrying("claim", move || {
            queue::claim(&self.pool, owner, lease)
        }))
    }
    fn heartbeat(&self, key: ClaimKey, lease: Duration) -> StoreFuture<'_, bool> {
        Box::pin(queue::heartbeat(&self.pool, key, lease))
    }
    fn complete(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreFuture<'_, bool> {
        Box::pin(retrying("complete", move || {
            queue::complete(&self.pool, key, result_json.clone(), sim_seconds)
        }))
    }
    fn fail(&self, key: ClaimKey, failure: Failure) -> StoreFuture<'_, bool> {
        Box::pin(retrying("fail", move || {
            queue::fail(&self.pool, key, failure.clone())
        }))
    }
    fn lease_owners(&self) -> StoreFuture<'_, Vec<String>> {
        Box::pin(queue::lease_owners(&self.pool))
    }
    fn expire_leases_of<'a>(&'a self, owners: &'a [String]) -> StoreFuture<'a, u64> {
        Box::pin(retrying("expire leases", move || {
            queue::expire_leases_of(&self.pool, owners)
        }))
    }
    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>> {
        Box::pin(async move { Ok(Some(notify::work(&self.url).await?)) })
    }
    fn stats(&self) -> StoreFuture<'_, Stats> {
        Box::pin(self.stats_impl())
    }
    fn ping(&self) -> StoreFuture<'_, ()> {
        Box::pin(self.ping_impl())
    }
    fn close(&self) -> BoxFuture<'_, ()> {
        Box::pin(PostgresStore::close(self))
    }
}
