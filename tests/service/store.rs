//! The queue itself, without HTTP, on the backend of the run (see `support`): leases,
//! fencing by attempt, giving up, taking over only dead nodes' leases, cancels that refuse
//! running results, deletes that fence every later write, purges of ended studies only,
//! admission, and claims racing from many tasks at once.

use std::collections::HashSet;
use std::sync::Arc;
use std::time::Duration;

use futures::future::join_all;
use metrodyn::store::webhooks::{AttemptReport, Outcome};
use metrodyn::store::{
    Claim, Completion, Derived, DerivedPart, Failure, FailureKind, MAX_ATTEMPTS, NewStudy,
    NewTarget, Refusal, Store, StoreError, StudyStatus, SubmitOutcome,
};
use metrodyn::worker::{NodeId, take_over_dead_leases};

use crate::support::TestDatabase;

async fn open() -> (TestDatabase, Arc<dyn Store>) {
    let database = TestDatabase::new();
    let store = metrodyn::store::open(&database.location()).await.unwrap();
    (database, store)
}

fn new_study(pieces: u32) -> NewStudy {
    NewStudy {
        request_json: format!("{{\"pieces\": {pieces}}}"),
        pieces_total: pieces,
        idempotency_key: None,
        max_active_pieces: 100,
        tenant: metrodyn::store::Tenant::DEFAULT,
        quota: None,
        notify: None,
        notify_own: false,
    }
}

async fn submit(store: &dyn Store, pieces: u32) -> uuid::Uuid {
    submit_new(store, new_study(pieces)).await
}

async fn submit_new(store: &dyn Store, new: NewStudy) -> uuid::Uuid {
    match store.submit(new).await.unwrap() {
        SubmitOutcome::Created(record) => record.id,
        other => panic!("not created: {other:?}"),
    }
}

async fn claim(store: &dyn Store, lease: Duration) -> Option<Claim> {
    store.claim("test-worker", lease).await.unwrap()
}

async fn refused(store: &dyn Store, reason: Refusal) -> u64 {
    let stats = store.stats().await.unwrap();
    stats
        .refused_writes
        .iter()
        .find(|(r, _)| *r == reason)
        .map_or(0, |(_, n)| *n)
}

const LONG: Duration = Duration::from_secs(30);

/// Whether the store keeps `result` as the piece of `key`'s result (a lost claim's is refused).
async fn saves(store: &dyn Store, key: metrodyn::store::ClaimKey, result: &str) -> bool {
    store
        .complete(key, result.into(), 1.0)
        .await
        .unwrap()
        .saved()
}

#[tokio::test]
async fn a_claim_whose_lease_expired_is_taken_over_and_the_old_attempt_is_fenced() {
    let (_db, store) = open().await;
    let store = &*store;
    let id = submit(store, 1).await;
    let stale = claim(store, Duration::ZERO).await.expect("first claim");
    assert_eq!(stale.key.attempt, 1);
    tokio::time::sleep(Duration::from_millis(5)).await;
    let fresh = claim(store, LONG).await.expect("taken over");
    assert_eq!(
        (fresh.key.study_id, fresh.key.index, fresh.key.attempt),
        (id, 0, 2)
    );
    // The stalled worker can neither renew nor save, and its refusal is counted.
    assert!(!store.heartbeat(stale.key, LONG).await.unwrap());
    assert!(!saves(store, stale.key, "{}").await);
    assert_eq!(refused(store, Refusal::LeaseLost).await, 1);
    assert!(store.heartbeat(fresh.key, LONG).await.unwrap());
    assert!(saves(store, fresh.key, "{\"r\": 2}").await);
    // Saving again with the same attempt (a worker whose first save committed but whose
    // answer was lost with the database) changes nothing and is no refusal: one result row
    // per piece, the first, counted once.
    assert!(saves(store, fresh.key, "{\"r\": 3}").await);
    assert_eq!(store.piece_results(id).await.unwrap(), vec!["{\"r\": 2}"]);
    let record = store.study(id).await.unwrap().unwrap();
    assert_eq!(record.status, StudyStatus::Succeeded);
    assert_eq!(record.pieces_done, 1);
    assert_eq!(refused(store, Refusal::LeaseLost).await, 1);
    // The stale attempt is still refused, and counted.
    assert!(!saves(store, stale.key, "{}").await);
    assert_eq!(refused(store, Refusal::LeaseLost).await, 2);
}

