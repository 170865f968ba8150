//! Deleting studies: one on request (`DELETE /v1/studies/{id}`), and those that ended long
//! enough ago (`--retain-days`).
//!
//! A study goes with one `DELETE` of its row, in a transaction of its own. Every table that
//! holds rows of one study references it, or a delivery of it, `ON DELETE CASCADE` since the
//! migration that made it, on both back-ends, and SQLite's connections enforce foreign keys
//! (`sqlite.rs`): `pieces`, `derived`, `webhook_targets`, `webhook_deliveries` and, through
//! the deliveries, `webhook_attempts`. The cascade rather than a delete per table here, so
//! that the database itself, not a list kept in step in two dialects, says what belongs to a
//! study, a table added later with its foreign key included; the study's idempotency key is a
//! column of its row. What stays is not the study's: the audit log (a record of what was
//! done, the delete included), the tenant's turn and token bucket, the refusal counters, keys
//! and secrets.
//!
//! A live study's pieces are locked first, as a cancel locks them, so that a worker's write
//! waits for the delete and then finds no piece: its heartbeat fails, its result is refused
//! (counted as cancelled), and nothing it writes afterwards can name the study (the writes of
//! derived figures and webhook attempts insert only beside a row that still exists).

use std::time::Duration;

use uuid::Uuid;

use super::conn::{Conn, args};
use super::retry::retrying;
use super::studies::lock_study_and_pieces;
use super::{Backend, SqlStore};
use crate::store::rows::{StudyRow, parse_id};
use crate::store::{StoreResult, StudyRecord, StudyStatus};

impl<B: Backend> SqlStore<B> {
    pub(super) async fn delete_impl(&self, id: Uuid) -> StoreResult<Option<StudyRecord>> {
        self.delete_if(id, |_| true).await
    }

    /// The candidates are read first, then each is deleted in a transaction of its own, so
    /// that a large purge never holds SQLite's one writer for long.
    pub(super) async fn purge_ended_impl(
        &self,
        age: Duration,
        limit: u32,
    ) -> StoreResult<Vec<StudyRecord>> {
        let ended: Vec<(String,)> = {
            let mut conn = self.reader.acquire().await?;
            let older = args![age.as_secs_f64(), limit];
            conn.fetch_all(B::SQL.studies.ended_before, older).await?
        };
        let mut purged = Vec::new();
        for (id,) in ended {
            let id = parse_id(&id)?;
            // An ended study never runs again; the check under the lock says so where it acts.
            let deleted = retrying("purge", || self.delete_if(id, StudyStatus::is_final));
            purged.extend(deleted.await?);
        }
        Ok(purged)
    }

    /// Delete study `id` if it exists and `deletable(status)`; the study as it was.
    async fn delete_if(
        &self,
        id: Uuid,
        deletable: fn(StudyStatus) -> bool,
    ) -> StoreResult<Option<StudyRecord>> {
        let mut tx = self.begin_write().await?;
        lock_study_and_pieces::<B>(&mut tx, id).await?;
        let row: Option<StudyRow> = tx
            .fetch_optional(B::SQL.studies.progress, args![id])
            .await?;
        let Some(record) = row.map(StudyRow::into_record).transpose()? else {
            return Ok(None);
        };
        if !deletable(record.status) {
            return Ok(None);
        }
        tx.execute(B::SQL.studies.delete, args![id]).await?;
        tx.commit().await?;
        Ok(Some(record))
    }
}
