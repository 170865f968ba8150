//! The per-tenant quotas checked inside the submit transaction: the submission rate (a
//! token bucket) and the bound on the tenant's queued pieces. What is decided lives in
//! [`bucket::admit`]; here, how SQLite stores it.

use sqlx::sqlite::SqliteConnection;

use super::now_ms;
use crate::store::bucket::{self, Admission, Bucket};
use crate::store::{NewStudy, StoreResult, TenantQuota};

/// The bucket to save with the study, or the refusal.
pub(super) async fn check(
    conn: &mut SqliteConnection,
    new: &NewStudy,
    quota: &TenantQuota,
) -> StoreResult<Admission> {
    let stored: Option<(f64, i64)> =
        sqlx::query_as("SELECT tokens, refilled_ms FROM tenant_buckets WHERE tenant = ?")
            .bind(&new.tenant)
            .fetch_optional(&mut *conn)
            .await?;
    let stored = stored.map(|(tokens, refilled_ms)| Bucket {
        tokens,
        refilled_ms,
    });
    let active = tenant_active_pieces(conn, &new.tenant).await?;
    Ok(bucket::admit(stored, active, new, quota, now_ms()))
}

pub(super) async fn save_bucket(
    conn: &mut SqliteConnection,
    tenant: &str,
    bucket: Bucket,
) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO tenant_buckets (tenant, tokens, refilled_ms) VALUES (?1, ?2, ?3) \
         ON CONFLICT (tenant) DO UPDATE SET tokens = ?2, refilled_ms = ?3",
    )
    .bind(tenant)
    .bind(bucket.tokens)
    .bind(bucket.refilled_ms)
    .execute(&mut *conn)
    .await?;
    Ok(())
}

async fn tenant_active_pieces(conn: &mut SqliteConnection, tenant: &str) -> StoreResult<u64> {
    let (n,): (i64,) = sqlx::query_as(
        "SELECT COUNT(*) FROM pieces p JOIN studies s ON s.id = p.study_id \
         WHERE s.tenant = ? AND s.status IN ('queued', 'running') \
           AND p.status IN ('queued', 'running')",
    )
    .bind(tenant)
    .fetch_one(&mut *conn)
    .await?;
    Ok(n as u64)
}
