//! Running one claimed piece: its study's plan (compiled once per process), simulate under a
//! heartbeat, save or fail, fenced.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::Context;
use super::persist::until_answered;
use super::stages::{Stage, StageTimes};
use crate::derived;
use crate::sim::{Cancel, InputError, PieceResult, Plan, SimError};
use crate::store::{Claim, ClaimKey, Completion, Failure, FailureKind, Store, StoreError};

/// The end of one piece, before it is written.
enum Outcome {
    Done {
        result_json: String,
        sim_seconds: f64,
    },
    Failed(Failure),
    /// The run stopped at its cancel flag: the lease had ended, there is nothing to write.
    Stopped,
}

pub(super) fn run(context: &Context, claim: Claim) {
    let key = claim.key;
    let cancel = Arc::new(Cancel::default());
    let heartbeat = context.runtime.spawn(heartbeat(
        Arc::clone(&context.store),
        key,
        context.config.lease,
        context.config.heartbeat,
        (Arc::clone(&cancel), Arc::clone(&context.stages)),
    ));
    let plan = context
        .stages
        .time(Stage::Compile, || compiled(context, &claim));
    let outcome = simulate(context, &claim, plan.as_ref(), &cancel);
    heartbeat.abort();
    let completed = matches!(outcome, Outcome::Done { .. });
    let Some(saved) = store_outcome(context, key, outcome) else {
        return;
    };
    match saved {
        Ok(Completion::Saved { ended }) => {
            // Only the save that ended the study derives its figures: no query after every
            // piece, and two workers finishing its last pieces at once derive them once.
            if let (true, true, Ok(plan)) = (completed, ended, &plan) {
                let stages = &context.stages;
                stages.time(Stage::Derive, || finish_if_last(context, key, plan));
            }
        }
        // Another worker took the piece over (this one stalled past its lease), or the study
        // was cancelled: the store refused the write and counted it.
        Ok(Completion::Refused) => tracing::warn!(study = %key.study_id, piece = key.index,
            attempt = key.attempt, "lease lost; result refused"),
        // The lease will expire and the piece run again.
        Err(e) => tracing::error!(study = %key.study_id, piece = key.index, error = %e,
            "saving a piece failed"),
    }
}

/// A piece's outcome written to the store: its result, or its failure (which fails its
/// study, so the study has ended, and derives nothing); None for a run that stopped, which
/// writes nothing.
fn store_outcome(
    context: &Context,
    key: ClaimKey,
    outcome: Outcome,
) -> Option<Result<Completion, StoreError>> {
    match outcome {
        Outcome::Stopped => {
            tracing::info!(study = %key.study_id, piece = key.index, attempt = key.attempt,
                "lease ended (cancelled or taken over): the run stopped, nothing stored");
            None
        }
        Outcome::Done {
            result_json,
            sim_seconds,
        } => Some(context.stages.time(Stage::Write, || {
            let saved = until_answered(context, "saving a piece", || {
                context
                    .store
                    .complete(key, result_json.clone(), sim_seconds)
            });
            if let Ok(Completion::Saved { .. }) = saved {
                context.stages.stored(result_json.len());
            }
            saved
        })),
        Outcome::Failed(failure) => {
            tracing::warn!(study = %key.study_id, piece = key.index, detail = %failure.detail,
                "piece failed; failing its study");
            let failed = until_answered(context, "failing a piece", || {
                context.store.fail(key, failure.clone())
            });
            Some(failed.map(|saved| match saved {
                true => Completion::Saved { ended: true },
                false => Completion::Refused,
            }))
        }
    }
}

/// The study's plan, compiled once per process.
fn compiled(context: &Context, claim: &Claim) -> Result<Arc<Plan>, InputError> {
    context
        .plans
        .get_or_compile(claim.key.study_id, &claim.request_json)
}

