//! [`Store`] on a PostgreSQL server shared by several nodes (HTTP nodes and worker hosts).
//!
//! - Claims are `SELECT … FOR UPDATE SKIP LOCKED` in a short transaction: concurrent
//!   claimers on any host skip each other's rows instead of waiting or taking the same piece.
//! - Lease expiry is the database's clock (`clock_timestamp()`), so worker hosts need no
//!   synchronized clocks; every write of a piece is fenced by its attempt.
//! - Submissions are serialized by a transaction-scoped advisory lock, so that the queue
//!   bound and idempotency keys hold across HTTP nodes.
//! - A submission `NOTIFY`s the work channel on commit; idle workers on every host `LISTEN`
//!   ([`notify`]).
//! - Migrations (migrations/postgres/) run on start; sqlx's migrator holds an advisory lock
//!   while it runs, so nodes starting together apply them once.
//!
//! The operations are the flows of `flow/`; here, how the server is reached, and its SQL
//! ([`sql`]).
//!
//! [`Store`]: super::Store

/// The channel a submission notifies and idle workers listen on.
macro_rules! work_channel {
    () => {
        "metrodyn_work"
    };
}

// After the macro, which they use.
mod notify;
mod sql;

use futures::stream::BoxStream;
use sqlx::postgres::PgPoolOptions;
use std::time::Duration;

use super::flow::{Backend, Sql, SqlStore};
use super::{StoreFuture, StoreResult};

/// Connections per node: one per worker thread at most is busy at a time, plus the
/// heartbeats and the API's reads; the listener has its own.
const CONNECTIONS: u32 = 12;
/// How long an operation waits for a connection before it fails rather than hangs: a free
/// one, or a new one while the server is down (connects refused are retried with backoff
/// until then). Well below the 10 s within which a client must get its 503 during an outage;
/// the connect itself is bounded by it too.
const ACQUIRE_TIMEOUT: Duration = Duration::from_secs(3);

/// The store on a PostgreSQL server.
pub type PostgresStore = SqlStore<PostgresBackend>;

/// PostgreSQL, and the URL that a node's listener connects to.
#[derive(Clone, Debug)]
pub struct PostgresBackend {
    url: String,
}

impl Backend for PostgresBackend {
    type Db = sqlx::Postgres;
    const SQL: &'static Sql = &sql::SQL;

    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>> {
        Box::pin(async move {
            // One connection of its own, reconnected by the listener after an outage.
            let pool = pool_options(1).connect(&self.url).await?;
            Ok(Some(notify::work(pool).await?))
        })
    }
}

/// A pool whose connections are tested before use (one left from before a restart of the
/// server is dropped, not handed out) and never waited for longer than [`ACQUIRE_TIMEOUT`].
fn pool_options(connections: u32) -> PgPoolOptions {
    PgPoolOptions::new()
        .max_connections(connections)
        .acquire_timeout(ACQUIRE_TIMEOUT)
        .test_before_acquire(true)
}

impl SqlStore<PostgresBackend> {
    /// Connect to `url` and migrate the database.
    pub async fn open(url: &str) -> StoreResult<PostgresStore> {
        let pool = pool_options(CONNECTIONS).connect(url).await?;
        crate::store::migrations::postgres().run(&pool).await?;
        let url = url.to_string();
        // One pool for reads and writes: the server runs writers side by side.
        Ok(SqlStore::new(pool.clone(), pool, PostgresBackend { url }))
    }
}
