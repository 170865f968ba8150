//! The SQLite dialect of every statement (see [`Sql`] for what each is given and returns).
//!
//! Ids and timestamps are text; "now" is SQLite's clock, which every statement reads once,
//! so that one statement's timestamps agree. Lease ends are integers, milliseconds since the
//! epoch. No statement locks: `BEGIN IMMEDIATE` holds the write lock for the transaction.

use crate::store::flow::{DerivedSql, KeySql, QueueSql, Sql, StudySql, WebhookSql};

/// Now as stored: RFC 3339, UTC, milliseconds.
macro_rules! now {
    () => {
        "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"
    };
}

/// Now in milliseconds since the epoch (the unit of `lease_expires`).
macro_rules! now_ms {
    () => {
        "CAST(unixepoch('subsec') * 1000 AS INTEGER)"
    };
}

/// A lease's end: now plus the milliseconds of parameter `$n`.
macro_rules! lease_end {
    ($n:literal) => {
        concat!("CAST(unixepoch('subsec') * 1000 + ", $n, " AS INTEGER)")
    };
}

/// A piece a claim may take: queued, or running under a lease that ran out.
macro_rules! claimable {
    () => {
        concat!(
            "(p.status = 'queued' OR (p.status = 'running' AND p.lease_expires < ",
            now_ms!(),
            "))"
        )
    };
}

/// `SELECT` of a study with its running-piece count; `$request` is `s.request` or `NULL`.
macro_rules! select_study {
    ($request:literal, $rest:literal) => {
        concat!(
            "SELECT s.id, s.tenant, s.status, ",
            $request,
            " AS request, s.pieces_total, s.pieces_done, \
             (SELECT COUNT(*) FROM pieces p WHERE p.study_id = s.id AND p.status = 'running') \
             AS pieces_running, s.cancel_requested, s.error, s.created_at, s.started_at, \
             s.finished_at FROM studies s ",
            $rest
        )
    };
}

macro_rules! select_key {
    ($rest:literal) => {
        concat!(
            "SELECT id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, created_at, last_used_at, revoked_at, \
             notify_url, notify_events, notify_secret FROM api_keys ",
            $rest
        )
    };
}

pub(super) const SQL: Sql = Sql {
    begin_write: "BEGIN IMMEDIATE",
    lock_study: None,
    lock_pieces: None,
    studies: STUDIES,
    derived: DERIVED,
    queue: QUEUE,
    keys: KEYS,
    webhooks: WEBHOOKS,
};

