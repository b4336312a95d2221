// Live commands to the run being watched: pause/resume, pace, presets, and four small forms (gust,
// rotor fault, mass, move to). The panel builds its own DOM inside the element it is given.
// Every field is checked here before anything is sent, against the ranges the server enforces
// (server/engine/command_json.cpp, parse_command): a blank, non-numeric or out-of-range field is
// never sent; it is marked (class invalid, aria-invalid) with the allowed range next to it. A
// refusal from the server marks the field its JSON Pointer names, else shows in cmd-result.
import { fillPaceSelect } from '../core/pace.js';

// The server's ranges (server/engine/command_json.cpp):
//   gust      accel: 3 numbers, each |a_i| <= 100 m/s²; duration in [0.001, 600] s
//   fault     rotor: integer in [1, 8]; effectiveness in [0, 1]
//   mass      scale in [0.1, 10]
//   setpoint  x, y in [-1000, 1000] m; z in [0, 1000] m; psi in [-π, π] rad; blend in [0.01, 600] s
//             (optional, the engine's default is 2 s, server/engine/command.hpp)
//   pace      value in [0, 1000] (0: as fast as possible)
// The gust is sent along one axis, so its strength is |a| along it: [0, 100]. ψ is entered in
// degrees, [-180, 180]°, and sent in radians.
const kNoRun = 'Commands act on a live run: launch one or open a running one.';
const kMaxAccel = 100;
const kMaxPosition = 1000;
const kDefaultBlend = 2;

const kDirections = [['1,0,0', '+x'], ['-1,0,0', '−x'], ['0,1,0', '+y'], ['0,-1,0', '−y'], ['0,0,1', '+z'], ['0,0,-1', '−z']];

/** The command forms: each field's id, label (with its unit), range and the pointer the server uses. */
const kForms = [
  {
    name: 'gust', title: 'Gust', button: 'send gust', testid: 'cmd-gust',
    hint: 'a push of the given acceleration along one axis, for the given time',
    fields: [
      { id: 'c-gust-dir', name: 'direction', label: 'direction', options: kDirections, value: '1,0,0' },
      { id: 'c-gust-accel', name: 'strength', label: 'strength [m/s²]', lo: 0, hi: kMaxAccel, unit: ' m/s²', value: '2', step: 0.5, pointers: ['/accel'] },
      { id: 'c-gust-dur', name: 'duration', label: 'duration [s]', lo: 0.001, hi: 600, unit: ' s', value: '1', step: 0.5, pointers: ['/duration'] },
    ],
  },
  {
    name: 'fault', title: 'Rotor fault', button: 'fail rotor', testid: 'cmd-fault',
    hint: 'effectiveness 0: the rotor stops; 1: healthy again',
    fields: [
      { id: 'c-fault-rotor', name: 'rotor', label: 'rotor', options: Array.from({ length: 8 }, (_, j) => [String(j + 1), `rotor ${j + 1}`]), value: '3', pointers: ['/rotor'] },
      { id: 'c-fault-eff', name: 'effectiveness', label: 'effectiveness [0–1]', lo: 0, hi: 1, unit: '', value: '0', step: 0.1, pointers: ['/effectiveness'] },
    ],
  },
  {
    name: 'mass', title: 'Mass', button: 'set mass', testid: 'cmd-mass',
    hint: 'a payload picked up (> 1) or dropped (< 1)',
    fields: [
      { id: 'c-mass-scale', name: 'mass', label: 'mass [× nominal]', lo: 0.1, hi: 10, unit: ' × nominal', value: '1.5', step: 0.1, pointers: ['/scale'] },
    ],
  },
  {
    name: 'setpoint', title: 'Move to', button: 'move to', testid: 'cmd-setpoint',
    hint: 'replaces the scenario\'s reference from now on: the craft blends to this target and holds it',
    fields: [
      { id: 'c-sp-x', name: 'x', label: 'x [m]', lo: -kMaxPosition, hi: kMaxPosition, unit: ' m', value: '1', step: 0.5, pointers: ['/x'] },
      { id: 'c-sp-y', name: 'y', label: 'y [m]', lo: -kMaxPosition, hi: kMaxPosition, unit: ' m', value: '1', step: 0.5, pointers: ['/y'] },
      { id: 'c-sp-z', name: 'z', label: 'z [m] (up)', lo: 0, hi: kMaxPosition, unit: ' m', value: '2', step: 0.5, pointers: ['/z'] },
      { id: 'c-sp-psi', name: 'ψ', label: 'ψ (yaw) [°]', lo: -180, hi: 180, unit: '°', value: '0', step: 15, pointers: ['/psi'] },
      { id: 'c-sp-blend', name: 'blend', label: 'blend [s]', lo: 0.01, hi: 600, unit: ' s', value: '', optional: true, placeholder: `${kDefaultBlend} (default)`, step: 0.5, pointers: ['/blend'] },
    ],
  },
];

