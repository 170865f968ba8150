// The control-law editor of the study form: one block per law, sent as the study's
// `control_laws` (each entry a variant: the electromechanical car with R_n(t) set by the law).
// A classic script sharing the page's scope with app.js, whose helpers it uses ($,
// numberFields, readNumber) and which calls setupLaws() and readLaws(). As for the rest of
// the form, the rules on the values are the API's: its errors (`control_laws[0].r_max_ohm`)
// are shown beside the field they name, through the data-field paths set here.
'use strict';

// What each law does, shown under its selector (the API's definitions, docs/control.md).
const LAW_RULES = {
  'skyhook-on-off': 'R_n is R_min while the body’s vertical velocity and the velocity across '
    + 'the absorber share their sign, else R_max.',
  skyhook: 'R_n gives the damping that makes the force c_sky·(body velocity), clipped to what '
    + 'R_n in [R_min, R_max] can give.',
  groundhook: 'R_n gives the damping that makes the force −c_ground·(bogie velocity) on the '
    + 'bogie, clipped to what R_n in [R_min, R_max] can give.',
  hybrid: 'One wanted force, α·skyhook + (1 − α)·groundhook, clipped to what R_n in '
    + '[R_min, R_max] can give.',
};

function setupLaws() {
  $('#add-law').addEventListener('click', addLaw);
  for (const radio of document.querySelectorAll('input[name="method"]')) {
    radio.addEventListener('change', showLawMethod);
  }
  showLawMethod();
}

function lawItems() {
  return [...document.querySelectorAll('#control-laws > li')];
}

function addLaw() {
  const item = $('#control-law').content.firstElementChild.cloneNode(true);
  const name = $('.law-name', item);
  // The name follows the law until the user writes one of their own.
  name.dataset.auto = 'true';
  name.addEventListener('input', () => { delete name.dataset.auto; });
  $('.law-kind', item).addEventListener('change', () => showLaw(item));
  $('.remove-law', item).addEventListener('click', () => {
    item.remove();
    numberLaws();
    $('#add-law').focus();
  });
  $('#control-laws').append(item);
  numberLaws();
  showLaw(item);
  name.focus();
}

// Ids, labels, legends and the field paths the API's errors name follow each law's position.
function numberLaws() {
  lawItems().forEach((item, k) => {
    numberFields(item, `control_laws[${k}]`, `law-${k}`); // app.js
    $('legend', item).textContent = `Control law ${k + 1}`;
    // The law's selector is described by its rule too.
    const rule = $('.law-rule', item);
    rule.id = `law-${k}-law-rule`;
    const kind = $('.law-kind', item);
    kind.setAttribute('aria-describedby', `${kind.getAttribute('aria-describedby')} ${rule.id}`);
  });
  showLawMethod();
}

// The parameters the chosen law takes, its rule, and the automatic name.
function showLaw(item) {
  const law = $('.law-kind', item).value;
  for (const holder of item.querySelectorAll('.field[data-laws]')) {
    holder.hidden = !holder.dataset.laws.split(' ').includes(law);
  }
  $('.law-rule', item).textContent = LAW_RULES[law] ?? '';
  const name = $('.law-name', item);
  if (name.dataset.auto) name.value = freeName(law, item);
}

// `skyhook`, else `skyhook-2`, `skyhook-3`…: a name no other law of the form has.
function freeName(base, item) {
  const taken = new Set(lawItems().filter((other) => other !== item)
    .map((other) => $('.law-name', other).value));
  let name = base;
  for (let n = 2; taken.has(name); n += 1) name = `${base}-${n}`;
  return name;
}

// The spectral method refuses control laws; said beside them before the API says it.
function showLawMethod() {
  const spectral = document.querySelector('input[name="method"]:checked')?.value === 'spectral';
  $('#laws-method').hidden = !(spectral && lawItems().length > 0);
}

// The `control_laws` of the study document, or null when the form has none. A parameter the
// law does not take is hidden and left out; an empty field is left out, for the API to
// default or to name as missing.
function readLaws(errors) {
  const items = lawItems();
  if (items.length === 0) return null;
  return items.map((item, k) => {
    const law = { name: $('.law-name', item).value.trim(), law: $('.law-kind', item).value };
    for (const holder of item.querySelectorAll('.field[data-role]')) {
      const input = $('input[type="number"]', holder);
      if (input === null || holder.hidden) continue;
      const { role } = holder.dataset;
      readNumber(input, `control_laws[${k}].${role}`, errors, (v) => { law[role] = v; });
    }
    return law;
  });
}