const STUDIES: StudySql = StudySql {
    lock_submissions: None,
    find_key: "SELECT id, request_hash FROM studies \
               WHERE tenant = $1 AND tenant_idempotency_key = $2",
    by_id: select_study!("s.request", "WHERE s.id = $1"),
    progress: select_study!("NULL", "WHERE s.id = $1"),
    list: select_study!(
        "NULL",
        "WHERE ($1 IS NULL OR s.status = $1) AND ($2 IS NULL OR s.id < $2) \
         AND ($4 IS NULL OR s.tenant = $4) ORDER BY s.id DESC LIMIT $3"
    ),
    insert: concat!(
        "INSERT INTO studies (id, tenant, status, request, request_hash, \
         tenant_idempotency_key, pieces_total, created_at) \
         VALUES ($1, $2, 'queued', $3, $4, $5, $6, ",
        now!(),
        ")"
    ),
    insert_pieces: "WITH RECURSIVE seq(i) AS \
                    (SELECT 0 UNION ALL SELECT i + 1 FROM seq WHERE i + 1 < $2) \
                    INSERT INTO pieces (study_id, idx, status) SELECT $1, i, 'queued' FROM seq",
    active_pieces: "SELECT COALESCE(SUM(p.status = 'queued'), 0), \
                    COALESCE(SUM(p.status = 'running'), 0) \
                    FROM pieces p JOIN studies s ON s.id = p.study_id \
                    WHERE s.status IN ('queued', 'running') \
                      AND p.status IN ('queued', 'running')",
    quota: concat!(
        "SELECT ",
        now_ms!(),
        ", (SELECT tokens FROM tenant_buckets WHERE tenant = $1), \
         (SELECT refilled_ms FROM tenant_buckets WHERE tenant = $1), \
         (SELECT COUNT(*) FROM pieces p JOIN studies s ON s.id = p.study_id \
          WHERE s.tenant = $1 AND s.status IN ('queued', 'running') \
            AND p.status IN ('queued', 'running'))"
    ),
    notify_work: None,
    piece_results: "SELECT result FROM pieces WHERE study_id = $1 AND status = 'done' \
                    ORDER BY idx",
    cancel: concat!(
        "UPDATE studies SET status = 'cancelled', cancel_requested = 1, finished_at = ",
        now!(),
        " WHERE id = $1"
    ),
    cancel_pieces: "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, \
                    lease_expires = NULL \
                    WHERE study_id = $1 AND status IN ('queued', 'running')",
    delete: "DELETE FROM studies WHERE id = $1",
    ended_before: "SELECT id FROM studies \
                   WHERE status IN ('succeeded', 'failed', 'cancelled') \
                     AND COALESCE(finished_at, created_at) < \
                         strftime('%Y-%m-%dT%H:%M:%fZ', unixepoch('subsec') - $1, 'unixepoch') \
                   ORDER BY COALESCE(finished_at, created_at), id LIMIT $2",
};

const DERIVED: DerivedSql = DerivedSql {
    modal: "SELECT modal FROM derived WHERE study_id = $1",
    results: "SELECT results FROM derived WHERE study_id = $1",
    power: "SELECT power FROM derived WHERE study_id = $1",
    report: "SELECT report FROM derived WHERE study_id = $1",
    // `SELECT … FROM studies`: nothing for a deleted study (the `WHERE` lets SQLite read the
    // `ON CONFLICT` as the upsert's).
    save_modal: "INSERT INTO derived (study_id, modal) SELECT id, $2 FROM studies WHERE id = $1 \
                 ON CONFLICT (study_id) \
                 DO UPDATE SET modal = COALESCE(derived.modal, excluded.modal)",
    save_all: "INSERT INTO derived (study_id, modal, results, power, report) \
               SELECT id, $2, $3, $4, $5 FROM studies WHERE id = $1 \
               ON CONFLICT (study_id) DO UPDATE SET modal = excluded.modal, \
               results = excluded.results, power = excluded.power, report = excluded.report",
};

