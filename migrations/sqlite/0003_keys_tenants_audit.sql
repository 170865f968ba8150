-- API keys, tenants, per-tenant quotas and the audit log (issue 8).

-- An API key. The token itself is never stored: `id` is its public part (the 16 hex
-- digits after `mdk_`), `token_hash` the SHA-256 of the whole token, compared in
-- constant time. A key is revoked, never deleted, so that the audit log keeps its name.
CREATE TABLE api_keys (
    id                     TEXT PRIMARY KEY NOT NULL,
    name                   TEXT NOT NULL UNIQUE,
    -- The team whose studies this key submits and sees.
    tenant                 TEXT NOT NULL,
    token_hash             TEXT NOT NULL,
    -- Comma-separated, of submit, read, admin.
    scopes                 TEXT NOT NULL,
    -- Quotas of the tenant when it submits with this key; NULL: the server's default.
    max_queued_pieces      INTEGER,
    submissions_per_minute INTEGER,
    submission_burst       INTEGER,
    created_at             TEXT NOT NULL,
    last_used_at           TEXT,
    revoked_at             TEXT
);

-- Studies belong to a tenant. Studies from before keys existed (and from the open mode)
-- belong to the tenant `default`.
ALTER TABLE studies ADD COLUMN tenant TEXT NOT NULL DEFAULT 'default';

-- Idempotency keys are per tenant. The column of 0001 is UNIQUE across all studies and
-- SQLite cannot drop that constraint without rebuilding the table (which would cascade
-- into `pieces`), so the key moves to a new column with a per-tenant unique index and
-- the old one stays NULL.
ALTER TABLE studies ADD COLUMN tenant_idempotency_key TEXT;
UPDATE studies SET tenant_idempotency_key = idempotency_key, idempotency_key = NULL;
CREATE UNIQUE INDEX studies_by_idempotency_key ON studies (tenant, tenant_idempotency_key);
CREATE INDEX studies_by_tenant ON studies (tenant, id);

-- Fairness across tenants: the tenant served least recently gets the next free worker.
CREATE TABLE tenant_turns (
    tenant      TEXT PRIMARY KEY NOT NULL,
    last_served INTEGER NOT NULL
);

-- The submission rate of each tenant: a token bucket, refilled continuously.
CREATE TABLE tenant_buckets (
    tenant      TEXT PRIMARY KEY NOT NULL,
    tokens      REAL NOT NULL,
    refilled_ms INTEGER NOT NULL
);

-- Every submit, cancel and key change.
CREATE TABLE audit_log (
    seq         INTEGER PRIMARY KEY AUTOINCREMENT,
    at          TEXT NOT NULL,
    -- The key that acted (NULL: the open mode, or the command line).
    key_id      TEXT,
    key_name    TEXT,
    tenant      TEXT,
    action      TEXT NOT NULL,
    -- What it acted on: a study id or a key name.
    target      TEXT,
    -- The peer address of the request, or `cli`.
    client      TEXT NOT NULL,
    detail      TEXT
);

-- Secrets every node of one database shares, generated once by whichever node starts first
-- (the key of the signed tickets: a ticket issued by one HTTP node opens on another).
CREATE TABLE service_secrets (
    name  TEXT PRIMARY KEY NOT NULL,
    value TEXT NOT NULL
);
