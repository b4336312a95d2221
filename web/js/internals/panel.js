// The controller panel (data-testid internals): one subsystem's interval type-2 fuzzy systems at
// work. Pick an axis (internals-axis); live, the run's stream sends that axis's internals (≤ 10
// Hz) while the panel is on screen; in a replay, the panel asks GET /api/runs/{id}/internals at
// the playhead's stored row. Shown: each input's sets with its marker (sets.js), the
// rule grid's firing (grid.js), the type-reduced intervals over time (band.js),
// the consequents θ (theta.js), the laws with numbers (laws.js) and a button
// flying the scenario with each footprint (fou.js). Snapshots only mark the panel dirty;
// it draws in the page's animation frame (frame()), like every other view.
import { kAxisSymbols } from '../core/palette.js';
import { BandCharts } from './band.js';
import { FootprintCompare } from './fou.js';
import { RuleGrid } from './grid.js';
import { LawsView } from './laws.js';
import { short } from './math.js';
import { SetsView } from './sets.js';
import { InternalsSource } from './source.js';
import { ThetaImages } from './theta.js';

const kAxes = ['x', 'y', 'z', 'phi', 'theta', 'psi'];
const kFuzzy = new Set(['it2_adaptive', 't1_adaptive']);

const el = (tag, cls, attrs = {}) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
};

// One line for each word of the panel a student meets first.
const kExplain = [
  ['NB … PB', 'the seven fuzzy sets of each input: negative big, negative medium, negative small, zero, positive small, medium, big. ' +
    'Each is a band (type-2): an upper and a lower membership, μ̄ and μ̲.'],
  ['rule grid', '7 × 7 rules, one per pair of sets of the two inputs; a cell is how strongly its rule fires now.'],
  ['type reduction', 'the 49 rules\' firing intervals give the estimate as an interval [y_l, y_r]; the controller uses its middle ½(y_l + y_r).'],
  ['switch points k_l, k_r of 49', 'where, in the rules sorted by their consequent θ, the left (right) end y_l (y_r) switches from upper to lower firing.'],
  ['θ', 'the consequents the adaptive laws (32)–(35) learn, one per rule: F̂ is what the controller thinks drives the axis, ĝ how strongly its input acts.'],
];

function explainer() {
  const d = el('details', 'in-explain', { 'data-testid': 'internals-explain' });
  d.open = true;
  const sum = el('summary');
  sum.textContent = 'how to read this panel';
  const dl = el('dl');
  for (const [term, text] of kExplain) {
    const dt = el('dt');
    dt.textContent = term;
    const dd = el('dd');
    dd.textContent = text;
    dl.append(dt, dd);
  }
  d.append(sum, dl);
  return d;
}

