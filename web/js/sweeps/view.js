// The Sweeps view: its panels live in the page's panel grid (data-views="sweeps"), so they are
// arranged, resized and kept like the other views' panels. This module wires them:
//   sweep-builder   the form and spec (form.js) → POST /api/sweeps
//   sweep-list      GET /api/sweeps (polled while the view is shown): select, cancel, delete, CSV
//   sweep-progress  the selected sweep's progress, live from GET /api/sweeps/{id}/progress (SSE)
//   sweep-boxplot, sweep-success, sweep-paired, sweep-scatter   its results (charts.js),
//                   from GET /api/sweeps/{id} and every case (GET /api/sweeps/{id}/cases pages)
//   sweep-cases     the case table (table.js); "fly" flies a case again as a run
// Results are read when a sweep is selected and again when its progress stream ends.
import { api } from '../core/api.js';
import { el, fmt, fmtInt, fmtIso, fmtTime, shortId } from '../core/format.js';
import { boxPlot, metricTitle, pairedTable, scatter, successRates, successRule } from './charts.js';
import { SweepForm, paramTitle } from './form.js';
import { labelsReady } from '../runs/labels.js';
import { CaseTable } from './table.js';
import { allCases, kSweepFinished, sweepApi } from './api.js';

const kPollMs = 2000;
const kScatterCap = 20000;   // flights read for the scatter at most

/** The seconds of an ETA or an elapsed time for people: "42 s", "3 min 20 s", "1 h 05 min". */
export function fmtDuration(s) {
  if (typeof s !== 'number' || !Number.isFinite(s)) return '–';
  if (s < 10) return `${fmt(s, 2)} s`;
  if (s < 60) return `${Math.round(s)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(Math.round(s - 60 * m)).padStart(2, '0')} s`;
  return `${Math.floor(m / 60)} h ${String(m % 60).padStart(2, '0')} min`;
}

/** The metric a sweep's results open on: the first whose values spread, else the first. */
function firstSpread(detail) {
  const ctls = detail.aggregates?.controllers ?? [];
  for (const m of detail.metrics ?? []) {
    if (ctls.some((c) => { const s = c.metrics?.[m]; return s && s.n > 0 && s.max > s.min; })) return m;
  }
  return detail.metrics?.[0] ?? null;
}

