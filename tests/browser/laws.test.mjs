// A control law through the dashboard (issue 18): added to a study in the form, refused beside
// its field when the API refuses it, and compared with the passive variants in the study view.
// Same set-up as dashboard.test.mjs (the real binary, Debian's Chromium); the tests run in
// order on one page, each where the previous one left it. Screenshots go to target/browser/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';

import {
  SHOTS, assertLabelled, isRejectedStudy, rowSucceeded, submitShortRecord, useDashboard,
} from './browser.mjs';

const STUDY_MS = 120_000;
// The studies this test has refused on purpose are answered 422: those lines are expected.
const dash = useDashboard({ prefix: 'metrodyn-laws-', expected: isRejectedStudy });
const law = () => dash.page.locator('#control-laws > li').first();
const row = () => dash.page.locator('#study-rows tr').first();

test('a law added in the form shows the parameters its law takes', async () => {
  const { page } = dash;
  await page.goto(dash.server.url);
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
  await page.getByRole('button', { name: 'Add a control law' }).click();
  await law().waitFor({ state: 'visible' });
  assert.equal(await law().locator('legend').textContent(), 'Control law 1');
  const kind = law().getByLabel('Law', { exact: true });
  assert.equal(await kind.inputValue(), 'skyhook');
  assert.equal(await law().getByLabel('Name of the variant').inputValue(), 'skyhook');

  const shown = async () => Promise.all(
    ['Skyhook gain', 'Groundhook gain', 'Blend α'].map((label) => law().getByLabel(label).isVisible()),
  );
  assert.deepEqual(await shown(), [true, false, false]);
  await kind.selectOption('hybrid');
  assert.deepEqual(await shown(), [true, true, true]);
  assert.equal(await law().getByLabel('Name of the variant').inputValue(), 'hybrid');
  await kind.selectOption('skyhook-on-off');
  assert.deepEqual(await shown(), [false, false, false]);
  await kind.selectOption('groundhook');
  assert.deepEqual(await shown(), [false, true, false]);
  await assertLabelled(law());

  // A second law is numbered, named apart, and removable; the first keeps its place.
  await page.getByRole('button', { name: 'Add a control law' }).click();
  const second = page.locator('#control-laws > li').nth(1);
  assert.equal(await second.locator('legend').textContent(), 'Control law 2');
  await second.getByLabel('Law', { exact: true }).selectOption('groundhook');
  assert.equal(await second.getByLabel('Name of the variant').inputValue(), 'groundhook-2');
  assert.equal(await second.getByLabel('R_max, Ω').getAttribute('id'), 'law-1-r-max-ohm');
  await second.getByRole('button', { name: 'Remove this law' }).click();
  assert.equal(await page.locator('#control-laws > li').count(), 1);

  // The spectral method cannot run a law: the form says so beside the laws.
  const notice = page.locator('#laws-method');
  assert.equal(await notice.isVisible(), false);
  await page.getByRole('radio', { name: /spectral/ }).check();
  assert.match(await notice.textContent(), /need the time method/);
  assert.equal(await notice.isVisible(), true);
  dash.assertNoErrors();
});

test("a law the API refuses shows the API's error beside its field", async () => {
  const { page } = dash;
  // The spectral method with a law: the API's reason lands beside the laws.
  await page.getByLabel('Speeds, km/h').fill('80');
  await page.getByRole('button', { name: 'Submit study' }).click();
  const lawsError = page.locator('#laws-error');
  await lawsError.waitFor({ state: 'visible' });
  assert.match(await lawsError.textContent(), /spectral method is linear.*time method/);

  // An inverted resistance range: the API names control_laws[0].r_max_ohm.
  await page.getByRole('radio', { name: /time domain/ }).check();
  assert.equal(await page.locator('#laws-method').isVisible(), false);
  await law().getByLabel('Law', { exact: true }).selectOption('skyhook');
  await law().getByLabel('R_min, Ω').fill('50');
  await law().getByLabel('R_max, Ω').fill('20');
  await page.getByRole('button', { name: 'Submit study' }).click();
  const error = page.locator('#law-0-r-max-ohm-error');
  await error.waitFor({ state: 'visible' });
  assert.match(await error.textContent(), /^20 Ω is below r_min_ohm = 50 Ω: the range of R_n is inverted$/);
  assert.equal(await law().getByLabel('R_max, Ω').getAttribute('aria-invalid'), 'true');
  const described = await law().getByLabel('R_max, Ω').getAttribute('aria-describedby');
  assert.ok(described.split(' ').includes('law-0-r-max-ohm-error'), described);
  assert.equal(await lawsError.isVisible(), false, 'the error of the previous attempt stayed');
  assert.equal(await page.locator('#form-error').isVisible(), false);
  assert.equal(await page.locator('#study-rows tr').count(), 0);
  await page.screenshot({ path: join(SHOTS, 'dashboard-law.png'), fullPage: true });
  dash.assertNoErrors();
});

