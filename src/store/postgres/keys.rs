//! [`KeyStore`] on PostgreSQL: API keys, the audit log and the secrets the nodes share.

use sqlx::postgres::{PgConnection, PgPool};

use super::PostgresStore;
use crate::store::rows::{AuditRow, KeyRow, clamp_i64};
use crate::store::{
    AuditEntry, AuditQuery, AuditRecord, CreateKeyOutcome, KeyCredential, KeyRecord, KeyStore,
    NewKey, RevokeOutcome, Scope, StoreError, StoreFuture, StoreResult,
};

macro_rules! select_key {
    ($rest:literal) => {
        concat!(
            "SELECT id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, ",
            rfc3339!("created_at"),
            " AS created_at, ",
            rfc3339!("last_used_at"),
            " AS last_used_at, ",
            rfc3339!("revoked_at"),
            " AS revoked_at FROM api_keys ",
            $rest
        )
    };
}

async fn create_key(pool: &PgPool, new: NewKey) -> StoreResult<CreateKeyOutcome> {
    // A unique name is the constraint; ON CONFLICT tells a taken one without an error.
    let inserted = sqlx::query(
        "INSERT INTO api_keys (id, name, tenant, token_hash, scopes, max_queued_pieces, \
         submissions_per_minute, submission_burst, created_at) \
         VALUES ($1, $2, $3, $4, $5, $6, $7, $8, now()) ON CONFLICT (name) DO NOTHING",
    )
    .bind(&new.id)
    .bind(&new.name)
    .bind(&new.tenant)
    .bind(&new.token_hash)
    .bind(Scope::join(&new.scopes))
    .bind(new.quotas.max_queued_pieces.map(clamp_i64))
    .bind(new.quotas.submissions_per_minute.map(i64::from))
    .bind(new.quotas.submission_burst.map(i64::from))
    .execute(pool)
    .await?;
    if inserted.rows_affected() == 0 {
        return Ok(CreateKeyOutcome::NameTaken);
    }
    let mut conn = pool.acquire().await?;
    let created = key_by(&mut conn, By::Id, &new.id)
        .await?
        .ok_or_else(|| StoreError::Corrupt("key not stored".into()))?;
    Ok(CreateKeyOutcome::Created(created.record))
}

async fn keys(pool: &PgPool) -> StoreResult<Vec<KeyRecord>> {
    let rows: Vec<KeyRow> = sqlx::query_as(select_key!("ORDER BY api_keys.created_at, id"))
        .fetch_all(pool)
        .await?;
    rows.into_iter()
        .map(|r| r.into_credential().map(|c| c.record))
        .collect()
}

async fn key_credential(pool: &PgPool, id: &str) -> StoreResult<Option<KeyCredential>> {
    let mut conn = pool.acquire().await?;
    key_by(&mut conn, By::Id, id).await
}

async fn revoke_key(pool: &PgPool, name: &str) -> StoreResult<RevokeOutcome> {
    let mut tx = pool.begin().await?;
    let Some(found) = key_by(&mut tx, By::NameForUpdate, name).await? else {
        return Ok(RevokeOutcome::NotFound);
    };
    if found.record.revoked_at.is_some() {
        return Ok(RevokeOutcome::AlreadyRevoked(found.record));
    }
    sqlx::query("UPDATE api_keys SET revoked_at = now() WHERE name = $1")
        .bind(name)
        .execute(&mut *tx)
        .await?;
    let revoked = key_by(&mut tx, By::Name, name).await?;
    tx.commit().await?;
    let revoked = revoked.ok_or_else(|| StoreError::Corrupt("key vanished".into()))?;
    Ok(RevokeOutcome::Revoked(revoked.record))
}

async fn touch_key(pool: &PgPool, id: &str) -> StoreResult<()> {
    sqlx::query("UPDATE api_keys SET last_used_at = now() WHERE id = $1")
        .bind(id)
        .execute(pool)
        .await?;
    Ok(())
}

async fn has_keys(pool: &PgPool) -> StoreResult<bool> {
    let (any,): (bool,) = sqlx::query_as("SELECT EXISTS (SELECT 1 FROM api_keys)")
        .fetch_one(pool)
        .await?;
    Ok(any)
}

