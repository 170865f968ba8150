//! Transactions that PostgreSQL aborted to break a deadlock (SQLSTATE 40P01) or a
//! serialization conflict (40001) run again, a few times. The write paths take their locks in
//! one order (study, then pieces: [`super::Sql::lock_study`]), so neither should happen; the
//! retry is what keeps a worker or a client from seeing an error if a path added later, or a
//! server configured with a stricter `default_transaction_isolation`, meets one. An aborted
//! transaction changed nothing, so running it again is safe. SQLite reports neither code (its
//! writers queue for one lock), so there the first run is the only one.

use std::future::Future;

use crate::store::{StoreError, StoreResult};

/// Runs of one transaction at most.
const RUNS: usize = 3;

pub(super) async fn retrying<T, F, Fut>(what: &'static str, mut run: F) -> StoreResult<T>
where
    F: FnMut() -> Fut,
    Fut: Future<Output = StoreResult<T>>,
{
    let mut runs = 1;
    loop {
        match run().await {
            Err(e) if runs < RUNS && transient(&e) => {
                tracing::warn!(error = %e, operation = what, run = runs, "retrying the transaction");
                runs += 1;
            }
            outcome => return outcome,
        }
    }
}

/// A conflict with a concurrent transaction, which the database resolved by aborting this one.
fn transient(error: &StoreError) -> bool {
    let StoreError::Database(sqlx::Error::Database(db)) = error else {
        return false;
    };
    matches!(db.code().as_deref(), Some("40P01" | "40001"))
}
