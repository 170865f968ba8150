//! The derived figures of a study and its progress alone, on PostgreSQL.

use sqlx::postgres::PgPool;
use uuid::Uuid;

use super::super::{Derived, DerivedPart, StoreResult};

pub(super) async fn derived(
    pool: &PgPool,
    id: Uuid,
    part: DerivedPart,
) -> StoreResult<Option<String>> {
    let query = select(part);
    let row: Option<(Option<String>,)> = sqlx::query_as(query)
        .bind(id.to_string())
        .fetch_optional(pool)
        .await?;
    Ok(row.and_then(|(v,)| v))
}

pub(super) async fn save_modal(pool: &PgPool, id: Uuid, modal: String) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO derived (study_id, modal) VALUES ($1::uuid, $2) \
         ON CONFLICT (study_id) DO UPDATE SET modal = COALESCE(derived.modal, EXCLUDED.modal)",
    )
    .bind(id.to_string())
    .bind(modal)
    .execute(pool)
    .await?;
    Ok(())
}

pub(super) async fn save_derived(pool: &PgPool, id: Uuid, d: Derived) -> StoreResult<()> {
    sqlx::query(
        "INSERT INTO derived (study_id, modal, results, power, report) \
         VALUES ($1::uuid, $2, $3, $4, $5) \
         ON CONFLICT (study_id) DO UPDATE SET modal = EXCLUDED.modal, \
         results = EXCLUDED.results, power = EXCLUDED.power, report = EXCLUDED.report",
    )
    .bind(id.to_string())
    .bind(d.modal)
    .bind(d.results)
    .bind(d.power)
    .bind(d.report)
    .execute(pool)
    .await?;
    Ok(())
}

/// The query of one derived figure (sqlx takes only static SQL).
fn select(part: DerivedPart) -> &'static str {
    match part {
        DerivedPart::Modal => "SELECT modal FROM derived WHERE study_id = $1::uuid",
        DerivedPart::Results => "SELECT results FROM derived WHERE study_id = $1::uuid",
        DerivedPart::Power => "SELECT power FROM derived WHERE study_id = $1::uuid",
        DerivedPart::Report => "SELECT report FROM derived WHERE study_id = $1::uuid",
    }
}
