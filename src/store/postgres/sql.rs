//! The PostgreSQL dialect of every statement (see [`Sql`] for what each is given and returns).
//!
//! Ids are `uuid` (bound as text, cast in the statement) and timestamps `timestamptz`, read
//! back as the text SQLite stores. "Now" is the server's clock, shared by every node. Writes
//! lock rows: the study first, then its pieces in index order, so that claims, completions,
//! failures and cancels of one study on different nodes wait for each other instead of
//! deadlocking.

use crate::store::flow::{DerivedSql, KeySql, QueueSql, Sql, StudySql, WebhookSql};

/// A timestamp column as the SQLite backend stores it: RFC 3339, UTC, milliseconds.
macro_rules! rfc3339 {
    ($column:literal) => {
        concat!(
            "to_char(",
            $column,
            " AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')"
        )
    };
}

/// A lease's end: now on the database's clock plus the milliseconds of parameter `$n`.
macro_rules! lease_end {
    ($n:literal) => {
        concat!(
            "clock_timestamp() + ",
            $n,
            "::float8 * interval '1 millisecond'"
        )
    };
}

/// A piece a claim may take: queued, or running under a lease that ran out.
macro_rules! claimable {
    () => {
        "(p.status = 'queued' OR (p.status = 'running' AND p.lease_expires < clock_timestamp()))"
    };
}

/// `SELECT` of a study with its running-piece count; `$request` is `s.request` or
/// `NULL::text`.
macro_rules! select_study {
    ($request:literal, $rest:literal) => {
        concat!(
            "SELECT s.id::text AS id, s.tenant, s.status, ",
            $request,
            " AS request, s.pieces_total::int8 AS pieces_total, \
             s.pieces_done::int8 AS pieces_done, \
             (SELECT COUNT(*) FROM pieces p WHERE p.study_id = s.id AND p.status = 'running') \
             AS pieces_running, s.cancel_requested, s.error, ",
            rfc3339!("s.created_at"),
            " AS created_at, ",
            rfc3339!("s.started_at"),
            " AS started_at, ",
            rfc3339!("s.finished_at"),
            " AS finished_at FROM studies s ",
            $rest
        )
    };
}

macro_rules! select_key {
    ($rest:literal) => {
        concat!(
            "SELECT id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, ",
            rfc3339!("created_at"),
            " AS created_at, ",
            rfc3339!("last_used_at"),
            " AS last_used_at, ",
            rfc3339!("revoked_at"),
            " AS revoked_at, notify_url, notify_events, notify_secret FROM api_keys ",
            $rest
        )
    };
}

pub(super) const SQL: Sql = Sql {
    begin_write: "BEGIN",
    lock_study: Some("SELECT 1 FROM studies WHERE id = $1::uuid FOR UPDATE"),
    lock_pieces: Some("SELECT 1 FROM pieces WHERE study_id = $1::uuid ORDER BY idx FOR UPDATE"),
    studies: STUDIES,
    derived: DERIVED,
    queue: QUEUE,
    keys: KEYS,
    webhooks: WEBHOOKS,
};

