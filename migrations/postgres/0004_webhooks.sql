-- Webhooks (docs/webhooks.md): where a study's events go, the durable outbox of its events,
-- and every attempt to deliver one. An event row is written in the transaction that changes
-- the study (its end, or a piece done for `study.progress`), so that no ended study goes
-- unannounced whatever process dies after it commits.
CREATE TABLE webhook_targets (
    study_id UUID PRIMARY KEY REFERENCES studies (id) ON DELETE CASCADE,
    url      TEXT NOT NULL,
    -- The events sent, comma-delimited with a comma at each end (`,study.succeeded,`), so
    -- that one LIKE on either back-end tells whether an event is wanted.
    events   TEXT NOT NULL,
    -- `whsec_` + base64 of the signing key; the delivering node signs with it.
    secret   TEXT NOT NULL
);

CREATE TABLE webhook_deliveries (
    -- The `webhook-id` header: the same on every attempt of this event.
    id              TEXT PRIMARY KEY NOT NULL,
    study_id        UUID NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
    event_type      TEXT NOT NULL,
    -- One row per event: the type, and for progress the pieces done.
    event_key       TEXT NOT NULL,
    pieces_done     BIGINT NOT NULL,
    pieces_total    BIGINT NOT NULL,
    -- pending, delivered, failed (a 4xx, a refused destination, or retries exhausted), gone (410).
    status          TEXT NOT NULL,
    attempts        BIGINT NOT NULL DEFAULT 0,
    created_at      TIMESTAMPTZ NOT NULL,
    -- Retries go on until this much after it (milliseconds since the epoch; a redelivery
    -- starts it again).
    window_start_ms BIGINT NOT NULL,
    -- When a pending delivery is due; NULL otherwise.
    next_attempt_ms BIGINT,
    -- The node sending it now, until `lease_expires` (milliseconds since the epoch).
    lease_owner     TEXT,
    lease_expires   BIGINT,
    UNIQUE (study_id, event_key)
);
CREATE INDEX webhook_deliveries_due ON webhook_deliveries (next_attempt_ms)
    WHERE status = 'pending';

CREATE TABLE webhook_attempts (
    delivery_id   TEXT NOT NULL REFERENCES webhook_deliveries (id) ON DELETE CASCADE,
    attempt       BIGINT NOT NULL,
    at            TIMESTAMPTZ NOT NULL,
    -- succeeded, retry, failed, gone.
    outcome       TEXT NOT NULL,
    response_code BIGINT,
    latency_ms    BIGINT NOT NULL,
    error         TEXT,
    -- When the next attempt is due (a retry); NULL otherwise.
    next_attempt_at TIMESTAMPTZ,
    PRIMARY KEY (delivery_id, attempt)
);