export class InternalsPanel {
  /**
   * @param {HTMLElement} panel  the section.panel[data-panel=internals] (its .pbody is filled)
   * @param {{stream: () => object|null, compare: (ids: string[]) => void, launched: () => void,
   *          report: (text: string, level?: string) => void}} on
   */
  constructor(panel, on) {
    this.panel = panel;
    this.on = on;
    this.body = panel.querySelector('.pbody');
    this.config = null;
    this.runId = null;
    this.mode = 'idle';
    this.snap = null;
    this.dirty = false;
    this.visible = false;
    this.cost = [];
    this.pendingCost = null;
    this.source = new InternalsSource({
      snapshot: (s) => this.#snapshot(s),
      error: (text) => this.#say(text, 'bad'),
      stream: () => on.stream(),
      events: () => (on.events ? on.events() : []),
    });

    const bar = el('div', 'in-bar');
    const lab = el('label', '', { for: 'internals-axis' });
    lab.textContent = 'subsystem';
    this.axisSel = el('select', '', { id: 'internals-axis', 'data-testid': 'internals-axis' });
    this.axisSel.replaceChildren(...kAxes.map((a) => new Option(`${kAxisSymbols[a] ?? a} (${a})`, a)));
    this.axisSel.addEventListener('change', () => this.#setAxis(this.axisSel.value));
    this.when = el('span', 'in-when mono', { 'data-testid': 'internals-t', 'aria-live': 'off' });
    this.status = el('span', 'in-status', { role: 'status' });
    bar.append(lab, this.axisSel, this.when, this.status);
    this.fou = new FootprintCompare(bar, {
      config: () => this.config,
      compare: (ids) => on.compare(ids),
      launched: () => on.launched?.(),
      report: on.report,
    });

    const sets = el('section', 'in-sets', { 'aria-label': 'the inputs\' fuzzy sets' });
    this.sets = [new SetsView(sets), new SetsView(sets)];
    const rules = el('section', 'in-rules', { 'aria-label': 'rule firing' });
    this.grid = new RuleGrid(rules);
    const theta = el('section', 'in-thetas', { 'aria-label': 'consequents θ' });
    this.theta = new ThetaImages(theta);
    const bands = el('section', 'in-bandsec', { 'aria-label': 'type-reduced intervals over time' });
    this.bands = new BandCharts(bands);
    const laws = el('section', 'in-lawsec', { 'aria-label': 'the adaptive laws with this step\'s numbers' });
    this.laws = new LawsView(laws);
    this.explain = explainer();
    this.fuzzyParts = [sets, rules, theta, bands, this.explain];
    this.content = el('div', 'in-content');
    this.content.append(this.explain, sets, rules, theta, bands, laws);
    this.empty = el('p', 'hint in-empty');
    this.empty.textContent = 'Open a run: live, its controller\'s insides stream here; in a replay, they follow the playhead.';
    this.body.replaceChildren(bar, this.empty, this.content);
    this.content.hidden = true;
    // The canvases and charts follow the size of what holds them (the panel's, the page's, a
    // part shown again).
    if (typeof ResizeObserver === 'function') {
      let pending = 0, width = -1;
      new ResizeObserver((entries) => {
        // Only a change of width matters (the height follows the text, which changes every update).
        const w = Math.round(entries.at(-1).contentRect.width);
        if (w === width) return;
        width = w;
        cancelAnimationFrame(pending);
        pending = requestAnimationFrame(() => this.resize());
      }).observe(this.content);
    }

    // Asked for only while on screen: not in another view, not collapsed, not scrolled away, the
    // tab shown.
    this.onScreen = false;
    if (typeof IntersectionObserver === 'function') {
      new IntersectionObserver((entries) => {
        for (const e of entries) this.onScreen = e.isIntersecting;
        this.#active();
      }).observe(this.body);
    } else {
      this.onScreen = true;
    }
    document.addEventListener('visibilitychange', () => this.#active());
    this.#active();
  }

  /** The run shown (mode live | replay | idle), its config and its telemetry. */
  setRun(id, config, mode, trace = null) {
    this.trace = trace;
    this.bands.setTrace(trace, this.axisSel.value);
    const changed = id !== this.runId;
    this.runId = id;
    this.config = config ?? null;
    this.mode = id ? mode : 'idle';
    if (changed) this.#reset();
    this.reviewing = false;
    const type = config?.controller?.type ?? '';
    this.panel.dataset.controller = type;
    this.fou.setEnabled(!!config && this.mode !== 'idle');
    this.source.setRun(id, this.mode);
    this.#say(this.mode === 'live' ? 'live, ≤ 10 Hz' : this.mode === 'replay' ? 'at the playhead' : '');
    this.status.title = this.mode === 'live' ? 'the run\'s stream sends this axis\'s internals (at most 10 a second) while the panel is on screen'
      : 'GET /api/runs/{id}/internals at the stored row under the playhead';
  }

  /** Replay: the playhead's stored row is at t. */
  seek(t) { if (this.mode === 'replay') this.source.seek(t); }

  /** Live: the playhead was moved back to the row at t (NaN: it follows the run again). */
  review(t) {
    if (this.mode !== 'live') return;
    const on = Number.isFinite(t);
    if (on !== this.reviewing) {
      this.reviewing = on;
      this.#say(on ? 'reviewing: at the playhead' : 'live, ≤ 10 Hz');
    }
    this.source.review(t);
  }

  /** A live internals message from the run's stream. */
  message(m) { this.source.message(m); }

  resize() {
    for (const s of this.sets) s.resize();
    this.bands.resize();
  }

  /**
   * Draws what arrived since the last frame (the page's animation loop calls it). What each redraw
   * cost (its DOM and canvas work, and the charts' draws that uPlot defers) is kept in `cost` [ms]
   * for the tests.
   */
  frame() {
    if (this.pendingCost !== null) {
      this.cost.push(this.pendingCost + this.bands.takeDrawMs());
      if (this.cost.length > 5000) this.cost.splice(0, 1000);
      this.pendingCost = null;
    }
    const t0 = performance.now();
    let did = false;
    // Off screen nothing is drawn (a message still in flight when the panel was hidden waits).
    if (this.dirty && this.snap && this.visible) {
      this.dirty = false;
      this.#render(this.snap);
      did = true;
    }
    if (this.visible && this.bands.frame()) did = true;
    if (did) this.pendingCost = performance.now() - t0;
  }

  #setAxis(a) {
    this.#reset();
    this.bands.setTrace(this.trace, a);
    this.source.setAxis(a);
  }

  #reset() {
    this.snap = null;
    this.bands.clear();
    this.panel.dataset.t = '';
    this.when.textContent = '';
  }

  #active() {
    const on = this.onScreen && !document.hidden && !this.panel.hidden;
    this.visible = on;
    this.panel.dataset.active = on ? 'yes' : 'no';
    this.source.setActive(on);
    if (on) requestAnimationFrame(() => this.resize());
  }

  #say(text, level = '') {
    this.status.textContent = text;
    this.status.className = `in-status ${level}`;
  }

  #snapshot(s) {
    this.snap = s;
    this.dirty = true;
    if (s.type_reduced) this.bands.add(s);
  }

  #render(s) {
    this.empty.hidden = true;
    const first = this.content.hidden;
    this.content.hidden = false;
    const t = String(s.t);
    this.panel.dataset.t = t;
    this.panel.dataset.axis = s.axis ?? '';
    this.when.textContent = `t = ${short(s.t, 7)} s · step ${s.step ?? '–'} · ${s.controller ?? ''}` +
      (s.fou?.kind ? ` · FOU ${s.fou.kind}${s.fou.kind.startsWith('uncertain') ? ` δ = ${s.fou.delta}` : ''}` : '');
    const fuzzy = kFuzzy.has(s.controller) && Array.isArray(s.inputs) && s.inputs.length === 2;
    for (const p of this.fuzzyParts) p.hidden = !fuzzy;
    if (fuzzy) {
      if (first) for (const v of this.sets) v.resize();
      s.inputs.forEach((inp, i) => this.sets[i].set(inp, s.fou, s.t));
      this.grid.set(s, s.inputs.map((i) => i.name));
      this.theta.set(s);
      this.bands.show(s);
    }
    this.laws.set(s, this.config?.controller?.[s.axis] ?? null);
    if (this.status.classList.contains('bad')) this.#say('');
  }
}