const STUDIES: StudySql = StudySql {
    // A transaction-scoped advisory lock, whose key is "metrodyn" in ASCII: the queue bound
    // is a count, and two nodes counting at once would both admit.
    lock_submissions: Some("SELECT pg_advisory_xact_lock(7882834757625870702)"),
    find_key: "SELECT id::text, request_hash FROM studies \
               WHERE tenant = $1 AND idempotency_key = $2",
    by_id: select_study!("s.request", "WHERE s.id = $1::uuid"),
    progress: select_study!("NULL::text", "WHERE s.id = $1::uuid"),
    list: select_study!(
        "NULL::text",
        "WHERE ($1::text IS NULL OR s.status = $1) AND ($2::uuid IS NULL OR s.id < $2::uuid) \
         AND ($4::text IS NULL OR s.tenant = $4) ORDER BY s.id DESC LIMIT $3"
    ),
    insert: "INSERT INTO studies (id, tenant, status, request, request_hash, idempotency_key, \
             pieces_total, created_at) VALUES ($1::uuid, $2, 'queued', $3, $4, $5, $6, now())",
    insert_pieces: "INSERT INTO pieces (study_id, idx, status) \
                    SELECT $1::uuid, i, 'queued' FROM generate_series(0, $2 - 1) AS i",
    active_pieces: "SELECT COUNT(*) FILTER (WHERE p.status = 'queued'), \
                           COUNT(*) FILTER (WHERE p.status = 'running') \
                    FROM pieces p JOIN studies s ON s.id = p.study_id \
                    WHERE s.status IN ('queued', 'running') \
                      AND p.status IN ('queued', 'running')",
    quota: "SELECT (extract(epoch FROM clock_timestamp()) * 1000)::int8, \
                   (SELECT tokens FROM tenant_buckets WHERE tenant = $1), \
                   (SELECT refilled_ms FROM tenant_buckets WHERE tenant = $1), \
                   (SELECT COUNT(*) FROM pieces p JOIN studies s ON s.id = p.study_id \
                    WHERE s.tenant = $1 AND s.status IN ('queued', 'running') \
                      AND p.status IN ('queued', 'running'))",
    notify_work: Some(concat!("SELECT pg_notify('", work_channel!(), "', '')")),
    piece_results: "SELECT result FROM pieces WHERE study_id = $1::uuid AND status = 'done' \
                    ORDER BY idx",
    cancel: "UPDATE studies SET status = 'cancelled', cancel_requested = TRUE, \
             finished_at = now() WHERE id = $1::uuid",
    cancel_pieces: "UPDATE pieces SET status = 'cancelled', lease_owner = NULL, \
                    lease_expires = NULL \
                    WHERE study_id = $1::uuid AND status IN ('queued', 'running')",
    delete: "DELETE FROM studies WHERE id = $1::uuid",
    ended_before: "SELECT id::text FROM studies \
                   WHERE status IN ('succeeded', 'failed', 'cancelled') \
                     AND COALESCE(finished_at, created_at) < \
                         clock_timestamp() - $1::float8 * interval '1 second' \
                   ORDER BY COALESCE(finished_at, created_at), id LIMIT $2",
};

const DERIVED: DerivedSql = DerivedSql {
    modal: "SELECT modal FROM derived WHERE study_id = $1::uuid",
    results: "SELECT results FROM derived WHERE study_id = $1::uuid",
    power: "SELECT power FROM derived WHERE study_id = $1::uuid",
    report: "SELECT report FROM derived WHERE study_id = $1::uuid",
    // `FOR KEY SHARE` waits for a delete of the study that is committing, then finds no row
    // (where the foreign key's own check would fail the statement).
    save_modal: "INSERT INTO derived (study_id, modal) \
                 SELECT id, $2 FROM studies WHERE id = $1::uuid FOR KEY SHARE \
                 ON CONFLICT (study_id) \
                 DO UPDATE SET modal = COALESCE(derived.modal, EXCLUDED.modal)",
    save_all: "INSERT INTO derived (study_id, modal, results, power, report) \
               SELECT id, $2, $3, $4, $5 FROM studies WHERE id = $1::uuid FOR KEY SHARE \
               ON CONFLICT (study_id) DO UPDATE SET modal = EXCLUDED.modal, \
               results = EXCLUDED.results, power = EXCLUDED.power, report = EXCLUDED.report",
};

