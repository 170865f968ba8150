//! The authentication layer: every `/v1` request (and `/metrics` off loopback) passes here
//! before any handler. It finds the key a bearer token names, compares the token's hash in
//! constant time, checks the route's scope, and hands the handlers a [`Caller`]. The token
//! never leaves this module: not in a log, an error, or the caller.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::extract::{ConnectInfo, Request, State};
use axum::http::{HeaderMap, Method, Uri, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};
use tokio::sync::OnceCell;

use super::caller::Caller;
use super::ticket::{SECRET_NAME, Tickets};
use super::token::{Token, constant_time_eq};
use crate::http::connection::ProblemListener;
use crate::http::problem::{ApiError, Unauthorized};
use crate::store::{KeyRecord, Scope, Store};
use uuid::Uuid;

/// `last_used_at` is written at most this often per key and process: a busy key must not
/// turn every read into a write on the single SQLite writer.
const TOUCH_EVERY: Duration = Duration::from_secs(60);

/// Compared against when the token names no key, so that an unknown key costs the same
/// hash and comparison as a known one.
const NO_HASH: &str = "0000000000000000000000000000000000000000000000000000000000000000";

pub struct Authenticator {
    store: Arc<dyn Store>,
    /// Set once a key was seen: keys are revoked, never deleted, so the service never
    /// reopens by itself.
    keyed: AtomicBool,
    /// `/metrics` needs no key (the service listens on loopback).
    metrics_open: bool,
    touched: Mutex<HashMap<String, Instant>>,
    /// Loaded from the store on first use (every node of one database shares the secret).
    tickets: OnceCell<Tickets>,
}

/// What a route asks of its caller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Guard {
    Open,
    Metrics,
    Api(Scope),
}

impl Authenticator {
    pub fn new(store: Arc<dyn Store>, metrics_open: bool) -> Authenticator {
        Authenticator {
            store,
            keyed: AtomicBool::new(false),
            metrics_open,
            touched: Mutex::new(HashMap::new()),
            tickets: OnceCell::new(),
        }
    }

    /// A ticket for the read routes of `study`, for `caller` (who may see it).
    pub async fn issue_ticket(
        &self,
        caller: &Caller,
        study: Uuid,
    ) -> Result<(String, u64), ApiError> {
        let key_id = caller.key.as_ref().map_or("open", |k| k.id.as_str());
        Ok(self.tickets().await?.issue(key_id, study, unix_now()))
    }

    /// The shared signing secret: a fresh one is offered, the stored one (maybe another
    /// node's) is used.
    async fn tickets(&self) -> Result<&Tickets, ApiError> {
        self.tickets
            .get_or_try_init(|| async {
                let fresh = Tickets::new().map_err(|e| ApiError::Internal(e.to_string()))?;
                let stored = self
                    .store
                    .shared_secret(SECRET_NAME, fresh.secret_hex())
                    .await?;
                Tickets::from_hex(&stored).ok_or_else(|| {
                    ApiError::Internal(format!(
                        "the stored {SECRET_NAME} secret is not 64 hex digits"
                    ))
                })
            })
            .await
    }

    async fn is_keyed(&self) -> Result<bool, ApiError> {
        if self.keyed.load(Ordering::Relaxed) {
            return Ok(true);
        }
        let keyed = self.store.has_keys().await?;
        if keyed {
            self.keyed.store(true, Ordering::Relaxed);
        }
        Ok(keyed)
    }

    /// The caller the headers prove, or why they prove none.
    async fn caller(
        &self,
        headers: &HeaderMap,
        ticket: Option<(String, Uuid)>,
        client: String,
    ) -> Result<Caller, ApiError> {
        let Some(presented) = bearer(headers)? else {
            if !self.is_keyed().await? {
                return Ok(Caller::open(client));
            }
            return match ticket {
                Some((ticket, study)) => self.ticket_caller(&ticket, study, client).await,
                None => Err(ApiError::Unauthorized(Unauthorized::Missing)),
            };
        };
        let key = self.verify(presented).await?;
        self.touch(&key.id);
        Ok(Caller::keyed(key, client))
    }

