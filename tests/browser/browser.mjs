// Chromium for the browser tests: Debian's build, headless, on a fresh profile, with every
// error the page reports collected so that each test can assert there were none.
import assert from 'node:assert/strict';
import { mkdir, mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { after, before } from 'node:test';

import { chromium } from 'playwright-core';

import { startServer } from './server.mjs';

// Without the background-networking flags Chromium keeps calling Google's hosts, which this
// machine's closed network refuses (and logs); --no-sandbox because CI runs as root.
export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

const EXECUTABLE = process.env.CHROMIUM ?? '/usr/bin/chromium';

// The repository, and where the tests' screenshots go.
export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const SHOTS = join(ROOT, 'target/browser');

// A browser without a profile, for tests that open pages of their own.
export function launchBrowser() {
  return chromium.launch({ executablePath: EXECUTABLE, args: CHROMIUM_ARGS });
}

// One page on a fresh profile in `profileDir` (a persistent context is how playwright takes a
// user-data dir, so no state of an earlier run leaks in). `errors` collects page errors,
// console errors except those `expected(message)` accepts and, when `failureAllowed` is
// given, every failed request it does not allow.
export async function openPage(profileDir, { expected = () => false, failureAllowed } = {}) {
  const context = await chromium.launchPersistentContext(profileDir, {
    executablePath: EXECUTABLE,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1400, height: 1000 },
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on('pageerror', (error) => errors.push(`page error: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error' && !expected(message)) {
      errors.push(`console error: ${message.text()} (${message.location().url})`);
    }
  });
  if (failureAllowed) {
    page.on('requestfailed', (request) => {
      if (!failureAllowed(request)) {
        errors.push(`request failed: ${request.url()} ${request.failure()?.errorText}`);
      }
    });
  }
  return { context, page, errors };
}

// Chromium logs every 4xx answer to fetch() as a console error: a study a test submits
// invalid on purpose is answered 422 at POST /v1/studies, and that line is expected.
export function isRejectedStudy(message) {
  const { url } = message.location();
  return /status of 422\b/.test(message.text()) && new URL(url).pathname === '/v1/studies';
}

// A fresh server (its database in a scratch directory named by `prefix`) and one page on a
// fresh profile, for the tests of one file; `assertNoErrors()` asserts the page reported no
// error so far, `close()` ends both and removes the directory. A closed event stream counts
// as a failed request when its study ends; no other may fail.
export async function openDashboard({ prefix, expected }) {
  await mkdir(SHOTS, { recursive: true });
  const scratch = await mkdtemp(join(tmpdir(), prefix));
  const server = await startServer({ root: ROOT, databaseDir: scratch });
  const { context, page, errors } = await openPage(join(scratch, 'profile'), {
    expected,
    failureAllowed: (request) => request.url().endsWith('/events'),
  });
  return {
    server,
    page,
    assertNoErrors() {
      assert.deepEqual(errors, [], `the page reported errors:\n${errors.join('\n')}`);
    },
    async close() {
      await context.close();
      await server.stop();
      await rm(scratch, { recursive: true, force: true });
    },
  };
}

// openDashboard() for the tests of the calling file, opened before the first and closed after
// the last: the session's `page`, `server` and `assertNoErrors` once the tests run.
export function useDashboard(options) {
  const session = {};
  before(async () => { Object.assign(session, await openDashboard(options)); });
  after(() => session.close?.());
  return session;
}

// Submit the form's study with a short record of the time method (8192 samples after a 2 s
// warm-up; `seed` if given), so that a study of a few pieces ends in seconds; resolves once
// the form says it is queued. The record's fields are folded away until then.
export async function submitShortRecord(page, seed) {
  await page.getByText('Record length').click();
  await page.getByLabel('Samples per realization').fill('8192');
  await page.getByLabel('Warm-up, s').fill('2');
  if (seed !== undefined) await page.getByLabel('Seed').fill(seed);
  await page.getByRole('button', { name: 'Submit study' }).click();
  await page.locator('#submit-status').filter({ hasText: 'queued' }).waitFor();
}

// Every control shown in `scope` has a label (an accessible name).
export async function assertLabelled(scope) {
  for (const control of await scope.locator('input, select').all()) {
    if (!(await control.isVisible())) continue;
    const name = await control.evaluate((el) => el.labels?.[0]?.textContent.trim() ?? '');
    const html = await control.evaluate((el) => el.outerHTML);
    assert.notEqual(name, '', `a control has no label: ${html}`);
  }
}

// Start recording every status the first study row shows, in order, as the events arrive;
// `seenStatuses(page)` reads them back.
export async function watchStatuses(page) {
  await page.evaluate(() => {
    window.seenStatuses = [];
    new MutationObserver((changes) => {
      for (const change of changes) {
        const status = change.target.dataset?.status;
        if (status && window.seenStatuses.at(-1) !== status) window.seenStatuses.push(status);
      }
    }).observe(document.querySelector('#study-rows'), {
      subtree: true, childList: true, attributes: true, attributeFilter: ['data-status'],
    });
  });
}

export function seenStatuses(page) {
  return page.evaluate(() => window.seenStatuses);
}

// Wait until the first study row shows `succeeded`.
export function rowSucceeded(page, timeout) {
  return page.waitForFunction(
    () => document.querySelector('#study-rows tr')?.dataset.status === 'succeeded',
    null,
    { timeout },
  );
}
