//! [`Store`] on an embedded SQLite file.
//!
//! One writer connection (SQLite serializes writers anyway; queueing them in the pool instead
//! of in `busy_timeout` means no "database is locked" under load) and a small pool of
//! read-only connections, which WAL lets run beside the writer. Every multi-statement write
//! is a `BEGIN IMMEDIATE` transaction so that it takes the write lock before it reads what it
//! decides on; that lock is all the locking a write needs. No transaction spans a
//! simulation: workers claim, run, then save.
//!
//! Several processes may share one file (WAL and `BEGIN IMMEDIATE` serialize them): a claim
//! takes only queued pieces or expired leases, and start-up ends only the leases of
//! processes known dead, so a second process never takes over the work of a live one.
//! Processes on one file learn of new work by polling; PostgreSQL notifies.
//!
//! The operations are the flows of `flow/`; here, how the file is opened, and its SQL
//! ([`sql`]).
//!
//! [`Store`]: super::Store

use std::path::Path;
use std::time::Duration;

use sqlx::Connection;
use sqlx::sqlite::{
    SqliteConnectOptions, SqliteJournalMode, SqlitePool, SqlitePoolOptions, SqliteSynchronous,
};

use super::StoreResult;
use super::flow::{Backend, Sql, SqlStore};

mod sql;

const BUSY_TIMEOUT: Duration = Duration::from_secs(10);
const READERS: u32 = 4;

/// The store on a SQLite file.
pub type SqliteStore = SqlStore<SqliteBackend>;

/// SQLite, whose processes learn of new work by polling.
#[derive(Clone, Copy, Debug)]
pub struct SqliteBackend;

impl Backend for SqliteBackend {
    type Db = sqlx::Sqlite;
    const SQL: &'static Sql = &sql::SQL;
}

impl SqlStore<SqliteBackend> {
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
        Ok(SqlStore::new(reader, writer, SqliteBackend))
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
