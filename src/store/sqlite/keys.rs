//! [`KeyStore`] on SQLite: API keys and the audit log.

use sqlx::sqlite::SqliteConnection;

use super::SqliteStore;
use crate::store::rows::{AuditRow, KeyRow, clamp_i64};
use crate::store::{
    AuditEntry, AuditQuery, AuditRecord, CreateKeyOutcome, KeyCredential, KeyRecord, KeyStore,
    NewKey, RevokeOutcome, Scope, StoreError, StoreFuture, StoreResult,
};

macro_rules! select_key {
    ($rest:literal) => {
        concat!(
            "SELECT id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, created_at, last_used_at, revoked_at \
             FROM api_keys ",
            $rest
        )
    };
}

impl SqliteStore {
    async fn create_key_impl(&self, new: NewKey) -> StoreResult<CreateKeyOutcome> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        if key_by(&mut tx, By::Name, &new.name).await?.is_some() {
            return Ok(CreateKeyOutcome::NameTaken);
        }
        sqlx::query(concat!(
            "INSERT INTO api_keys (id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, created_at) \
             VALUES (?, ?, ?, ?, ?, ?, ?, ?, ",
            now_sql!(),
            ")"
        ))
        .bind(&new.id)
        .bind(&new.name)
        .bind(&new.tenant)
        .bind(&new.token_hash)
        .bind(Scope::join(&new.scopes))
        .bind(new.quotas.max_queued_pieces.map(clamp_i64))
        .bind(new.quotas.submissions_per_minute)
        .bind(new.quotas.submission_burst)
        .execute(&mut *tx)
        .await?;
        let created = key_by(&mut tx, By::Id, &new.id).await?;
        tx.commit().await?;
        let created = created.ok_or_else(|| StoreError::Corrupt("key not stored".into()))?;
        Ok(CreateKeyOutcome::Created(created.record))
    }

    async fn keys_impl(&self) -> StoreResult<Vec<KeyRecord>> {
        let rows: Vec<KeyRow> = sqlx::query_as(select_key!("ORDER BY created_at, id"))
            .fetch_all(&self.reader)
            .await?;
        rows.into_iter()
            .map(|r| r.into_credential().map(|c| c.record))
            .collect()
    }

    async fn key_credential_impl(&self, id: &str) -> StoreResult<Option<KeyCredential>> {
        let mut conn = self.reader.acquire().await?;
        key_by(&mut conn, By::Id, id).await
    }

    async fn revoke_key_impl(&self, name: &str) -> StoreResult<RevokeOutcome> {
        let mut tx = self.writer.begin_with("BEGIN IMMEDIATE").await?;
        let Some(found) = key_by(&mut tx, By::Name, name).await? else {
            return Ok(RevokeOutcome::NotFound);
        };
        if found.record.revoked_at.is_some() {
            return Ok(RevokeOutcome::AlreadyRevoked(found.record));
        }
        sqlx::query(concat!(
            "UPDATE api_keys SET revoked_at = ",
            now_sql!(),
            " WHERE name = ?"
        ))
        .bind(name)
        .execute(&mut *tx)
        .await?;
        let revoked = key_by(&mut tx, By::Name, name).await?;
        tx.commit().await?;
        let revoked = revoked.ok_or_else(|| StoreError::Corrupt("key vanished".into()))?;
        Ok(RevokeOutcome::Revoked(revoked.record))
    }

    async fn touch_key_impl(&self, id: &str) -> StoreResult<()> {
        sqlx::query(concat!(
            "UPDATE api_keys SET last_used_at = ",
            now_sql!(),
            " WHERE id = ?"
        ))
        .bind(id)
        .execute(&self.writer)
        .await?;
        Ok(())
    }

    async fn has_keys_impl(&self) -> StoreResult<bool> {
        let (any,): (bool,) = sqlx::query_as("SELECT EXISTS (SELECT 1 FROM api_keys)")
            .fetch_one(&self.reader)
            .await?;
        Ok(any)
    }

    async fn record_audit_impl(&self, e: AuditEntry) -> StoreResult<()> {
        sqlx::query(concat!(
            "INSERT INTO audit_log (at, key_id, key_name, tenant, action, target, client, detail) \
             VALUES (",
            now_sql!(),
            ", ?, ?, ?, ?, ?, ?, ?)"
        ))
        .bind(e.key_id)
        .bind(e.key_name)
        .bind(e.tenant)
        .bind(e.action)
        .bind(e.target)
        .bind(e.client)
        .bind(e.detail)
        .execute(&self.writer)
        .await?;
        Ok(())
    }

    async fn audit_impl(&self, q: AuditQuery) -> StoreResult<Vec<AuditRecord>> {
        let rows: Vec<AuditRow> = sqlx::query_as(
            "SELECT seq, at, key_id, key_name, tenant, action, target, client, detail \
             FROM audit_log WHERE (?1 IS NULL OR seq < ?1) ORDER BY seq DESC LIMIT ?2",
        )
        .bind(q.before)
        .bind(i64::from(q.limit))
        .fetch_all(&self.reader)
        .await?;
        Ok(rows.into_iter().map(AuditRow::into_record).collect())
    }
}

impl SqliteStore {
    async fn shared_secret_impl(&self, name: &str, fresh: String) -> StoreResult<String> {
        sqlx::query(
            "INSERT INTO service_secrets (name, value) VALUES (?, ?) ON CONFLICT (name) DO NOTHING",
        )
        .bind(name)
        .bind(fresh)
        .execute(&self.writer)
        .await?;
        let (value,): (String,) =
            sqlx::query_as("SELECT value FROM service_secrets WHERE name = ?")
                .bind(name)
                .fetch_one(&self.writer)
                .await?;
        Ok(value)
    }
}

impl KeyStore for SqliteStore {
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

#[derive(Clone, Copy)]
enum By {
    Id,
    Name,
}

async fn key_by(
    conn: &mut SqliteConnection,
    by: By,
    value: &str,
) -> StoreResult<Option<KeyCredential>> {
    let sql = match by {
        By::Id => select_key!("WHERE id = ?"),
        By::Name => select_key!("WHERE name = ?"),
    };
    let row: Option<KeyRow> = sqlx::query_as(sql)
        .bind(value)
        .fetch_optional(&mut *conn)
        .await?;
    row.map(KeyRow::into_credential).transpose()
}