    async fn verify(&self, presented: &str) -> Result<KeyRecord, ApiError> {
        let credential = match Token::parse(presented) {
            Some(token) => self.store.key_credential(token.id()).await?,
            None => None,
        };
        let hash = hex_sha256(presented);
        let stored = credential
            .as_ref()
            .map_or(NO_HASH, |c| c.token_hash.as_str());
        let matches = constant_time_eq(&hash, stored);
        match credential {
            Some(c) if matches && c.record.revoked_at.is_none() => Ok(c.record),
            Some(_) if matches => Err(ApiError::Unauthorized(Unauthorized::Revoked)),
            _ => Err(ApiError::Unauthorized(Unauthorized::Unknown)),
        }
    }

    async fn ticket_caller(
        &self,
        ticket: &str,
        study: Uuid,
        client: String,
    ) -> Result<Caller, ApiError> {
        let expired = || ApiError::Unauthorized(Unauthorized::BadTicket);
        let key_id = self
            .tickets()
            .await?
            .verify(ticket, study, unix_now())
            .ok_or_else(expired)?;
        let credential = self
            .store
            .key_credential(key_id)
            .await?
            .ok_or_else(expired)?;
        if credential.record.revoked_at.is_some() {
            return Err(ApiError::Unauthorized(Unauthorized::Revoked));
        }
        Ok(Caller::keyed(credential.record, client))
    }

    /// Record the use in the background, at most once per [`TOUCH_EVERY`].
    fn touch(&self, id: &str) {
        let now = Instant::now();
        {
            let mut touched = self.touched.lock().unwrap_or_else(|e| e.into_inner());
            if touched
                .get(id)
                .is_some_and(|at| now.duration_since(*at) < TOUCH_EVERY)
            {
                return;
            }
            touched.insert(id.to_string(), now);
        }
        let store = Arc::clone(&self.store);
        let id = id.to_string();
        tokio::spawn(async move {
            if let Err(e) = store.touch_key(&id).await {
                tracing::warn!(key = %id, error = %e, "recording the use of a key failed");
            }
        });
    }
}

/// The middleware: `from_fn_with_state(authenticator, authenticate)`.
pub async fn authenticate(
    State(auth): State<Arc<Authenticator>>,
    mut request: Request,
    next: Next,
) -> Response {
    let needed = match guard(request.method(), request.uri().path()) {
        Guard::Open => return next.run(request).await,
        Guard::Metrics if auth.metrics_open => return next.run(request).await,
        Guard::Metrics => Scope::Admin,
        Guard::Api(scope) => scope,
    };
    let client = peer(&request);
    // The request's body cannot cross an await of a `Send` future by reference: take what
    // the check needs first.
    let ticket = ticket_of(&request).map(|(t, id)| (t.to_string(), id));
    let caller = match auth.caller(request.headers(), ticket, client).await {
        Ok(caller) => caller,
        Err(e) => return e.into_response(),
    };
    // The handlers' queries refuse unknown parameters; the ticket was for this layer.
    if let Some(uri) = without_ticket(request.uri()) {
        *request.uri_mut() = uri;
    }
    if !caller.has(needed) {
        // Without a key, a key would help (401); with one, it lacks the scope (403).
        let error = if caller.key.is_none() {
            ApiError::Unauthorized(Unauthorized::AdminNeeded)
        } else {
            ApiError::Forbidden { needed }
        };
        return error.into_response();
    }
    request.extensions_mut().insert(caller);
    request.extensions_mut().insert(Arc::clone(&auth));
    next.run(request).await
}

/// The `ticket` query parameter of a `GET` of a study's read routes (the study itself, its
/// results, power curve, report and plots; not its events, nor another ticket), with the
/// study it must be for.
fn ticket_of(request: &Request) -> Option<(&str, Uuid)> {
    if request.method() != Method::GET {
        return None;
    }
    let rest = request.uri().path().strip_prefix("/v1/studies/")?;
    let (id, route) = rest.split_once('/').unwrap_or((rest, ""));
    let readable =
        matches!(route, "" | "results" | "power" | "report") || route.starts_with("plots/");
    if !readable {
        return None;
    }
    let study = Uuid::try_parse(id).ok()?;
    let ticket = request
        .uri()
        .query()?
        .split('&')
        .find_map(|pair| pair.strip_prefix("ticket="))?;
    Some((ticket, study))
}

