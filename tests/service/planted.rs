//! Rows written straight into a test app's database, as an earlier version of metrodyn could
//! have left them, on either back-end: the tests that read such rows run in both passes.
//!
//! A statement is written once, in SQL that both dialects read: `?` placeholders (numbered
//! `$1`, `$2`, … here for PostgreSQL), text parameters, and study ids compared as text
//! (`CAST(study_id AS TEXT) = ?`), since PostgreSQL stores them as `UUID` and SQLite as
//! `TEXT`, both in the hyphenated lower-case form the API prints.

use std::collections::BTreeMap;
use std::time::Duration;

use metrodyn::store::Location;
use sqlx::{AssertSqlSafe, PgPool, SqlitePool};

use crate::support::TestApp;

/// A connection pool on the app's database, of its back-end.
pub enum Planted {
    Sqlite(SqlitePool),
    Postgres(PgPool),
}

impl Planted {
    pub async fn open(app: &TestApp) -> Planted {
        match app.location() {
            Location::Sqlite(options) => Planted::Sqlite(
                SqlitePool::connect_with(*options)
                    .await
                    .expect("open the SQLite file"),
            ),
            Location::Postgres(url) => Planted::Postgres(
                PgPool::connect(&url)
                    .await
                    .expect("connect to the test database"),
            ),
        }
    }

    /// Run a statement that must change at least one row (a statement that matched nothing
    /// would leave the test checking rows it never planted); the rows changed.
    pub async fn change(&self, sql: &str, binds: &[&str]) -> u64 {
        let changed = match self {
            Planted::Sqlite(pool) => {
                let query = binds
                    .iter()
                    .fold(sqlx::query(AssertSqlSafe(sql.to_string())), |q, b| {
                        q.bind(b.to_string())
                    });
                query.execute(pool).await.map(|r| r.rows_affected())
            }
            Planted::Postgres(pool) => {
                let query = binds
                    .iter()
                    .fold(sqlx::query(AssertSqlSafe(numbered(sql))), |q, b| {
                        q.bind(b.to_string())
                    });
                query.execute(pool).await.map(|r| r.rows_affected())
            }
        };
        let changed = changed.unwrap_or_else(|e| panic!("{sql}: {e}"));
        assert!(changed > 0, "{sql} {binds:?} changed no row");
        changed
    }

    /// The one text value a query selects.
    pub async fn text(&self, sql: &str, binds: &[&str]) -> String {
        let value = match self {
            Planted::Sqlite(pool) => {
                let query = binds.iter().fold(
                    sqlx::query_scalar(AssertSqlSafe(sql.to_string())),
                    |q, b| q.bind(b.to_string()),
                );
                query.fetch_one(pool).await
            }
            Planted::Postgres(pool) => {
                let query = binds
                    .iter()
                    .fold(sqlx::query_scalar(AssertSqlSafe(numbered(sql))), |q, b| {
                        q.bind(b.to_string())
                    });
                query.fetch_one(pool).await
            }
        };
        value.unwrap_or_else(|e| panic!("{sql}: {e}"))
    }

    /// The rows of every table of the schema (the migrator's own aside), by table: what a
    /// test compares to know that nothing was left anywhere.
    pub async fn row_counts(&self) -> BTreeMap<String, u64> {
        let list = match self {
            Planted::Sqlite(_) => {
                "SELECT name FROM sqlite_master WHERE type = 'table' \
                 AND name NOT LIKE 'sqlite_%' AND name <> '_sqlx_migrations'"
            }
            Planted::Postgres(_) => {
                "SELECT tablename::text FROM pg_tables WHERE schemaname = current_schema() \
                 AND tablename <> '_sqlx_migrations'"
            }
        };
        let tables: Vec<String> = match self {
            Planted::Sqlite(pool) => sqlx::query_scalar(list).fetch_all(pool).await,
            Planted::Postgres(pool) => sqlx::query_scalar(list).fetch_all(pool).await,
        }
        .expect("the tables");
        let mut counts = BTreeMap::new();
        for table in tables {
            let count = format!("SELECT CAST(COUNT(*) AS TEXT) FROM {table}");
            let n = self.text(&count, &[]).await.parse().expect("a count");
            counts.insert(table, n);
        }
        counts
    }

    /// Wait (at most 5 s) until the `column` of the derived figures of every study in `ids` is
    /// stored. The worker that completes a study stores them just after marking it final, so
    /// a row planted in between could be overwritten, or a derived row deleted come back.
    pub async fn wait_for_derived(&self, ids: &[&str], column: &str) {
        let marks = vec!["?"; ids.len()].join(", ");
        let sql = format!(
            "SELECT CAST(COUNT(*) AS TEXT) FROM derived \
             WHERE CAST(study_id AS TEXT) IN ({marks}) AND {column} IS NOT NULL"
        );
        for _ in 0..200 {
            if self.text(&sql, ids).await == ids.len().to_string() {
                return;
            }
            tokio::time::sleep(Duration::from_millis(25)).await;
        }
        panic!("the derived {column} of {ids:?} was never stored");
    }

    pub async fn close(self) {
        match self {
            Planted::Sqlite(pool) => pool.close().await,
            Planted::Postgres(pool) => pool.close().await,
        }
    }
}

/// `sql` with its `?` placeholders numbered `$1`, `$2`, … (PostgreSQL's form); a `?` inside a
/// quoted literal is left alone.
fn numbered(sql: &str) -> String {
    let (mut out, mut n, mut quoted) = (String::with_capacity(sql.len()), 0, false);
    for c in sql.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                out.push(c);
            }
            '?' if !quoted => {
                n += 1;
                out += &format!("${n}");
            }
            _ => out.push(c),
        }
    }
    out
}
