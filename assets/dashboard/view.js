// The study view of the dashboard: one study's results, every variant side by side (spring,
// electromechanical, each control law) at a chosen speed, then the charts of its report.
// A classic script sharing the page's scope with app.js, whose helpers and state it uses ($,
// getJson, storedKey, shortId; FINAL, rows) and which calls setupView() and viewUpdated().
// Values reach the page as text only; the charts are the SVG routes, as images.
'use strict';

// What a designer compares first, in this order; the other indicators follow as the API
// lists them.
const LEADING_INDICATORS = [
  'C1', 'C2', 'zdd1', 'zdd2',
  'en12299_awz1', 'en12299_awz2', 'en12299_cc_z1_max', 'en12299_cc_z2_max',
  'en12299_nmv_z1', 'en12299_nmv_z2',
  'power_total', 'harvested_fraction', 'rn_mean_ohm', 'rn_share_at_min', 'rn_share_at_max',
  'rn_switchings_per_s',
];
const DESIGN_KEYS = ['sweep', 'optimize', 'calibrate'];

// The study shown: its resource, its results and the ticket its charts carry (with a key).
let shown = null;

function setupView() {
  $('#close-view').addEventListener('click', closeView);
  $('#view-speed').addEventListener('change', () => showSpeed(Number($('#view-speed').value)));
  $('#study-rows').addEventListener('click', (event) => {
    const button = event.target.closest('button.view');
    if (button) openView(button.closest('tr').dataset.studyId);
  });
}

function closeView() {
  shown = null;
  $('#study-view').hidden = true;
}

// Called by app.js with every state of a study it follows: the view of a study that has just
// ended is loaded again, with its final results.
function viewUpdated(study) {
  if (shown?.study.id === study.id && shown.study.status !== study.status
    && FINAL.has(study.status)) {
    openView(study.id);
  }
}

async function openView(id) {
  const section = $('#study-view');
  section.hidden = false;
  $('#view-title').textContent = `Results of study ${shortId(id)}`;
  $('#view-error').hidden = true;
  $('#view-status').textContent = 'Loading the results…';
  section.focus();
  try {
    const study = await getJson(`/v1/studies/${encodeURIComponent(id)}`);
    const result = await getJson(study.links.results);
    const ticket = storedKey() === null ? null
      : (await getJson(`/v1/studies/${encodeURIComponent(id)}/ticket`)).ticket;
    shown = { study, result, ticket };
    showStudy();
    // The study ended while this loaded (its row says so): load its final results.
    if (!FINAL.has(study.status) && FINAL.has(rows.get(id)?.dataset.status)) openView(id);
  } catch (error) {
    if (error.status === 401) return; // the key prompt says what to do
    $('#view-status').textContent = '';
    $('#view-error').textContent = `The results could not be loaded: ${error.message}`;
    $('#view-error').hidden = false;
  }
}

function showStudy() {
  const { study, result } = shown;
  const speeds = [...new Set(result.pieces.map((p) => p.speed_kmh))].sort((a, b) => a - b);
  const design = DESIGN_KEYS.find((key) => study.request?.[key]);
  $('#view-status').textContent = viewStatus(study, result, design);
  $('#view-results').hidden = speeds.length === 0 || design !== undefined;
  if ($('#view-results').hidden) return;
  $('#view-allowable').textContent = allowable(result);
  const linear = linearLimits(result);
  $('#view-linear').textContent = linear;
  $('#view-linear').hidden = linear === '';
  const select = $('#view-speed');
  select.replaceChildren(...speeds.map((v) => new Option(String(v), String(v))));
  select.value = String(speeds.includes(result.design_speed_kmh) ? result.design_speed_kmh
    : speeds.at(-1));
  $('#view-speed-field').hidden = speeds.length === 1;
  showSpeed(Number(select.value));
  showRouteFigures(result);
  showCharts();
}

// A route study's energy, per piece: `electromechanical: 24.18 Wh a trip, 2.902 kWh a day
// (120 trips) · spring: no absorbers`.
function showRouteFigures(result) {
  const routes = result.pieces.filter((p) => p.details?.route);
  const trips = shown.study.request?.route?.trips_per_day;
  const parts = routes.map((piece) => {
    const r = piece.details.route;
    const who = piece.load_case ? `${variantOf(piece)}, ${piece.load_case}` : variantOf(piece);
    if (r.energy_harvested_wh == null) return `${who}: no energy harvested (no absorbers)`;
    const day = r.energy_per_day_kwh == null ? ''
      : `, ${short(r.energy_per_day_kwh)} kWh a day (${trips} trips)`;
    return `${who}: ${short(r.energy_harvested_wh)} Wh a trip${day}`;
  });
  const text = parts.length === 0 ? ''
    : `Route: ${short(routes[0].details.route.distance_m)} m in ${short(routes[0].details.route.trip_s)} s. Energy harvested: ${parts.join(' · ')}.`;
  $('#view-route').textContent = text;
  $('#view-route').hidden = text === '';
}

function viewStatus(study, result, design) {
  const pieces = `${result.pieces_done} of ${result.pieces_total} pieces`;
  if (design) return `A ${design} study (${pieces}): its cases are in its report.`;
  if (result.pieces.length === 0) return `${study.status}: no piece has ended yet.`;
  return result.partial ? `${study.status}: partial results, ${pieces}.`
    : `${study.status}: ${pieces}.`;
}

// `spring: 80 km/h (C1) · sky: below the lowest speed studied (kdb4) · …`
function allowable(result) {
  const every = { ...result.allowable_speed, ...result.controlled_allowable_speed };
  const parts = Object.entries(every).map(([variant, verdict]) => {
    const speed = verdict.speed_kmh === null ? verdict.bound.replaceAll('_', ' ')
      : `${verdict.speed_kmh} km/h`;
    return `${variant}: ${speed}${verdict.limited_by ? ` (${verdict.limited_by})` : ''}`;
  });
  return parts.length === 0 ? '' : `Allowable speed: ${parts.join(' · ')}.`;
}

