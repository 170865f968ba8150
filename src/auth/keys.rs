//! Issuing keys: one path for `metrodyn keys create` and `POST /v1/keys`, so that both
//! check names the same way and both store only the hash.

use super::token::Token;
use crate::notify::{Notify, sign};
use crate::store::{
    CreateKeyOutcome, KeyQuotas, KeyRecord, KeyStore, NewKey, NewTarget, Scope, StoreError, Tenant,
};

/// A key to issue, as a person asked for it.
#[derive(Clone, Debug)]
pub struct KeyRequest {
    pub name: String,
    /// Default: the key's name (one key, one team).
    pub tenant: Option<String>,
    pub scopes: Vec<Scope>,
    pub quotas: KeyQuotas,
    /// The default webhook of the key's studies, already read and checked by the caller
    /// (the API against its allow-list, the command line as a URL only).
    pub notify: Option<Notify>,
}

#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    #[error("{field}: {reason}")]
    Invalid { field: &'static str, reason: String },
    #[error("a key named {0:?} already exists (names are unique; revoked keys keep theirs)")]
    NameTaken(String),
    #[error("no random source: {0}")]
    Random(getrandom::Error),
    #[error(transparent)]
    Store(#[from] StoreError),
}

/// Store a new key and return it with its token (the only time the token exists in clear).
pub async fn issue(
    store: &(impl KeyStore + ?Sized),
    request: KeyRequest,
) -> Result<(KeyRecord, Token), KeyError> {
    check_name("name", &request.name)?;
    let tenant = request.tenant.unwrap_or_else(|| request.name.clone());
    let tenant = Tenant::new(tenant).map_err(|e| invalid_name("tenant", e))?;
    if request.scopes.is_empty() {
        return Err(KeyError::Invalid {
            field: "scopes",
            reason: "at least one of submit, read, admin".into(),
        });
    }
    check_quotas(&request.quotas)?;
    let token = Token::generate().map_err(KeyError::Random)?;
    let new = NewKey {
        id: token.id().to_string(),
        name: request.name.clone(),
        tenant,
        token_hash: token.hash(),
        scopes: request.scopes,
        quotas: request.quotas,
        // The secret is made here, once: the creator sees it in the answer, never again.
        notify: request.notify.map(|n| NewTarget {
            url: n.url,
            events: n.events,
            secret: sign::new_secret(),
        }),
    };
    match store.create_key(new).await? {
        CreateKeyOutcome::Created(record) => Ok((*record, token)),
        CreateKeyOutcome::NameTaken => Err(KeyError::NameTaken(request.name)),
    }
}

/// A key's name checked by the rule of names ([`crate::store::check_name`], which tenants
/// follow too).
pub fn check_name(field: &'static str, text: &str) -> Result<(), KeyError> {
    crate::store::check_name(text).map_err(|e| invalid_name(field, e))
}

fn invalid_name(field: &'static str, e: crate::store::NameError) -> KeyError {
    KeyError::Invalid {
        field,
        reason: e.to_string(),
    }
}

fn check_quotas(q: &KeyQuotas) -> Result<(), KeyError> {
    let positive = |field: &'static str, v: Option<u64>| match v {
        Some(0) => Err(KeyError::Invalid {
            field,
            reason: "must be at least 1".into(),
        }),
        _ => Ok(()),
    };
    positive("max_queued_pieces", q.max_queued_pieces)?;
    positive(
        "submissions_per_minute",
        q.submissions_per_minute.map(u64::from),
    )?;
    positive("submission_burst", q.submission_burst.map(u64::from))
}
