//! The store's operations, each written once over a [`Backend`]: a database with its pools
//! and the statements of its dialect ([`Sql`]).
//!
//! What an operation decides lives here: replaying an idempotent submission, the queue bound
//! and the tenant's quotas, the order in which claims serve tenants and studies, giving a
//! piece up after [`super::MAX_ATTEMPTS`], fencing every write of a piece by its attempt,
//! counting refused writes. What differs between SQLite and PostgreSQL is the SQL text, how a
//! write transaction starts and what it locks, and whether submissions notify: each
//! backend's [`Sql`] says it. No transaction spans a simulation: a worker claims (one short
//! transaction), runs the piece, then saves it (another).

use futures::future::BoxFuture;
use futures::stream::BoxStream;
use sqlx::{Pool, Transaction};
use std::time::Duration;
use uuid::Uuid;

pub(crate) mod conn;
mod keys;
mod queue;
mod removal;
mod retry;
mod sql;
mod studies;
mod webhooks;

use super::webhooks::{AttemptReport, DeliveryRecord, DueDelivery, NewTarget, WebhookStore};
use super::{
    AuditEntry, AuditQuery, AuditRecord, CancelOutcome, Claim, ClaimKey, Completion,
    CreateKeyOutcome, Derived, DerivedPart, Failure, KeyCredential, KeyRecord, KeyStore, ListQuery,
    NewKey, NewStudy, RevokeOutcome, Stats, Store, StoreFuture, StoreResult, StudyRecord,
    SubmitOutcome,
};
pub use conn::Conn;
use retry::retrying;
pub use sql::{DerivedSql, KeySql, QueueSql, Sql, StudySql, WebhookSql};

/// A database the store runs on: its dialect, and what only it can do.
pub trait Backend: Clone + Send + Sync + 'static {
    type Db: sqlx::Database<Connection: Conn>;
    /// The dialect's statements.
    const SQL: &'static Sql;
    /// See [`Store::work_notifications`]; by default there is no such channel (workers poll).
    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>> {
        Box::pin(async { Ok(None) })
    }
}

/// The [`Store`] on a [`Backend`].
#[derive(Clone, Debug)]
pub struct SqlStore<B: Backend> {
    /// Where reads go (SQLite: read-only connections, which WAL lets run beside the writer).
    reader: Pool<B::Db>,
    /// Where writes go (SQLite: its one connection, so that writers queue here and not in
    /// `busy_timeout`). It may be the reader.
    writer: Pool<B::Db>,
    backend: B,
}

type Connection<B> = <<B as Backend>::Db as sqlx::Database>::Connection;

impl<B: Backend> SqlStore<B> {
    pub(super) fn new(reader: Pool<B::Db>, writer: Pool<B::Db>, backend: B) -> SqlStore<B> {
        SqlStore {
            reader,
            writer,
            backend,
        }
    }

    async fn begin_write(&self) -> StoreResult<Transaction<'static, B::Db>> {
        Ok(self.writer.begin_with(B::SQL.begin_write).await?)
    }

    async fn ping_impl(&self) -> StoreResult<()> {
        for pool in [&self.reader, &self.writer] {
            pool.acquire().await?.execute("SELECT 1", &[]).await?;
        }
        Ok(())
    }

    /// Close the pools (SQLite checkpoints its WAL when its writer closes).
    async fn close_impl(&self) {
        self.reader.close().await;
        self.writer.close().await;
    }
}

