//! The delivery of webhooks, on every node that has workers or an HTTP server: lease the
//! delivery due first, send it, log the attempt, and settle it (delivered, retried after a
//! backoff, failed, or gone).
//!
//! What an answer means: a 2xx is delivered; a timeout, a connection error, a 5xx or a 429 is
//! retried with exponential backoff and full jitter until the retry window (24 h) has passed
//! since the event (or its redelivery); a 410 is gone (never retried); any other answer,
//! a redirect included (redirects are not followed), fails the delivery, as does a
//! destination that the checks now refuse.

use std::sync::{Arc, Once};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use futures::FutureExt;
use reqwest::StatusCode;
use reqwest::redirect::Policy;
use tokio::sync::{Semaphore, watch};
use tokio::task::JoinHandle;

use super::destination::{Destinations, Refusal};
use super::sign;
use crate::store::Store;
use crate::store::webhooks::{AttemptReport, DueDelivery, Outcome};

/// Most of a response body read (the rest is dropped unread).
const MAX_BODY: usize = 1024;
/// Longest error text logged with an attempt.
const MAX_ERROR: usize = 500;

/// How deliveries are sent and retried.
#[derive(Clone, Debug)]
pub struct DeliverySettings {
    pub destinations: Destinations,
    /// The first retry waits up to this; each one after up to twice the one before.
    pub retry_base: Duration,
    /// No retry waits longer than this.
    pub retry_cap: Duration,
    /// Retries go on until this long after the event.
    pub retry_window: Duration,
    /// Time allowed for one attempt, from the connection to the end of the answer.
    pub timeout: Duration,
    /// How often an idle node looks for due deliveries.
    pub poll: Duration,
    /// Attempts in flight at once on this node.
    pub concurrency: usize,
}

impl Default for DeliverySettings {
    fn default() -> Self {
        DeliverySettings {
            destinations: Destinations::default(),
            retry_base: Duration::from_secs(5),
            retry_cap: Duration::from_secs(3600),
            retry_window: Duration::from_secs(24 * 3600),
            timeout: Duration::from_secs(10),
            poll: Duration::from_millis(500),
            concurrency: 8,
        }
    }
}

impl DeliverySettings {
    /// A lease outlives the attempt it covers, so that only a dead node loses one.
    fn lease(&self) -> Duration {
        self.timeout * 3 + Duration::from_secs(5)
    }
}

/// Deliver until `stop` turns `true`, under `owner` (the node's id).
pub fn spawn(
    store: Arc<dyn Store>,
    settings: DeliverySettings,
    owner: String,
    mut stop: watch::Receiver<bool>,
) -> JoinHandle<()> {
    install_crypto();
    let settings = Arc::new(settings);
    let slots = Arc::new(Semaphore::new(settings.concurrency.max(1)));
    tokio::spawn(async move {
        while !*stop.borrow() {
            let Ok(slot) = Arc::clone(&slots).acquire_owned().await else {
                return;
            };
            match store.claim_delivery(&owner, settings.lease()).await {
                Ok(Some(due)) => {
                    let (store, settings, owner) =
                        (Arc::clone(&store), Arc::clone(&settings), owner.clone());
                    tokio::spawn(async move {
                        attempt(&*store, &settings, owner, due).await;
                        drop(slot);
                    });
                    continue;
                }
                Ok(None) => {}
                Err(e) => tracing::warn!(error = %e, "claiming a webhook delivery failed"),
            }
            drop(slot);
            tokio::select! {
                _ = tokio::time::sleep(settings.poll) => {}
                _ = stop.changed() => {}
            }
        }
    })
}

/// rustls on the ring provider, for the whole process: reqwest is built without one, and
/// building a client before this is called panics (a test's or a benchmark's client too).
pub fn install_crypto() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // An error means a provider is installed already: that one serves. ring (deprecated
        // for lacking post-quantum key exchange) builds with the C compiler SQLite needs
        // anyway, where aws-lc would need cmake.
        #[allow(deprecated)]
        let _ = rustls::crypto::ring::default_provider().install_default();
    });
}

/// What one attempt met.
struct Answer {
    code: Option<StatusCode>,
    /// Retried if not delivered.
    transient: bool,
    error: Option<String>,
}

