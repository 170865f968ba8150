//! Submitting, reading, listing and cancelling studies, and their derived figures.

use uuid::Uuid;

use super::conn::{Conn, args};
use super::webhooks;
use super::{Backend, Connection, SqlStore};
use crate::store::bucket::{self, Admission, Bucket};
use crate::store::rows::{StudyRow, over_bound, parse_id, replay, request_hash, to_u64};
use crate::store::{
    CancelOutcome, Derived, DerivedPart, ListQuery, NewStudy, StoreError, StoreResult, StudyRecord,
    StudyStatus, SubmitOutcome, Tenant, TenantQuota,
};

/// `$1` tenant, `$2` tokens, `$3` refilled_ms: the tenant's bucket stored (the same SQL on
/// both backends).
const SAVE_BUCKET: &str = "INSERT INTO tenant_buckets (tenant, tokens, refilled_ms) \
                           VALUES ($1, $2, $3) \
                           ON CONFLICT (tenant) DO UPDATE SET tokens = $2, refilled_ms = $3";

impl<B: Backend> SqlStore<B> {
    /// One transaction, serialized with every other submission: the replay of a known
    /// idempotency key, then the tenant's quotas, then the queue bound, then the study.
    pub(super) async fn submit_impl(&self, new: NewStudy) -> StoreResult<SubmitOutcome> {
        let sql = &B::SQL.studies;
        let hash = request_hash(&new);
        let mut tx = self.begin_write().await?;
        if let Some(lock) = sql.lock_submissions {
            tx.execute(lock, &[]).await?;
        }
        if let Some(key) = &new.idempotency_key {
            let found: Option<(String, String)> = tx
                .fetch_optional(sql.find_key, args![&new.tenant, key])
                .await?;
            if let Some((id, stored_hash)) = found {
                let id = parse_id(&id)?;
                return replay(
                    id,
                    &stored_hash,
                    &hash,
                    fetch_study::<B>(&mut tx, id).await?,
                );
            }
        }
        let bucket = match &new.quota {
            Some(quota) => match admission::<B>(&mut tx, &new, quota).await? {
                Admission::Admitted(bucket) => Some(bucket),
                Admission::Refused(refused) => return Ok(refused),
            },
            None => None,
        };
        if let Some(full) = over_bound(active_pieces::<B>(&mut tx).await?, &new) {
            return Ok(full);
        }
        let id = Uuid::now_v7();
        insert_study::<B>(&mut tx, id, &new, &hash).await?;
        if let Some(Bucket {
            tokens,
            refilled_ms,
        }) = bucket
        {
            let save = args![&new.tenant, tokens, refilled_ms];
            tx.execute(SAVE_BUCKET, save).await?;
        }
        if let Some(notify) = sql.notify_work {
            // Delivered when the transaction commits.
            tx.execute(notify, &[]).await?;
        }
        let record = fetch_study::<B>(&mut tx, id).await?;
        tx.commit().await?;
        record
            .map(SubmitOutcome::Created)
            .ok_or_else(|| StoreError::Corrupt(format!("study {id} not stored")))
    }

    pub(super) async fn study_impl(&self, id: Uuid) -> StoreResult<Option<StudyRecord>> {
        let mut conn = self.reader.acquire().await?;
        fetch_study::<B>(&mut conn, id).await
    }

    pub(super) async fn progress_impl(&self, id: Uuid) -> StoreResult<Option<StudyRecord>> {
        let mut conn = self.reader.acquire().await?;
        let row: Option<StudyRow> = conn
            .fetch_optional(B::SQL.studies.progress, args![id])
            .await?;
        row.map(StudyRow::into_record).transpose()
    }

    pub(super) async fn list_impl(&self, q: ListQuery) -> StoreResult<Vec<StudyRecord>> {
        let mut conn = self.reader.acquire().await?;
        let status = q.status.map(StudyStatus::as_str);
        let before = q.before.map(|id| id.to_string());
        let tenant = q.tenant.as_ref().map(Tenant::as_str);
        let filter = args![status, before.as_deref(), q.limit, tenant];
        let rows: Vec<StudyRow> = conn.fetch_all(B::SQL.studies.list, filter).await?;
        rows.into_iter().map(StudyRow::into_record).collect()
    }

    pub(super) async fn piece_results_impl(&self, id: Uuid) -> StoreResult<Vec<String>> {
        let mut conn = self.reader.acquire().await?;
        let sql = B::SQL.studies.piece_results;
        let rows: Vec<(String,)> = conn.fetch_all(sql, args![id]).await?;
        Ok(rows.into_iter().map(|(r,)| r).collect())
    }