// Where the linear model stops being physics (docs/results.md): `spring at 60, 80 km/h
// (wheel_unloading 1.48 > 1: a wheel would lift; contact.law answers it) · …`.
function linearLimits(result) {
  const parts = Object.entries(result.linear_limits ?? {}).flatMap(([variant, breaches]) =>
    breaches.map((b) => `${variant} at ${b.speeds_kmh.join(', ')} km/h (${b.indicator} `
      + `${short(b.largest)} > ${b.threshold}: ${b.reason}; ${b.element} answers it)`));
  return parts.length === 0 ? ''
    : `Where the linear model stops: ${parts.join(' · ')}.`;
}

// The comparison at one speed: an indicator per row, a variant per column.
function showSpeed(speed) {
  const { study, result } = shown;
  const pieces = result.pieces.filter((p) => p.speed_kmh === speed);
  const table = $('#comparison');
  $('caption', table).textContent = `Every variant at ${speed} km/h`;
  const head = $('thead tr', table);
  head.replaceChildren(...['indicator', 'unit', 'limit'].map((text) => cell('th', text)));
  for (const piece of pieces) head.append(cell('th', variantTitle(variantOf(piece), study)));
  for (const th of head.children) th.scope = 'col';
  $('tbody', table).replaceChildren(...indicatorNames(pieces).map((name) => indicatorRow(name, pieces)));
}

// A piece's variant: a controlled one is the electromechanical car with its law's name in
// `control_law` (docs/results.md).
function variantOf(piece) {
  return piece.control_law ?? piece.variant;
}

// A controlled variant is named by its law: `sky (skyhook)`.
function variantTitle(variant, study) {
  const law = study.request?.control_laws?.find((l) => l.name === variant);
  return law ? `${variant} (${law.law})` : variant;
}

function indicatorNames(pieces) {
  const present = [];
  for (const piece of pieces) {
    for (const name of Object.keys(piece.indicators)) {
      if (!present.includes(name)) present.push(name);
    }
  }
  const leading = LEADING_INDICATORS.filter((name) => present.includes(name));
  return [...leading, ...present.filter((name) => !leading.includes(name))];
}

function indicatorRow(name, pieces) {
  const row = document.createElement('tr');
  row.dataset.indicator = name;
  const title = cell('th', name);
  title.scope = 'row';
  const checked = pieces.map((p) => p.indicators[name]).find((c) => c !== undefined);
  const limit = pieces.map((p) => p.indicators[name]?.limit).find((l) => l != null);
  const unit = (checked?.unit ?? '').replaceAll('^2', '²');
  row.append(title, cell('td', unit), cell('td', limit == null ? '' : short(limit)));
  for (const piece of pieces) row.append(valueCell(name, piece));
  return row;
}

// The value rounded for reading (the full one in the tooltip), ✗ beyond its limit, and the
// comfort class beside the vertical term of N_MV (or, resting on fewer blocks than EN 12299
// takes, how many: it then has no class).
function valueCell(name, piece) {
  const checked = piece.indicators[name];
  const td = cell('td', checked ? short(checked.value) : '–');
  td.dataset.variant = variantOf(piece);
  if (!checked) return td;
  td.title = String(checked.value);
  const pivot = /^en12299_nmv_z([12])$/.exec(name);
  const en12299 = piece.details?.en12299;
  const comfort = pivot && en12299?.nmv_vertical_class?.[Number(pivot[1]) - 1];
  if (comfort) td.append(` (${comfort})`);
  else if (pivot && en12299?.nmv_blocks < en12299?.blocks_required) {
    td.append(` (no class: ${en12299.nmv_blocks} of ${en12299.blocks_required} blocks)`);
  }
  if (checked.pass === false) {
    td.classList.add('fail');
    const mark = cell('span', ' ✗');
    mark.setAttribute('aria-hidden', 'true');
    const said = cell('span', ' (beyond its limit)');
    said.className = 'visually-hidden';
    td.append(mark, said);
  }
  return td;
}

// The charts of the report, as images of their SVG routes (a key's ticket on each).
function showCharts() {
  const { study, ticket } = shown;
  const holder = $('#view-charts');
  const names = holder.dataset.charts.split(' ').filter((n) => n !== '');
  // The charts listed are a plain study's; a route study has its charts along the line first.
  if (study.request?.route) names.unshift('route', 'route-comfort');
  holder.replaceChildren(...names.map((name) => {
    const url = new URL(`${study.links.self}/plots/${name}.svg`, window.location.href);
    if (ticket) url.searchParams.set('ticket', ticket);
    const figure = document.createElement('figure');
    figure.className = 'chart';
    figure.dataset.plot = name;
    const image = document.createElement('img');
    image.src = url.pathname + url.search;
    image.alt = `the ${name} chart of study ${shortId(study.id)}`;
    const caption = document.createElement('figcaption');
    const link = document.createElement('a');
    link.href = image.src;
    link.textContent = `${name}.svg`;
    caption.append(link);
    figure.append(image, caption);
    return figure;
  }));
}

function cell(tag, text) {
  const element = document.createElement(tag);
  element.textContent = text;
  return element;
}

// Four significant digits, plain between 10⁻³ and 10⁶, else in powers of ten.
function short(value) {
  if (typeof value !== 'number') return String(value);
  const size = Math.abs(value);
  if (value === 0 || (size >= 1e-3 && size < 1e6)) return String(Number(value.toPrecision(4)));
  return value.toExponential(3);
}