fn without_ticket(uri: &Uri) -> Option<Uri> {
    let query = uri.query()?;
    if !query.split('&').any(|p| p.starts_with("ticket=")) {
        return None;
    }
    let kept: Vec<&str> = query
        .split('&')
        .filter(|p| !p.starts_with("ticket="))
        .collect();
    let path = uri.path();
    let rebuilt = if kept.is_empty() {
        path.to_string()
    } else {
        format!("{path}?{}", kept.join("&"))
    };
    rebuilt.parse().ok()
}

fn unix_now() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

fn guard(method: &Method, path: &str) -> Guard {
    // A CORS preflight carries no credentials by design; the request it announces does.
    if method == Method::OPTIONS {
        return Guard::Open;
    }
    if path == "/metrics" {
        return Guard::Metrics;
    }
    if path != "/v1" && !path.starts_with("/v1/") {
        return Guard::Open;
    }
    if path.starts_with("/v1/keys") || path.starts_with("/v1/audit") {
        Guard::Api(Scope::Admin)
    } else if method == Method::POST || method == Method::DELETE {
        // A delete asks what a cancel asks: the same tenant's `submit`.
        Guard::Api(Scope::Submit)
    } else {
        Guard::Api(Scope::Read)
    }
}

/// The token of an `Authorization: Bearer` header; a header of another shape is refused
/// rather than ignored, so that a client with a broken header learns why.
fn bearer(headers: &HeaderMap) -> Result<Option<&str>, ApiError> {
    let Some(value) = headers.get(header::AUTHORIZATION) else {
        return Ok(None);
    };
    let malformed = || ApiError::Unauthorized(Unauthorized::Malformed);
    let text = value.to_str().map_err(|_| malformed())?;
    let (scheme, token) = text.trim().split_once(' ').ok_or_else(malformed)?;
    if !scheme.eq_ignore_ascii_case("bearer") {
        return Err(malformed());
    }
    Ok(Some(token.trim()))
}

/// The peer address of a connection, for the audit log (`ConnectInfo<PeerAddr>`).
#[derive(Clone, Copy, Debug)]
pub struct PeerAddr(pub SocketAddr);

impl axum::extract::connect_info::Connected<axum::serve::IncomingStream<'_, ProblemListener>>
    for PeerAddr
{
    fn connect_info(stream: axum::serve::IncomingStream<'_, ProblemListener>) -> PeerAddr {
        PeerAddr(*stream.remote_addr())
    }
}

fn peer(request: &Request) -> String {
    request
        .extensions()
        .get::<ConnectInfo<PeerAddr>>()
        .map_or_else(|| "unknown".to_string(), |c| c.0.0.to_string())
}

fn hex_sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routes_ask_for_the_scope_of_what_they_do() {
        let cases = [
            (Method::GET, "/v1/studies", Guard::Api(Scope::Read)),
            (Method::POST, "/v1/studies", Guard::Api(Scope::Submit)),
            (
                Method::POST,
                "/v1/studies/x/cancel",
                Guard::Api(Scope::Submit),
            ),
            (Method::DELETE, "/v1/studies/x", Guard::Api(Scope::Submit)),
            (Method::GET, "/v1/keys", Guard::Api(Scope::Admin)),
            (Method::GET, "/v1/audit", Guard::Api(Scope::Admin)),
            (Method::GET, "/v1/unknown", Guard::Api(Scope::Read)),
            (Method::OPTIONS, "/v1/studies", Guard::Open),
            (Method::GET, "/metrics", Guard::Metrics),
            (Method::GET, "/healthz", Guard::Open),
            (Method::GET, "/v1x", Guard::Open),
        ];
        for (method, path, expected) in cases {
            assert_eq!(guard(&method, path), expected, "{method} {path}");
        }
    }

    #[test]
    fn only_a_bearer_header_carries_a_token() {
        let mut headers = HeaderMap::new();
        assert_eq!(bearer(&headers).unwrap(), None);
        headers.insert(header::AUTHORIZATION, "Bearer  mdk_x ".parse().unwrap());
        assert_eq!(bearer(&headers).unwrap(), Some("mdk_x"));
        headers.insert(header::AUTHORIZATION, "Basic dXNlcjpwYXNz".parse().unwrap());
        assert!(bearer(&headers).is_err());
    }
}