const QUEUE: QueueSql = QueueSql {
    next_study: concat!(
        "SELECT s.id FROM studies s LEFT JOIN tenant_turns t ON t.tenant = s.tenant \
         WHERE s.status IN ('queued', 'running') \
           AND EXISTS (SELECT 1 FROM pieces p WHERE p.study_id = s.id AND ",
        claimable!(),
        ") ORDER BY COALESCE(t.last_served, 0), s.last_served, s.id LIMIT 1"
    ),
    live_study: "SELECT status FROM studies WHERE id = $1 AND status IN ('queued', 'running')",
    candidate: concat!(
        "SELECT p.study_id, p.idx, p.attempt, s.request \
         FROM pieces p JOIN studies s ON s.id = p.study_id WHERE p.study_id = $1 AND ",
        claimable!(),
        " ORDER BY p.idx LIMIT 1"
    ),
    take_piece: concat!(
        "UPDATE pieces SET status = 'running', attempt = $1, lease_owner = $2, \
         lease_expires = ",
        lease_end!("$3"),
        " WHERE study_id = $4 AND idx = $5"
    ),
    serve_study: concat!(
        "UPDATE studies SET status = 'running', started_at = COALESCE(started_at, ",
        now!(),
        "), last_served = (SELECT MAX(last_served) + 1 FROM studies) WHERE id = $1"
    ),
    // Turns are numbered from the studies' counter, which only grows.
    serve_tenant: "INSERT INTO tenant_turns (tenant, last_served) \
                   SELECT tenant, last_served FROM studies WHERE id = $1 \
                   ON CONFLICT (tenant) DO UPDATE SET last_served = excluded.last_served",
    heartbeat: concat!(
        "UPDATE pieces SET lease_expires = ",
        lease_end!("$1"),
        " WHERE study_id = $2 AND idx = $3 AND attempt = $4 AND status = 'running'"
    ),
    complete_piece: concat!(
        "UPDATE pieces SET status = 'done', result = $1, sim_seconds = $2, \
         lease_owner = NULL, lease_expires = NULL, finished_at = ",
        now!(),
        " WHERE study_id = $3 AND idx = $4 AND attempt = $5 AND status = 'running'"
    ),
    count_done: concat!(
        "UPDATE studies SET pieces_done = pieces_done + 1, \
         status = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                  THEN 'succeeded' ELSE status END, \
         finished_at = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                       THEN ",
        now!(),
        " ELSE finished_at END WHERE id = $1 RETURNING status"
    ),
    fail_piece: concat!(
        "UPDATE pieces SET status = 'failed', lease_owner = NULL, lease_expires = NULL, \
         finished_at = ",
        now!(),
        " WHERE study_id = $1 AND idx = $2 AND attempt = $3 AND status = 'running'"
    ),
    fail_study: concat!(
        "UPDATE studies SET status = 'failed', error = $1, finished_at = ",
        now!(),
        " WHERE id = $2 AND status IN ('queued', 'running')"
    ),
    drop_queued: "UPDATE pieces SET status = 'cancelled' \
                  WHERE study_id = $1 AND status = 'queued'",
    piece_status: "SELECT status, attempt FROM pieces WHERE study_id = $1 AND idx = $2",
    expire_owners: "UPDATE pieces SET lease_expires = 0 WHERE status = 'running' \
                    AND lease_owner IN (SELECT value FROM json_each($1))",
    simulation_seconds: "SELECT CAST(COALESCE(SUM(sim_seconds), 0) AS REAL) \
                         FROM pieces WHERE status = 'done'",
};

const KEYS: KeySql = KeySql {
    insert: concat!(
        "INSERT INTO api_keys (id, name, tenant, token_hash, scopes, max_queued_pieces, \
         submissions_per_minute, submission_burst, notify_url, notify_events, notify_secret, \
         created_at) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, ",
        now!(),
        ") ON CONFLICT (name) DO NOTHING"
    ),
    by_id: select_key!("WHERE id = $1"),
    by_name: select_key!("WHERE name = $1"),
    by_name_locked: select_key!("WHERE name = $1"),
    all: select_key!("ORDER BY created_at, id"),
    revoke: concat!(
        "UPDATE api_keys SET revoked_at = ",
        now!(),
        " WHERE name = $1"
    ),
    touch: concat!(
        "UPDATE api_keys SET last_used_at = ",
        now!(),
        " WHERE id = $1"
    ),
    insert_audit: concat!(
        "INSERT INTO audit_log (at, key_id, key_name, tenant, action, target, client, detail) \
         VALUES (",
        now!(),
        ", $1, $2, $3, $4, $5, $6, $7)"
    ),
    audit: "SELECT seq, at, key_id, key_name, tenant, action, target, client, detail \
            FROM audit_log WHERE ($1 IS NULL OR seq < $1) ORDER BY seq DESC LIMIT $2",
};

/// Milliseconds since the epoch as text: RFC 3339, UTC, milliseconds.
macro_rules! ms_text {
    ($ms:literal) => {
        concat!(
            "strftime('%Y-%m-%dT%H:%M:%fZ', (",
            $ms,
            ") / 1000.0, 'unixepoch')"
        )
    };
}

