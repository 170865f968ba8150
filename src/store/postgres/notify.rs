//! Wake-ups across hosts: `LISTEN` on the work channel, which every submission notifies.

use std::time::Duration;

use futures::stream::BoxStream;
use sqlx::PgPool;
use sqlx::postgres::PgListener;

use crate::store::StoreResult;

/// Pause before listening again after an error, so that a database that is down is not
/// hammered (workers poll meanwhile).
const RETRY: Duration = Duration::from_secs(1);

/// Yields on every notification, and also after a reconnect or an error: a notification may
/// have been missed then, and a needless look for work costs one query.
///
/// The listener reconnects (and listens again) on its own after the server went away, on
/// `pool`, whose acquire timeout bounds each try. It reconnects lazily, on the call after the
/// one that found the connection lost, so that a server still down costs one refused
/// connect per [`RETRY`] rather than a tight loop of them.
pub(super) async fn work(pool: PgPool) -> StoreResult<BoxStream<'static, ()>> {
    let mut listener = PgListener::connect_with(&pool).await?;
    listener.eager_reconnect(false);
    listener.listen(work_channel!()).await?;
    Ok(Box::pin(async_stream::stream! {
        loop {
            match listener.try_recv().await {
                Ok(Some(_)) => {}
                Ok(None) => {
                    tracing::warn!("work notifications: the connection was lost; reconnecting");
                }
                Err(e) => {
                    tracing::warn!(error = %e, "work notifications: listening failed");
                    tokio::time::sleep(RETRY).await;
                }
            }
            yield ();
        }
    }))
}