impl<B: Backend> Store for SqlStore<B> {
    fn submit(&self, new: NewStudy) -> StoreFuture<'_, SubmitOutcome> {
        Box::pin(self.submit_impl(new))
    }
    fn study(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(self.study_impl(id))
    }
    fn progress(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(self.progress_impl(id))
    }
    fn derived(&self, id: Uuid, part: DerivedPart) -> StoreFuture<'_, Option<String>> {
        Box::pin(self.derived_impl(id, part))
    }
    fn save_modal(&self, id: Uuid, modal_json: String) -> StoreFuture<'_, ()> {
        Box::pin(self.save_modal_impl(id, modal_json))
    }
    fn save_derived(&self, id: Uuid, figures: Derived) -> StoreFuture<'_, ()> {
        Box::pin(self.save_derived_impl(id, figures))
    }
    fn list(&self, query: ListQuery) -> StoreFuture<'_, Vec<StudyRecord>> {
        Box::pin(self.list_impl(query))
    }
    fn piece_results(&self, id: Uuid) -> StoreFuture<'_, Vec<String>> {
        Box::pin(self.piece_results_impl(id))
    }
    fn cancel(&self, id: Uuid) -> StoreFuture<'_, CancelOutcome> {
        Box::pin(retrying("cancel", move || self.cancel_impl(id)))
    }
    fn delete(&self, id: Uuid) -> StoreFuture<'_, Option<StudyRecord>> {
        Box::pin(retrying("delete", move || self.delete_impl(id)))
    }
    fn purge_ended(&self, age: Duration, limit: u32) -> StoreFuture<'_, Vec<StudyRecord>> {
        Box::pin(self.purge_ended_impl(age, limit))
    }
    fn claim<'a>(&'a self, owner: &'a str, lease: Duration) -> StoreFuture<'a, Option<Claim>> {
        Box::pin(retrying("claim", move || self.claim_impl(owner, lease)))
    }
    fn heartbeat(&self, key: ClaimKey, lease: Duration) -> StoreFuture<'_, bool> {
        Box::pin(self.heartbeat_impl(key, lease))
    }
    fn complete(
        &self,
        key: ClaimKey,
        result_json: String,
        sim_seconds: f64,
    ) -> StoreFuture<'_, Completion> {
        Box::pin(retrying("complete", move || {
            self.complete_impl(key, result_json.clone(), sim_seconds)
        }))
    }
    fn fail(&self, key: ClaimKey, failure: Failure) -> StoreFuture<'_, bool> {
        Box::pin(retrying("fail", move || {
            self.fail_impl(key, failure.clone())
        }))
    }
    fn lease_owners(&self) -> StoreFuture<'_, Vec<String>> {
        Box::pin(self.lease_owners_impl())
    }
    fn expire_leases_of<'a>(&'a self, owners: &'a [String]) -> StoreFuture<'a, u64> {
        Box::pin(retrying("expire leases", move || {
            self.expire_leases_of_impl(owners)
        }))
    }
    fn work_notifications(&self) -> StoreFuture<'_, Option<BoxStream<'static, ()>>> {
        self.backend.work_notifications()
    }
    fn stats(&self) -> StoreFuture<'_, Stats> {
        Box::pin(self.stats_impl())
    }
    fn ping(&self) -> StoreFuture<'_, ()> {
        Box::pin(self.ping_impl())
    }
    fn close(&self) -> BoxFuture<'_, ()> {
        Box::pin(self.close_impl())
    }
}

impl<B: Backend> KeyStore for SqlStore<B> {
    fn create_key(&self, new: NewKey) -> StoreFuture<'_, CreateKeyOutcome> {
        Box::pin(self.create_key_impl(new))
    }
    fn keys(&self) -> StoreFuture<'_, Vec<KeyRecord>> {
        Box::pin(self.keys_impl())
    }
    fn key_credential<'a>(&'a self, id: &'a str) -> StoreFuture<'a, Option<KeyCredential>> {
        Box::pin(self.key_credential_impl(id))
    }
    fn revoke_key<'a>(&'a self, name: &'a str) -> StoreFuture<'a, RevokeOutcome> {
        Box::pin(self.revoke_key_impl(name))
    }
    fn touch_key<'a>(&'a self, id: &'a str) -> StoreFuture<'a, ()> {
        Box::pin(self.touch_key_impl(id))
    }
    fn has_keys(&self) -> StoreFuture<'_, bool> {
        Box::pin(self.has_keys_impl())
    }
    fn record_audit(&self, entry: AuditEntry) -> StoreFuture<'_, ()> {
        Box::pin(self.record_audit_impl(entry))
    }
    fn audit(&self, query: AuditQuery) -> StoreFuture<'_, Vec<AuditRecord>> {
        Box::pin(self.audit_impl(query))
    }
    fn shared_secret<'a>(&'a self, name: &'a str, fresh: String) -> StoreFuture<'a, String> {
        Box::pin(self.shared_secret_impl(name, fresh))
    }
}

impl<B: Backend> WebhookStore for SqlStore<B> {
    fn claim_delivery<'a>(
        &'a self,
        owner: &'a str,
        lease: Duration,
    ) -> StoreFuture<'a, Option<DueDelivery>> {
        Box::pin(retrying("claim delivery", move || {
            self.claim_delivery_impl(owner, lease)
        }))
    }
    fn finish_attempt(&self, report: AttemptReport) -> StoreFuture<'_, bool> {
        Box::pin(retrying("finish attempt", move || {
            self.finish_attempt_impl(report.clone())
        }))
    }
    fn target(&self, study: Uuid) -> StoreFuture<'_, Option<NewTarget>> {
        Box::pin(self.target_impl(study))
    }
    fn deliveries(&self, study: Uuid) -> StoreFuture<'_, Vec<DeliveryRecord>> {
        Box::pin(self.deliveries_impl(study))
    }
    fn redeliver<'a>(&'a self, study: Uuid, delivery: &'a str) -> StoreFuture<'a, bool> {
        Box::pin(self.redeliver_impl(study, delivery))
    }
}
