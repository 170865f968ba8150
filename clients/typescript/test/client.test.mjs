// The TypeScript client against a real `metrodyn serve`, which .ci/clients starts: an open
// server at METRODYN_URL and a keyed one at METRODYN_KEYED_URL with the key METRODYN_TOKEN.
import assert from "node:assert/strict";
import { test } from "node:test";

import { Metrodyn, ProblemError } from "metrodyn-client";

function env(name) {
  const value = process.env[name];
  assert.ok(value, `${name} is not set: run these tests with .ci/clients, which starts the servers`);
  return value;
}

const STUDY = { speeds_kmh: [60, 80], seed: 7 };

/** Submit, wait with a callback, fetch results, CSV and a chart; what each gave. */
async function roundTrip(api) {
  const seen = [];
  const queued = await api.submit(STUDY);
  assert.equal(queued.status, "queued");
  const ended = await api.wait(queued.id, {
    intervalMs: 100,
    timeoutMs: 60_000,
    onProgress: (study) => seen.push({ status: study.status, ...study.progress }),
  });
  assert.equal(ended.status, "succeeded");
  assert.ok(seen.length >= 1, "the callback was called");
  assert.deepEqual(seen.at(-1), {
    status: "succeeded",
    pieces_done: 4,
    pieces_running: 0,
    pieces_total: 4,
    percent: 100,
  });
  const results = await api.results(ended.id);
  assert.deepEqual(
    results.power_curve.map((p) => p.speed_kmh),
    [60, 80],
  );
  const csv = await api.csv(ended.id);
  const lines = csv.trim().split("\n");
  assert.match(lines[0], /^speed_kmh,variant,/);
  assert.equal(lines.length, 1 + 4, "a row per speed and variant");
  const svg = await api.plot(ended.id, "smoothness.svg");
  assert.match(svg, /^<svg[\s>]/);
  return results;
}

test("anonymous: submit, wait with progress, results, CSV and a chart", async () => {
  await roundTrip(new Metrodyn(env("METRODYN_URL")));
});

test("a study that cannot be run is a ProblemError naming its field", async () => {
  const api = new Metrodyn(env("METRODYN_URL"));
  const bad = { vehicle: { preset: "metro-81-717", overrides: { "body.mass": -3 } } };
  await assert.rejects(api.submit(bad), (e) => {
    assert.ok(e instanceof ProblemError);
    assert.equal(e.status, 422);
    assert.equal(e.title, "The study cannot be run");
    assert.equal(e.field, "vehicle.body.mass");
    assert.match(e.detail, /must be a finite number > 0, got -3/);
    assert.equal(e.errors[0].reason, "must be a finite number > 0, got -3");
    return true;
  });
});

test("an unknown key of the study document is refused by name, not dropped", async () => {
  const api = new Metrodyn(env("METRODYN_URL"));
  await assert.rejects(api.submit({ speeds_kmh: [60], sped: 1 }), (e) => {
    assert.ok(e instanceof ProblemError);
    assert.equal(e.status, 422);
    assert.equal(e.field, "sped");
    return true;
  });
});

test("an unknown study is a 404 ProblemError", async () => {
  const api = new Metrodyn(env("METRODYN_URL"));
  await assert.rejects(api.study("019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b"), (e) => {
    assert.ok(e instanceof ProblemError);
    assert.equal(e.status, 404);
    return true;
  });
});

test("keyed: no key is a 401 ProblemError, the key runs the whole round trip", async () => {
  const url = env("METRODYN_KEYED_URL");
  await assert.rejects(new Metrodyn(url).submit(STUDY), (e) => {
    assert.ok(e instanceof ProblemError);
    assert.equal(e.status, 401);
    return true;
  });
  await assert.rejects(new Metrodyn(url, { token: "not-a-key" }).study("x"), (e) => e.status === 401);
  await roundTrip(new Metrodyn(url, { token: env("METRODYN_TOKEN") }));
});
