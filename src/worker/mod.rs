//! The worker pool: a fixed number of OS threads that run the simulator on claimed pieces.
//!
//! Simulations are CPU-bound for milliseconds to seconds, so they run on plain threads rather
//! than on tokio's async threads (which they would starve) or `spawn_blocking` (which cannot
//! be bounded per study or stopped). Each worker claims one piece at a time from the store
//! (the store decides fairness), runs it outside any transaction while a tokio task renews the
//! lease, and saves the result at once, fenced by its attempt number. A cancel ends the
//! leases of the study's running pieces: the heartbeat reports the lease lost and sets the
//! piece's [`Cancel`] flag, the simulation stops at its next look at it (within about a
//! millisecond) and nothing is written; the store never hands out a piece of a cancelled study.
//!
//! The pool can run in `serve` beside the API or alone (`metrodyn worker`); either way the
//! workers of one process share one [`NodeId`], written on every lease they hold.

mod doorbell;
mod node;
mod persist;
mod piece;
mod plans;
pub mod stages;
mod takeover;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use tokio::runtime::Handle;

pub use doorbell::{Doorbell, ring_on_notifications};
pub use node::NodeId;
pub use takeover::take_over_dead_leases;

use crate::sim::{Cancel, PieceResult, Plan, SimError};
use crate::store::Store;
use stages::{Stage, StageTimes};

/// What computes a piece: [`Plan::run_piece_until`] in the service, stopping once the flag is
/// set; tests substitute a runner that fails or panics to exercise those paths.
pub type Runner = Arc<dyn Fn(&Plan, usize, &Cancel) -> Result<PieceResult, SimError> + Send + Sync>;

pub fn sim_runner() -> Runner {
    Arc::new(Plan::run_piece_until)
}

#[derive(Clone, Debug)]
pub struct WorkerConfig {
    pub workers: usize,
    /// How long a claim stays valid without a heartbeat.
    pub lease: Duration,
    /// How often a running piece renews its lease (well inside `lease`).
    pub heartbeat: Duration,
    /// Longest sleep of an idle worker before it looks again (expired leases ring no bell).
    pub idle_poll: Duration,
}

impl Default for WorkerConfig {
    fn default() -> Self {
        WorkerConfig {
            workers: default_workers(),
            lease: Duration::from_secs(30),
            heartbeat: Duration::from_secs(5),
            idle_poll: Duration::from_secs(1),
        }
    }
}

/// The number of cores, the size that keeps every core busy without oversubscribing.
pub fn default_workers() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Shared by every worker thread.
struct Context {
    node: NodeId,
    store: Arc<dyn Store>,
    runner: Runner,
    /// The compiled plans of the studies being run, shared by every worker thread.
    plans: plans::PlanCache,
    config: WorkerConfig,
    runtime: Handle,
    bell: Arc<Doorbell>,
    stop: AtomicBool,
    /// Where the pieces' time goes, for `/metrics`.
    stages: Arc<StageTimes>,
}

pub struct Pool {
    context: Arc<Context>,
    threads: Vec<JoinHandle<()>>,
}

impl Pool {
    /// Start `config.workers` threads (none: an HTTP-only node) for `node`; `runtime`
    /// drives their database calls.
    pub fn start(
        store: Arc<dyn Store>,
        runner: Runner,
        config: WorkerConfig,
        runtime: Handle,
        bell: Arc<Doorbell>,
        node: NodeId,
    ) -> std::io::Result<Pool> {
        let context = Arc::new(Context {
            node,
            store,
            runner,
            plans: plans::PlanCache::default(),
            config,
            runtime,
            bell,
            stop: AtomicBool::new(false),
            stages: Arc::default(),
        });
        let threads = (0..context.config.workers)
            .map(|n| {
                let context = Arc::clone(&context);
                let owner = context.node.worker(n);
                let span = tracing::info_span!("worker", node = %context.node, n);
                std::thread::Builder::new()
                    .name(format!("metrodyn-worker-{n}"))
                    .spawn(move || span.in_scope(|| worker_loop(&context, &owner)))
            })
            .collect::<std::io::Result<_>>()?;
        Ok(Pool { context, threads })
    }

    /// The counters of this pool's stages, which `/metrics` reads.
    pub fn stages(&self) -> Arc<StageTimes> {
        Arc::clone(&self.context.stages)
    }

    /// Stop claiming; pieces already running finish and are saved.
    pub fn stop(&self) {
        self.context.stop.store(true, Ordering::SeqCst);
        self.context.bell.ring();
    }

    /// Wait for every worker to finish its current piece. Blocks: call it off the runtime.
    pub fn join(self) {
        self.stop();
        for thread in self.threads {
            if thread.join().is_err() {
                tracing::error!("a worker thread panicked outside a simulation");
            }
        }
    }
}

/// The pause after a claim found the database unreachable.
const RECLAIM_PAUSE: Duration = Duration::from_millis(200);

/// Claim and run pieces until the pool stops. A database that does not answer never ends the
/// loop: the worker waits a poll and claims again.
fn worker_loop(context: &Context, owner: &str) {
    let config = &context.config;
    // A claim whose answer was lost may have taken a piece this thread never heard of.
    let mut orphan = false;
    loop {
        // Read the bell before the stop flag: `stop` sets the flag, then rings, so a stop
        // after this read either shows in the flag or cuts the wait below short.
        let rung = context.bell.rung();
        if context.stop.load(Ordering::SeqCst) {
            return;
        }
        if orphan {
            orphan = !release_own_leases(context, owner);
        }
        let started = std::time::Instant::now();
        let claim = context
            .runtime
            .block_on(context.store.claim(owner, config.lease));
        match claim {
            Ok(Some(claim)) => {
                context.stages.add(Stage::Claim, started.elapsed());
                piece::run(context, claim)
            }
            Ok(None) => context.bell.wait(rung, config.idle_poll),
            Err(e) => {
                // The claim already waited out the pool's acquire timeout: look again soon,
                // so that a server back up is used at once.
                let pause = if e.is_unreachable() {
                    tracing::warn!(error = %e, "the database does not answer; claiming again soon");
                    orphan = true;
                    RECLAIM_PAUSE.min(config.idle_poll)
                } else {
                    tracing::error!(error = %e, "claiming a piece failed");
                    config.idle_poll
                };
                std::thread::sleep(pause);
            }
        }
    }
}

/// End the leases this worker thread holds: between two pieces it holds none it knows of,
/// so any is a claim whose commit reached the database while its answer was lost. Its piece
/// is claimed again at once instead of when the lease expires. Whether the store answered.
fn release_own_leases(context: &Context, owner: &str) -> bool {
    let owners = [owner.to_string()];
    match context
        .runtime
        .block_on(context.store.expire_leases_of(&owners))
    {
        Ok(0) => true,
        Ok(released) => {
            tracing::info!(
                released,
                "released the lease of a claim whose answer was lost"
            );
            true
        }
        Err(_) => false,
    }
}
