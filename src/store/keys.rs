//! What the store keeps for access control: API keys, the audit log, and the per-tenant
//! quota settings a key carries. Tokens never reach the store: only their SHA-256.

use serde::{Deserialize, Serialize};

use super::webhooks::NewTarget;
use super::{StoreFuture, Tenant, Timestamp};

/// What a key may do. `admin` implies the others and sees every tenant.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Serialize,
    Deserialize,
    utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Scope {
    /// Submit, cancel and delete studies.
    Submit,
    /// Read studies, their events, results, reports and plots.
    Read,
    /// Manage keys, read the audit log and the metrics; see every tenant.
    Admin,
}

impl Scope {
    pub const ALL: [Scope; 3] = [Scope::Submit, Scope::Read, Scope::Admin];

    pub fn as_str(self) -> &'static str {
        match self {
            Scope::Submit => "submit",
            Scope::Read => "read",
            Scope::Admin => "admin",
        }
    }

    pub fn parse(s: &str) -> Option<Scope> {
        Scope::ALL.into_iter().find(|scope| scope.as_str() == s)
    }

    /// `submit,read` → the scopes, sorted and without repeats; `None` names the bad one.
    pub fn parse_list(text: &str) -> Result<Vec<Scope>, String> {
        let mut scopes = text
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|s| {
                Scope::parse(s).ok_or_else(|| format!("{s:?} is not a scope (submit, read, admin)"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        scopes.sort();
        scopes.dedup();
        if scopes.is_empty() {
            return Err("at least one scope is needed (submit, read, admin)".into());
        }
        Ok(scopes)
    }

    pub fn join(scopes: &[Scope]) -> String {
        scopes
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// Quotas of the tenant while it submits with a key; `None` takes the server's default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
pub struct KeyQuotas {
    /// Pieces of the tenant's studies queued or running above which a submission gets 429.
    pub max_queued_pieces: Option<u64>,
    /// Accepted submissions per minute (the refill rate of the token bucket).
    pub submissions_per_minute: Option<u32>,
    /// Submissions that may arrive at once (the size of the bucket).
    pub submission_burst: Option<u32>,
}

/// A key to store: its public id, the hash of its token, and what it may do.
#[derive(Clone, Debug)]
pub struct NewKey {
    pub id: String,
    pub name: String,
    pub tenant: Tenant,
    pub token_hash: String,
    pub scopes: Vec<Scope>,
    pub quotas: KeyQuotas,
    /// The key's default webhook, its secret generated with the key.
    pub notify: Option<NewTarget>,
}

/// A key as stored, without its hash.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyRecord {
    pub id: String,
    pub name: String,
    pub tenant: Tenant,
    pub scopes: Vec<Scope>,
    pub quotas: KeyQuotas,
    pub created_at: Timestamp,
    pub last_used_at: Option<Timestamp>,
    pub revoked_at: Option<Timestamp>,
    /// The webhook of the studies submitted with this key that name none (with its secret:
    /// it signs their deliveries; listings show only the url and events).
    pub notify: Option<NewTarget>,
}

/// A key with the hash its token must match.
#[derive(Clone, Debug)]
pub struct KeyCredential {
    pub record: KeyRecord,
    pub token_hash: String,
}

#[derive(Clone, Debug)]
pub enum CreateKeyOutcome {
    Created(Box<KeyRecord>),
    /// Names are unique (they are what `revoke` and the audit log name).
    NameTaken,
}

#[derive(Clone, Debug)]
pub enum RevokeOutcome {
    Revoked(KeyRecord),
    /// Revoked before: the first revocation time stands.
    AlreadyRevoked(KeyRecord),
    NotFound,
}

/// One thing that happened, by whom and from where.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditEntry {
    pub key_id: Option<String>,
    pub key_name: Option<String>,
    pub tenant: Option<Tenant>,
    /// `study.submit`, `study.cancel`, `study.delete`, `study.purge`, `key.create`,
    /// `key.revoke`.
    pub action: String,
    /// The study id or key name acted on.
    pub target: Option<String>,
    /// The peer address of the request, `cli`, or `retention` (a purge).
    pub client: String,
    pub detail: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AuditRecord {
    /// Increasing: the pagination cursor.
    pub seq: i64,
    pub at: Timestamp,
    pub entry: AuditEntry,
}

/// A page of the audit log, newest first, strictly older than `before`.
#[derive(Clone, Copy, Debug, Default)]
pub struct AuditQuery {
    pub before: Option<i64>,
    pub limit: u32,
}

/// The access-control part of the store (a supertrait of [`super::Store`]).
pub trait KeyStore {
    fn create_key(&self, new: NewKey) -> StoreFuture<'_, CreateKeyOutcome>;
    /// Every key, oldest first.
    fn keys(&self) -> StoreFuture<'_, Vec<KeyRecord>>;
    /// The key with this public id (revoked or not), to check a token against.
    fn key_credential<'a>(&'a self, id: &'a str) -> StoreFuture<'a, Option<KeyCredential>>;
    fn revoke_key<'a>(&'a self, name: &'a str) -> StoreFuture<'a, RevokeOutcome>;
    /// Note that the key was just used.
    fn touch_key<'a>(&'a self, id: &'a str) -> StoreFuture<'a, ()>;
    /// Whether any key was ever created (a revoked key counts: the service never reopens).
    fn has_keys(&self) -> StoreFuture<'_, bool>;
    fn record_audit(&self, entry: AuditEntry) -> StoreFuture<'_, ()>;
    fn audit(&self, query: AuditQuery) -> StoreFuture<'_, Vec<AuditRecord>>;
    /// The secret called `name` that every node of this database shares: `fresh` becomes
    /// it if none is stored yet (the first node to ask wins), else the stored one returns.
    fn shared_secret<'a>(&'a self, name: &'a str, fresh: String) -> StoreFuture<'a, String>;
}
