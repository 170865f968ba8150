// The dashboard and a study's report in a real browser (issue 4): Debian's Chromium, headless,
// driven by playwright-core against the real server binary.
//
// Run: `cargo build && node --test tests/browser/`. Screenshots go to target/browser/
// (report-full.png: the whole report); with UPDATE_SCREENSHOTS=1 the report and plot screenshots also replace the committed ones
// in docs/screenshots/. The tests run in order and share one page: each step starts where
// the previous one left the dashboard, as a user would.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { copyFile, mkdir } from 'node:fs/promises';
import { join } from 'node:path';

import {
  ROOT, SHOTS, assertLabelled, isRejectedStudy, openDashboard, rowSucceeded, seenStatuses,
  submitShortRecord, watchStatuses,
} from './browser.mjs';

const DOCS_SHOTS = join(ROOT, 'docs/screenshots');
const STUDY_MS = 120_000;

let session;
let server;
let page;

// The invalid studies this test submits on purpose are answered 422: those console lines
// are expected, nothing else.
before(async () => {
  session = await openDashboard({ prefix: 'metrodyn-browser-', expected: isRejectedStudy });
  ({ server, page } = session);
});

after(() => session?.close());

// Each test ends by asserting that the page reported no error.
const assertNoPageErrors = () => session.assertNoErrors();

const row = () => page.locator('#study-rows tr').first();

test('the dashboard loads its presets and an empty study list', async () => {
  const response = await page.goto(server.url);
  assert.equal(response.status(), 200);
  assert.equal(await page.title(), 'metrodyn dashboard');
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
  await page.locator('#no-studies').waitFor({ state: 'visible' });
  // Every control of the form has a label (accessible name).
  await assertLabelled(page.locator('#study-form'));
  assertNoPageErrors();
});

const LIVE = 'a study submitted through the form runs to the end with live progress';
test(LIVE, { timeout: STUDY_MS }, async (t) => {
  // Every status the row shows, in order, as the SSE events arrive.
  await watchStatuses(page);

  // A small study of the time method, so that it shows running pieces but ends in seconds.
  await page.getByLabel('Speeds, km/h').fill('40, 50, 60, 70, 80, 90, 100');
  await submitShortRecord(page, '7');
  await rowSucceeded(page, STUDY_MS - 10_000);
  const statuses = await seenStatuses(page);
  t.diagnostic(`statuses shown: ${statuses.join(' → ')}`);
  assert.equal(statuses.at(-1), 'succeeded');
  assert.ok(statuses.length >= 2, `the row went straight to its end: ${statuses}`);
  assert.ok(Number(await row().getAttribute('data-updates')) >= 1, 'no SSE event reached the row');
  assert.equal(await row().locator('progress').evaluate((bar) => bar.value), 100);
  assert.match(await row().locator('.count').textContent(), /^14\/14 pieces/);
  assert.equal((await row().locator('.badge').textContent()).trim(), 'succeeded');

  // The result links answer with what they say.
  const csv = await page.request.get(await row().locator('a.csv').evaluate((a) => a.href));
  assert.equal(csv.status(), 200);
  assert.match(csv.headers()['content-type'], /^text\/csv/);
  const json = await page.request.get(await row().locator('a.json').evaluate((a) => a.href));
  assert.equal(json.status(), 200);
  assert.equal((await json.json()).partial, false);
  assertNoPageErrors();
});

test("an invalid study shows the API's error beside its field", async () => {
  const rowsBefore = await page.locator('#study-rows tr').count();
  await page.getByLabel('Speeds, km/h').fill('60, 500');
  await page.getByRole('button', { name: 'Submit study' }).click();

  const error = page.locator('#speeds-error');
  await error.waitFor({ state: 'visible' });
  // The reason is the API's (the form checks no range itself), with the exact field path.
  assert.match(await error.textContent(), /speeds_kmh\[1\]: 500 km\/h is outside 1–400 km\/h/);
  assert.equal(await page.getByLabel('Speeds, km/h').getAttribute('aria-invalid'), 'true');
  assert.equal(await page.locator('#form-error').isVisible(), false);
  await page.screenshot({ path: join(SHOTS, 'dashboard.png'), fullPage: true });

  // A rule across fields lands beside the field the API names (`method`), and the error
  // of the previous attempt is gone.
  await page.getByLabel('Speeds, km/h').fill('60, 80');
  await page.getByLabel('Track', { exact: true }).selectOption('harmonic');
  await page.getByRole('radio', { name: /spectral/ }).check();
  await page.getByRole('button', { name: 'Submit study' }).click();
  const methodError = page.locator('#method-error');
  await methodError.waitFor({ state: 'visible' });
  assert.match(await methodError.textContent(), /spectral method needs the random track/);
  assert.equal(await error.isVisible(), false);
  assert.equal(await page.locator('#study-rows tr').count(), rowsBefore);
  assertNoPageErrors();
});