/// After this worker completed a piece: if that was the study's last, its figures are derived
/// and stored now, so that no read computes them (a failure here only leaves them to the
/// first read).
fn finish_if_last(context: &Context, key: ClaimKey, plan: &Plan) {
    let id = key.study_id;
    let store = context.store.as_ref();
    let finished = until_answered(context, "deriving the figures", || {
        derived::after_piece(store, id, &plan.study)
    });
    if let Err(e) = finished {
        tracing::warn!(study = %id, error = %e, "deriving or storing the figures failed");
    }
}

fn simulate(
    context: &Context,
    claim: &Claim,
    plan: Result<&Arc<Plan>, &InputError>,
    cancel: &Cancel,
) -> Outcome {
    let index = claim.key.index;
    let plan = match plan {
        Ok(plan) => plan,
        // Accepted once, rejected now: the simulator's validation changed since submission.
        Err(e) => {
            return failed(
                FailureKind::Simulation,
                index,
                format!("the stored request no longer validates: {e}"),
            );
        }
    };
    let started = Instant::now();
    let run = catch_unwind(AssertUnwindSafe(|| {
        (context.runner)(plan, index as usize, cancel)
    }));
    let took = started.elapsed();
    context.stages.add(Stage::Simulate, took);
    let sim_seconds = took.as_secs_f64();
    match run {
        Ok(Ok(result)) => context
            .stages
            .time(Stage::Encode, || done(result, sim_seconds, index)),
        Ok(Err(SimError::Cancelled)) => Outcome::Stopped,
        Ok(Err(e)) => failed(FailureKind::Simulation, index, sim_error(&e, index)),
        Err(panic) => failed(
            FailureKind::Panic,
            index,
            format!(
                "the simulator panicked on piece {index} (a bug; please report it): {}",
                panic_message(panic.as_ref())
            ),
        ),
    }
}

fn done(result: PieceResult, sim_seconds: f64, index: u32) -> Outcome {
    // JSON has no NaN or infinity (serde_json would write `null`, which no read turns back into
    // a number): store only what reads back; otherwise the study fails, saying where.
    if let Some(path) = result.first_non_finite() {
        return failed(
            FailureKind::Simulation,
            index,
            format!(
                "the simulation of piece {index} produced a non-finite number at `{path}`: the \
                 inputs drive the model outside the range of floating point"
            ),
        );
    }
    match serde_json::to_string(&result) {
        Ok(result_json) => Outcome::Done {
            result_json,
            sim_seconds,
        },
        Err(e) => failed(
            FailureKind::Simulation,
            index,
            format!("the result of piece {index} cannot be stored as JSON: {e}"),
        ),
    }
}

fn sim_error(e: &SimError, index: u32) -> String {
    format!("the simulation of piece {index} failed: {e}")
}

fn failed(kind: FailureKind, piece: u32, detail: String) -> Outcome {
    Outcome::Failed(Failure {
        kind,
        piece,
        detail,
    })
}

fn panic_message(panic: &(dyn Any + Send)) -> &str {
    panic
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| panic.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Renew the lease until aborted; when the claim is lost, set `cancel` and stop.
async fn heartbeat(
    store: Arc<dyn Store>,
    key: ClaimKey,
    lease: Duration,
    every: Duration,
    (cancel, stages): (Arc<Cancel>, Arc<StageTimes>),
) {
    loop {
        tokio::time::sleep(every).await;
        let started = Instant::now();
        let renewed = store.heartbeat(key, lease).await;
        stages.add(Stage::Lease, started.elapsed());
        match renewed {
            Ok(true) => {}
            // Taken over after a stall, or the study was cancelled: stop the run (a runner
            // that does not look at the flag has its result refused when it is saved).
            Ok(false) => {
                tracing::warn!(study = %key.study_id, piece = key.index, attempt = key.attempt,
                    "lease lost (taken over or cancelled); stopping the run");
                cancel.set();
                return;
            }
            Err(e) => tracing::warn!(study = %key.study_id, error = %e, "heartbeat failed"),
        }
    }
}
