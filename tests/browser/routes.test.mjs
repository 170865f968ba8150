// The dashboard's route form in a real browser (docs/routes.md): a line submitted through it
// (and its load cases) runs as a route study, its view shows the energy per trip and per day and the charts along
// the line (speed and power, continuous comfort); a bad station is the API's 422 beside its field.
//
// Run: `cargo build && node --test tests/browser/`.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';

import { SHOTS, assertLabelled, isRejectedStudy, openDashboard, rowSucceeded } from './browser.mjs';

const STUDY_MS = 120_000;

let session;
let page;

before(async () => {
  session = await openDashboard({ prefix: 'metrodyn-routes-', expected: isRejectedStudy });
  ({ page } = session);
  await page.goto(session.server.url);
  await page.locator('#preset option[value="metro-81-717"]').waitFor({ state: 'attached' });
});

after(() => session?.close());

// The view's chart `name`: its image loads, and its SVG route answers; the SVG's text.
async function loadedChart(name) {
  const selector = `#view-charts figure[data-plot="${name}"] img`;
  const image = page.locator(selector);
  await image.waitFor({ state: 'visible' });
  await page.waitForFunction((s) => document.querySelector(s)?.naturalWidth > 0, selector);
  const svg = await page.request.get(await image.evaluate((img) => img.src));
  assert.equal(svg.status(), 200);
  assert.equal(svg.headers()['content-type'], 'image/svg+xml');
  return svg.text();
}

test("a bad station is the API's error beside the stations", async () => {
  // The route's fields are off (and the speeds on) until the route is chosen.
  assert.equal(await page.getByLabel('Stations, m along the line').isDisabled(), true);
  await page.getByLabel('Run a metro line instead of the speeds').check();
  assert.equal(await page.getByLabel('Speeds, km/h').isDisabled(), true);
  await assertLabelled(page.locator('#study-form'));
  await page.getByLabel('Stations, m along the line').fill('0, 800, 700');
  await page.getByRole('button', { name: 'Submit study' }).click();
  const error = page.locator('#route-stations-error');
  await error.waitFor({ state: 'visible' });
  assert.match(await error.textContent(), /route\.stations_m\[2\]/);
  assert.equal(await page.locator('#study-rows tr').count(), 0);
  session.assertNoErrors();
});

test('a line submitted through the route form shows its energy per day and its chart', { timeout: STUDY_MS }, async () => {
  await page.getByLabel('Stations, m along the line').fill('0, 800, 1700');
  await page.getByLabel('Line speed, km/h').fill('70');
  await page.getByLabel('Dwell, s').fill('20');
  await page.getByLabel('Trips per day').fill('120');
  await page.getByLabel('Load cases (optional)').fill('tare, normal');
  const [posted] = await Promise.all([
    page.waitForRequest((r) => r.method() === 'POST' && new URL(r.url()).pathname === '/v1/studies'),
    page.getByRole('button', { name: 'Submit study' }).click(),
  ]);
  const sent = posted.postDataJSON();
  assert.deepEqual(sent.route, { stations_m: [0, 800, 1700], line_speed_kmh: 70, dwell_s: 20, trips_per_day: 120 });
  assert.equal(sent.speeds_kmh, undefined);
  assert.equal(sent.samples, undefined);
  assert.deepEqual(sent.load_cases, ['tare', 'normal']);
  await rowSucceeded(page, STUDY_MS - 20_000);

  const row = page.locator('#study-rows tr').first();
  const id = await row.getAttribute('data-study-id');
  const results = await (await page.request.get(`${session.server.url}/v1/studies/${id}/results`)).json();
  assert.equal(results.pieces.length, 4, 'a piece per variant and load case');
  const em = results.pieces.find((p) => p.variant === 'electromechanical'
    && p.load_case === 'normal').details.route;
  await row.getByRole('button', { name: 'View' }).click();
  const figures = page.locator('#view-route');
  await figures.waitFor({ state: 'visible' });
  const text = await figures.textContent();
  const short = (v) => String(Number(v.toPrecision(4)));
  const perDay = short(em.energy_per_day_kwh);
  assert.ok(
    text.includes(`electromechanical, normal: ${short(em.energy_harvested_wh)} Wh a trip, ${perDay} kWh a day (120 trips)`),
    `${perDay} kWh in: ${text}`,
  );
  assert.match(text, /spring, tare: no energy harvested/);

  // The chart along the line is an image of its SVG route, and it loads.
  const svg = await loadedChart('route');
  // A line per variant and load case in each panel (the spring car has no power line), and
  // one load case's alone on asking; a curve has a point per 50 m bin, 34 of them.
  const polylines = (text) => [...text.matchAll(/<polyline[^>]* points="([^"]*)"/g)]
    .map((m) => m[1].trim().split(/\s+/).length);
  const curves = (text) => polylines(text).filter((n) => n === 34).length;
  assert.equal(curves(svg), 4 + 2);
  const one = await page.request.get(`${session.server.url}/v1/studies/${id}/plots/route.svg?load_case=normal`);
  assert.equal(one.status(), 200);
  assert.equal(curves(await one.text()), 2 + 1);
  // The continuous comfort along the line loads beside it: a line per variant and load
  // case above each pivot (the stations' marks have two points), over N_MV's classes.
  const drawn = await loadedChart('route-comfort');
  assert.ok(drawn.includes('comfortable, 0.167–0.333'), 'the classes named');
  assert.equal(polylines(drawn).filter((n) => n > 2).length, 2 * 4);
  await page.locator('#study-view').screenshot({ path: join(SHOTS, 'route-view.png') });
  session.assertNoErrors();
});
