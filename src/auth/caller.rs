//! Who is asking: the key (none in the open mode), its tenant and scopes, and the peer.

use crate::store::{AuditEntry, KeyQuotas, KeyRecord, Scope, Tenant, TenantQuota};

/// Put in the request's extensions by the authentication layer for every `/v1` route.
#[derive(Clone, Debug)]
pub struct Caller {
    /// `None`: the open mode (no key exists).
    pub key: Option<KeyRecord>,
    /// The peer address, for the audit log.
    pub client: String,
}

impl Caller {
    pub fn open(client: String) -> Caller {
        Caller { key: None, client }
    }

    pub fn keyed(key: KeyRecord, client: String) -> Caller {
        Caller {
            key: Some(key),
            client,
        }
    }

    pub fn tenant(&self) -> &Tenant {
        self.key.as_ref().map_or(&Tenant::DEFAULT, |k| &k.tenant)
    }

    /// Admin keys imply every scope; the open mode has all but `admin`.
    pub fn has(&self, scope: Scope) -> bool {
        match &self.key {
            None => scope != Scope::Admin,
            Some(key) => key.scopes.contains(&scope) || key.scopes.contains(&Scope::Admin),
        }
    }

    /// Admins see every tenant; so does the open mode, which has only one.
    pub fn sees_all(&self) -> bool {
        self.key.is_none() || self.has(Scope::Admin)
    }

    pub fn can_see(&self, tenant: &Tenant) -> bool {
        self.sees_all() || self.tenant() == tenant
    }

    /// The tenant a listing is restricted to (`None`: every tenant).
    pub fn tenant_filter(&self) -> Option<Tenant> {
        (!self.sees_all()).then(|| self.tenant().clone())
    }

    /// The quotas of this caller's submissions: the key's, else `defaults`; none when open.
    pub fn quota(&self, defaults: &TenantQuota) -> Option<TenantQuota> {
        let q: KeyQuotas = self.key.as_ref()?.quotas;
        Some(TenantQuota {
            max_queued_pieces: q.max_queued_pieces.unwrap_or(defaults.max_queued_pieces),
            per_minute: q.submissions_per_minute.unwrap_or(defaults.per_minute),
            burst: q.submission_burst.unwrap_or(defaults.burst),
        })
    }

    /// An audit entry of `action` on `target` by this caller.
    pub fn audit(
        &self,
        action: &str,
        target: Option<String>,
        detail: Option<String>,
    ) -> AuditEntry {
        AuditEntry {
            key_id: self.key.as_ref().map(|k| k.id.clone()),
            key_name: self.key.as_ref().map(|k| k.name.clone()),
            tenant: Some(self.tenant().clone()),
            action: action.to_string(),
            target,
            client: self.client.clone(),
            detail,
        }
    }
}