#[tokio::test]
async fn a_piece_that_keeps_dying_is_given_up_and_fails_its_study() {
    let (_db, store) = open().await;
    let store = &*store;
    let id = submit(store, 2).await;
    for attempt in 1..=MAX_ATTEMPTS {
        let claimed = claim(store, Duration::ZERO).await.expect("claim");
        assert_eq!((claimed.key.index, claimed.key.attempt), (0, attempt));
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(
        claim(store, Duration::ZERO).await.is_none(),
        "nothing left to run"
    );
    let record = store.study(id).await.unwrap().unwrap();
    assert_eq!(record.status, StudyStatus::Failed);
    let failure = record.failure.expect("failure");
    assert_eq!(failure.kind, FailureKind::GaveUp);
    assert!(
        failure.detail.contains("gave up after 3 attempts"),
        "{}",
        failure.detail
    );
}

#[tokio::test]
async fn start_up_takes_over_the_leases_of_dead_processes_only() {
    let (_db, store) = open().await;
    let store = &*store;
    submit(store, 3).await;
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    let dead = format!("{}:999999999:00000000#0", host.trim());
    let live = NodeId::new().worker(0);
    let elsewhere = "another-host:1:abcdef01#0";
    let mut held = Vec::new();
    for owner in [dead.as_str(), live.as_str(), elsewhere] {
        held.push(store.claim(owner, LONG).await.unwrap().expect("claim"));
    }
    assert!(claim(store, LONG).await.is_none(), "every piece is leased");

    let starting = NodeId::new();
    assert_eq!(take_over_dead_leases(store, &starting).await.unwrap(), 1);
    let resumed = claim(store, LONG).await.expect("the dead process's piece");
    assert_eq!(resumed.key.index, held[0].key.index);
    assert_eq!(resumed.key.attempt, 2);
    // A live node on this host and a node on another host keep theirs.
    assert!(claim(store, LONG).await.is_none());
    assert!(store.heartbeat(held[1].key, LONG).await.unwrap());
    assert!(store.heartbeat(held[2].key, LONG).await.unwrap());
}

#[tokio::test]
async fn a_cancel_ends_the_running_lease_and_refuses_its_result() {
    let (_db, store) = open().await;
    let store = &*store;
    let id = submit(store, 3).await;
    let running = claim(store, LONG).await.expect("claim");
    assert!(store.cancel(id).await.is_ok());
    let record = store.study(id).await.unwrap().unwrap();
    assert_eq!(
        (record.status, record.pieces_running),
        (StudyStatus::Cancelled, 0)
    );
    // The worker learns it at its next heartbeat; what it computed is not stored.
    assert!(!store.heartbeat(running.key, LONG).await.unwrap());
    assert!(!saves(store, running.key, "{}").await);
    assert!(store.piece_results(id).await.unwrap().is_empty());
    assert_eq!(refused(store, Refusal::Cancelled).await, 1);
    assert_eq!(refused(store, Refusal::LeaseLost).await, 0);
    assert!(
        claim(store, LONG).await.is_none(),
        "nothing of it is claimed"
    );
}

#[tokio::test]
async fn a_full_queue_refuses_new_studies() {
    let (_db, store) = open().await;
    let store = &*store;
    submit(store, 60).await;
    match store.submit(new_study(60)).await.unwrap() {
        SubmitOutcome::QueueFull { active_pieces } => assert_eq!(active_pieces, 60),
        other => panic!("accepted over the bound: {other:?}"),
    }
    let stats = store.stats().await.unwrap();
    assert_eq!((stats.pieces_queued, stats.pieces_running), (60, 0));
}

#[tokio::test]
async fn simultaneous_submissions_never_exceed_the_bound() {
    let (_db, store) = open().await;
    // 20 studies of 10 pieces against a bound of 100: exactly ten fit, whoever counts first.
    let outcomes = join_all((0..20).map(|_| {
        let store = Arc::clone(&store);
        async move { store.submit(new_study(10)).await.unwrap() }
    }))
    .await;
    let created = outcomes
        .iter()
        .filter(|o| matches!(o, SubmitOutcome::Created(_)))
        .count();
    assert_eq!(created, 10, "{outcomes:?}");
    assert_eq!(store.stats().await.unwrap().pieces_queued, 100);
}

#[tokio::test]
async fn simultaneous_claims_hand_out_every_piece_once() {
    let (_db, store) = open().await;
    for _ in 0..4 {
        submit(&*store, 10).await;
    }
    let claims = join_all((0..16).map(|n| {
        let store = Arc::clone(&store);
        async move {
            let mut mine = Vec::new();
            let owner = format!("racer-{n}");
            while let Some(c) = store.claim(&owner, LONG).await.unwrap() {
                mine.push((c.key.study_id, c.key.index, c.key.attempt));
            }
            mine
        }
    }))
    .await;
    let all: Vec<_> = claims.into_iter().flatten().collect();
    let distinct: HashSet<_> = all.iter().map(|(s, i, _)| (*s, *i)).collect();
    assert_eq!((all.len(), distinct.len()), (40, 40), "{all:?}");
    assert!(all.iter().all(|(_, _, attempt)| *attempt == 1));
}

fn new_key(name: &str) -> metrodyn::store::NewKey {
    metrodyn::store::NewKey {
        id: format!("{:0>16}", name.len()),
        name: name.into(),
        tenant: "team".parse().unwrap(),
        token_hash: "ab".repeat(32),
        scopes: vec![metrodyn::store::Scope::Read],
        quotas: Default::default(),
        notify: None,
    }
}

#[tokio::test]
async fn keys_are_stored_by_hash_unique_by_name_and_revoked_not_deleted() {
    use metrodyn::store::{CreateKeyOutcome, RevokeOutcome};
    let (_db, store) = open().await;
    assert!(!store.has_keys().await.unwrap());
    let CreateKeyOutcome::Created(key) = store.create_key(new_key("ci")).await.unwrap() else {
        panic!("not created")
    };
    assert!(matches!(
        store.create_key(new_key("ci")).await.unwrap(),
        CreateKeyOutcome::NameTaken
    ));
    let found = store.key_credential(&key.id).await.unwrap().expect("by id");
    assert_eq!(found.token_hash, "ab".repeat(32));
    assert_eq!(found.record, *key);
    assert!(matches!(
        store.revoke_key("ci").await.unwrap(),
        RevokeOutcome::Revoked(_)
    ));
    assert!(matches!(
        store.revoke_key("ci").await.unwrap(),
        RevokeOutcome::AlreadyRevoked(_)
    ));
    assert!(matches!(
        store.revoke_key("x").await.unwrap(),
        RevokeOutcome::NotFound
    ));
    store.touch_key(&key.id).await.unwrap();
    let listed = store.keys().await.unwrap();
    assert!(listed[0].revoked_at.is_some() && listed[0].last_used_at.is_some());
    assert!(
        store.has_keys().await.unwrap(),
        "a revoked key still counts"
    );
}

#[tokio::test]
async fn a_tenant_quota_refuses_without_storing_and_the_bucket_refills() {
    use metrodyn::store::TenantQuota;
    let (_db, store) = open().await;
    let quota = TenantQuota {
        max_queued_pieces: 3,
        per_minute: 60_000,
        burst: 1,
    };
    let with_quota = |pieces| NewStudy {
        tenant: "team".parse().unwrap(),
        quota: Some(quota),
        ..new_study(pieces)
    };
    assert!(matches!(
        store.submit(with_quota(2)).await.unwrap(),
        SubmitOutcome::Created(_)
    ));
    // The bucket of one refills in a millisecond; the first answer may still be empty.
    let refused = store.submit(with_quota(2)).await.unwrap();
    assert!(
        matches!(
            refused,
            SubmitOutcome::TenantQueueFull {
                active_pieces: 2,
                limit: 3
            } | SubmitOutcome::RateLimited { .. }
        ),
        "{refused:?}"
    );
    tokio::time::sleep(Duration::from_millis(5)).await;
    assert!(matches!(
        store.submit(with_quota(2)).await.unwrap(),
        SubmitOutcome::TenantQueueFull {
            active_pieces: 2,
            limit: 3
        }
    ));
    assert!(matches!(
        store.submit(with_quota(1)).await.unwrap(),
        SubmitOutcome::Created(_)
    ));
    // Another tenant, and the open mode, are not bound by this tenant's quota.
    assert!(matches!(
        store.submit(new_study(2)).await.unwrap(),
        SubmitOutcome::Created(_)
    ));
}

/// A cancel from an HTTP node, a worker failing a piece, another completing one and four
/// more claiming, all on one study at the same moment. They lock the same rows; taken in
/// different orders (a piece then its study, the pieces then the study) PostgreSQL breaks
/// the cycle by aborting one of them as a deadlock (SQLSTATE 40P01), and a worker or the
/// client got an error. Every call must succeed, and the study end cancelled or failed.
#[tokio::test]
async fn a_cancel_racing_a_failure_completions_and_claims_of_one_study_never_errors() {
    let (_db, store) = open().await;
    for round in 0..40 {
        let id = submit(&*store, 40).await;
        let completing = claim(&*store, LONG).await.expect("claim");
        let failing = claim(&*store, LONG).await.expect("claim");
        let failure = Failure {
            kind: FailureKind::Simulation,
            piece: failing.key.index,
            detail: "unstable".into(),
        };
        let claimers = join_all((0..4).map(|n| claim_some(Arc::clone(&store), n, 5)));
        let (cancelled, failed, completed, claimed) = tokio::join!(
            store.cancel(id),
            store.fail(failing.key, failure),
            store.complete(completing.key, "{}".into(), 1.0),
            claimers
        );
        let context = format!("round {round}");
        cancelled.expect(&context);
        failed.expect(&context);
        completed.expect(&context);
        for claims in claimed {
            claims.expect(&context);
        }
        let record = store.study(id).await.unwrap().unwrap();
        assert!(
            matches!(record.status, StudyStatus::Cancelled | StudyStatus::Failed),
            "{context}: {record:?}"
        );
    }
}

/// Claim up to `most` pieces as the worker `racer-{n}`.
async fn claim_some(store: Arc<dyn Store>, n: usize, most: usize) -> Result<usize, StoreError> {
    let owner = format!("racer-{n}");
    let mut held = 0;
    while held < most && store.claim(&owner, LONG).await?.is_some() {
        held += 1;
    }
    Ok(held)
}

fn unstable(piece: u32) -> Failure {
    Failure {
        kind: FailureKind::Simulation,
        piece,
        detail: "unstable".into(),
    }
}

/// After a delete, whatever a worker or a delivering node still holds writes nothing: the
/// running piece's heartbeat fails and its result or failure is refused (counted as
/// cancelled), the figures a worker derives and the attempt a node logs store no row.
#[tokio::test]
async fn a_deleted_study_fences_every_later_write_of_its_workers_and_deliveries() {
    let (_db, store) = open().await;
    let store = &*store;
    let notify = NewTarget {
        url: "http://127.0.0.1:9/hook".into(),
        events: vec!["study.progress".into()],
        secret: "whsec_c2VjcmV0".into(),
    };
    let id = submit_new(
        store,
        NewStudy {
            notify: Some(notify),
            ..new_study(3)
        },
    )
    .await;
    let done = claim(store, LONG).await.expect("claim");
    let running = claim(store, LONG).await.expect("claim");
    assert!(saves(store, done.key, "{}").await);
    let due = store.claim_delivery("node", LONG).await.unwrap();
    let due = due.expect("the progress event of the piece done");
    store.save_modal(id, "{}".into()).await.unwrap();

    let deleted = store.delete(id).await.unwrap().expect("deleted");
    assert_eq!(
        (deleted.status, deleted.pieces_done, deleted.pieces_running),
        (StudyStatus::Running, 1, 1)
    );
    assert!(store.study(id).await.unwrap().is_none());
    assert!(!store.heartbeat(running.key, LONG).await.unwrap());
    assert!(!saves(store, running.key, "{}").await);
    assert!(!store.fail(running.key, unstable(1)).await.unwrap());
    assert_eq!(refused(store, Refusal::Cancelled).await, 2);
    assert_eq!(refused(store, Refusal::LeaseLost).await, 0);
    store.save_modal(id, "{}".into()).await.unwrap();
    store.save_derived(id, Derived::default()).await.unwrap();
    for part in [
        DerivedPart::Modal,
        DerivedPart::Results,
        DerivedPart::Report,
    ] {
        assert_eq!(store.derived(id, part).await.unwrap(), None, "{part:?}");
    }
    let logged = AttemptReport {
        delivery_id: due.id,
        attempt: due.attempt,
        owner: "node".into(),
        outcome: Outcome::Delivered,
        response_code: Some(200),
        latency_ms: 1,
        error: None,
    };
    assert!(!store.finish_attempt(logged).await.unwrap());
    assert!(store.deliveries(id).await.unwrap().is_empty());
    assert!(store.target(id).await.unwrap().is_none());
    assert!(store.piece_results(id).await.unwrap().is_empty());
    assert!(
        claim(store, LONG).await.is_none(),
        "nothing of it is claimed"
    );
    assert!(store.delete(id).await.unwrap().is_none(), "a second delete");
}

/// A purge takes the studies that ended (succeeded, failed, cancelled) longer ago than its
/// age, the longest ended first and no more than its limit, and never a live one.
#[tokio::test]
async fn a_purge_deletes_only_studies_that_ended_long_enough_ago() {
    let (_db, store) = open().await;
    let store = &*store;
    let succeeded = submit(store, 1).await;
    let piece = claim(store, LONG).await.expect("claim");
    assert!(saves(store, piece.key, "{}").await);
    let failed = submit(store, 1).await;
    let piece = claim(store, LONG).await.expect("claim");
    assert!(store.fail(piece.key, unstable(0)).await.unwrap());
    let cancelled = submit(store, 1).await;
    store.cancel(cancelled).await.unwrap();
    let running = submit(store, 2).await;
    claim(store, LONG).await.expect("claim");
    let queued = submit(store, 1).await;

    let hour = Duration::from_secs(3600);
    assert!(store.purge_ended(hour, 10).await.unwrap().is_empty());
    tokio::time::sleep(Duration::from_millis(50)).await;
    let age = Duration::from_millis(10);
    let first: Vec<_> = store.purge_ended(age, 2).await.unwrap();
    let first: Vec<_> = first.iter().map(|r| (r.id, r.status)).collect();
    assert_eq!(
        first,
        [
            (succeeded, StudyStatus::Succeeded),
            (failed, StudyStatus::Failed)
        ]
    );
    let rest = store.purge_ended(age, 2).await.unwrap();
    assert_eq!(rest.iter().map(|r| r.id).collect::<Vec<_>>(), [cancelled]);
    assert!(store.purge_ended(age, 2).await.unwrap().is_empty());
    for live in [running, queued] {
        assert!(store.study(live).await.unwrap().is_some());
    }
    for gone in [succeeded, failed, cancelled] {
        assert!(store.study(gone).await.unwrap().is_none());
    }
}

#[tokio::test]
async fn only_the_save_that_ends_a_study_says_it_ended() {
    let (_db, store) = open().await;
    let store = &*store;
    let id = submit(store, 3).await;
    let mut claims = Vec::new();
    for _ in 0..3 {
        claims.push(claim(store, LONG).await.expect("a piece to claim"));
    }
    // Saved at once: the completions are counted in turn, and only the last reads the end.
    let saves = claims
        .iter()
        .map(|c| store.complete(c.key, "{}".into(), 1.0));
    let ended: Vec<bool> = join_all(saves)
        .await
        .into_iter()
        .map(|answer| match answer.unwrap() {
            Completion::Saved { ended } => ended,
            Completion::Refused => panic!("a live claim's result was refused"),
        })
        .collect();
    assert_eq!(ended.iter().filter(|e| **e).count(), 1, "{ended:?}");
    let record = store.study(id).await.unwrap().unwrap();
    assert_eq!(record.status, StudyStatus::Succeeded);
    // Saved again (the first answer lost): whether it ended is not known, so it says so.
    let again = store.complete(claims[0].key, "{}".into(), 1.0).await;
    assert_eq!(again.unwrap(), Completion::Saved { ended: true });
}
