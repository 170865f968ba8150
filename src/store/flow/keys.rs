//! [`crate::store::KeyStore`]: API keys, the audit log and the secrets the nodes share.

use super::conn::{Conn, args};
use super::{Backend, Connection, SqlStore};
use crate::store::rows::{AuditRow, KeyRow, clamp_i64};
use crate::store::{
    AuditEntry, AuditQuery, AuditRecord, CreateKeyOutcome, KeyCredential, KeyRecord, NewKey,
    RevokeOutcome, Scope, StoreError, StoreResult,
};

// Statements that read the same on both backends.
const ANY_KEY: &str = "SELECT EXISTS (SELECT 1 FROM api_keys)";
const INSERT_SECRET: &str = "INSERT INTO service_secrets (name, value) VALUES ($1, $2) \
                             ON CONFLICT (name) DO NOTHING";
const SECRET: &str = "SELECT value FROM service_secrets WHERE name = $1";

impl<B: Backend> SqlStore<B> {
    pub(super) async fn create_key_impl(&self, new: NewKey) -> StoreResult<CreateKeyOutcome> {
        let sql = &B::SQL.keys;
        let scopes = Scope::join(&new.scopes);
        let q = new.quotas;
        let notify = new.notify.as_ref();
        let events = notify.map(|n| super::webhooks::stored_events(&n.events));
        let key = args![
            &new.id,
            &new.name,
            &new.tenant,
            &new.token_hash,
            &scopes,
            q.max_queued_pieces.map(clamp_i64),
            q.submissions_per_minute,
            q.submission_burst,
            notify.map(|n| n.url.as_str()),
            &events,
            notify.map(|n| n.secret.as_str()),
        ];
        let mut tx = self.begin_write().await?;
        // Names are unique: the insert tells a taken one without an error.
        if tx.execute(sql.insert, key).await? == 0 {
            return Ok(CreateKeyOutcome::NameTaken);
        }
        let created = key_by::<B>(&mut tx, sql.by_id, &new.id).await?;
        tx.commit().await?;
        let created = created.ok_or_else(|| StoreError::Corrupt("key not stored".into()))?;
        Ok(CreateKeyOutcome::Created(Box::new(created.record)))
    }

    pub(super) async fn keys_impl(&self) -> StoreResult<Vec<KeyRecord>> {
        let mut conn = self.reader.acquire().await?;
        let rows: Vec<KeyRow> = conn.fetch_all(B::SQL.keys.all, &[]).await?;
        rows.into_iter()
            .map(|r| r.into_credential().map(|c| c.record))
            .collect()
    }

    pub(super) async fn key_credential_impl(&self, id: &str) -> StoreResult<Option<KeyCredential>> {
        let mut conn = self.reader.acquire().await?;
        key_by::<B>(&mut conn, B::SQL.keys.by_id, id).await
    }

    /// The first revocation stands: a second one changes nothing.
    pub(super) async fn revoke_key_impl(&self, name: &str) -> StoreResult<RevokeOutcome> {
        let sql = &B::SQL.keys;
        let mut tx = self.begin_write().await?;
        let Some(found) = key_by::<B>(&mut tx, sql.by_name_locked, name).await? else {
            return Ok(RevokeOutcome::NotFound);
        };
        if found.record.revoked_at.is_some() {
            return Ok(RevokeOutcome::AlreadyRevoked(found.record));
        }
        tx.execute(sql.revoke, args![name]).await?;
        let revoked = key_by::<B>(&mut tx, sql.by_name, name).await?;
        tx.commit().await?;
        let revoked = revoked.ok_or_else(|| StoreError::Corrupt("key vanished".into()))?;
        Ok(RevokeOutcome::Revoked(revoked.record))
    }

    pub(super) async fn touch_key_impl(&self, id: &str) -> StoreResult<()> {
        let mut conn = self.writer.acquire().await?;
        conn.execute(B::SQL.keys.touch, args![id]).await?;
        Ok(())
    }

    pub(super) async fn has_keys_impl(&self) -> StoreResult<bool> {
        let mut conn = self.reader.acquire().await?;
        let (any,): (bool,) = conn.fetch_one(ANY_KEY, &[]).await?;
        Ok(any)
    }

    pub(super) async fn record_audit_impl(&self, e: AuditEntry) -> StoreResult<()> {
        let entry = args![
            &e.key_id,
            &e.key_name,
            &e.tenant,
            &e.action,
            &e.target,
            &e.client,
            &e.detail
        ];
        let mut conn = self.writer.acquire().await?;
        conn.execute(B::SQL.keys.insert_audit, entry).await?;
        Ok(())
    }

    pub(super) async fn audit_impl(&self, q: AuditQuery) -> StoreResult<Vec<AuditRecord>> {
        let mut conn = self.reader.acquire().await?;
        let page = args![q.before, q.limit];
        let rows: Vec<AuditRow> = conn.fetch_all(B::SQL.keys.audit, page).await?;
        rows.into_iter().map(AuditRow::into_record).collect()
    }

    /// The first node to ask stores `fresh`; every node then reads what is stored.
    pub(super) async fn shared_secret_impl(
        &self,
        name: &str,
        fresh: String,
    ) -> StoreResult<String> {
        let mut conn = self.writer.acquire().await?;
        conn.execute(INSERT_SECRET, args![name, &fresh]).await?;
        let (value,): (String,) = conn.fetch_one(SECRET, args![name]).await?;
        Ok(value)
    }
}

/// The key that `sql` selects by `value` (an id or a name).
async fn key_by<B: Backend>(
    conn: &mut Connection<B>,
    sql: &'static str,
    value: &str,
) -> StoreResult<Option<KeyCredential>> {
    let row: Option<KeyRow> = conn.fetch_optional(sql, args![value]).await?;
    row.map(KeyRow::into_credential).transpose()
}