test('a study with a skyhook law runs and its view compares every variant', { timeout: STUDY_MS }, async (t) => {
  const { page } = dash;
  // Small: one speed, a short record, so that the three pieces end in seconds.
  await law().getByLabel('Name of the variant').fill('sky');
  await law().getByLabel('Skyhook gain').fill('60000');
  await law().getByLabel('R_min, Ω').fill('1');
  await law().getByLabel('R_max, Ω').fill('2000');
  await submitShortRecord(page, '7');
  // Opened at once, the view shows the study as it is, and loads again when it ends.
  await page.evaluate(() => {
    const status = document.querySelector('#view-status');
    window.viewStatuses = [];
    new MutationObserver(() => window.viewStatuses.push(status.textContent))
      .observe(status, { childList: true, characterData: true, subtree: true });
  });
  await row().getByRole('button', { name: 'View' }).click();
  const view = page.locator('#study-view');
  const status = view.locator('#view-status');
  await rowSucceeded(page, STUDY_MS - 20_000);
  assert.match(await row().locator('.count').textContent(), /^3\/3 pieces/);
  await status.filter({ hasText: /^succeeded: 3 of 3 pieces/ }).waitFor();
  t.diagnostic(`the view said: ${(await page.evaluate(() => window.viewStatuses)).join(' → ')}`);
  const table = view.locator('table#comparison');
  await table.waitFor({ state: 'visible' });
  assert.equal(await table.locator('caption').textContent(), 'Every variant at 80 km/h');
  const head = await table.locator('thead th').allTextContents();
  assert.deepEqual(head, ['indicator', 'unit', 'limit', 'spring', 'electromechanical', 'sky (skyhook)']);

  // The view shows the API's numbers: each cell's tooltip is the value of the results.
  const results = await (await page.request.get(
    await row().locator('a.json').evaluate((a) => a.href),
  )).json();
  const piece = (variant) => results.pieces.find((p) => (p.control_law ?? p.variant) === variant);
  const value = (indicator, variant) => table
    .locator(`tr[data-indicator="${indicator}"] td[data-variant="${variant}"]`);
  const harvested = piece('sky').indicators.harvested_fraction.value;
  assert.ok(harvested > 0 && harvested < 1, `harvested fraction ${harvested}`);
  assert.equal(Number(await value('harvested_fraction', 'sky').getAttribute('title')), harvested);
  // Shown to four significant digits.
  assert.equal(await value('harvested_fraction', 'sky').textContent(),
    String(Number(harvested.toPrecision(4))));
  assert.equal(await value('harvested_fraction', 'spring').textContent(), '–');
  // A passive electromechanical car harvests too: its loads take half of what its machines
  // absorb (R_n = R_a), shown as every other number.
  const passive = piece('electromechanical').indicators.harvested_fraction.value;
  assert.ok(Math.abs(passive - 0.5) < 1e-3, `passive harvested fraction ${passive}`);
  assert.equal(await value('harvested_fraction', 'electromechanical').textContent(),
    String(Number(passive.toPrecision(4))));
  for (const indicator of ['rn_mean_ohm', 'rn_share_at_min', 'rn_share_at_max', 'en12299_awz1',
    'en12299_nmv_z1', 'power_total', 'C1']) {
    assert.equal(
      Number(await value(indicator, 'sky').getAttribute('title')),
      piece('sky').indicators[indicator].value,
      indicator,
    );
  }
  for (const variant of ['spring', 'electromechanical']) {
    assert.equal(
      Number(await value('en12299_awz1', variant).getAttribute('title')),
      piece(variant).indicators.en12299_awz1.value,
    );
  }
  // Where a wheel would lift, the view says the linear model stops, as the result does.
  const linear = view.locator('#view-linear');
  const breaches = Object.entries(results.linear_limits);
  assert.equal(await linear.isVisible(), breaches.length > 0);
  for (const [variant, [breach]] of breaches) {
    assert.match(await linear.textContent(),
      new RegExp(`${variant} at ${breach.speeds_kmh.join(', ')} km/h .*${breach.element}`));
  }
  // The switchings are an on-off law's: a skyhook row has none, so the row is absent.
  assert.equal(await table.locator('tr[data-indicator="rn_switchings_per_s"]').count(), 0);
  // The form's record (one realization of 6 blocks of 5 s) is short of EN 12299's 60: the
  // N_MV term has no class, and the view says how many blocks it rests on.
  const comfort = piece('sky').details.en12299;
  assert.ok(comfort.nmv_blocks < 60 && comfort.nmv_vertical_class[0] === null);
  assert.match(await value('en12299_nmv_z1', 'sky').textContent(),
    new RegExp(` \\(no class: ${comfort.nmv_blocks} of 60 blocks\\)$`));

  // The report's charts, in the report's order, each an image the browser drew.
  const report = await (await page.request.get(
    await row().locator('a.report').evaluate((a) => a.href),
  )).text();
  const reportCharts = [...report.matchAll(/<figure class="plot" data-plot="([^"]+)"/g)]
    .map((m) => m[1]);
  assert.ok(reportCharts.includes('power'), `the report's charts: ${reportCharts}`);
  const charts = view.locator('#view-charts figure.chart');
  const names = await charts.evaluateAll((figures) => figures.map((f) => f.dataset.plot));
  assert.deepEqual(names, reportCharts);
  await page.waitForFunction(
    () => [...document.querySelectorAll('#view-charts img')].every((i) => i.complete),
  );
  for (const image of await charts.locator('img').all()) {
    assert.ok(await image.evaluate((i) => i.naturalWidth > 0), await image.getAttribute('src'));
  }
  const power = await page.request.get(
    await view.locator('figure[data-plot="power"] img').evaluate((i) => i.src),
  );
  assert.match(await power.text(), /sky \(controlled\)/);
  await view.screenshot({ path: join(SHOTS, 'dashboard-comparison.png') });
  dash.assertNoErrors();
});
