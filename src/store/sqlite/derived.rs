//! The derived figures of a study and its progress alone, on SQLite.

use uuid::Uuid;

use super::super::rows::StudyRow;
use super::super::{Derived, DerivedPart, StoreResult, StudyRecord};
use super::SqliteStore;

impl SqliteStore {
    pub(super) async fn progress_impl(&self, id: Uuid) -> StoreResult<Option<StudyRecord>> {
        let row: Option<StudyRow> = sqlx::query_as(select_study!("NULL", "WHERE s.id = ?"))
            .bind(id.to_string())
            .fetch_optional(&self.reader)
            .await?;
        row.map(StudyRow::into_record).transpose()
    }

    pub(super) async fn derived_impl(
        &self,
        id: Uuid,
        part: DerivedPart,
    ) -> StoreResult<Option<String>> {
        let query = select(part);
        let row: Option<(Option<String>,)> = sqlx::query_as(query)
            .bind(id.to_string())
            .fetch_optional(&self.reader)
            .await?;
        Ok(row.and_then(|(v,)| v))
    }

    pub(super) async fn save_modal_impl(&self, id: Uuid, modal: String) -> StoreResult<()> {
        sqlx::query(
            "INSERT INTO derived (study_id, modal) VALUES (?, ?) \
             ON CONFLICT (study_id) DO UPDATE SET modal = COALESCE(derived.modal, excluded.modal)",
        )
        .bind(id.to_string())
        .bind(modal)
        .execute(&self.writer)
        .await?;
        Ok(())
    }

    pub(super) async fn save_derived_impl(&self, id: Uuid, d: Derived) -> StoreResult<()> {
        sqlx::query(
            "INSERT INTO derived (study_id, modal, results, power, report) VALUES (?, ?, ?, ?, ?) \
             ON CONFLICT (study_id) DO UPDATE SET modal = excluded.modal, \
             results = excluded.results, power = excluded.power, report = excluded.report",
        )
        .bind(id.to_string())
        .bind(d.modal)
        .bind(d.results)
        .bind(d.power)
        .bind(d.report)
        .execute(&self.writer)
        .await?;
        Ok(())
    }
}

/// The query of one derived figure (sqlx takes only static SQL).
fn select(part: DerivedPart) -> &'static str {
    match part {
        DerivedPart::Modal => "SELECT modal FROM derived WHERE study_id = ?",
        DerivedPart::Results => "SELECT results FROM derived WHERE study_id = ?",
        DerivedPart::Power => "SELECT power FROM derived WHERE study_id = ?",
        DerivedPart::Report => "SELECT report FROM derived WHERE study_id = ?",
    }
}
