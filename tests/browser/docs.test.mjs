// Swagger UI at /docs renders in a real browser under the Content-Security-Policy the service
// sends (issue 8): every operation listed, and not one CSP violation or other console error.
//
// Run: `cargo build && node --test tests/browser/`.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { launchBrowser } from './browser.mjs';
import { startServer } from './server.mjs';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');

let server;
let browser;
let scratch;

before(async () => {
  scratch = await mkdtemp(join(tmpdir(), 'metrodyn-docs-'));
  server = await startServer({ root: ROOT, databaseDir: scratch });
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await server?.stop();
  if (scratch) await rm(scratch, { recursive: true, force: true });
});

test('Swagger UI renders every operation under its Content-Security-Policy', async () => {
  const page = await browser.newPage();
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  const response = await page.goto(`${server.url}/docs/`);
  const policy = response.headers()['content-security-policy'] ?? '';
  assert.match(policy, /default-src 'none'/);
  assert.equal(response.headers()['x-content-type-options'], 'nosniff');
  await page.waitForSelector('.swagger-ui .info .title', { timeout: 20_000 });
  assert.match(await page.textContent('.swagger-ui .info .title'), /metrodyn/);
  const spec = await (await fetch(`${server.url}/openapi.json`)).json();
  const operations = Object.values(spec.paths).reduce((n, p) => n + Object.keys(p).length, 0);
  assert.equal(await page.locator('.opblock').count(), operations);
  // Opening an operation renders its parameters and schemas (more components, more styles).
  await page.locator('.opblock-summary').first().click();
  await page.waitForSelector('.opblock-body', { timeout: 10_000 });
  assert.deepEqual(problems, []);
  await page.close();
});