const fmt = (v) => String(Number(v.toPrecision(12)));
const rangeText = (f) => `a number in [${fmt(f.lo)}, ${fmt(f.hi)}]${f.unit}`;
const wrapAngle = (a) => Math.atan2(Math.sin(a), Math.cos(a));

/** Reads a number typed by a person: "2", "-1.5", "1e-3", "−3" (a typographic minus); else NaN. */
function parseNumber(text) {
  const s = text.trim().replace(/^[−–]/, '-');
  if (!/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(s)) return NaN;
  const v = Number(s);
  return Number.isFinite(v) ? v : NaN;
}

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k.startsWith('data-') || k.startsWith('aria-') || k === 'role' || k === 'for' || k === 'inputmode' || k === 'autocomplete') e.setAttribute(k, v === true ? '' : v);
    else e[k] = v;
  }
  e.append(...children);
  return e;
}

export class Commands {
  /**
   * @param {HTMLElement} root  an empty element (class "panel"); the panel is built inside it
   * @param {object} opts
   * @param {(body: object) => Promise<object>} opts.send  resolves with the ack {t, ...}, or rejects
   *        with an Error carrying the server's detail (an ApiError's errors [{pointer, detail}] are used)
   * @param {(text: string, level?: string) => void} [opts.report]  the page's status line
   * @param {(target: {x: number, y: number, z: number} | null) => void} [opts.onTarget]  a "move to"
   *        was acknowledged: the 3D view shows its target
   * @param {(paused: boolean) => void} [opts.onPausedChange]  a pause or resume was acknowledged
   */
  constructor(root, opts = {}, legacyReport = undefined) {
    // The old signature (root, send, report) keeps working until the page moves to the new one.
    if (typeof opts === 'function') opts = { send: opts, report: legacyReport };
    this.root = root;
    this.send = opts.send ?? (() => Promise.reject(new Error('no connection to a run')));
    this.report = opts.report ?? (() => {});
    this.onTarget = opts.onTarget ?? (() => {});
    this.onPausedChange = opts.onPausedChange ?? (() => {});
    this.enabled = false;
    this.paused = false;
    this.toggling = null;      // 'pause' or 'resume' while one is on its way
    this.toggleSeq = 0;        // which toggle's ack may still change the state
    this.reference = null;     // {x, y, z, psi} the run follows now, from the page
    this.forms = new Map();    // command name -> {form, fields: [{spec, input, error}]}
    this.watchers = [];        // called after every change of state (the presentation strip)
    this.#build();
    this.setEnabled(false);
  }

  // ---- public API --------------------------------------------------------------------------

  /**
   * Commands only make sense for a run that is live (queued or running) and this browser's to
   * change; why: what the panel and the disabled buttons' titles say when it is not (another
   * student's run, the link lost), else the default line.
   */
  setEnabled(on, why = '') {
    this.enabled = !!on;
    this.why = this.enabled ? '' : why;
    this.root.dataset.enabled = this.enabled ? 'yes' : 'no';
    this.offline.textContent = this.why || kNoRun;
    this.offline.hidden = this.enabled;
    for (const b of this.root.querySelectorAll('.cmd-act')) b.disabled = !this.enabled;
    this.#render();
  }

  /** The run's paused state as the page learned it (stream, status). */
  setPaused(paused) {
    this.paused = !!paused;
    // The run's own event (sent before the ack) says the toggle in flight took effect: the next
    // space or click acts on the new state, and the late ack changes nothing.
    if (this.toggling && (this.toggling === 'pause') === this.paused) {
      this.toggling = null;
      this.toggleSeq++;
    }
    this.#render();
  }

  /** The run's pace, shown in the selector (a pace not in the list is added to it). */
  setPace(p) {
    const v = Number(p);
    if (!Number.isFinite(v)) return;
    const sel = this.pace;
    let opt = [...sel.options].find((o) => Number(o.value) === v);
    if (!opt) {
      for (const o of [...sel.options]) if (o.dataset.extra) o.remove();
      opt = new Option(`${fmt(v)}×`, String(v));
      opt.dataset.extra = 'yes';
      sel.add(opt);
    }
    sel.value = opt.value;
    this.paceValue = opt.value;
    this.#render();
  }

