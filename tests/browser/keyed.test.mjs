// The dashboard against a keyed service (issue 8): with no key it asks for one; with a key
// it submits, follows the progress (the event stream read with fetch, carrying the key)
// and opens the report and the study view's charts (with a ticket); another team's study is
// not found.
//
// Run: `cargo build && node --test tests/browser/`. The tests run in order on one page.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import {
  openPage, rowSucceeded, seenStatuses, submitShortRecord, watchStatuses,
} from './browser.mjs';
import { createKey, startServer } from './server.mjs';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const STUDY_MS = 120_000;

let server;
let context;
let page;
let scratch;
let keyA;
let otherStudy;
let pageErrors;

before(async () => {
  scratch = await mkdtemp(join(tmpdir(), 'metrodyn-keyed-'));
  keyA = createKey({ root: ROOT, databaseDir: scratch, name: 'team-a', scopes: 'submit,read' });
  const keyB = createKey({ root: ROOT, databaseDir: scratch, name: 'team-b', scopes: 'submit,read' });
  server = await startServer({ root: ROOT, databaseDir: scratch });
  // Team B's study, submitted over HTTP as another team's client would.
  const answer = await fetch(`${server.url}/v1/studies`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', Authorization: `Bearer ${keyB}` },
    body: JSON.stringify({ speeds_kmh: [60], samples: 4096, warmup_s: 1 }),
  });
  assert.equal(answer.status, 202);
  otherStudy = (await answer.json()).id;

  ({ context, page, errors: pageErrors } = await openPage(join(scratch, 'profile'), {
    expected,
  }));
});

after(async () => {
  await context?.close();
  await server?.stop();
  if (scratch) await rm(scratch, { recursive: true, force: true });
});

// Chromium logs each 4xx answer to fetch() as a console error: the 401s before the key is
// given and the 404 of the other team's study are the ones this test asks for.
function expected(message) {
  return /status of (401|404)\b/.test(message.text());
}

function assertNoPageErrors() {
  assert.deepEqual(pageErrors, [], `the page reported errors:\n${pageErrors.join('\n')}`);
}

const row = () => page.locator('#study-rows tr').first();

test('without a key the dashboard asks for one', async () => {
  const response = await page.goto(server.url);
  assert.equal(response.status(), 200);
  await page.locator('#key-prompt').waitFor({ state: 'visible' });
  assert.equal(await page.locator('#key-form').getByLabel('API key').getAttribute('type'), 'password');
  assert.equal(await page.locator('#study-rows tr').count(), 0);
  assert.equal(await page.locator('#list-error').isVisible(), false);
  assertNoPageErrors();
});

test('a wrong key is refused and asked for again', async () => {
  await page.locator('#key-form').getByLabel('API key').fill(`mdk_${'0'.repeat(16)}_${'0'.repeat(64)}`);
  await page.getByRole('button', { name: 'Use this key' }).click();
  await page.locator('#key-reason').filter({ hasText: 'not accepted' }).waitFor();
  assert.equal(await page.evaluate(() => sessionStorage.length), 0);
  assertNoPageErrors();
});

test('with a key a study is submitted, followed live and its report opened', { timeout: STUDY_MS }, async (t) => {
  await page.locator('#key-form').getByLabel('API key').fill(keyA);
  await page.getByRole('button', { name: 'Use this key' }).click();
  await page.locator('#key-prompt').waitFor({ state: 'hidden' });
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
  // Only team A's studies are listed: none yet.
  await page.locator('#no-studies').waitFor({ state: 'visible' });
  // Kept for the tab: a reload does not ask again.
  await page.reload();
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
  assert.equal(await page.locator('#key-prompt').isVisible(), false);

  await watchStatuses(page);
  await page.getByLabel('Speeds, km/h').fill('40, 60, 80, 100');
  await submitShortRecord(page);
  await rowSucceeded(page, STUDY_MS - 10_000);
  const statuses = await seenStatuses(page);
  t.diagnostic(`statuses shown: ${statuses.join(' → ')}`);
  assert.ok(statuses.length >= 2, `the row went straight to its end: ${statuses}`);
  assert.ok(Number(await row().getAttribute('data-updates')) >= 1, 'no event reached the row');
  assert.match(await row().locator('.count').textContent(), /^8\/8 pieces/);

  const [answer] = await Promise.all([
    page.waitForResponse((r) => /\/v1\/studies\/[^/]+\/report$/.test(new URL(r.url()).pathname)),
    row().getByRole('link', { name: 'Report' }).click(),
  ]);
  assert.equal(answer.status(), 200, `the report answered ${answer.status()}`);
  assert.match(new URL(answer.url()).search, /^\?ticket=/);
  // The response arrives before the navigation commits (the title is Chromium's "Loading …"
  // until then): wait for the report's own URL to have loaded.
  await page.waitForURL(/\/report\?ticket=/, { waitUntil: 'load' });
  assert.match(await page.title(), /^metrodyn report/);
  await page.goBack();
  assertNoPageErrors();
});

test('with a key the study view loads the results, and its charts with a ticket', async () => {
  // Back from the report, the list is the current one (not the cached empty list).
  await row().getByRole('button', { name: 'View' }).click();
  await page.locator('#comparison tbody tr').first().waitFor({ state: 'visible' });
  const images = page.locator('#view-charts img');
  assert.ok((await images.count()) > 0, 'the view shows no chart');
  await page.waitForFunction(
    () => [...document.querySelectorAll('#view-charts img')].every((i) => i.complete),
  );
  for (const image of await images.all()) {
    const src = await image.getAttribute('src');
    assert.match(src, /\/plots\/[a-z-]+\.svg\?ticket=/);
    assert.ok(await image.evaluate((i) => i.naturalWidth > 0), `${src} did not load`);
  }
  assertNoPageErrors();
});

test("another team's study is not found", async () => {
  await page.locator('#find-id').waitFor({ state: 'visible' });
  await page.getByLabel('Study id').fill(otherStudy);
  await page.getByRole('button', { name: 'Show' }).click();
  const result = page.locator('#find-result');
  await result.filter({ hasText: 'not found' }).waitFor();
  assert.equal(await page.locator(`#study-rows tr[data-study-id="${otherStudy}"]`).count(), 0);
  assertNoPageErrors();
});
