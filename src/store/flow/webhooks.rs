//! The outbox of webhooks: a study's target stored with it, its events written by the
//! transactions that change it ([`enqueue_event`]), and the leased attempts of delivery.
//!
//! An event is one row per study and event key (`study.succeeded`, or `study.progress:4`
//! for the fourth piece done), so that a transaction run twice, or a path that ends a study
//! already ended, writes nothing more. A delivery is leased like a piece: a node that dies
//! in the middle of an attempt leaves it to another once the lease runs out, which is when a
//! receiver may see an event twice (at least once is the promise).

use std::time::Duration;

use uuid::Uuid;

use super::conn::{Conn, args};
use super::{Backend, Connection, SqlStore};
use crate::store::rows::{from_row, millis, parse_id, parse_timestamp, to_u64};
use crate::store::webhooks::{
    AttemptRecord, AttemptReport, DeliveryRecord, DueDelivery, NewTarget, Outcome,
};
use crate::store::{StoreError, StoreResult};

pub(super) struct DueRow {
    id: String,
    study_id: String,
    event_type: String,
    pieces_done: i64,
    pieces_total: i64,
    attempts: i64,
    created_at: String,
    url: String,
    secret: String,
    now_ms: i64,
    window_start_ms: i64,
}
from_row!(DueRow {
    id,
    study_id,
    event_type,
    pieces_done,
    pieces_total,
    attempts,
    created_at,
    url,
    secret,
    now_ms,
    window_start_ms,
});

pub(super) struct DeliveryRow {
    id: String,
    event_type: String,
    status: String,
    attempts: i64,
    created_at: String,
    next_attempt_at: Option<String>,
}
from_row!(DeliveryRow {
    id,
    event_type,
    status,
    attempts,
    created_at,
    next_attempt_at,
});

pub(super) struct AttemptRow {
    delivery_id: String,
    attempt: i64,
    at: String,
    outcome: String,
    response_code: Option<i64>,
    latency_ms: i64,
    error: Option<String>,
    next_attempt_at: Option<String>,
}
from_row!(AttemptRow {
    delivery_id,
    attempt,
    at,
    outcome,
    response_code,
    latency_ms,
    error,
    next_attempt_at,
});

fn count(n: i64) -> u32 {
    u32::try_from(n.max(0)).unwrap_or(u32::MAX)
}

impl DueRow {
    fn into_due(self) -> StoreResult<DueDelivery> {
        let created_at = parse_timestamp(&format!("delivery {}", self.id), self.created_at)?;
        Ok(DueDelivery {
            study_id: parse_id(&self.study_id)?,
            id: self.id,
            event_type: self.event_type,
            pieces_done: count(self.pieces_done),
            pieces_total: count(self.pieces_total),
            attempt: count(self.attempts),
            created_at,
            url: self.url,
            secret: self.secret,
            now_ms: self.now_ms,
            window_start_ms: self.window_start_ms,
        })
    }
}

impl AttemptRow {
    fn into_record(self) -> StoreResult<AttemptRecord> {
        let what = format!("attempt {} of delivery {}", self.attempt, self.delivery_id);
        let stamp = |text: String| parse_timestamp(&what, text);
        Ok(AttemptRecord {
            attempt: count(self.attempt),
            at: stamp(self.at)?,
            outcome: self.outcome,
            response_code: self.response_code.and_then(|c| u16::try_from(c).ok()),
            latency_ms: to_u64(self.latency_ms),
            error: self.error,
            next_attempt_at: self.next_attempt_at.map(stamp).transpose()?,
        })
    }
}

impl DeliveryRow {
    /// The delivery without its attempts.
    fn into_record(self) -> StoreResult<DeliveryRecord> {
        let what = format!("delivery {}", self.id);
        let stamp = |text: String| parse_timestamp(&what, text);
        Ok(DeliveryRecord {
            created_at: stamp(self.created_at)?,
            next_attempt_at: self.next_attempt_at.map(stamp).transpose()?,
            id: self.id,
            event_type: self.event_type,
            status: self.status,
            attempts: count(self.attempts),
            log: Vec::new(),
        })
    }
}

/// The events a target names, as stored: comma-delimited with a comma at each end.
pub(super) fn stored_events(events: &[String]) -> String {
    format!(",{},", events.join(","))
}

