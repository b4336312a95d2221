// The run list (GET /api/runs, polled: status, scenario, controller, headline metrics, live
// progress) and the selected run's details (metrics table, config, events, CSV link, cancel,
// delete). Ticking finished runs enables the comparison.
import { api, kFinished } from './api.js';
import { el, fmt, kMetricAxes, kPerAxis, kScalars } from './format.js';

const kPollMs = 1500;
const kPage = 50;         // runs listed at first, and added by "show older"
const kMaxListed = 1000;  // the most GET /api/runs returns at once

export class RunList {
  /**
   * @param {HTMLTableElement} table
   * @param {HTMLElement} details
   * @param {{open: (summary) => void, checked: (ids) => void, deleted: (id) => void,
   *          report: (text, level) => void}} on
   */
  constructor(table, details, on) {
    this.table = table;
    this.body = table.tBodies[0];
    this.details = details;
    this.on = on;
    this.rows = new Map();     // id -> {tr, summary}
    this.selected = null;
    this.ticked = new Set();
    this.timer = 0;
    this.failing = false;
    this.limit = kPage;
    this.more = table.closest('section')?.querySelector('[data-testid="runs-more"]') ?? null;
    this.more?.addEventListener('click', () => {
      this.limit = Math.min(this.limit + kPage, kMaxListed);
      this.refresh();
    });
  }

  start() { this.refresh(); }

  async refresh() {
    clearTimeout(this.timer);
    try {
      const list = await api.listRuns(this.limit);
      if (this.failing) { this.failing = false; this.on.report('server reachable again'); }
      this.#render(list.runs ?? []);
      // Older runs exist past this page: offer them (up to the most one request returns).
      if (this.more) this.more.hidden = !list.next_cursor || this.limit >= kMaxListed;
    } catch (e) {
      if (!this.failing) this.on.report(`run list: ${e.message}; retrying`, 'bad');
      this.failing = true;
    }
    this.timer = setTimeout(() => this.refresh(), kPollMs);
  }

  summary(id) { return this.rows.get(id)?.summary ?? null; }

  #render(runs) {
    const seen = new Set();
    let prev = null;
    for (const s of runs) {
      seen.add(s.id);
      let r = this.rows.get(s.id);
      if (!r) {
        r = { tr: this.#makeRow(s), summary: s };
        this.rows.set(s.id, r);
      }
      const old = r.summary;
      r.summary = s;
      this.#fillRow(r.tr, s);
      // Newest first: keep the DOM in the server's order.
      const want = prev ? prev.nextSibling : this.body.firstChild;
      if (want !== r.tr) this.body.insertBefore(r.tr, want);
      prev = r.tr;
      if (s.id === this.selected) {
        if (old.status !== s.status) this.showDetails(s.id);
        const t = this.details.querySelector('.sim-time');
        if (t) t.textContent = fmt(s.sim_time, 4);
      }
    }
    for (const [id, r] of this.rows) {
      if (!seen.has(id)) {
        r.tr.remove();
        this.rows.delete(id);
        this.ticked.delete(id);
      }
    }
    this.on.checked([...this.ticked]);
  }

