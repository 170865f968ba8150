//! The compiled plans of the studies a worker process is running (issue 9): the pieces of
//! one study share its [`Plan`], so the request is parsed and validated, and each variant's
//! model, discretization and stability check and each speed's track weights are computed,
//! once per process rather than once per piece.

use std::sync::{Arc, Mutex};

use uuid::Uuid;

use crate::sim::{InputError, Plan, Study};

/// Plans kept: the workers of a process rarely run pieces of more studies than this at once,
/// and a plan evicted too early is only compiled again.
const KEPT: usize = 8;

/// A small cache of plans keyed by study id; a study's request never changes once stored.
#[derive(Default)]
pub struct PlanCache {
    /// Most recently used last.
    plans: Mutex<Vec<(Uuid, Arc<Plan>)>>,
}

impl PlanCache {
    /// The plan of `study_id`, compiled from `request_json` when it is not kept yet.
    pub fn get_or_compile(
        &self,
        study_id: Uuid,
        request_json: &str,
    ) -> Result<Arc<Plan>, InputError> {
        if let Some(plan) = self.take(study_id) {
            return Ok(self.keep(study_id, plan));
        }
        // Parsed outside the lock: a large measured profile takes a while to validate.
        let plan = Arc::new(Plan::new(Study::from_stored(request_json)?));
        Ok(self.keep(study_id, plan))
    }

    fn take(&self, study_id: Uuid) -> Option<Arc<Plan>> {
        let mut plans = self.plans.lock().expect("no panic holds the lock");
        let at = plans.iter().position(|(id, _)| *id == study_id)?;
        Some(plans.remove(at).1)
    }

    /// Keep `plan` as the most recent; if another thread compiled the same study meanwhile,
    /// keep one of the two (they are equal).
    fn keep(&self, study_id: Uuid, plan: Arc<Plan>) -> Arc<Plan> {
        let mut plans = self.plans.lock().expect("no panic holds the lock");
        if let Some(at) = plans.iter().position(|(id, _)| *id == study_id) {
            let (_, kept) = plans.remove(at);
            plans.push((study_id, Arc::clone(&kept)));
            return kept;
        }
        if plans.len() >= KEPT {
            plans.remove(0);
        }
        plans.push((study_id, Arc::clone(&plan)));
        plan
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_of_one_study_share_its_plan_and_old_plans_are_evicted() {
        let cache = PlanCache::default();
        let doc = r#"{"speeds_kmh":[60],"samples":1024,"warmup_s":0.1}"#;
        let first = Uuid::now_v7();
        let a = cache.get_or_compile(first, doc).unwrap();
        let b = cache.get_or_compile(first, doc).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        for _ in 0..KEPT {
            cache.get_or_compile(Uuid::now_v7(), doc).unwrap();
        }
        let c = cache.get_or_compile(first, doc).unwrap();
        assert!(!Arc::ptr_eq(&a, &c), "evicted after KEPT other studies");
        assert!(cache.get_or_compile(Uuid::now_v7(), "{").is_err());
    }
}
