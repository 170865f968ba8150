//! Wake-ups across hosts: `LISTEN` on the work channel, which every submission notifies.

use std::time::Duration;

use futures::stream::BoxStream;
use sqlx::postgres::PgListener;

use crate::store::StoreResult;

/// Pause before listening again after an error, so that a database that is down is not
/// hammered (workers poll meanwhile).
const RETRY: Duration = Duration::from_secs(1);

/// Yields on every notification, and also after a reconnect or an error: a notification may
/// have been missed then, and a needless look for work costs one query.
pub(super) async fn work(url: &str) -> StoreResult<BoxStream<'static, ()>> {
    let mut listener = PgListener::connect(url).await?;
    listener.listen(work_channel!()).await?;
    Ok(Box::pin(async_stream::stream! {
        loop {
            match listener.try_recv().await {
                Ok(Some(_)) => {}
                Ok(None) => tracing::warn!("work notifications: reconnected to the database"),
                Err(e) => {
                    tracing::warn!(error = %e, "work notifications: listening failed");
                    tokio::time::sleep(RETRY).await;
                }
            }
            yield ();
        }
    }))
}
