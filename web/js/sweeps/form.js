// The sweep builder: a form (name, scenario, duration, the controllers to compare, the fields to
// vary, each a grid of values or a random distribution, the random draws' n and seed, the
// success threshold, the telemetry kept) that writes the sweep spec into an editable "spec JSON"
// text area. Launch posts the text area's spec (so a spec pasted there, even a broken one, is what
// the server judges) to POST /api/sweeps; a 400's errors [{pointer, detail}] are listed under the
// spec, each naming its JSON Pointer, and the form field a pointer names is marked.
import { ApiError } from '../core/api.js';
import { el, fmt } from '../core/format.js';
import { sweepApi } from './api.js';
import { fieldLabel, fieldShownValue, fieldUnitShown, labelsReady } from '../runs/labels.js';

/** Fields commonly varied: pointer, label, unit, a default range. */
export const kCommonFields = [
  ['/plant/mass', 'mass', 'kg', [1.3, 2.0]],
  ['/plant/Ix', 'inertia Ix', 'kg·m²', [0.035, 0.05]],
  ['/plant/Iy', 'inertia Iy', 'kg·m²', [0.035, 0.05]],
  ['/plant/Iz', 'inertia Iz', 'kg·m²', [0.06, 0.09]],
  ['/plant/thrust_max', 'rotor thrust limit', 'N', [5, 7]],
  ['/disturbances/wind_scale', 'wind scale', '×', [0.5, 2]],
  ['/disturbances/torque_ratio', 'disturbance torque ratio', '', [0.01, 0.2]],
  ['/faults/0/rotor', 'failed rotor', '', [1, 8]],
  ['/faults/0/t', 'fault time', 's', [10, 30]],
  ['/faults/0/effectiveness', 'failed rotor effectiveness', '', [0, 0.5]],
  ['/variations/0/t', 'mass change time', 's', [30, 90]],
  ['/variations/0/mass_scale', 'mass change ×', '×', [1, 1.5]],
  ['/seed', 'seed (sensor noise, turbulence)', '', [1, 1000]],
];
const kFieldInfo = new Map(kCommonFields.map(([p, label, unit, range]) => [p, { label, unit, range }]));

/**
 * The unit a varied field is shown and entered in: the server's label table's ("kg" for
 * /plant/mass; "°" for an angle, which the API takes in rad), else the list's.
 */
export function paramUnit(pointer) { return fieldUnitShown(pointer) || (kFieldInfo.get(pointer)?.unit ?? ''); }

/** A field's API value in the unit it is shown in (angles: rad → °); paramShownValue(p, 1) is the factor. */
export function paramShownValue(pointer, v) { return fieldShownValue(pointer, v); }

/** A parameter's value for people: numbers with 4 digits and the shown unit (angles in degrees), the rest as JSON. */
export function fmtParam(pointer, v) {
  if (typeof v === 'number') {
    const u = paramUnit(pointer);
    const sv = paramShownValue(pointer, v);
    const n = Number.isInteger(sv) ? String(sv) : fmt(sv, 4);
    return u ? `${n}${u === '×' || u === '°' ? u : ` ${u}`}` : n;
  }
  return v === undefined ? '–' : JSON.stringify(v);
}
/** "mass [kg]", "wind scale [×]": the field's label from the server's table (its pointer when unknown). */
export function paramTitle(pointer) {
  const label = fieldLabel(pointer) !== pointer ? fieldLabel(pointer) : kFieldInfo.get(pointer)?.label ?? pointer;
  const u = paramUnit(pointer);
  return u ? `${label} [${u}]` : label;
}

const kKinds = [
  ['grid', 'grid: these values'], ['uniform', 'random: uniform'], ['normal', 'random: normal'],
  ['loguniform', 'random: log-uniform'], ['integer', 'random: integer'], ['choice', 'random: choice'],
];
// Which parameters each kind takes (the others are hidden).
const kParams = {
  grid: ['values'], uniform: ['min', 'max'], loguniform: ['min', 'max'], integer: ['min', 'max'],
  normal: ['mean', 'sd', 'min', 'max'], choice: ['values'],
};
const kOptional = { normal: ['min', 'max'] };