  /** The reference the run follows now ({x, y, z, psi} in m and rad), or null if unknown. */
  setReference(ref) {
    const ok = ref && ['x', 'y', 'z', 'psi'].every((k) => Number.isFinite(ref[k]));
    this.reference = ok ? { x: ref.x, y: ref.y, z: ref.z, psi: ref.psi } : null;
    this.#render();
  }

  /** Moves keyboard focus to the panel's first enabled control. */
  focus() {
    const first = [...this.root.querySelectorAll('button, select, input')].find((e) => !e.disabled && e.offsetParent !== null);
    (first ?? this.root).focus();
  }

  /**
   * A keyboard shortcut from the page (called only when focus is not in a text field):
   * " " (space) toggles pause/resume, "g" sends the gust form. Returns true if handled.
   */
  shortcut(key) {
    if (!this.enabled) return false;
    if (key === ' ' || key === 'Space' || key === 'Spacebar') {
      if (!this.toggling) this.#toggle(this.paused ? 'resume' : 'pause');
      return true;
    }
    if (key === 'g' || key === 'G') {
      this.#submit('gust');
      return true;
    }
    return false;
  }

  /** Sends a command as the panel's own buttons do (its result shown here); true once acknowledged. */
  command(body) {
    if (!this.enabled) return Promise.resolve(false);
    return this.#dispatch(body, null);
  }