test("the study's report shows the indicators and the plots", { timeout: 60_000 }, async () => {
  const [answer] = await Promise.all([
    page.waitForResponse((r) => /\/v1\/studies\/[^/]+\/report$/.test(new URL(r.url()).pathname)),
    row().getByRole('link', { name: 'Report' }).click(),
  ]);
  const path = new URL(answer.url()).pathname;
  assert.equal(answer.status(), 200, `GET ${path} answered ${answer.status()}`);
  assert.match(answer.headers()['content-type'], /^text\/html/);
  await page.waitForLoadState('load');
  assert.match(await page.title(), /^metrodyn report/);

  const indicators = page.locator('table#indicators');
  await indicators.waitFor({ state: 'visible' });
  assert.ok((await indicators.locator('tbody tr').count()) > 0, 'the indicator table is empty');

  const plots = page.locator('section#plots figure.plot');
  const count = await plots.count();
  assert.ok(count > 0, 'the report has no plots');
  for (const plot of await plots.all()) {
    const name = await plot.getAttribute('data-plot');
    assert.ok(name, 'a plot has no data-plot name');
    assert.equal(await plot.locator('svg').count() >= 1, true, `plot ${name} has no inline <svg>`);
  }

  // The whole report is the CI artifact; the README wants a glance, so docs/ gets the
  // screen that starts at the indicator table. The plot is its <svg> alone: the figure
  // spans the page width.
  await page.screenshot({ path: join(SHOTS, 'report-full.png'), fullPage: true });
  await indicators.evaluate((table) => table.scrollIntoView({ block: 'start' }));
  await page.screenshot({ path: join(SHOTS, 'report.png') });
  await plots.first().locator('svg').first().screenshot({ path: join(SHOTS, 'plot.png') });
  if (process.env.UPDATE_SCREENSHOTS) {
    await mkdir(DOCS_SHOTS, { recursive: true });
    for (const name of ['report.png', 'plot.png']) {
      await copyFile(join(SHOTS, name), join(DOCS_SHOTS, name));
    }
  }
  assertNoPageErrors();
});

test('a sweep submitted through the form runs and its report charts it', { timeout: STUDY_MS }, async () => {
  await page.goto(server.url);
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
  await page.getByLabel('Speeds, km/h').fill('60, 100');
  await page.getByRole('radio', { name: /spectral/ }).check();
  await page.getByRole('button', { name: 'Add a swept parameter' }).click();
  const swept = page.locator('#sweep-parameters > li').first();
  // The paths are the preset's numeric parameters; the first one offered is the load resistance.
  const path = swept.getByLabel('Parameter');
  assert.equal(await path.inputValue(), 'variants.electromechanical.r_n');
  assert.ok(await path.locator('option[value="body.mass"]').count() === 1, 'no body.mass path');
  assert.equal(await path.locator('option[value^="sources"]').count(), 0, 'metadata offered');
  assert.match(await swept.locator('.sweep-now').textContent(), /^preset value: 90$/);
  await swept.getByLabel('Values (comma-separated)').fill('30, 90, x');
  await page.getByRole('button', { name: 'Submit study' }).click();
  // A value that is no number is refused beside its field, before anything is sent.
  const valuesError = page.locator('#sweep-0-values-error');
  await valuesError.waitFor({ state: 'visible' });
  assert.match(await valuesError.textContent(), /"x" is not a number/);
  // The API's rule on a value lands beside the values of that parameter, with its exact path.
  await swept.getByLabel('Values (comma-separated)').fill('30, -5');
  await page.getByRole('button', { name: 'Submit study' }).click();
  await valuesError.filter({ hasText: 'sweep.parameters[0].values[1]' }).waitFor();
  assert.match(await valuesError.textContent(), /must be a finite number > 0, got -5/);

  await swept.getByLabel('Values (comma-separated)').fill('30, 90, 270');
  await page.getByRole('button', { name: 'Submit study' }).click();
  await page.locator('#submit-status').filter({ hasText: 'a sweep of 12 pieces' }).waitFor();
  await rowSucceeded(page, STUDY_MS - 20_000);
  assert.match(await row().locator('.count').textContent(), /^12\/12 pieces/);
  assert.equal(await row().locator('progress').evaluate((bar) => bar.value), 100);
  const chart = await page.request.get(
    await row().getByRole('link', { name: 'Sweep plot' }).evaluate((a) => a.href),
  );
  assert.equal(chart.status(), 200);
  assert.equal(chart.headers()['content-type'], 'image/svg+xml');

  await Promise.all([
    page.waitForResponse((r) => /\/v1\/studies\/[^/]+\/report$/.test(new URL(r.url()).pathname)),
    row().getByRole('link', { name: 'Report' }).click(),
  ]);
  await page.waitForLoadState('load');
  const design = page.locator('section#design');
  await design.waitFor({ state: 'visible' });
  assert.equal(await design.locator('table#design-cases tbody tr').count(), 3);
  const plot = design.locator('figure.plot[data-plot="sweep"] svg');
  await plot.waitFor({ state: 'visible' });
  assert.match(await plot.textContent(), /power_total against r_n/);
  assert.equal(await page.locator('figure.plot[data-plot="smoothness"]').count(), 0);
  await plot.screenshot({ path: join(SHOTS, 'sweep-plot.png') });
  if (process.env.UPDATE_SCREENSHOTS) {
    await copyFile(join(SHOTS, 'sweep-plot.png'), join(DOCS_SHOTS, 'sweep-plot.png'));
  }
  assertNoPageErrors();
});