export const escapeToken = (s) => String(s).replace(/~/g, '~0').replace(/\//g, '~1');

/** A number from a text field: '' when blank, the text itself when it is not a number (the server says why). */
function num(raw) {
  const s = String(raw).trim();
  if (s === '') return '';
  const n = Number(s);
  return Number.isFinite(n) ? n : s;
}

/** "1.2, 1.6, 2" → [1.2, 1.6, 2]; each item is JSON when it parses ("true", "\"a\""), else a string. */
export function parseList(raw) {
  return String(raw).split(',').map((s) => s.trim()).filter(Boolean).map((s) => {
    try { return JSON.parse(s); } catch { return s; }
  });
}

let uid = 0;

export class SweepForm {
  /**
   * @param {HTMLElement} root  the panel body to build the form in
   * @param {{launched: (sweep) => void, report: (text, level) => void}} on
   */
  constructor(root, on) {
    this.root = root;
    this.on = on;
    this.scenarios = [];
    this.controllers = [];
    this.edited = false;   // the spec text was edited by hand: the form no longer writes it
    this.#build();
    // The units shown (an angle's in degrees) and the factor the spec is written with come from
    // the label table: once it is here, the rows say them and the spec is written again.
    labelsReady.then(() => {
      for (const row of this.rows.querySelectorAll('.sw-row')) row.update?.();
      this.#changed();
    });
  }

  #build() {
    const id = (s) => `sw-${s}`;
    const field = (label, input, unit) => el('div', { class: 'field' },
      el('label', { for: input.id }, label, unit ? el('span', { class: 'unit' }, ` [${unit}]`) : null), input);
    this.name = el('input', { id: id('name'), type: 'text', maxlength: '80', placeholder: 'e.g. heavier, rotor lost', 'data-testid': 'sweep-name', 'data-spec': '/name' });
    this.scenario = el('select', { id: id('scenario'), 'data-testid': 'sweep-scenario', 'data-spec': '/base/scenario' });
    this.duration = el('input', { id: id('duration'), type: 'text', inputmode: 'decimal', 'data-testid': 'sweep-duration', 'data-spec': '/base/duration' });
    this.ctlBox = el('div', { class: 'sw-ctls', role: 'group', 'aria-labelledby': id('ctl-legend') });
    this.ctlSet = el('fieldset', { class: 'sw-ctlset', 'data-spec': '/controllers' },
      el('legend', { id: id('ctl-legend') }, 'controllers (each case is flown by each)'), this.ctlBox);
    this.rows = el('div', { class: 'sw-rows', 'data-testid': 'vary-rows' });
    this.addBtn = el('button', { type: 'button', 'data-testid': 'vary-add', onclick: () => { this.addRow(); this.rows.lastElementChild?.querySelector('input')?.focus(); } }, '+ add a field to vary');
    this.datalist = el('datalist', { id: id('fields') }, ...kCommonFields.map(([p, label, unit]) => el('option', { value: p }, `${label}${unit ? ` [${unit}]` : ''}`)));
    this.n = el('input', { id: id('n'), type: 'text', inputmode: 'numeric', value: '20', 'data-testid': 'sweep-n', 'data-spec': '/random/n' });
    this.seed = el('input', { id: id('seed'), type: 'text', inputmode: 'numeric', value: '1', 'data-testid': 'sweep-seed', 'data-spec': '/random/seed' });
    this.success = el('input', { id: id('success'), type: 'text', inputmode: 'decimal', value: '0.1', 'data-spec': '/success' });
    this.telemetry = el('select', { id: id('telemetry'), 'data-spec': '/telemetry' },
      new Option('none (metrics only)', 'none'), new Option('of the failures', 'failures'));
    this.spec = el('textarea', { id: id('spec'), class: 'sw-spec mono', rows: '10', spellcheck: 'false', 'data-testid': 'sweep-spec',
      'aria-describedby': id('spec-note') });
    this.note = el('p', { class: 'hint', id: id('spec-note') }, 'Written by the form; edit it or paste a spec here, and Launch sends it as it is.');
    this.rebuild = el('button', { type: 'button', hidden: true, onclick: () => { this.edited = false; this.#sync(); this.spec.focus(); } }, 'use the form\u2019s spec');
    this.errors = el('ul', { class: 'sw-errors', 'data-testid': 'sweep-errors', 'aria-live': 'polite' });
    this.launchBtn = el('button', { type: 'submit', class: 'primary', 'data-testid': 'sweep-launch' }, 'Launch sweep');
    this.summary = el('span', { class: 'hint', 'data-testid': 'sweep-size' });

    this.form = el('form', { class: 'sweep-form', novalidate: true, autocomplete: 'off' },
      field('name', this.name),
      el('div', { class: 'row2' }, field('scenario', this.scenario), field('duration', this.duration, 's')),
      this.ctlSet,
      el('fieldset', { class: 'sw-vary' }, el('legend', {}, 'fields to vary (JSON Pointers into the run config)'),
        this.rows, this.addBtn, this.datalist,
        this.randomRow = el('div', { class: 'row2', 'data-testid': 'sweep-random' }, field('random draws n', this.n), field('random seed', this.seed))),
      el('div', { class: 'row2' }, field('success: max |error| of x, y, z after 5 s', this.success, 'm'), field('telemetry kept', this.telemetry)),
      el('div', { class: 'field' }, el('label', { for: this.spec.id }, 'spec JSON'), this.spec),
      el('div', { class: 'sw-note' }, this.note, this.rebuild),
      this.errors,
      el('div', { class: 'actions' }, this.launchBtn, this.summary));
    this.root.append(this.form);

    this.form.addEventListener('submit', (ev) => { ev.preventDefault(); this.launch(); });
    this.form.addEventListener('input', (ev) => this.#changed(ev));
    this.form.addEventListener('change', (ev) => this.#changed(ev));
    this.scenario.addEventListener('change', () => this.#fillFromPreset());
  }

  /** Fills the scenario and controller choices (GET /api/scenarios, GET /api/controllers). */
  load(scenarios, controllers) {
    this.scenarios = scenarios ?? [];
    this.controllers = controllers ?? [];
    this.scenario.replaceChildren(...this.scenarios.map((s) => new Option(s.name, s.name)));
    if (this.scenarios.some((s) => s.name === 'paper')) this.scenario.value = 'paper';
    const on = new Set(['it2_adaptive', 'pid']);
    this.ctlBox.replaceChildren(...this.controllers.map((c) => {
      const box = el('input', { type: 'checkbox', value: c.type, id: `sw-ctl-${c.type}`, 'data-testid': 'sweep-controller' });
      box.checked = on.has(c.type);
      return el('label', { class: 'sw-ctl', for: box.id }, box, ` ${c.type}`);
    }));
    if (!this.rows.childElementCount) this.addRow({ pointer: '/plant/mass', kind: 'uniform', min: 1.3, max: 2.0 });
    this.#fillFromPreset();
  }

  #fillFromPreset() {
    const p = this.scenarios.find((s) => s.name === this.scenario.value)?.config ?? {};
    this.duration.value = p.duration ?? '';
    this.#changed();
  }

  /** Adds a "field to vary" row: pointer, kind, the kind's parameters, remove. */
  addRow({ pointer = '', kind = 'uniform', min = '', max = '', mean = '', sd = '', values = '' } = {}) {
    const k = ++uid;
    const pid = `sw-ptr-${k}`;
    const ptr = el('input', { id: pid, type: 'text', list: 'sw-fields', value: pointer, placeholder: '/plant/mass', 'data-testid': 'vary-pointer',
      'aria-label': 'field to vary (JSON Pointer)' });
    const kindSel = el('select', { 'data-testid': 'vary-kind', 'aria-label': 'how it varies' }, ...kKinds.map(([v, t]) => new Option(t, v)));
    kindSel.value = kind;
    const param = (name, label, value, hint) => {
      const input = el('input', { type: 'text', inputmode: name === 'values' ? 'text' : 'decimal', value: String(value), id: `sw-${name}-${k}`,
        'data-param': name, 'data-testid': `vary-${name}`, placeholder: hint ?? '' });
      return el('div', { class: `field sw-p sw-p-${name}`, 'data-param': name }, el('label', { for: input.id }, label, el('span', { class: 'unit sw-u' })), input);
    };
    const remove = el('button', { type: 'button', class: 'sw-remove', 'data-testid': 'vary-remove', 'aria-label': 'remove this field',
      title: 'remove this field', onclick: () => { row.remove(); this.#changed(); this.addBtn.focus(); } }, '×');
    const row = el('div', { class: 'sw-row', 'data-testid': 'vary-row' },
      el('div', { class: 'sw-row-head' }, ptr, kindSel, remove),
      el('div', { class: 'sw-row-params' },
        param('values', 'values, comma-separated', values, '1.2, 1.6, 2.0'), param('mean', 'mean', mean), param('sd', 'sd', sd),
        param('min', 'min', min), param('max', 'max', max)));
    const update = () => {
      const kd = kindSel.value;
      for (const p of row.querySelectorAll('.sw-p')) {
        const name = p.dataset.param;
        p.hidden = !kParams[kd].includes(name);
        const opt = (kOptional[kd] ?? []).includes(name);
        p.querySelector('label').firstChild.textContent = name === 'values' ? 'values, comma-separated' : opt ? `${name} (optional)` : name;
      }
      const u = paramUnit(ptr.value.trim());
      for (const s of row.querySelectorAll('.sw-u')) s.textContent = u && u !== '×' ? ` [${u}]` : '';
    };
    ptr.addEventListener('change', () => {
      // A common field picked into an empty row gets its usual range.
      const info = kFieldInfo.get(ptr.value.trim());
      const mn = row.querySelector('[data-param="min"]'), mx = row.querySelector('[data-param="max"]');
      if (info && mn.value === '' && mx.value === '') { mn.value = info.range[0]; mx.value = info.range[1]; }
      if (info && ptr.value.trim() === '/faults/0/rotor' && kindSel.value === 'uniform') kindSel.value = 'integer';
      update();
      this.#changed();
    });
    ptr.addEventListener('input', update);
    kindSel.addEventListener('change', update);
    row.update = update;
    this.rows.append(row);
    update();
    this.#changed();
    return row;
  }

  /** The spec the form describes. */
  build() {
    const spec = {};
    const name = this.name.value.trim();
    if (name) spec.name = name;
    spec.base = { scenario: this.scenario.value };
    const d = num(this.duration.value);
    if (d !== '') spec.base.duration = d;
    spec.controllers = [...this.ctlBox.querySelectorAll('input:checked')].map((b) => b.value);
    const grid = {};
    const draws = {};
    for (const row of this.rows.querySelectorAll('.sw-row')) {
      const pointer = row.querySelector('[data-testid="vary-pointer"]').value.trim();
      if (!pointer) continue;
      const kind = row.querySelector('[data-testid="vary-kind"]').value;
      const v = (p) => row.querySelector(`input[data-param="${p}"]`).value;
      // Entered in the unit shown (an angle in degrees), sent in the API's (radians).
      const k = paramShownValue(pointer, 1);
      const api = (x) => (typeof x === 'number' && k !== 1 ? x / k : x);
      if (kind === 'grid') { grid[pointer] = parseList(v('values')).map(api); continue; }
      const dist = { dist: kind };
      if (kind === 'choice') dist.values = parseList(v('values')).map(api);
      else {
        for (const p of kParams[kind]) {
          const x = api(num(v(p)));
          if (x !== '' || !(kOptional[kind] ?? []).includes(p)) dist[p] = x;
        }
      }
      draws[pointer] = dist;
    }
    if (Object.keys(grid).length) spec.grid = grid;
    if (Object.keys(draws).length) spec.random = { n: num(this.n.value), seed: num(this.seed.value), draws };
    const s = num(this.success.value);
    if (s !== 0.1) spec.success = { max_abs_error: { x: s, y: s, z: s } };
    if (this.telemetry.value !== 'none') spec.telemetry = this.telemetry.value;
    return spec;
  }

  /** Puts a spec into the text area as if pasted (e.g. to rerun or edit a past sweep). */
  setSpec(spec) {
    this.spec.value = JSON.stringify(spec, null, 2);
    this.#markEdited(true);
    this.clearErrors();
  }

  #changed(ev) {
    if (ev?.target === this.spec) { this.#markEdited(true); this.#clearSpecErrors(); return; }
    if (ev?.target) { ev.target.classList?.remove('invalid'); ev.target.removeAttribute?.('aria-invalid'); }
    if (!this.edited) this.#sync();
    else this.note.textContent = 'The spec was edited by hand: the form\u2019s changes are not in it.';
  }

  #markEdited(on) {
    this.edited = on;
    this.rebuild.hidden = !on;
    this.note.textContent = on ? 'Edited by hand: Launch sends this spec; the form no longer writes it.'
      : 'Written by the form; edit it or paste a spec here, and Launch sends it as it is.';
  }

  #sync() {
    const spec = this.build();
    // n and seed are the random draws': with only grid values (or nothing) varied they mean nothing.
    this.randomRow.hidden = !spec.random;
    this.spec.value = JSON.stringify(spec, null, 2);
    this.#markEdited(false);
    const g = Object.values(spec.grid ?? {}).reduce((a, l) => a * (Array.isArray(l) ? l.length : 1), 1);
    const r = spec.random ? Math.max(1, Number(spec.random.n) || 0) : 1;
    const c = spec.controllers.length;
    this.summary.textContent = `${g * r} case${g * r === 1 ? '' : 's'} × ${c} controller${c === 1 ? '' : 's'} = ${g * r * c} flights`;
  }

  async launch() {
    this.clearErrors();
    const text = this.spec.value;
    let body;
    try { body = JSON.parse(text); } catch { body = text; }  // the server names where it breaks
    this.launchBtn.disabled = true;
    try {
      const sweep = await sweepApi.create(body);
      this.on.report?.(`sweep ${sweep.id} queued: ${sweep.n_cases} cases, ${sweep.n_flights} flights`);
      this.on.launched?.(sweep);
    } catch (e) {
      this.showErrors(e);
    } finally {
      this.launchBtn.disabled = false;
    }
  }

  /** Lists each error with its pointer into the spec, and marks the form field it names. */
  showErrors(e) {
    const errs = e instanceof ApiError && e.errors.length ? e.errors : [{ pointer: null, detail: e.message }];
    this.errors.replaceChildren(...errs.map(({ pointer, detail }) => el('li', { 'data-pointer': pointer ?? '' },
      pointer === null ? '' : el('code', {}, pointer === '' ? '(the spec)' : pointer), pointer === null ? '' : ': ', detail)));
    this.errors.prepend(el('li', { class: 'sw-errors-head' },
      e.status === 400 ? `The server refused the spec (${errs.length} error${errs.length === 1 ? '' : 's'}):`
        : e.status === 503 ? 'The sweep queue is full; try again when a sweep has finished.' : 'The sweep was not launched:'));
    for (const { pointer } of errs) this.#fieldOf(pointer ?? '')?.forEach((f) => { f.classList.add('invalid'); f.setAttribute('aria-invalid', 'true'); });
    if (errs.length) this.spec.setAttribute('aria-invalid', 'true');
    this.on.report?.(e.status === 400 ? 'the server refused the sweep spec' : `sweep not launched: ${e.message}`, 'bad');
  }

  clearErrors() {
    this.errors.replaceChildren();
    for (const f of this.form.querySelectorAll('.invalid')) f.classList.remove('invalid');
    for (const f of this.form.querySelectorAll('[aria-invalid]')) f.removeAttribute('aria-invalid');
  }

  #clearSpecErrors() { this.spec.removeAttribute('aria-invalid'); }

  // The form fields an error's pointer into the spec names (none when the spec was edited by hand).
  #fieldOf(pointer) {
    if (this.edited) return null;
    const direct = [...this.form.querySelectorAll('[data-spec]')].filter((f) => pointer === f.dataset.spec || pointer.startsWith(`${f.dataset.spec}/`));
    if (direct.length) return direct;
    const m = /^\/(grid|random\/draws)\/([^/]*)(?:\/(\w+))?/.exec(pointer);
    if (!m) return null;
    for (const row of this.rows.querySelectorAll('.sw-row')) {
      const ptr = row.querySelector('[data-testid="vary-pointer"]');
      const kind = row.querySelector('[data-testid="vary-kind"]').value;
      if (escapeToken(ptr.value.trim()) !== m[2] || (m[1] === 'grid') !== (kind === 'grid')) continue;
      const p = m[3] && row.querySelector(`input[data-param="${m[3]}"]`);
      return [p && !p.closest('[hidden]') ? p : m[1] === 'grid' && m[3] !== undefined ? row.querySelector('input[data-param="values"]') : ptr];
    }
    return null;
  }
}
