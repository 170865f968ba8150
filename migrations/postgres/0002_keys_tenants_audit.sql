-- API keys, tenants, per-tenant quotas and the audit log (issue 8): the same shape as
-- migrations/sqlite/0003_keys_tenants_audit.sql, in PostgreSQL's types.

-- An API key. The token itself is never stored: `id` is its public part (the 16 hex
-- digits after `mdk_`), `token_hash` the SHA-256 of the whole token, compared in
-- constant time. A key is revoked, never deleted, so that the audit log keeps its name.
CREATE TABLE api_keys (
    id                     TEXT PRIMARY KEY,
    name                   TEXT NOT NULL UNIQUE,
    -- The team whose studies this key submits and sees.
    tenant                 TEXT NOT NULL,
    token_hash             TEXT NOT NULL,
    -- Comma-separated, of submit, read, admin.
    scopes                 TEXT NOT NULL,
    -- Quotas of the tenant when it submits with this key; NULL: the server's default.
    max_queued_pieces      BIGINT,
    submissions_per_minute BIGINT,
    submission_burst       BIGINT,
    created_at             TIMESTAMPTZ NOT NULL,
    last_used_at           TIMESTAMPTZ,
    revoked_at             TIMESTAMPTZ
);

-- Studies belong to a tenant; those from before keys existed (and from the open mode)
-- belong to the tenant `default`. Idempotency keys become unique per tenant.
ALTER TABLE studies ADD COLUMN tenant TEXT NOT NULL DEFAULT 'default';
ALTER TABLE studies DROP CONSTRAINT studies_idempotency_key_key;
CREATE UNIQUE INDEX studies_by_idempotency_key ON studies (tenant, idempotency_key);
CREATE INDEX studies_by_tenant ON studies (tenant, id);

-- Fairness across tenants: the tenant served least recently gets the next free worker.
-- Its turn is a value of `served_order`, like a study's.
CREATE TABLE tenant_turns (
    tenant      TEXT PRIMARY KEY,
    last_served BIGINT NOT NULL
);

-- The submission rate of each tenant: a token bucket, refilled continuously. Read and
-- written under the submission lock, on the database's clock, so every node agrees.
CREATE TABLE tenant_buckets (
    tenant      TEXT PRIMARY KEY,
    tokens      DOUBLE PRECISION NOT NULL,
    refilled_ms BIGINT NOT NULL
);

-- Every submit, cancel and key change.
CREATE TABLE audit_log (
    seq      BIGSERIAL PRIMARY KEY,
    at       TIMESTAMPTZ NOT NULL,
    -- The key that acted (NULL: the open mode, or the command line).
    key_id   TEXT,
    key_name TEXT,
    tenant   TEXT,
    action   TEXT NOT NULL,
    -- What it acted on: a study id or a key name.
    target   TEXT,
    -- The peer address of the request, or `cli`.
    client   TEXT NOT NULL,
    detail   TEXT
);

-- Secrets every node shares, generated once by whichever node starts first (the key of
-- the signed tickets: a ticket issued by one HTTP node opens on another).
CREATE TABLE service_secrets (
    name  TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