  #makeRow(s) {
    const box = el('input', { type: 'checkbox', 'aria-label': `compare ${s.id}`, 'data-testid': 'compare-pick' });
    box.addEventListener('click', (ev) => ev.stopPropagation());
    box.addEventListener('change', () => {
      if (box.checked) this.ticked.add(s.id); else this.ticked.delete(s.id);
      this.on.checked([...this.ticked]);
    });
    const open = el('button', { type: 'button', class: 'open', 'data-testid': 'run-open' }, 'watch');
    open.addEventListener('click', (ev) => { ev.stopPropagation(); this.select(s.id, true); });
    const tr = el('tr', { 'data-run-id': s.id, 'data-testid': 'run-row' },
      el('td', {}, box),
      el('td', {}, el('div', { class: 'run-name' }), el('div', { class: 'run-id mono' }, s.id)),
      el('td', {}, el('span', { class: 'st' }), el('div', { class: 'progress' }, el('i'))),
      el('td', { class: 'num rmse' }),
      el('td', {}, open));
    tr.addEventListener('click', () => this.select(s.id, true));
    return tr;
  }

  #fillRow(tr, s) {
    tr.dataset.status = s.status;
    tr.dataset.progress = String(s.progress ?? 0);
    tr.querySelector('.run-name').textContent = `${s.scenario || 'custom'} · ${s.controller}${s.name ? ` · ${s.name}` : ''}`;
    const st = tr.querySelector('.st');
    st.className = `st st-${s.status}`;
    const pct = Math.round(100 * (s.progress ?? 0));
    st.textContent = s.status === 'running' ? `running ${pct}%${s.paused ? ' (paused)' : ''}` : s.status;
    tr.querySelector('.progress > i').style.width = `${pct}%`;
    tr.querySelector('.progress').style.visibility = kFinished.has(s.status) ? 'hidden' : 'visible';
    const r = s.metrics?.rmse;
    tr.querySelector('.rmse').textContent = r ? `${fmt(r.x, 3)} / ${fmt(r.y, 3)} / ${fmt(r.z, 3)}` : '–';
    tr.querySelector('.open').textContent = kFinished.has(s.status) ? 'replay' : 'watch';
    const box = tr.querySelector('input[type=checkbox]');
    box.disabled = !kFinished.has(s.status) || !s.metrics;
    tr.classList.toggle('selected', s.id === this.selected);
  }

  /** Selects a run: highlights it, shows its details and (open) tells the page to show it. */
  select(id, open = false) {
    this.selected = id;
    for (const [rid, r] of this.rows) r.tr.classList.toggle('selected', rid === id);
    this.showDetails(id);
    if (open) {
      const s = this.summary(id) ?? { id, status: 'queued' };
      this.on.open(s);
    }
  }

  async showDetails(id) {
    let run;
    try {
      run = await api.run(id);
    } catch (e) {
      if (this.selected === id) this.details.replaceChildren(el('p', { class: 'err' }, e.message));
      return;
    }
    if (this.selected !== id) return;
    const d = this.details;
    d.hidden = false;
    d.dataset.run = id;
    const m = run.metrics;
    const finished = kFinished.has(run.status);
    const del = el('button', { type: 'button', class: 'danger', 'data-testid': 'run-delete', disabled: !finished }, 'delete');
    let armed = 0;
    del.addEventListener('click', async () => {
      if (!armed) {
        del.textContent = 'really delete?';
        armed = setTimeout(() => { armed = 0; del.textContent = 'delete'; }, 3000);
        return;
      }
      clearTimeout(armed);
      try {
        await api.deleteRun(id);
        this.on.report(`deleted ${id}`);
        this.details.hidden = true;
        this.selected = null;
        this.on.deleted(id);
        this.refresh();
      } catch (e) {
        this.on.report(`delete: ${e.message}`, 'bad');
      }
    });
    const cancel = el('button', { type: 'button', 'data-testid': 'run-cancel', disabled: finished }, 'cancel');
    cancel.addEventListener('click', async () => {
      try { await api.cancelRun(id); this.refresh(); } catch (e) { this.on.report(`cancel: ${e.message}`, 'bad'); }
    });
    const csv = el('a', { href: api.csvUrl(id), download: `octosim-${id}.csv`, 'data-testid': 'run-csv' }, 'CSV');
    const parts = [
      el('h2', {}, `run ${id}`),
      el('p', {}, `${run.scenario || 'custom'} · ${run.controller} · `, el('b', {}, run.status),
        run.error ? el('span', { class: 'err' }, ` ${run.error}`) : null,
        ' · t = ', el('span', { class: 'sim-time' }, fmt(run.sim_time, 4)), ` s of ${fmt(run.config?.duration, 4)} s`),
      el('div', { class: 'actions' }, csv, cancel, del),
    ];
    if (m) parts.push(metricsTable(m));
    if (run.events?.length) {
      parts.push(el('h2', {}, 'events'),
        el('ul', { class: 'events' }, run.events.map((e) => el('li', {}, `t = ${fmt(e.t, 5)} s: ${e.kind}${e.detail ? ` (${e.detail})` : ''}`))));
    }
    parts.push(el('details', {}, el('summary', {}, 'config'), el('pre', { 'data-testid': 'run-config' }, JSON.stringify(run.config, null, 2))));
    d.replaceChildren(...parts);
  }
}

/** One run's metrics: the per-axis ones as a table, then the scalars. */
export function metricsTable(m) {
  const head = el('tr', {}, el('th', {}, 'metric'), kMetricAxes.map((a) => el('th', {}, a)));
  const rows = kPerAxis.filter((k) => m[k]).map((k) =>
    el('tr', {}, el('td', {}, k), kMetricAxes.map((a) => el('td', { class: 'num' }, fmt(m[k][a], 3)))));
  const scal = kScalars.filter((k) => k in m).map((k) => el('tr', {}, el('td', {}, k), el('td', { class: 'num', colspan: 6 }, fmt(m[k], 4))));
  return el('table', { 'data-testid': 'metrics' }, el('thead', {}, head), el('tbody', {}, rows, scal));
}
