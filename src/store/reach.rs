//! Whether an error means that the database cannot be reached right now (down, restarting,
//! a dropped connection) rather than that the operation is wrong: the API answers the first
//! kind with 503 and `Retry-After`, and a worker keeps its result and writes it again later.
//!
//! A connection that broke mid-statement says so in several ways: the socket's error (`Io`),
//! a message cut off (`Protocol`), TLS failing, the pool finding no connection within its
//! acquire timeout (`PoolTimedOut`: every connect was refused), or the server's own goodbye,
//! a `FATAL` of SQLSTATE class 08 (connection exception) or 57P01–57P03 (the server shuts
//! down, crashed, or is still starting up).

use super::StoreError;

/// SQLSTATEs of a server that went away or is not back yet, besides class 08.
const SERVER_GONE: [&str; 3] = [
    "57P01", // admin_shutdown: `pg_ctl stop -m fast`, a restart
    "57P02", // crash_shutdown: another backend crashed, the server reinitializes
    "57P03", // cannot_connect_now: the database system is starting up
];

impl StoreError {
    /// The database does not answer now; the same operation may succeed once it does.
    pub fn is_unreachable(&self) -> bool {
        match self {
            StoreError::Database(e) => unreachable(e),
            StoreError::Migrate(_) | StoreError::Corrupt(_) => false,
        }
    }
}

fn unreachable(error: &sqlx::Error) -> bool {
    match error {
        sqlx::Error::Io(_)
        | sqlx::Error::Tls(_)
        | sqlx::Error::Protocol(_)
        | sqlx::Error::PoolTimedOut
        | sqlx::Error::PoolClosed => true,
        sqlx::Error::Database(db) => db
            .code()
            .is_some_and(|code| code.starts_with("08") || SERVER_GONE.contains(&code.as_ref())),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lost_connection_is_unreachable_and_a_wrong_query_is_not() {
        let io = std::io::Error::new(std::io::ErrorKind::ConnectionRefused, "refused");
        for e in [
            sqlx::Error::Io(io),
            sqlx::Error::PoolTimedOut,
            sqlx::Error::PoolClosed,
            sqlx::Error::Protocol("unexpected end of stream".into()),
        ] {
            assert!(StoreError::Database(e).is_unreachable());
        }
        for e in [
            sqlx::Error::RowNotFound,
            sqlx::Error::ColumnNotFound("id".into()),
        ] {
            assert!(!StoreError::Database(e).is_unreachable());
        }
        assert!(!StoreError::Corrupt("bad row".into()).is_unreachable());
    }

    #[test]
    fn the_server_going_away_is_unreachable_by_its_sqlstate() {
        let by_code = |code: &'static str| {
            StoreError::Database(sqlx::Error::Database(Box::new(Coded(code)))).is_unreachable()
        };
        for code in ["08006", "08001", "08P01", "57P01", "57P02", "57P03"] {
            assert!(by_code(code), "{code}");
        }
        // A deadlock, a unique violation, a syntax error: the operation itself.
        for code in ["40P01", "23505", "42601", "57014"] {
            assert!(!by_code(code), "{code}");
        }
    }

    /// A database error with only a SQLSTATE.
    #[derive(Debug)]
    struct Coded(&'static str);

    impl std::fmt::Display for Coded {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "SQLSTATE {}", self.0)
        }
    }

    impl std::error::Error for Coded {}

    impl sqlx::error::DatabaseError for Coded {
        fn message(&self) -> &str {
            self.0
        }
        fn code(&self) -> Option<std::borrow::Cow<'_, str>> {
            Some(self.0.into())
        }
        fn as_error(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
            self
        }
        fn as_error_mut(&mut self) -> &mut (dyn std::error::Error + Send + Sync + 'static) {
            self
        }
        fn into_error(self: Box<Self>) -> Box<dyn std::error::Error + Send + Sync + 'static> {
            self
        }
        fn kind(&self) -> sqlx::error::ErrorKind {
            sqlx::error::ErrorKind::Other
        }
    }
}