const QUEUE: QueueSql = QueueSql {
    next_study: concat!(
        "SELECT s.id::text FROM studies s LEFT JOIN tenant_turns t ON t.tenant = s.tenant \
         WHERE s.status IN ('queued', 'running') \
           AND EXISTS (SELECT 1 FROM pieces p WHERE p.study_id = s.id AND ",
        claimable!(),
        ") ORDER BY COALESCE(t.last_served, 0), s.last_served, s.id LIMIT 1"
    ),
    live_study: "SELECT status FROM studies \
                 WHERE id = $1::uuid AND status IN ('queued', 'running') FOR UPDATE",
    candidate: concat!(
        "SELECT p.study_id::text AS study_id, p.idx::int8 AS idx, p.attempt::int8 AS attempt, \
                s.request \
         FROM pieces p JOIN studies s ON s.id = p.study_id WHERE p.study_id = $1::uuid AND ",
        claimable!(),
        " ORDER BY p.idx LIMIT 1 FOR UPDATE OF p SKIP LOCKED"
    ),
    take_piece: concat!(
        "UPDATE pieces SET status = 'running', attempt = $1, lease_owner = $2, \
         lease_expires = ",
        lease_end!("$3"),
        " WHERE study_id = $4::uuid AND idx = $5"
    ),
    // `served_order` instead of MAX + 1: claims on several nodes run at once.
    serve_study: "UPDATE studies SET \
                  status = CASE WHEN status = 'queued' THEN 'running' ELSE status END, \
                  started_at = COALESCE(started_at, now()), \
                  last_served = nextval('served_order') WHERE id = $1::uuid",
    // GREATEST, since claims on other nodes of the same tenant commit in any order.
    serve_tenant: "INSERT INTO tenant_turns (tenant, last_served) \
                   SELECT tenant, last_served FROM studies WHERE id = $1::uuid \
                   ON CONFLICT (tenant) DO UPDATE \
                   SET last_served = GREATEST(tenant_turns.last_served, excluded.last_served)",
    heartbeat: concat!(
        "UPDATE pieces SET lease_expires = ",
        lease_end!("$1"),
        " WHERE study_id = $2::uuid AND idx = $3 AND attempt = $4 AND status = 'running'"
    ),
    complete_piece: "UPDATE pieces SET status = 'done', result = $1, sim_seconds = $2, \
                     lease_owner = NULL, lease_expires = NULL, finished_at = now() \
                     WHERE study_id = $3::uuid AND idx = $4 AND attempt = $5 \
                       AND status = 'running'",
    count_done: "UPDATE studies SET pieces_done = pieces_done + 1, \
                 status = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                          THEN 'succeeded' ELSE status END, \
                 finished_at = CASE WHEN status = 'running' AND pieces_done + 1 = pieces_total \
                               THEN now() ELSE finished_at END \
                 WHERE id = $1::uuid RETURNING status",
    fail_piece: "UPDATE pieces SET status = 'failed', lease_owner = NULL, lease_expires = NULL, \
                 finished_at = now() \
                 WHERE study_id = $1::uuid AND idx = $2 AND attempt = $3 AND status = 'running'",
    fail_study: "UPDATE studies SET status = 'failed', error = $1, finished_at = now() \
                 WHERE id = $2::uuid AND status IN ('queued', 'running')",
    drop_queued: "UPDATE pieces SET status = 'cancelled' \
                  WHERE study_id = $1::uuid AND status = 'queued'",
    piece_status: "SELECT status, attempt::int8 FROM pieces WHERE study_id = $1::uuid AND idx = $2",
    // The pieces are locked in (study, idx) order, the order a cancel locks them in.
    expire_owners: "UPDATE pieces SET lease_expires = '-infinity' WHERE (study_id, idx) IN \
                    (SELECT study_id, idx FROM pieces WHERE status = 'running' \
                       AND lease_owner IN (SELECT jsonb_array_elements_text($1::jsonb)) \
                     ORDER BY study_id, idx FOR UPDATE)",
    simulation_seconds: "SELECT COALESCE(SUM(sim_seconds), 0)::float8 FROM pieces \
                         WHERE status = 'done'",
};

const KEYS: KeySql = KeySql {
    insert: "INSERT INTO api_keys (id, name, tenant, token_hash, scopes, max_queued_pieces, \
             submissions_per_minute, submission_burst, notify_url, notify_events, \
             notify_secret, created_at) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, \
             now()) ON CONFLICT (name) DO NOTHING",
    by_id: select_key!("WHERE id = $1"),
    by_name: select_key!("WHERE name = $1"),
    by_name_locked: select_key!("WHERE name = $1 FOR UPDATE"),
    all: select_key!("ORDER BY api_keys.created_at, id"),
    revoke: "UPDATE api_keys SET revoked_at = now() WHERE name = $1",
    touch: "UPDATE api_keys SET last_used_at = now() WHERE id = $1",
    insert_audit: "INSERT INTO audit_log \
                   (at, key_id, key_name, tenant, action, target, client, detail) \
                   VALUES (now(), $1, $2, $3, $4, $5, $6, $7)",
    audit: concat!(
        "SELECT seq, ",
        rfc3339!("at"),
        " AS at, key_id, key_name, tenant, action, target, client, detail \
         FROM audit_log WHERE ($1::int8 IS NULL OR seq < $1) ORDER BY seq DESC LIMIT $2"
    ),
};

/// Now in milliseconds since the epoch, on the server's clock.
macro_rules! now_ms {
    () => {
        "(extract(epoch FROM clock_timestamp()) * 1000)::int8"
    };
}

