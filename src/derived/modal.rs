//! The modal tables of a study's variants: computed from its document once and stored, so
//! that the reads of a queued or running study show them and a final study's figures reuse
//! them.

use std::borrow::Cow;
use std::collections::BTreeMap;

use serde::Deserialize;
use uuid::Uuid;

use crate::sim::Study;
use crate::sim::car::modal::ModalTable;
use crate::sim::car::vehicle::Variant;
use crate::sim::run::modal::{StudyModal, modal_tables};
use crate::store::{DerivedPart, Store, StoreError};

pub type Modal = StudyModal;

/// The stored tables as this version writes them (`tables` and `bounds`), or as versions
/// before the bounding cars of controlled variants did: the built-in variants' tables alone.
#[derive(Deserialize)]
#[serde(untagged)]
enum Stored {
    Current(StudyModal),
    BuiltInOnly(BTreeMap<Variant, ModalTable>),
}

/// Store the modal tables of study `id` unless they are stored already: the API calls this as
/// it queues a study (so a queued study shows them before any worker takes it), a worker as it
/// compiles a study's plan (for a study queued by a version that did not). The tables are
/// computed on the blocking pool, never on an async thread (a large car takes a while); a
/// borrowed study is copied only when they must be computed. A car whose modes cannot be
/// found stores the variants that have some; its pieces end with the error that says why.
/// Failures are logged: the final study's figures compute the tables again if none were
/// stored.
pub async fn ensure_stored(store: &dyn Store, id: Uuid, study: Cow<'_, Study>) {
    match store.derived(id, DerivedPart::Modal).await {
        Ok(Some(_)) => return,
        Ok(None) => {}
        Err(e) => tracing::warn!(study = %id, error = %e, "reading the modal tables failed"),
    }
    let study = study.into_owned();
    let Ok(json) = tokio::task::spawn_blocking(move || to_json(&modal_tables(&study))).await else {
        return;
    };
    // Those stored first are kept (two processes may race here: the tables are equal).
    if let Err(e) = store.save_modal(id, json).await {
        tracing::warn!(study = %id, error = %e, "storing the modal tables failed");
    }
}

/// The stored modal tables of study `id`, or `None` when there are none that read back.
pub(super) async fn stored(store: &dyn Store, id: Uuid) -> Result<Option<Modal>, StoreError> {
    let json = store.derived(id, DerivedPart::Modal).await?;
    Ok(json.as_deref().and_then(read))
}

fn read(json: &str) -> Option<Modal> {
    Some(match serde_json::from_str(json).ok()? {
        Stored::Current(modal) => modal,
        Stored::BuiltInOnly(tables) => StudyModal {
            tables,
            bounds: BTreeMap::new(),
        },
    })
}

/// The stored modal tables of study `id`, or (stored by a version before them, or lost)
/// computed from its document; computed too when they lack the bounding cars of a
/// controlled variant (stored by a version before those).
pub(super) async fn stored_or_computed(
    store: &dyn Store,
    id: Uuid,
    study: &Study,
) -> Result<Modal, StoreError> {
    let mut controlled = study.variants().iter().filter_map(Variant::control_law);
    Ok(match stored(store, id).await? {
        Some(modal) if controlled.all(|name| modal.bounds.contains_key(&name)) => modal,
        _ => modal_tables(study),
    })
}

pub(super) fn to_json(modal: &Modal) -> String {
    serde_json::to_string(modal).expect("modal tables are plain numbers")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::parse_study;

    #[test]
    fn tables_stored_before_the_bounding_cars_read_as_the_built_in_ones() {
        let modal = modal_tables(&parse_study(br#"{"speeds_kmh": [60]}"#).unwrap());
        let old = serde_json::to_string(&modal.tables).unwrap();
        assert_eq!(read(&old), Some(modal.clone()));
        assert_eq!(read(&to_json(&modal)), Some(modal));
        assert_eq!(read("[1]"), None);
    }
}
