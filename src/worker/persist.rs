//! A worker that loses its database keeps what it computed and writes it again until the
//! database answers, rather than dropping the result (the piece would run again) or failing
//! the study (nothing was wrong with it).
//!
//! The write stays fenced by its attempt: if the outage outlived the lease and another worker
//! took the piece over, the late write is refused and counted like any other, and the piece
//! is simply the other worker's. A write whose commit reached the database but whose answer
//! was lost is recognised by the store when it comes again, and not counted twice.

use std::future::Future;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::Context;
use crate::derived::DeriveError;
use crate::store::StoreError;

/// The first pause after a write found the database unreachable; it doubles up to
/// [`LONGEST_PAUSE`], short enough that a restarted server sees the write within a second.
const FIRST_PAUSE: Duration = Duration::from_millis(100);
const LONGEST_PAUSE: Duration = Duration::from_secs(1);

/// An error that may mean only that the database does not answer now.
pub(super) trait Outage: std::fmt::Display {
    fn is_unreachable(&self) -> bool;
}

impl Outage for StoreError {
    fn is_unreachable(&self) -> bool {
        StoreError::is_unreachable(self)
    }
}

impl Outage for DeriveError {
    fn is_unreachable(&self) -> bool {
        matches!(self, DeriveError::Store(e) if e.is_unreachable())
    }
}

/// Run `write` on the worker's runtime until it succeeds or fails for another reason than an
/// unreachable database. A stopping pool gives up once a lease has passed since the first
/// failure: its result could no longer be accepted, and shutdown must end.
pub(super) fn until_answered<T, E, F>(
    context: &Context,
    what: &str,
    mut write: impl FnMut() -> F,
) -> Result<T, E>
where
    E: Outage,
    F: Future<Output = Result<T, E>>,
{
    let first_failure = Instant::now();
    let mut pause = FIRST_PAUSE;
    loop {
        match context.runtime.block_on(write()) {
            Err(e) if e.is_unreachable() && !given_up(context, first_failure) => {
                tracing::warn!(error = %e, retry_in = ?pause,
                    "{what}: the database does not answer; keeping the result and retrying");
                std::thread::sleep(pause);
                pause = (pause * 2).min(LONGEST_PAUSE);
            }
            outcome => return outcome,
        }
    }
}

fn given_up(context: &Context, since: Instant) -> bool {
    context.stop.load(Ordering::SeqCst) && since.elapsed() > context.config.lease
}