async fn record_audit(pool: &PgPool, e: AuditEntry) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO audit_log (at, key_id, key_name, tenant, action, target, client, detail) \
         VALUES (now(), $1, $2, $3, $4, $5, $6, $7)",
    )
    .bind(e.key_id)
    .bind(e.key_name)
    .bind(e.tenant)
    .bind(e.action)
    .bind(e.target)
    .bind(e.client)
    .bind(e.detail)
    .execute(pool)
    .await?;
    Ok(())
}

async fn audit(pool: &PgPool, q: AuditQuery) -> StoreResult<Vec<AuditRecord>> {
    let rows: Vec<AuditRow> = sqlx::query_as(concat!(
        "SELECT seq, ",
        rfc3339!("at"),
        " AS at, key_id, key_name, tenant, action, target, client, detail \
         FROM audit_log WHERE ($1::int8 IS NULL OR seq < $1) ORDER BY seq DESC LIMIT $2"
    ))
    .bind(q.before)
    .bind(i64::from(q.limit))
    .fetch_all(pool)
    .await?;
    Ok(rows.into_iter().map(AuditRow::into_record).collect())
}

async fn shared_secret(pool: &PgPool, name: &str, fresh: String) -> StoreResult<String> {
    sqlx::query(
        "INSERT INTO service_secrets (name, value) VALUES ($1, $2) ON CONFLICT (name) DO NOTHING",
    )
    .bind(name)
    .bind(fresh)
    .execute(pool)
    .await?;
    let (value,): (String,) = sqlx::query_as("SELECT value FROM service_secrets WHERE name = $1")
        .bind(name)
        .fetch_one(pool)
        .await?;
    Ok(value)
}

impl KeyStore for PostgresStore {
    fn create_key(&self, new: NewKey) -> StoreFuture<'_, CreateKeyOutcome> {
        Box::pin(create_key(&self.pool, new))
    }
    fn keys(&self) -> StoreFuture<'_, Vec<KeyRecord>> {
        Box::pin(keys(&self.pool))
    }
    fn key_credential<'a>(&'a self, id: &'a str) -> StoreFuture<'a, Option<KeyCredential>> {
        Box::pin(key_credential(&self.pool, id))
    }
    fn revoke_key<'a>(&'a self, name: &'a str) -> StoreFuture<'a, RevokeOutcome> {
        Box::pin(revoke_key(&self.pool, name))
    }
    fn touch_key<'a>(&'a self, id: &'a str) -> StoreFuture<'a, ()> {
        Box::pin(touch_key(&self.pool, id))
    }
    fn has_keys(&self) -> StoreFuture<'_, bool> {
        Box::pin(has_keys(&self.pool))
    }
    fn record_audit(&self, entry: AuditEntry) -> StoreFuture<'_, ()> {
        Box::pin(record_audit(&self.pool, entry))
    }
    fn audit(&self, query: AuditQuery) -> StoreFuture<'_, Vec<AuditRecord>> {
        Box::pin(audit(&self.pool, query))
    }
    fn shared_secret<'a>(&'a self, name: &'a str, fresh: String) -> StoreFuture<'a, String> {
        Box::pin(shared_secret(&self.pool, name, fresh))
    }
}

#[derive(Clone, Copy)]
enum By {
    Id,
    Name,
    /// By name, locking the row (a revocation on another node waits).
    NameForUpdate,
}

async fn key_by(
    conn: &mut PgConnection,
    by: By,
    value: &str,
) -> StoreResult<Option<KeyCredential>> {
    let sql = match by {
        By::Id => select_key!("WHERE id = $1"),
        By::Name => select_key!("WHERE name = $1"),
        By::NameForUpdate => select_key!("WHERE name = $1 FOR UPDATE"),
    };
    let row: Option<KeyRow> = sqlx::query_as(sql)
        .bind(value)
        .fetch_optional(&mut *conn)
        .await?;
    row.map(KeyRow::into_credential).transpose()
}