async fn attempt(store: &dyn Store, settings: &DeliverySettings, owner: String, due: DueDelivery) {
    let started = Instant::now();
    let answer = send(settings, &due).await;
    let latency_ms = u64::try_from(started.elapsed().as_millis()).unwrap_or(u64::MAX);
    let outcome = decide(settings, &due, &answer, rand::random::<f64>());
    let mut error = answer.error;
    if outcome == Outcome::Failed && answer.transient {
        let hours = settings.retry_window.as_secs_f64() / 3600.0;
        error = Some(format!(
            "retries ended after {hours} h; last: {}",
            error.unwrap_or_default()
        ));
    }
    tracing::info!(webhook_id = %due.id, study = %due.study_id, event = %due.event_type,
        attempt = due.attempt, code = answer.code.map(|c| c.as_u16()), latency_ms,
        outcome = outcome.as_str(), "webhook attempt");
    let report = AttemptReport {
        delivery_id: due.id,
        attempt: due.attempt,
        owner,
        outcome,
        response_code: answer.code.map(|c| c.as_u16()),
        latency_ms,
        error: error.map(|e| e.chars().take(MAX_ERROR).collect()),
    };
    match store.finish_attempt(report).await {
        Ok(true) => {}
        Ok(false) => tracing::warn!(
            "a webhook delivery's lease ran out during its attempt, or its study was deleted"
        ),
        Err(e) => tracing::warn!(error = %e, "logging a webhook attempt failed"),
    }
}

/// The outcome of an attempt; `jitter` is uniform in [0, 1).
fn decide(settings: &DeliverySettings, due: &DueDelivery, answer: &Answer, jitter: f64) -> Outcome {
    match answer.code {
        Some(code) if code.is_success() => return Outcome::Delivered,
        Some(StatusCode::GONE) => return Outcome::Gone,
        _ if !answer.transient => return Outcome::Failed,
        _ => {}
    }
    let elapsed = due.now_ms.saturating_sub(due.window_start_ms);
    if elapsed >= millis(settings.retry_window) {
        return Outcome::Failed;
    }
    // Full jitter: anywhere from now to the exponential bound.
    let doubling = 2f64.powi(
        i32::try_from(due.attempt.saturating_sub(1))
            .unwrap_or(i32::MAX)
            .min(40),
    );
    let bound =
        (settings.retry_base.as_secs_f64() * doubling).min(settings.retry_cap.as_secs_f64());
    Outcome::Retry {
        after_ms: (bound * 1000.0 * jitter) as i64,
    }
}

fn millis(d: Duration) -> i64 {
    i64::try_from(d.as_millis()).unwrap_or(i64::MAX)
}

/// Check the destination again, then post the signed event to the addresses checked.
async fn send(settings: &DeliverySettings, due: &DueDelivery) -> Answer {
    let failed = |transient, error: String| Answer {
        code: None,
        transient,
        error: Some(error),
    };
    let checked = match settings.destinations.check(&due.url).await {
        Ok(checked) => checked,
        Err(Refusal::Refused(why)) => return failed(false, format!("destination refused: {why}")),
        Err(Refusal::Unresolved(why)) => return failed(true, why),
    };
    let body = sign::body(due);
    let timestamp = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64);
    let Some(signature) = sign::signature(&due.secret, &due.id, timestamp, &body) else {
        return failed(false, "the stored secret is not a whsec_ secret".into());
    };
    let mut client = reqwest::Client::builder()
        .redirect(Policy::none())
        .timeout(settings.timeout)
        .no_proxy()
        .user_agent(concat!("metrodyn-webhooks/", env!("CARGO_PKG_VERSION")));
    if let Some(name) = &checked.name {
        // Connect to what was checked, not to a second answer of the resolver.
        client = client.resolve_to_addrs(name, &checked.addrs);
    }
    let client = match client.build() {
        Ok(client) => client,
        Err(e) => return failed(true, format!("no HTTP client: {}", chain(&e))),
    };
    let sent = client
        .post(checked.url)
        .header("content-type", "application/json")
        .header("webhook-id", &due.id)
        .header("webhook-timestamp", timestamp.to_string())
        .header("webhook-signature", signature)
        .body(body)
        .send()
        .then(|answer| async move { read_answer(answer?).await })
        .await;
    match sent {
        Ok(answer) => answer,
        Err(e) => failed(true, describe(&e, settings.timeout)),
    }
}

