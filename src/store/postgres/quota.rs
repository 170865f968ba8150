//! The per-tenant quotas checked inside the submit transaction (under the submission lock,
//! so that every node sees the bucket the previous submission left). What is decided lives
//! in [`bucket::admit`]; here, how PostgreSQL stores it. The bucket's clock is the
//! database's, so nodes with skewed clocks still agree.

use sqlx::postgres::PgConnection;

use crate::store::bucket::{self, Admission, Bucket};
use crate::store::rows::to_u64;
use crate::store::{NewStudy, StoreResult, TenantQuota};

/// The bucket to save with the study, or the refusal.
pub(super) async fn check(
    conn: &mut PgConnection,
    new: &NewStudy,
    quota: &TenantQuota,
) -> StoreResult<Admission> {
    let (now_ms, tokens, refilled_ms, active): (i64, Option<f64>, Option<i64>, i64) =
        sqlx::query_as(
            "SELECT (extract(epoch FROM clock_timestamp()) * 1000)::int8, \
                    (SELECT tokens FROM tenant_buckets WHERE tenant = $1), \
                    (SELECT refilled_ms FROM tenant_buckets WHERE tenant = $1), \
                    (SELECT COUNT(*) FROM pieces p JOIN studies s ON s.id = p.study_id \
                     WHERE s.tenant = $1 AND s.status IN ('queued', 'running') \
                       AND p.status IN ('queued', 'running'))",
        )
        .bind(&new.tenant)
        .fetch_one(&mut *conn)
        .await?;
    let stored = tokens.zip(refilled_ms).map(|(tokens, refilled_ms)| Bucket {
        tokens,
        refilled_ms,
    });
    Ok(bucket::admit(stored, to_u64(active), new, quota, now_ms))
}

pub(super) async fn save_bucket(
    conn: &mut PgConnection,
    tenant: &str,
    bucket: Bucket,
) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO tenant_buckets (tenant, tokens, refilled_ms) VALUES ($1, $2, $3) \
         ON CONFLICT (tenant) DO UPDATE SET tokens = $2, refilled_ms = $3",
    )
    .bind(tenant)
    .bind(bucket.tokens)
    .bind(bucket.refilled_ms)
    .execute(&mut *conn)
    .await?;
    Ok(())
}