export class Sweeps {
  /**
   * @param {(id: string) => HTMLElement} bodyOf  a panel's body
   * @param {{launched: (run) => void, report: (text, level) => void}} on
   */
  constructor(bodyOf, on) {
    this.on = on;
    this.bodyOf = bodyOf;
    this.items = [];
    this.selected = null;       // sweep id
    this.detail = null;         // GET /api/sweeps/{id}
    this.cases = null;          // every case (up to kScatterCap), for the scatter
    this.metric = null;
    this.scatterMetric = null;
    this.param = null;
    this.picked = { box: false, scatter: false };   // a metric chosen by the user is kept
    this.es = null;
    this.events = 0;            // progress events received for the selected sweep
    this.timer = 0;
    this.visible = false;
    this.seq = 0;

    this.form = new SweepForm(bodyOf('sweep-builder'), { launched: (s) => this.#launched(s), report: on.report });
    this.#buildList(bodyOf('sweep-list'));
    this.progressEl = el('div', { class: 'sw-progress', 'data-testid': 'sweep-progress', 'data-status': '', 'data-done': '', 'data-total': '', 'data-events': '0' });
    bodyOf('sweep-progress').append(this.progressEl);
    this.#buildResults();
    this.table = new CaseTable(bodyOf('sweep-cases'), { fly: (c, k, pace) => this.fly(c, k, pace), report: on.report });
    this.#emptyResults();
    this.#renderProgress(null);
  }

  /** Fills the builder's choices (the same lists the launch form uses). */
  async load() {
    const [s, c] = await Promise.all([api.scenarios(), api.controllers(), labelsReady]);
    this.form.load(s.scenarios ?? [], c.controllers ?? []);
  }

  /** The view is shown (true) or left: the list is polled only while it is shown. */
  setVisible(on) {
    this.visible = on;
    clearTimeout(this.timer);
    this.timer = 0;
    if (on) this.refresh();
  }

  // ---- the list ----

  #buildList(root) {
    this.listBody = el('tbody', {});
    this.listEmpty = el('p', { class: 'hint', 'data-testid': 'sweeps-empty' }, 'No sweep yet: build one in the sweep builder and launch it.');
    root.append(this.listEmpty, el('div', { class: 'sw-scroll' }, el('table', { class: 'sw-table sw-list', 'data-testid': 'sweeps' },
      el('caption', { class: 'sr-only' }, 'sweeps, newest first'),
      el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'name'), el('th', { scope: 'col' }, 'status'), el('th', { scope: 'col', class: 'c-prog' }, 'progress'),
        el('th', { scope: 'col', class: 'num' }, 'cases'), el('th', { scope: 'col' }, 'created'), el('th', { scope: 'col' }, el('span', { class: 'sr-only' }, 'actions')))),
      this.listBody)));
    this.listBody.addEventListener('click', (ev) => {
      const b = ev.target.closest('button, a');
      const tr = ev.target.closest('tr[data-sweep-id]');
      if (!tr) return;
      const id = tr.dataset.sweepId;
      if (b?.dataset.act === 'cancel') this.#cancel(id, b);
      else if (b?.dataset.act === 'delete') this.#delete(id, b);
      else if (b?.dataset.act === 'spec') this.#copySpec(id);
      else if (!b || b.dataset.act === 'select') this.select(id);
    });
  }

  async refresh() {
    clearTimeout(this.timer);
    try {
      const r = await sweepApi.list();
      this.items = r.sweeps ?? [];
      this.#renderList();
    } catch (e) {
      this.on.report?.(`cannot list the sweeps: ${e.message}`, 'bad');
    }
    if (this.visible) this.timer = setTimeout(() => this.refresh(), kPollMs);
  }

  #renderList() {
    this.listEmpty.hidden = this.items.length > 0;
    const focused = document.activeElement?.closest?.('tr[data-sweep-id]') && document.activeElement;
    const focusKey = focused ? [focused.closest('tr').dataset.sweepId, focused.dataset.act] : null;
    this.listBody.replaceChildren(...this.items.map((s) => {
      const p = s.progress ?? {};
      const running = !kSweepFinished.has(s.status);
      const frac = Math.max(0, Math.min(1, p.fraction ?? 0));
      const tr = el('tr', { 'data-sweep-id': s.id, 'data-testid': 'sweep-row', 'data-status': s.status, class: s.id === this.selected ? 'selected' : '',
        'aria-selected': String(s.id === this.selected) },
      el('td', { class: 'c-name' }, el('button', { type: 'button', class: 'link', 'data-act': 'select', title: `show sweep ${s.name ? `${s.name} (${s.id})` : s.id}` },
        s.name || shortId(s.id))),
      el('td', {}, el('span', { class: `st st-${s.status}`, title: s.error ?? '' }, s.status === 'queued' && p.queue_position ? `queued #${p.queue_position}` : s.status)),
      el('td', { class: 'c-prog' }, el('progress', { max: '1', value: String(frac), 'aria-label': `${s.name || s.id}: ${fmtInt(p.flights_done ?? 0)} of ${fmtInt(p.flights_total ?? s.n_flights)} flights` }),
        el('span', { class: 'muted small num' }, ` ${Math.round(100 * frac)} %`)),
      el('td', { class: 'num', title: `${fmtInt(s.n_flights)} flights` }, fmtInt(s.n_cases)),
      el('td', { class: 'small', title: fmtIso(s.created_at) }, fmtTime(s.created_at)),
      el('td', { class: 'acts' },
        running ? el('button', { type: 'button', 'data-act': 'cancel', 'data-testid': 'sweep-cancel', 'aria-label': `cancel sweep ${s.name || s.id}` }, 'cancel')
          : el('button', { type: 'button', class: 'danger', 'data-act': 'delete', 'data-testid': 'sweep-delete', 'aria-label': `delete sweep ${s.name || s.id}` }, 'delete'),
        el('button', { type: 'button', 'data-act': 'spec', title: 'put this sweep\u2019s spec into the builder, to edit and launch again', 'aria-label': `copy the spec of ${s.name || s.id} into the builder` }, 'copy spec'),
        kSweepFinished.has(s.status) ? el('a', { href: sweepApi.csvUrl(s.id), download: `sweep-${s.id}.csv`, 'aria-label': `download the results of ${s.name || s.id} as CSV` }, 'CSV') : null));
      return tr;
    }));
    if (focusKey) this.listBody.querySelector(`tr[data-sweep-id="${focusKey[0]}"] [data-act="${focusKey[1]}"]`)?.focus();
    // The selected sweep's row keeps the progress panel's numbers when the stream is not open.
    const sel = this.items.find((s) => s.id === this.selected);
    if (sel && !this.es && this.events === 0) this.#renderProgress(sel.progress, sel);
  }

  async #cancel(id, btn) {
    btn.disabled = true;
    try {
      await sweepApi.cancel(id);
      this.on.report?.(`sweep ${id} cancelled`);
    } catch (e) {
      this.on.report?.(`cancel: ${e.message}`, 'bad');
    }
    this.refresh();
  }

  async #delete(id, btn) {
    if (!btn.classList.contains('armed')) {
      btn.classList.add('armed');
      btn.textContent = 'really delete?';
      setTimeout(() => { btn.classList.remove('armed'); btn.textContent = 'delete'; }, 3000);
      return;
    }
    btn.disabled = true;
    try {
      await sweepApi.remove(id);
      this.on.report?.(`deleted sweep ${id}`);
      if (id === this.selected) this.#unselect();
    } catch (e) {
      this.on.report?.(`delete: ${e.message}`, 'bad');
    }
    this.refresh();
  }

  async #copySpec(id) {
    try {
      const d = await sweepApi.get(id, { aggregates: false });
      this.form.setSpec(d.spec);
      this.bodyOf('sweep-builder').querySelector('[data-testid="sweep-spec"]').focus();
      this.on.report?.(`the spec of ${d.name || id} is in the builder`);
    } catch (e) {
      this.on.report?.(`cannot read the spec: ${e.message}`, 'bad');
    }
  }

  #launched(s) {
    this.items = [s, ...this.items.filter((x) => x.id !== s.id)];
    this.#renderList();
    this.select(s.id);
    this.refresh();
  }

  // ---- the selected sweep ----

  #unselect() {
    this.selected = null;
    this.es?.close();
    this.es = null;
    this.detail = null;
    this.cases = null;
    this.#renderProgress(null);
    this.#emptyResults();
    this.table.clear();
  }

  /** Shows a sweep: its progress (live) and its results. */
  select(id) {
    if (!id) return;
    this.selected = id;
    history.replaceState(null, '', `#sweep=${id}`);
    for (const tr of this.listBody.querySelectorAll('tr[data-sweep-id]')) {
      tr.classList.toggle('selected', tr.dataset.sweepId === id);
      tr.setAttribute('aria-selected', String(tr.dataset.sweepId === id));
    }
    this.detail = null;
    this.cases = null;
    this.#emptyResults('reading the results…');
    this.table.clear('reading the cases…');
    const s = this.items.find((x) => x.id === id);
    this.#renderProgress(s?.progress ?? null, s);
    this.#openProgress(id);
    this.loadResults(id);
  }

  #openProgress(id) {
    this.es?.close();
    this.events = 0;
    this.progressEl.dataset.events = '0';
    const es = new EventSource(sweepApi.progressUrl(id));
    this.es = es;
    es.addEventListener('progress', (ev) => {
      if (this.es !== es) return;
      let p;
      try { p = JSON.parse(ev.data); } catch { return; }
      this.events++;
      this.progressEl.dataset.events = String(this.events);
      this.#renderProgress(p, this.items.find((x) => x.id === id));
      const item = this.items.find((x) => x.id === id);
      if (item) { item.progress = p; item.status = p.status; }
    });
    es.addEventListener('end', (ev) => {
      if (this.es !== es) return;
      es.close();
      this.es = null;
      let status = '';
      try { status = JSON.parse(ev.data).status; } catch { /* keep the last */ }
      this.progressEl.dataset.ended = status || 'yes';
      this.on.report?.(`sweep ${id} ${status || 'ended'}`);
      this.loadResults(id);
      this.refresh();
    });
    es.addEventListener('error', () => {
      if (this.es !== es) return;
      // EventSource reconnects by itself while the server is away; say so meanwhile.
      this.progressEl.dataset.conn = es.readyState === EventSource.CLOSED ? 'closed' : 'reconnecting';
      if (es.readyState === EventSource.CLOSED) { this.es = null; }
    });
    es.addEventListener('open', () => { delete this.progressEl.dataset.conn; });
  }

  #renderProgress(p, s) {
    const e = this.progressEl;
    if (!p) {
      e.dataset.status = '';
      e.replaceChildren(el('p', { class: 'hint' }, 'Select a sweep (or launch one) to follow it here.'));
      return;
    }
    const done = p.flights_done ?? 0, total = p.flights_total ?? 0;
    e.dataset.status = p.status ?? '';
    e.dataset.done = String(done);
    e.dataset.total = String(total);
    const frac = total ? done / total : 0;
    const running = p.status === 'running';
    // A finished sweep's progress has no clock any more: its elapsed time is finished − started.
    let elapsed = p.elapsed_s;
    if (!running && !(elapsed > 0) && Number.isFinite(s?.started_at) && Number.isFinite(s?.finished_at)) elapsed = s.finished_at - s.started_at;
    const rate = running ? p.rate_flights_per_s : elapsed > 0 ? done / elapsed : null;
    const name = s?.name || shortId(this.selected);
    const stat = (label, value, testid) => el('div', { class: 'sw-stat' }, el('span', { class: 'muted' }, label), el('strong', { class: 'num', 'data-testid': testid }, value));
    e.replaceChildren(
      el('div', { class: 'sw-prog-head' }, el('strong', {}, name), el('span', { class: `st st-${p.status}` },
        p.status === 'queued' && p.queue_position ? `queued, #${p.queue_position} in the queue` : p.status)),
      el('progress', { max: String(Math.max(1, total)), value: String(done), 'aria-label': `flights done: ${done} of ${total}` }),
      el('div', { class: 'sw-stats' },
        stat('flights', `${fmtInt(done)} / ${fmtInt(total)} (${Math.round(100 * frac)} %)`, 'progress-flights'),
        stat('cases', `${fmtInt(p.cases_done ?? 0)} / ${fmtInt(p.cases_total ?? 0)}`, 'progress-cases'),
        stat(running ? 'rate' : 'mean rate', rate > 0 ? `${fmt(rate, 3)} flights/s` : '–', 'progress-rate'),
        stat('time left', running ? fmtDuration(p.eta_s) : p.status === 'queued' ? 'waiting' : '–', 'progress-eta'),
        stat('elapsed', elapsed > 0 ? fmtDuration(elapsed) : '–', 'progress-elapsed')),
      el('div', { class: 'sw-outcomes', 'data-testid': 'progress-outcomes' },
        el('span', { class: 'st st-completed' }, `completed ${fmtInt(p.completed ?? 0)}`), ' ',
        el('span', { class: 'st st-diverged' }, `diverged ${fmtInt(p.diverged ?? 0)}`), ' ',
        el('span', { class: 'st st-grounded' }, `grounded ${fmtInt(p.grounded ?? 0)}`), ' ',
        el('span', { class: 'st st-failed' }, `crashed ${fmtInt(p.crashed ?? 0)}`)),
      ...(s?.error ? [el('p', { class: 'err' }, s.error)] : []));
  }

  // ---- the results ----

  #buildResults() {
    const sel = (id, label, testid) => {
      const s = el('select', { id, 'data-testid': testid });
      return [s, el('label', { for: id, class: 'sw-inline' }, label, ' ', s)];
    };
    const [m, mLab] = sel('sw-metric', 'metric', 'box-metric');
    this.metricSel = m;
    this.boxHost = el('div', { class: 'sw-plot' });
    this.boxTable = el('div', { class: 'sw-scroll' });
    this.boxNote = el('span', { class: 'hint', 'data-testid': 'results-note' });
    this.bodyOf('sweep-boxplot').append(el('div', { class: 'sw-controls' }, mLab, this.boxNote), this.boxHost, this.boxTable);
    m.addEventListener('change', () => { this.metric = m.value; this.picked.box = true; this.#renderBox(); this.#renderPaired(); });

    this.successHost = el('div', {});
    this.bodyOf('sweep-success').append(this.successHost);
    this.pairedHost = el('div', {});
    this.bodyOf('sweep-paired').append(this.pairedHost);

    const [sm, smLab] = sel('sw-scatter-metric', 'metric', 'scatter-metric');
    const [sp, spLab] = sel('sw-scatter-param', 'against', 'scatter-param');
    this.scatterMetricSel = sm;
    this.paramSel = sp;
    this.scatterHost = el('div', { class: 'sw-plot' });
    this.legend = el('div', { class: 'sw-legend' });
    this.scatterNote = el('span', { class: 'hint', 'data-testid': 'scatter-note' });
    this.bodyOf('sweep-scatter').append(el('div', { class: 'sw-controls' }, smLab, spLab, this.scatterNote), this.scatterHost, this.legend);
    sm.addEventListener('change', () => { this.scatterMetric = sm.value; this.picked.scatter = true; this.#renderScatter(); });
    sp.addEventListener('change', () => { this.param = sp.value; this.#renderScatter(); });
  }

  #emptyResults(text = 'Select a finished sweep to see its results.') {
    for (const h of [this.boxHost, this.successHost, this.pairedHost, this.scatterHost]) h.replaceChildren(el('p', { class: 'hint' }, text));
    this.boxTable.replaceChildren();
    this.legend.replaceChildren();
    this.boxNote.textContent = '';
    this.scatterNote.textContent = '';
  }

  async loadResults(id) {
    const seq = ++this.seq;
    let d;
    try {
      d = await sweepApi.get(id);
    } catch (e) {
      if (seq === this.seq) this.#emptyResults(`cannot read sweep ${id}: ${e.message}`);
      return;
    }
    if (seq !== this.seq || id !== this.selected) return;
    this.detail = d;
    const metrics = d.metrics ?? [];
    // Until one is chosen, the metric shown is the first whose values spread (read again when the
    // sweep ends: a running sweep's first flights may not spread yet).
    if (!this.picked.box || !metrics.includes(this.metric)) this.metric = firstSpread(d);
    if (!this.picked.scatter || !metrics.includes(this.scatterMetric)) this.scatterMetric = this.metric;
    const params = [...(d.params ?? []), 'case'];
    if (!params.includes(this.param)) this.param = params[0];
    const opt = (m) => new Option(metricTitle(m), m);
    this.metricSel.replaceChildren(...metrics.map(opt));
    this.metricSel.value = this.metric ?? '';
    this.scatterMetricSel.replaceChildren(...metrics.map(opt));
    this.scatterMetricSel.value = this.scatterMetric ?? '';
    this.paramSel.replaceChildren(...params.map((p) => new Option(p === 'case' ? 'case number' : paramTitle(p), p)));
    this.paramSel.value = this.param;
    const done = kSweepFinished.has(d.status);
    // What the results show, for tests and for scripts reading the page.
    Object.assign(this.bodyOf('sweep-boxplot').dataset, { sweep: id, final: String(done) });
    this.boxNote.textContent = done ? `${fmtInt(d.flights_recorded ?? 0)} flights` : `partial: ${fmtInt(d.flights_recorded ?? 0)} of ${fmtInt(d.n_flights)} flights so far (refreshed when it ends)`;
    this.#renderBox();
    this.#renderSuccess();
    this.#renderPaired();
    this.table.set(d);
    this.scatterHost.replaceChildren(el('p', { class: 'hint' }, 'reading the cases…'));
    let all;
    try {
      all = await allCases(id, kScatterCap, () => seq !== this.seq);
    } catch (e) {
      if (seq === this.seq) this.scatterHost.replaceChildren(el('p', { class: 'hint' }, `cannot read the cases: ${e.message}`));
      return;
    }
    if (!all || seq !== this.seq) return;
    this.cases = all;
    this.#renderScatter();
    this.bodyOf('sweep-scatter').closest('.panel').dataset.ready = String(seq);
  }

  #renderBox() {
    const d = this.detail;
    if (!d) return;
    const ctls = d.aggregates?.controllers ?? [];
    if (!ctls.length || !this.metric) { this.boxHost.replaceChildren(el('p', { class: 'hint' }, 'No flight recorded yet.')); this.boxTable.replaceChildren(); return; }
    boxPlot(this.boxHost, this.boxTable, ctls.map((c, i) => ({ label: c.label, index: i, stats: c.metrics?.[this.metric] ?? null })), this.metric);
  }

  #renderSuccess() {
    const ctls = this.detail?.aggregates?.controllers ?? [];
    if (!ctls.length) { this.successHost.replaceChildren(el('p', { class: 'hint' }, 'No flight recorded yet.')); return; }
    successRates(this.successHost, ctls, successRule(this.detail.spec));
  }

  #renderPaired() {
    const d = this.detail;
    if (!d) return;
    pairedTable(this.pairedHost, d.aggregates?.paired ?? [], d.metrics ?? [], this.metric);
  }

  #renderScatter() {
    const d = this.detail;
    if (!d || !this.cases) return;
    const n = scatter(this.scatterHost, this.legend, this.cases.cases, d.controllers ?? [], this.scatterMetric, this.param,
      { pick: (c, k) => this.table.show(c, k) });
    const shown = this.cases.cases.length;
    this.scatterNote.textContent = `${fmtInt(n)} flights drawn${shown < this.cases.total ? ` (the first ${fmtInt(shown)} of ${fmtInt(this.cases.total)})` : ''}` +
      `${n < shown ? `; ${fmtInt(shown - n)} without a value` : ''} · click a point: its row in the case table`;
  }

  /** Re-draws the charts at their panels' new sizes. */
  resized(id) {
    if (id === 'sweep-boxplot') this.#renderBox();
    else if (id === 'sweep-scatter') this.#renderScatter();
  }

  // ---- flying a case ----

  /**
   * Flies flight (case, controller) of the selected sweep again as an ordinary run: its config
   * (GET /api/sweeps/{id}/cases/{case}/{controller}) with full telemetry, at the pace chosen to
   * watch it, named after the sweep and the case when it has no name of its own.
   */
  async fly(caseIndex, controllerIndex, pace = 1) {
    const id = this.selected;
    if (!id) return;
    try {
      const f = await sweepApi.flight(id, caseIndex, controllerIndex);
      const config = { ...f.config };
      if (Number.isFinite(pace)) config.pace = pace;
      if (!config.name) config.name = `${this.detail?.name || 'sweep'} · case ${caseIndex} · ${f.controller}`;
      const run = await api.createRun(config);
      this.on.report?.(`flying case ${caseIndex} of sweep ${this.detail?.name || id} with ${f.controller}: run ${run.id}`);
      this.on.launched?.(run);
    } catch (e) {
      this.on.report?.(`cannot fly case ${caseIndex}: ${e.message}`, 'bad');
    }
  }
}