    /// Running pieces are cancelled too: their workers' next heartbeat fails and their
    /// results are refused, so nothing computed after the cancel is stored.
    pub(super) async fn cancel_impl(&self, id: Uuid) -> StoreResult<CancelOutcome> {
        let sql = &B::SQL.studies;
        let mut tx = self.begin_write().await?;
        lock_study_and_pieces::<B>(&mut tx, id).await?;
        let Some(record) = fetch_study::<B>(&mut tx, id).await? else {
            return Ok(CancelOutcome::NotFound);
        };
        match record.status {
            StudyStatus::Succeeded | StudyStatus::Failed => {
                return Ok(CancelOutcome::AlreadyFinal(record));
            }
            StudyStatus::Cancelled => return Ok(CancelOutcome::Cancelled(record)),
            StudyStatus::Queued | StudyStatus::Running => {}
        }
        tx.execute(sql.cancel, args![id]).await?;
        tx.execute(sql.cancel_pieces, args![id]).await?;
        webhooks::enqueue_event::<B>(&mut tx, id).await?;
        let record = fetch_study::<B>(&mut tx, id).await?;
        tx.commit().await?;
        record
            .map(CancelOutcome::Cancelled)
            .ok_or_else(|| StoreError::Corrupt(format!("study {id} vanished")))
    }

    pub(super) async fn derived_impl(
        &self,
        id: Uuid,
        part: DerivedPart,
    ) -> StoreResult<Option<String>> {
        let sql = &B::SQL.derived;
        let query = match part {
            DerivedPart::Modal => sql.modal,
            DerivedPart::Results => sql.results,
            DerivedPart::Power => sql.power,
            DerivedPart::Report => sql.report,
        };
        let mut conn = self.reader.acquire().await?;
        let row: Option<(Option<String>,)> = conn.fetch_optional(query, args![id]).await?;
        Ok(row.and_then(|(v,)| v))
    }

    pub(super) async fn save_modal_impl(&self, id: Uuid, modal: String) -> StoreResult<()> {
        let mut conn = self.writer.acquire().await?;
        let sql = B::SQL.derived.save_modal;
        conn.execute(sql, args![id, &modal]).await?;
        Ok(())
    }

    pub(super) async fn save_derived_impl(&self, id: Uuid, d: Derived) -> StoreResult<()> {
        let mut conn = self.writer.acquire().await?;
        let figures = args![id, &d.modal, &d.results, &d.power, &d.report];
        conn.execute(B::SQL.derived.save_all, figures).await?;
        Ok(())
    }
}

/// Lock the study, then its pieces (PostgreSQL; SQLite's write transaction holds them), as a
/// transaction that changes the study and every piece of it must.
pub(super) async fn lock_study_and_pieces<B: Backend>(
    conn: &mut Connection<B>,
    id: Uuid,
) -> StoreResult<()> {
    for lock in [B::SQL.lock_study, B::SQL.lock_pieces]
        .into_iter()
        .flatten()
    {
        conn.execute(lock, args![id]).await?;
    }
    Ok(())
}

/// The study with its request, read inside a transaction or on a reader.
async fn fetch_study<B: Backend>(
    conn: &mut Connection<B>,
    id: Uuid,
) -> StoreResult<Option<StudyRecord>> {
    let row: Option<StudyRow> = conn.fetch_optional(B::SQL.studies.by_id, args![id]).await?;
    row.map(StudyRow::into_record).transpose()
}

/// Pieces (queued, running) of studies that are still live: the queue depth.
pub(super) async fn active_pieces<B: Backend>(conn: &mut Connection<B>) -> StoreResult<(u64, u64)> {
    let sql = B::SQL.studies.active_pieces;
    let (queued, running): (i64, i64) = conn.fetch_one(sql, &[]).await?;
    Ok((to_u64(queued), to_u64(running)))
}

/// The tenant's quotas, on the two facts both backends store (its token bucket, its live
/// pieces) and the database's clock, so that nodes with skewed clocks still agree. What is
/// decided lives in [`bucket::admit`].
async fn admission<B: Backend>(
    conn: &mut Connection<B>,
    new: &NewStudy,
    quota: &TenantQuota,
) -> StoreResult<Admission> {
    let sql = B::SQL.studies.quota;
    let (now_ms, tokens, refilled_ms, active): (i64, Option<f64>, Option<i64>, i64) =
        conn.fetch_one(sql, args![&new.tenant]).await?;
    let stored = tokens.zip(refilled_ms).map(|(tokens, refilled_ms)| Bucket {
        tokens,
        refilled_ms,
    });
    Ok(bucket::admit(stored, to_u64(active), new, quota, now_ms))
}

async fn insert_study<B: Backend>(
    conn: &mut Connection<B>,
    id: Uuid,
    new: &NewStudy,
    hash: &str,
) -> StoreResult<()> {
    let sql = &B::SQL.studies;
    let study = args![
        id,
        &new.tenant,
        &new.request_json,
        hash,
        &new.idempotency_key,
        new.pieces_total
    ];
    conn.execute(sql.insert, study).await?;
    conn.execute(sql.insert_pieces, args![id, new.pieces_total])
        .await?;
    if let Some(target) = &new.notify {
        webhooks::insert_target::<B>(conn, id, target).await?;
    }
    Ok(())
}