const WEBHOOKS: WebhookSql = WebhookSql {
    insert_target: "INSERT INTO webhook_targets (study_id, url, events, secret) \
                    VALUES ($1::uuid, $2, $3, $4)",
    target: "SELECT url, events, secret FROM webhook_targets WHERE study_id = $1::uuid",
    enqueue: concat!(
        "INSERT INTO webhook_deliveries (id, study_id, event_type, event_key, pieces_done, \
         pieces_total, status, created_at, window_start_ms, next_attempt_ms) \
         SELECT 'msg_' || replace(gen_random_uuid()::text, '-', ''), e.id, e.kind, \
         CASE WHEN e.kind = 'study.progress' THEN e.kind || ':' || e.pieces_done \
              ELSE e.kind END, \
         e.pieces_done, e.pieces_total, 'pending', clock_timestamp(), ",
        now_ms!(),
        ", ",
        now_ms!(),
        " FROM (SELECT id, pieces_done, pieces_total, \
                CASE WHEN status = 'running' THEN 'study.progress' \
                     ELSE 'study.' || status END AS kind \
                FROM studies WHERE id = $1::uuid AND status <> 'queued') e \
         JOIN webhook_targets w ON w.study_id = e.id \
         WHERE w.events LIKE '%,' || e.kind || ',%' \
         ON CONFLICT (study_id, event_key) DO NOTHING"
    ),
    due: concat!(
        "SELECT id FROM webhook_deliveries WHERE status = 'pending' AND next_attempt_ms <= ",
        now_ms!(),
        " AND (lease_expires IS NULL OR lease_expires < ",
        now_ms!(),
        ") ORDER BY next_attempt_ms, id LIMIT 1 FOR UPDATE SKIP LOCKED"
    ),
    take: concat!(
        "UPDATE webhook_deliveries SET attempts = attempts + 1, lease_owner = $1, \
         lease_expires = ",
        now_ms!(),
        " + $2::int8 WHERE id = $3"
    ),
    claimed: concat!(
        "SELECT d.id, d.study_id::text AS study_id, d.event_type, d.pieces_done, \
         d.pieces_total, d.attempts, ",
        rfc3339!("d.created_at"),
        " AS created_at, w.url, w.secret, ",
        now_ms!(),
        " AS now_ms, d.window_start_ms \
         FROM webhook_deliveries d JOIN webhook_targets w ON w.study_id = d.study_id \
         WHERE d.id = $1"
    ),
    log_attempt: "INSERT INTO webhook_attempts (delivery_id, attempt, at, outcome, \
                  response_code, latency_ms, error, next_attempt_at) \
                  SELECT id, $2, clock_timestamp(), $3, $4, $5, $6, \
                  clock_timestamp() + $7::int8 * interval '1 millisecond' \
                  FROM webhook_deliveries WHERE id = $1 FOR KEY SHARE \
                  ON CONFLICT (delivery_id, attempt) DO NOTHING",
    finish: concat!(
        "UPDATE webhook_deliveries SET status = $1, next_attempt_ms = ",
        now_ms!(),
        " + $2::int8, lease_owner = NULL, lease_expires = NULL \
         WHERE id = $3 AND attempts = $4 AND lease_owner = $5"
    ),
    list: concat!(
        "SELECT id, event_type, status, attempts, ",
        rfc3339!("created_at"),
        " AS created_at, CASE WHEN status = 'pending' THEN ",
        rfc3339!("to_timestamp(next_attempt_ms / 1000.0)"),
        " END AS next_attempt_at \
         FROM webhook_deliveries WHERE study_id = $1::uuid ORDER BY webhook_deliveries.created_at, id"
    ),
    attempts: concat!(
        "SELECT a.delivery_id, a.attempt, ",
        rfc3339!("a.at"),
        " AS at, a.outcome, a.response_code, a.latency_ms, a.error, ",
        rfc3339!("a.next_attempt_at"),
        " AS next_attempt_at \
         FROM webhook_attempts a JOIN webhook_deliveries d ON d.id = a.delivery_id \
         WHERE d.study_id = $1::uuid ORDER BY a.delivery_id, a.attempt"
    ),
    redeliver: concat!(
        "UPDATE webhook_deliveries SET status = 'pending', next_attempt_ms = ",
        now_ms!(),
        ", window_start_ms = ",
        now_ms!(),
        " WHERE study_id = $1::uuid AND id = $2"
    ),
};