/// The status, and at most [`MAX_BODY`] bytes of the body for the log of a failure.
async fn read_answer(mut response: reqwest::Response) -> reqwest::Result<Answer> {
    let code = response.status();
    let mut body = Vec::new();
    while body.len() < MAX_BODY {
        match response.chunk().await? {
            Some(chunk) => body.extend_from_slice(&chunk),
            None => break,
        }
    }
    body.truncate(MAX_BODY);
    let transient = code.is_server_error() || code == StatusCode::TOO_MANY_REQUESTS;
    let error = (!code.is_success()).then(|| {
        let text = String::from_utf8_lossy(&body);
        let what = if code.is_redirection() {
            "a redirect, not followed"
        } else {
            "not a 2xx"
        };
        format!("HTTP {code} ({what}): {}", text.trim())
    });
    Ok(Answer {
        code: Some(code),
        transient,
        error,
    })
}

fn describe(e: &reqwest::Error, timeout: Duration) -> String {
    if e.is_timeout() {
        format!("timed out after {} s", timeout.as_secs_f64())
    } else if e.is_connect() {
        format!("connection failed: {}", chain(e))
    } else {
        chain(e)
    }
}

/// An error with its sources, which say what reqwest's own message leaves out.
fn chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn due(attempt: u32, elapsed_ms: i64) -> DueDelivery {
        DueDelivery {
            id: "msg_1".into(),
            study_id: uuid::Uuid::nil(),
            event_type: "study.succeeded".into(),
            pieces_done: 1,
            pieces_total: 1,
            attempt,
            created_at: "2026-01-01T00:00:00.000Z".parse().unwrap(),
            url: "https://a.test/".into(),
            secret: sign::new_secret(),
            now_ms: 1_000_000_000 + elapsed_ms,
            window_start_ms: 1_000_000_000,
        }
    }

    fn answer(code: Option<u16>, transient: bool) -> Answer {
        Answer {
            code: code.map(|c| StatusCode::from_u16(c).unwrap()),
            transient,
            error: None,
        }
    }

    #[test]
    fn what_each_answer_means() {
        let s = DeliverySettings::default();
        let d = due(1, 0);
        assert_eq!(
            decide(&s, &d, &answer(Some(204), false), 0.5),
            Outcome::Delivered
        );
        assert_eq!(
            decide(&s, &d, &answer(Some(410), false), 0.5),
            Outcome::Gone
        );
        for refused in [301, 400, 401, 404, 422] {
            assert_eq!(
                decide(&s, &d, &answer(Some(refused), false), 0.5),
                Outcome::Failed
            );
        }
        for again in [Some(500), Some(503), Some(429), None] {
            assert!(matches!(
                decide(&s, &d, &answer(again, true), 0.5),
                Outcome::Retry { .. }
            ));
        }
    }

    #[test]
    fn retries_back_off_with_full_jitter_for_the_whole_window() {
        let s = DeliverySettings::default();
        let retry = |attempt, elapsed, jitter| {
            decide(&s, &due(attempt, elapsed), &answer(None, true), jitter)
        };
        assert_eq!(retry(1, 0, 0.5), Outcome::Retry { after_ms: 2500 });
        assert_eq!(
            retry(3, 0, 0.999_999).clone(),
            Outcome::Retry { after_ms: 19_999 }
        );
        assert_eq!(retry(3, 0, 0.0), Outcome::Retry { after_ms: 0 });
        // Capped at an hour however many attempts came before.
        assert_eq!(
            retry(60, 0, 0.5),
            Outcome::Retry {
                after_ms: 1_800_000
            }
        );
        // Still retried just inside the 24 hours, given up after.
        assert!(matches!(
            retry(30, 24 * 3_600_000 - 1, 0.5),
            Outcome::Retry { .. }
        ));
        assert_eq!(retry(30, 24 * 3_600_000, 0.5), Outcome::Failed);
    }
}
