//! How the flows speak to a connection of either backend: the statement's text comes from
//! the dialect ([`super::Sql`]), its arguments are a few plain kinds that both backends
//! encode alike, and rows are read by column name into the types of `rows.rs`.

use futures::future::BoxFuture;
use sqlx::postgres::{PgConnection, PgRow};
use sqlx::sqlite::{SqliteConnection, SqliteRow};
use uuid::Uuid;

use crate::store::{StoreResult, Tenant};

/// One parameter of a statement. Ids travel as their hyphenated text (PostgreSQL casts it to
/// `uuid` in the statement; SQLite stores it as text), counts as 64-bit integers.
#[derive(Clone, Copy, Debug)]
pub enum Arg<'a> {
    Text(Option<&'a str>),
    Id(Uuid),
    Int(Option<i64>),
    Real(f64),
}

impl<'a> From<&'a str> for Arg<'a> {
    fn from(text: &'a str) -> Self {
        Arg::Text(Some(text))
    }
}

impl<'a> From<&'a String> for Arg<'a> {
    fn from(text: &'a String) -> Self {
        Arg::Text(Some(text))
    }
}

impl<'a> From<Option<&'a str>> for Arg<'a> {
    fn from(text: Option<&'a str>) -> Self {
        Arg::Text(text)
    }
}

impl<'a> From<&'a Option<String>> for Arg<'a> {
    fn from(text: &'a Option<String>) -> Self {
        Arg::Text(text.as_deref())
    }
}

impl<'a> From<&'a Tenant> for Arg<'a> {
    fn from(tenant: &'a Tenant) -> Self {
        Arg::Text(Some(tenant.as_str()))
    }
}

impl<'a> From<&'a Option<Tenant>> for Arg<'a> {
    fn from(tenant: &'a Option<Tenant>) -> Self {
        Arg::Text(tenant.as_ref().map(Tenant::as_str))
    }
}

impl From<Uuid> for Arg<'_> {
    fn from(id: Uuid) -> Self {
        Arg::Id(id)
    }
}

impl From<i64> for Arg<'_> {
    fn from(n: i64) -> Self {
        Arg::Int(Some(n))
    }
}

impl From<u32> for Arg<'_> {
    fn from(n: u32) -> Self {
        Arg::Int(Some(i64::from(n)))
    }
}

impl From<Option<i64>> for Arg<'_> {
    fn from(n: Option<i64>) -> Self {
        Arg::Int(n)
    }
}

impl From<Option<u32>> for Arg<'_> {
    fn from(n: Option<u32>) -> Self {
        Arg::Int(n.map(i64::from))
    }
}

impl From<f64> for Arg<'_> {
    fn from(x: f64) -> Self {
        Arg::Real(x)
    }
}

/// The arguments of a statement, in the order of its placeholders (`$1`, `$2`, …).
macro_rules! args {
    ($($arg:expr),* $(,)?) => {
        &[$($crate::store::flow::conn::Arg::from($arg)),*]
    };
}
pub(crate) use args;

/// A row type that both backends can read (every type of `rows.rs`, and tuples).
pub trait Readable:
    for<'r> sqlx::FromRow<'r, SqliteRow> + for<'r> sqlx::FromRow<'r, PgRow> + Send + Unpin
{
}

impl<T> Readable for T where
    T: for<'r> sqlx::FromRow<'r, SqliteRow> + for<'r> sqlx::FromRow<'r, PgRow> + Send + Unpin
{
}

/// A connection (or a transaction, which derefs to one) as the flows use it.
pub trait Conn: Send {
    /// Run a statement; the rows it changed.
    fn execute<'a>(
        &'a mut self,
        sql: &'static str,
        args: &[Arg<'_>],
    ) -> BoxFuture<'a, StoreResult<u64>>;

    fn fetch_all<'a, T: Readable + 'a>(
        &'a mut self,
        sql: &'static str,
        args: &[Arg<'_>],
    ) -> BoxFuture<'a, StoreResult<Vec<T>>>;

    /// The row of a statement that selects at most one (by a key, or `LIMIT 1`).
    fn fetch_optional<'a, T: Readable + 'a>(
        &'a mut self,
        sql: &'static str,
        args: &[Arg<'_>],
    ) -> BoxFuture<'a, StoreResult<Option<T>>> {
        let rows = self.fetch_all(sql, args);
        Box::pin(async move { Ok(rows.await?.into_iter().next()) })
    }

    /// The row of a statement that selects exactly one (an aggregate, a key just stored).
    fn fetch_one<'a, T: Readable + 'a>(
        &'a mut self,
        sql: &'static str,
        args: &[Arg<'_>],
    ) -> BoxFuture<'a, StoreResult<T>> {
        let row = self.fetch_optional(sql, args);
        Box::pin(async move { row.await?.ok_or(sqlx::Error::RowNotFound.into()) })
    }
}

/// The arguments encoded for `DB`.
fn encode<DB: sqlx::Database>(args: &[Arg<'_>]) -> StoreResult<DB::Arguments>
where
    for<'q> Option<&'q str>: sqlx::Encode<'q, DB> + sqlx::Type<DB>,
    for<'q> String: sqlx::Encode<'q, DB> + sqlx::Type<DB>,
    for<'q> Option<i64>: sqlx::Encode<'q, DB> + sqlx::Type<DB>,
    for<'q> f64: sqlx::Encode<'q, DB> + sqlx::Type<DB>,
{
    use sqlx::Arguments;
    let mut out = DB::Arguments::default();
    for arg in args {
        match *arg {
            Arg::Text(text) => out.add(text),
            Arg::Id(id) => out.add(id.to_string()),
            Arg::Int(n) => out.add(n),
            Arg::Real(x) => out.add(x),
        }
        .map_err(sqlx::Error::Encode)?;
    }
    Ok(out)
}

/// [`Conn`] for one sqlx connection type: written once, for both.
macro_rules! conn_for {
    ($conn:ty, $db:ty) => {
        impl Conn for $conn {
            fn execute<'a>(
                &'a mut self,
                sql: &'static str,
                args: &[Arg<'_>],
            ) -> BoxFuture<'a, StoreResult<u64>> {
                let arguments = encode::<$db>(args);
                Box::pin(async move {
                    let done = sqlx::query_with(sql, arguments?).execute(self).await?;
                    Ok(done.rows_affected())
                })
            }

            fn fetch_all<'a, T: Readable + 'a>(
                &'a mut self,
                sql: &'static str,
                args: &[Arg<'_>],
            ) -> BoxFuture<'a, StoreResult<Vec<T>>> {
                let arguments = encode::<$db>(args);
                Box::pin(
                    async move { Ok(sqlx::query_as_with(sql, arguments?).fetch_all(self).await?) },
                )
            }
        }
    };
}

conn_for!(SqliteConnection, sqlx::Sqlite);
conn_for!(PgConnection, sqlx::Postgres);