/// Store where the study's events go (in the submission's transaction).
pub(super) async fn insert_target<B: Backend>(
    conn: &mut Connection<B>,
    id: Uuid,
    target: &NewTarget,
) -> StoreResult<()> {
    let events = stored_events(&target.events);
    let row = args![id, &target.url, &events, &target.secret];
    conn.execute(B::SQL.webhooks.insert_target, row).await?;
    Ok(())
}

/// Write the event of the study's state as this transaction leaves it, if its target wants
/// it: its end, or a piece done while it runs.
pub(super) async fn enqueue_event<B: Backend>(
    conn: &mut Connection<B>,
    id: Uuid,
) -> StoreResult<()> {
    conn.execute(B::SQL.webhooks.enqueue, args![id]).await?;
    Ok(())
}

impl<B: Backend> SqlStore<B> {
    pub(super) async fn claim_delivery_impl(
        &self,
        owner: &str,
        lease: Duration,
    ) -> StoreResult<Option<DueDelivery>> {
        let sql = &B::SQL.webhooks;
        let mut tx = self.begin_write().await?;
        let Some((id,)) = tx.fetch_optional::<(String,)>(sql.due, &[]).await? else {
            return Ok(None);
        };
        tx.execute(sql.take, args![owner, millis(lease), &id])
            .await?;
        let row: DueRow = tx.fetch_one(sql.claimed, args![&id]).await?;
        tx.commit().await?;
        row.into_due().map(Some)
    }

    pub(super) async fn finish_attempt_impl(&self, r: AttemptReport) -> StoreResult<bool> {
        let sql = &B::SQL.webhooks;
        let delay = match r.outcome {
            Outcome::Retry { after_ms } => Some(after_ms.max(0)),
            _ => None,
        };
        let code = r.response_code.map(i64::from);
        let latency = i64::try_from(r.latency_ms).unwrap_or(i64::MAX);
        let mut tx = self.begin_write().await?;
        let logged = args![
            &r.delivery_id,
            r.attempt,
            r.outcome.as_str(),
            code,
            latency,
            &r.error,
            delay
        ];
        tx.execute(sql.log_attempt, logged).await?;
        let settle = args![
            r.outcome.status(),
            delay,
            &r.delivery_id,
            r.attempt,
            r.owner.as_str()
        ];
        let settled = tx.execute(sql.finish, settle).await? == 1;
        tx.commit().await?;
        Ok(settled)
    }

    pub(super) async fn target_impl(&self, study: Uuid) -> StoreResult<Option<NewTarget>> {
        let mut conn = self.reader.acquire().await?;
        let sql = B::SQL.webhooks.target;
        let row: Option<(String, String, String)> = conn.fetch_optional(sql, args![study]).await?;
        Ok(row.map(|(url, events, secret)| NewTarget {
            url,
            events: events
                .split(',')
                .filter(|e| !e.is_empty())
                .map(String::from)
                .collect(),
            secret,
        }))
    }

    pub(super) async fn deliveries_impl(&self, study: Uuid) -> StoreResult<Vec<DeliveryRecord>> {
        let sql = &B::SQL.webhooks;
        let mut conn = self.reader.acquire().await?;
        let rows: Vec<DeliveryRow> = conn.fetch_all(sql.list, args![study]).await?;
        let attempts: Vec<AttemptRow> = conn.fetch_all(sql.attempts, args![study]).await?;
        let mut out: Vec<DeliveryRecord> = rows
            .into_iter()
            .map(DeliveryRow::into_record)
            .collect::<StoreResult<_>>()?;
        for a in attempts {
            let delivery = out.iter_mut().find(|d| d.id == a.delivery_id);
            let delivery = delivery.ok_or_else(|| {
                StoreError::Corrupt(format!("attempt of an unknown delivery {}", a.delivery_id))
            })?;
            delivery.log.push(a.into_record()?);
        }
        Ok(out)
    }

    pub(super) async fn redeliver_impl(&self, study: Uuid, delivery: &str) -> StoreResult<bool> {
        let mut conn = self.writer.acquire().await?;
        let sql = B::SQL.webhooks.redeliver;
        Ok(conn.execute(sql, args![study, delivery]).await? == 1)
    }
}