const WEBHOOKS: WebhookSql = WebhookSql {
    insert_target: "INSERT INTO webhook_targets (study_id, url, events, secret) \
                    VALUES ($1, $2, $3, $4)",
    target: "SELECT url, events, secret FROM webhook_targets WHERE study_id = $1",
    enqueue: concat!(
        "INSERT INTO webhook_deliveries (id, study_id, event_type, event_key, pieces_done, \
         pieces_total, status, created_at, window_start_ms, next_attempt_ms) \
         SELECT 'msg_' || lower(hex(randomblob(16))), e.id, e.kind, \
         CASE WHEN e.kind = 'study.progress' THEN e.kind || ':' || e.pieces_done \
              ELSE e.kind END, \
         e.pieces_done, e.pieces_total, 'pending', ",
        now!(),
        ", ",
        now_ms!(),
        ", ",
        now_ms!(),
        " FROM (SELECT id, pieces_done, pieces_total, \
                CASE WHEN status = 'running' THEN 'study.progress' \
                     ELSE 'study.' || status END AS kind \
                FROM studies WHERE id = $1 AND status <> 'queued') e \
         JOIN webhook_targets w ON w.study_id = e.id \
         WHERE w.events LIKE '%,' || e.kind || ',%' \
         ON CONFLICT (study_id, event_key) DO NOTHING"
    ),
    due: concat!(
        "SELECT id FROM webhook_deliveries WHERE status = 'pending' AND next_attempt_ms <= ",
        now_ms!(),
        " AND (lease_expires IS NULL OR lease_expires < ",
        now_ms!(),
        ") ORDER BY next_attempt_ms, id LIMIT 1"
    ),
    take: concat!(
        "UPDATE webhook_deliveries SET attempts = attempts + 1, lease_owner = $1, \
         lease_expires = ",
        lease_end!("$2"),
        " WHERE id = $3"
    ),
    claimed: concat!(
        "SELECT d.id, d.study_id, d.event_type, d.pieces_done, d.pieces_total, d.attempts, \
         d.created_at, w.url, w.secret, ",
        now_ms!(),
        " AS now_ms, d.window_start_ms \
         FROM webhook_deliveries d JOIN webhook_targets w ON w.study_id = d.study_id \
         WHERE d.id = $1"
    ),
    log_attempt: concat!(
        "INSERT INTO webhook_attempts (delivery_id, attempt, at, outcome, response_code, \
         latency_ms, error, next_attempt_at) SELECT id, $2, ",
        now!(),
        ", $3, $4, $5, $6, CASE WHEN $7 IS NULL THEN NULL ELSE ",
        ms_text!("unixepoch('subsec') * 1000 + $7"),
        " END FROM webhook_deliveries WHERE id = $1 \
         ON CONFLICT (delivery_id, attempt) DO NOTHING"
    ),
    finish: concat!(
        "UPDATE webhook_deliveries SET status = $1, next_attempt_ms = \
         CASE WHEN $2 IS NULL THEN NULL ELSE ",
        lease_end!("$2"),
        " END, lease_owner = NULL, lease_expires = NULL \
         WHERE id = $3 AND attempts = $4 AND lease_owner = $5"
    ),
    list: concat!(
        "SELECT id, event_type, status, attempts, created_at, \
         CASE WHEN status = 'pending' THEN ",
        ms_text!("next_attempt_ms"),
        " END AS next_attempt_at \
         FROM webhook_deliveries WHERE study_id = $1 ORDER BY created_at, id"
    ),
    attempts: "SELECT a.delivery_id, a.attempt, a.at, a.outcome, a.response_code, \
               a.latency_ms, a.error, a.next_attempt_at \
               FROM webhook_attempts a JOIN webhook_deliveries d ON d.id = a.delivery_id \
               WHERE d.study_id = $1 ORDER BY a.delivery_id, a.attempt",
    redeliver: concat!(
        "UPDATE webhook_deliveries SET status = 'pending', next_attempt_ms = ",
        now_ms!(),
        ", window_start_ms = ",
        now_ms!(),
        " WHERE study_id = $1 AND id = $2"
    ),
};