  /** Sends one of the forms ('gust', 'fault', 'mass', 'setpoint') with the values it holds. */
  submitForm(name) { this.#submit(name); }

  /** Pause if running, resume if paused. */
  togglePause() { if (!this.toggling) this.#toggle(this.paused ? 'resume' : 'pause'); }

  /** Selects a pace and sends it. */
  choosePace(value) {
    this.pace.value = String(value);
    if (this.pace.value === String(value)) this.#sendPace();
  }

  /** The "step x + 1 m" preset's command, or null while the reference is unknown. */
  stepCommand() {
    const r = this.reference;
    if (!r) return null;
    return { command: 'setpoint', x: Math.min(kMaxPosition, r.x + 1), y: r.y, z: Math.max(0, r.z), psi: wrapAngle(r.psi) };
  }

  /** fn() is called after every change of state (enabled, paused, reference, result, pace). */
  watch(fn) { this.watchers.push(fn); }

  // ---- the DOM -----------------------------------------------------------------------------

  #build() {
    const root = this.root;
    root.classList.add('cmd-panel');
    if (!root.hasAttribute('role') && !/^(SECTION|ASIDE)$/.test(root.tagName)) root.setAttribute('role', 'region');
    if (!root.hasAttribute('aria-label')) root.setAttribute('aria-label', 'live commands');

    this.badge = el('span', { class: 'cmd-paused', 'data-testid': 'cmd-paused', role: 'status', text: 'PAUSED', hidden: true });
    const head = el('div', { class: 'cmd-head' }, el('h2', { text: 'Live commands' }), this.badge);

    // Pause/resume and pace: the frequent actions, first in the tab order.
    this.pauseBtn = el('button', { type: 'button', class: 'cmd-act cmd-pause', 'data-testid': 'cmd-pause', text: 'pause',
      'aria-label': 'pause the run', title: 'pause the run (space)' });
    this.resumeBtn = el('button', { type: 'button', class: 'cmd-act cmd-resume', 'data-testid': 'cmd-resume', text: 'resume',
      'aria-label': 'resume the run', title: 'resume the run (space)' });
    this.pauseBtn.addEventListener('click', () => this.#toggle('pause'));
    this.resumeBtn.addEventListener('click', () => this.#toggle('resume'));
    this.pace = el('select', { id: 'c-pace', class: 'cmd-act', 'data-testid': 'cmd-pace' });
    fillPaceSelect(this.pace, 1);
    this.paceValue = this.pace.value;
    this.pace.addEventListener('change', () => this.#sendPace());
    const paceField = el('div', { class: 'cmd-field cmd-pace-field' },
      el('label', { for: 'c-pace', text: 'pace (simulated s per s)' }), this.pace);
    const run = el('div', { class: 'cmd-run' },
      el('div', { class: 'cmd-toggle', role: 'group', 'aria-label': 'pause or resume' }, this.pauseBtn, this.resumeBtn), paceField);

    this.result = el('p', { id: 'cmd-result', class: 'cmd-result', 'data-testid': 'cmd-result', role: 'status', 'aria-live': 'polite' });
    this.offline = el('p', { class: 'cmd-offline', 'data-testid': 'cmd-offline', text: kNoRun });

    // Presets: one click, a known command.
    const preset = (testid, text, title, make) => {
      const b = el('button', { type: 'button', class: 'cmd-act cmd-preset', 'data-testid': testid, text, title });
      b.addEventListener('click', () => { const body = make(); if (body) this.#dispatch(body, null); });
      return b;
    };
    this.stepBtn = preset('cmd-preset-step', 'step x + 1 m', 'move to the current reference + 1 m in x (needs the reference)', () => this.stepCommand());
    const presets = el('div', { class: 'cmd-presets', role: 'group', 'aria-labelledby': 'cmd-presets-h' },
      el('h3', { id: 'cmd-presets-h', text: 'Presets' }),
      el('div', { class: 'cmd-preset-row' },
        preset('cmd-preset-fault', 'lose rotor 3', 'rotor 3 fails: effectiveness 0', () => ({ command: 'fault', rotor: 3, effectiveness: 0 })),
        preset('cmd-preset-gust', 'gust +x 2 m/s² for 1 s', 'a gust of 2 m/s² along +x for 1 s', () => ({ command: 'gust', accel: [2, 0, 0], duration: 1 })),
        this.stepBtn));

    const forms = kForms.map((spec) => this.#buildForm(spec));
    root.replaceChildren(head, run, this.result, this.offline, presets, ...forms);
  }

  #buildForm(spec) {
    const fields = [];
    const grid = el('div', { class: 'cmd-grid' });
    for (const f of spec.fields) {
      const error = el('span', { class: 'err cmd-err', id: `${f.id}-err`, 'data-testid': 'error', 'data-for': f.id });
      let input;
      if (f.options) {
        input = el('select', { id: f.id, name: f.name });
        input.replaceChildren(...f.options.map(([v, t]) => new Option(t, v)));
        input.value = f.value;
      } else {
        input = el('input', { id: f.id, name: f.name, type: 'text', inputmode: 'decimal', value: f.value, autocomplete: 'off',
          placeholder: f.placeholder, 'aria-describedby': `${f.id}-err`, title: f.optional ? `blank: ${f.placeholder}, or ${rangeText(f)}` : rangeText(f) });
        input.spellcheck = false;
        input.addEventListener('keydown', (ev) => this.#step(ev, f, input));
      }
      input.addEventListener('input', () => this.#clearField({ spec: f, input, error }));
      input.addEventListener('change', () => this.#clearField({ spec: f, input, error }));
      grid.append(el('div', { class: 'cmd-field' }, el('label', { for: f.id, text: f.label }), input, error));
      fields.push({ spec: f, input, error });
    }
    const button = el('button', { type: 'submit', class: 'cmd-act cmd-send', 'data-testid': spec.testid, text: spec.button,
      'aria-label': spec.name === 'setpoint' ? 'move to the target' : spec.button });
    grid.append(el('div', { class: 'cmd-field cmd-send-cell' }, button));
    const form = el('form', { class: `cmd-form cmd-form-${spec.name}`, noValidate: true },
      el('fieldset', {}, el('legend', { text: spec.title }), grid, el('p', { class: 'cmd-hint', text: spec.hint })));
    form.addEventListener('submit', (ev) => { ev.preventDefault(); this.#submit(spec.name); });
    this.forms.set(spec.name, { form, spec, fields, button });
    return form;
  }

  /** ArrowUp/ArrowDown step a numeric field by its step, within its range. */
  #step(ev, f, input) {
    if (ev.key !== 'ArrowUp' && ev.key !== 'ArrowDown') return;
    const v = parseNumber(input.value);
    const base = Number.isFinite(v) ? v : (f.optional ? kDefaultBlend : 0);
    const next = Math.min(f.hi, Math.max(f.lo, base + (ev.key === 'ArrowUp' ? f.step : -f.step)));
    input.value = fmt(next);
    ev.preventDefault();
    input.dispatchEvent(new Event('input', { bubbles: true }));
  }

  #render() {
    const live = this.enabled;
    // Only the applicable one of pause/resume is enabled; a press in flight is guarded by
    // this.toggling rather than by disabling, so keyboard focus is not dropped; focus follows
    // from the one that becomes disabled to the other.
    const had = document.activeElement;
    this.pauseBtn.disabled = !live || this.paused;
    this.resumeBtn.disabled = !live || !this.paused;
    this.pauseBtn.setAttribute('aria-busy', this.toggling ? 'true' : 'false');
    this.resumeBtn.setAttribute('aria-busy', this.toggling ? 'true' : 'false');
    if (had === this.pauseBtn && this.pauseBtn.disabled && !this.resumeBtn.disabled) this.resumeBtn.focus();
    if (had === this.resumeBtn && this.resumeBtn.disabled && !this.pauseBtn.disabled) this.pauseBtn.focus();
    this.pauseBtn.classList.toggle('cmd-primary', live && !this.paused);
    this.resumeBtn.classList.toggle('cmd-primary', live && this.paused);
    this.badge.hidden = !(live && this.paused);
    this.root.dataset.paused = this.paused ? 'yes' : 'no';
    this.stepBtn.disabled = !live || !this.reference;
    const r = this.reference;
    this.stepBtn.title = r ? `move to x ${fmt(r.x + 1)} m, y ${fmt(r.y)} m, z ${fmt(r.z)} m (the reference + 1 m in x)`
      : 'move to the current reference + 1 m in x (the reference is not known yet)';
    // A disabled button says why (its own title back once enabled).
    for (const b of this.root.querySelectorAll('.cmd-act')) {
      if (b === this.stepBtn) b.dataset.tip = b.title;
      if (this.why && b.disabled) {
        b.dataset.tip ??= b.title;
        b.title = this.why;
      } else if (b.dataset.tip !== undefined) {
        b.title = b.dataset.tip;
        delete b.dataset.tip;
      }
    }
    for (const fn of this.watchers) fn();
  }

  // ---- validation --------------------------------------------------------------------------

  /** The form's values, or null after marking every invalid field (focus on the first). */
  #read(name) {
    const f = this.forms.get(name);
    const values = {};
    const bad = [];
    for (const x of f.fields) {
      this.#clearField(x);
      if (x.spec.options) { values[x.spec.id] = x.input.value; continue; }
      const text = x.input.value;
      if (text.trim() === '' && x.spec.optional) { values[x.spec.id] = undefined; continue; }
      const v = parseNumber(text);
      let why = null;
      if (text.trim() === '') why = `${x.spec.name}: required, ${rangeText(x.spec)}`;
      else if (Number.isNaN(v)) why = `${x.spec.name}: "${text.trim().slice(0, 20)}" is not ${rangeText(x.spec)}`;
      else if (!(v >= x.spec.lo && v <= x.spec.hi)) why = `${x.spec.name}: ${rangeText(x.spec)}, got ${fmt(v)}`;
      if (why) { this.#markField(x, why); bad.push(x); } else values[x.spec.id] = v;
    }
    if (bad.length) {
      bad[0].input.focus();
      const n = bad.length;
      this.result.textContent = `${name}: not sent, ${n} field${n > 1 ? 's' : ''} to fix`;
      this.result.dataset.level = 'bad';
      return null;
    }
    return values;
  }

  #markField(x, why) {
    x.input.classList.add('invalid');
    x.input.setAttribute('aria-invalid', 'true');
    x.error.textContent = x.error.textContent ? `${x.error.textContent}; ${why}` : why;
  }

  #clearField(x) {
    x.input.classList.remove('invalid');
    x.input.removeAttribute('aria-invalid');
    x.error.textContent = '';
  }

  #body(name, v) {
    switch (name) {
      case 'gust': {
        const dir = v['c-gust-dir'].split(',').map(Number);
        return { command: 'gust', accel: dir.map((d) => d * v['c-gust-accel'] + 0), duration: v['c-gust-dur'] };
      }
      case 'fault': return { command: 'fault', rotor: Number(v['c-fault-rotor']), effectiveness: v['c-fault-eff'] };
      case 'mass': return { command: 'mass', scale: v['c-mass-scale'] };
      case 'setpoint': {
        const deg = v['c-sp-psi'];
        const psi = Math.max(-Math.PI, Math.min(Math.PI, (deg * Math.PI) / 180));
        const body = { command: 'setpoint', x: v['c-sp-x'], y: v['c-sp-y'], z: v['c-sp-z'], psi };
        if (v['c-sp-blend'] !== undefined) body.blend = v['c-sp-blend'];
        return body;
      }
      default: return null;
    }
  }

  #submit(name) {
    const values = this.#read(name);
    if (!values) return;
    if (!this.enabled) {
      this.result.textContent = `${name}: not sent, no live run`;
      this.result.dataset.level = 'bad';
      return;
    }
    this.#dispatch(this.#body(name, values), name);
  }

  // ---- sending -----------------------------------------------------------------------------

  #toggle(which) {
    if (!this.enabled || this.toggling) return;
    if ((which === 'pause') === this.paused) return;
    this.toggling = which;
    const seq = ++this.toggleSeq;
    this.#render();
    this.#dispatch({ command: which }, null).then((ok) => {
      if (seq !== this.toggleSeq) return;
      this.toggling = null;
      if (ok) {
        this.paused = which === 'pause';
        this.onPausedChange(this.paused);
      }
      this.#render();
    });
  }

  #sendPace() {
    const before = this.paceValue;
    const value = Number(this.pace.value);
    this.#dispatch({ command: 'pace', value }, 'pace').then((ok) => {
      if (ok) this.paceValue = String(value);
      else if (this.pace.value === String(value)) this.pace.value = before;
      this.#render();
    });
  }

  /** Sends one command; true once acknowledged. formName: the form whose fields a refusal marks. */
  async #dispatch(body, formName) {
    const name = body.command;
    this.result.textContent = `${name}: sent…`;
    delete this.result.dataset.level;
    try {
      const ack = await this.send(body);
      const t = Number.isFinite(ack?.t) ? ` at t = ${ack.t.toFixed(3)} s` : '';
      const what = describe(body);
      this.result.textContent = `${name}: applied${t}${what ? ` (${what})` : ''}`;
      this.result.dataset.level = 'ok';
      this.report(`${name} applied${t}`);
      this.#render();
      if (name === 'setpoint') {
        this.reference = { x: body.x, y: body.y, z: body.z, psi: body.psi ?? 0 };
        this.#render();
        this.onTarget({ x: body.x, y: body.y, z: body.z });
      }
      return true;
    } catch (e) {
      const message = e?.message ?? String(e);
      this.#markRefusal(formName, e);
      this.result.textContent = `${name}: refused: ${message}`;
      this.result.dataset.level = 'bad';
      this.report(`${name} refused: ${message}`, 'bad');
      this.#render();
      return false;
    }
  }

  /** Puts each of the server's field errors next to the field it names (focus on the first). */
  #markRefusal(formName, e) {
    const errors = Array.isArray(e?.errors) && e.errors.length
      ? e.errors.map((x) => ({ pointer: x.pointer ?? '', detail: x.detail ?? '' }))
      : parseErrors(e?.message ?? '');
    const fields = formName === 'pace'
      ? [{ spec: { name: 'pace', pointers: ['/value'] }, input: this.pace, error: null }]
      : this.forms.get(formName)?.fields ?? [];
    let first = null;
    for (const err of errors) {
      const x = err.pointer && fields.find((f) => f.spec.pointers?.some((p) => err.pointer === p || err.pointer.startsWith(`${p}/`)));
      if (!x?.error) continue;  // no such field here: cmd-result has the whole message
      this.#markField(x, `${x.spec.name}: ${err.detail} (the server)`);
      first = first ?? x;
    }
    first?.input.focus();
  }
}

/** "/x: must be in [...], got 2; /z: ..." (the server's detail) as [{pointer, detail}]. */
function parseErrors(message) {
  const out = [];
  for (const part of message.split('; ')) {
    const m = /^(\/[\w/]*): (.*)$/s.exec(part);
    out.push(m ? { pointer: m[1], detail: m[2] } : { pointer: '', detail: part });
  }
  return out;
}

function describe(b) {
  const n = (v) => fmt(v);
  switch (b.command) {
    case 'gust': return `[${b.accel.map(n).join(', ')}] m/s² for ${n(b.duration)} s`;
    case 'fault': return `rotor ${b.rotor}, effectiveness ${n(b.effectiveness)}`;
    case 'mass': return `mass × ${n(b.scale)}`;
    case 'setpoint': return `x ${n(b.x)} m, y ${n(b.y)} m, z ${n(b.z)} m, ψ ${n((b.psi * 180) / Math.PI)}°${b.blend !== undefined ? `, blend ${n(b.blend)} s` : ''}`;
    case 'pace': return b.value === 0 ? 'as fast as possible' : `${n(b.value)}×`;
    default: return '';
  }
}
