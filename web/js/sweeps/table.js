// The sweep's case table: one row per flight (case × controller) from
// GET /api/sweeps/{id}/cases, sorted by the server (a click on the case or a metric column's
// header sorts by it, a second click reverses), filtered by controller and status, a page at a
// time. Each row's "fly" button flies that flight again as an ordinary run, with full telemetry.
import { fillPaceSelect } from '../core/pace.js';
import { el, fmtInt, fmtMetric, fmtSeconds } from '../core/format.js';
import { metricTitle } from './charts.js';
import { fmtParam, paramTitle } from './form.js';
import { sweepApi } from './api.js';

const kStatuses = ['completed', 'diverged', 'grounded', 'crashed'];

export { fmtParam };

export class CaseTable {
  /**
   * @param {HTMLElement} root
   * @param {{fly: (caseIndex, controllerIndex, pace) => Promise<void>, report: (text, level) => void}} on
   */
  constructor(root, on) {
    this.root = root;
    this.on = on;
    this.sweep = null;
    this.sort = 'case';
    this.order = 'asc';
    this.offset = 0;
    this.limit = 25;
    this.total = 0;
    this.seq = 0;
    this.mark = null;   // {case, controller} to highlight
    this.ctlSel = el('select', { id: 'sw-t-ctl', 'data-testid': 'cases-controller' });
    this.stSel = el('select', { id: 'sw-t-st', 'data-testid': 'cases-status' },
      new Option('any', ''), ...kStatuses.map((s) => new Option(s, s)));
    this.sizeSel = el('select', { id: 'sw-t-size' }, ...[25, 50, 100, 250].map((n) => new Option(String(n), String(n))));
    this.pace = el('select', { id: 'sw-t-pace', 'data-testid': 'fly-pace' });
    fillPaceSelect(this.pace, 1);
    this.prev = el('button', { type: 'button', 'data-testid': 'cases-prev', onclick: () => this.page(-1) }, '◀ previous');
    this.next = el('button', { type: 'button', 'data-testid': 'cases-next', onclick: () => this.page(+1) }, 'next ▶');
    this.range = el('span', { class: 'muted', 'data-testid': 'cases-range', 'aria-live': 'polite' });
    const lab = (sel, text) => el('label', { for: sel.id, class: 'sw-inline' }, text, ' ', sel);
    this.table = el('table', { class: 'sw-table sw-cases', 'data-testid': 'cases-table' });
    this.root.append(
      el('div', { class: 'sw-controls' }, lab(this.ctlSel, 'controller'), lab(this.stSel, 'status'), lab(this.sizeSel, 'rows'),
        lab(this.pace, 'fly at'), this.prev, this.range, this.next),
      el('div', { class: 'sw-scroll' }, this.table));
    for (const s of [this.ctlSel, this.stSel]) s.addEventListener('change', () => { this.offset = 0; this.mark = null; this.load(); });
    this.sizeSel.addEventListener('change', () => { this.limit = Number(this.sizeSel.value); this.offset = 0; this.load(); });
    this.table.addEventListener('click', (ev) => {
      const b = ev.target.closest('button');
      if (!b) return;
      if (b.dataset.sort) this.sortBy(b.dataset.sort);
      else if (b.dataset.fly !== undefined) this.#fly(b);
    });
    this.clear();
  }

  clear(text = 'Select a sweep to see its cases.') {
    this.sweep = null;
    this.table.replaceChildren(el('caption', { class: 'hint' }, text));
    this.range.textContent = '';
    this.prev.disabled = this.next.disabled = true;
  }

  /** A sweep's detail (GET /api/sweeps/{id}): its controllers, metrics and params make the columns. */
  set(sweep) {
    const same = this.sweep?.id === sweep.id;
    this.sweep = sweep;
    if (!same) {
      this.sort = 'case';
      this.order = 'asc';
      this.offset = 0;
      this.mark = null;
      this.ctlSel.replaceChildren(new Option('any', ''), ...(sweep.controllers ?? []).map((c, i) => new Option(c, String(i))));
      this.stSel.value = '';
    }
    return this.load();
  }

  sortBy(key) {
    if (this.sort === key) this.order = this.order === 'asc' ? 'desc' : 'asc';
    else { this.sort = key; this.order = 'asc'; }
    this.offset = 0;
    this.mark = null;
    return this.load().then(() => this.table.querySelector(`button[data-sort="${CSS.escape(key)}"]`)?.focus());
  }

  page(d) {
    this.offset = Math.max(0, Math.min(this.offset + d * this.limit, Math.max(0, this.total - 1)));
    this.offset -= this.offset % this.limit;
    return this.load();
  }

  /** Shows the page with flight (case, controller) on it, in case order without filters, and marks it. */
  show(caseIndex, controllerIndex) {
    if (!this.sweep) return null;
    const n = this.sweep.controllers?.length || 1;
    this.sort = 'case';
    this.order = 'asc';
    this.ctlSel.value = '';
    this.stSel.value = '';
    const k = caseIndex * n + controllerIndex;
    this.offset = k - (k % this.limit);
    this.mark = { case: caseIndex, controller: controllerIndex };
    return this.load().then(() => this.table.querySelector('tr.marked button[data-fly]')?.focus());
  }

  async load() {
    const s = this.sweep;
    if (!s) return;
    const seq = ++this.seq;
    let page;
    try {
      page = await sweepApi.cases(s.id, { sort: this.sort, order: this.order, limit: this.limit, offset: this.offset,
        controller: this.ctlSel.value, status: this.stSel.value });
    } catch (e) {
      if (seq === this.seq) this.on.report?.(`cannot read the cases: ${e.message}`, 'bad');
      return;
    }
    if (seq !== this.seq) return;
    this.total = page.total;
    this.#render(page);
  }

  #render(page) {
    const s = this.sweep;
    const metrics = s.metrics ?? [];
    const params = s.params ?? [];
    const sortHead = (key, label) => {
      const on = this.sort === key;
      const th = el('th', { scope: 'col', class: key === 'case' ? '' : 'num', 'aria-sort': on ? (this.order === 'asc' ? 'ascending' : 'descending') : 'none' },
        el('button', { type: 'button', class: 'sort', 'data-sort': key, 'data-testid': `sort-${key}`,
          title: `sort by ${label}${on ? (this.order === 'asc' ? ' (now ascending; click: descending)' : ' (now descending; click: ascending)') : ''}` },
        label, el('span', { class: 'arrow', 'aria-hidden': 'true' }, on ? (this.order === 'asc' ? ' ▲' : ' ▼') : '')));
      return th;
    };
    const head = el('tr', {}, sortHead('case', 'case'), el('th', { scope: 'col' }, 'controller'),
      ...params.map((p) => el('th', { scope: 'col', class: 'num' }, paramTitle(p))),
      el('th', { scope: 'col' }, 'status'), el('th', { scope: 'col' }, 'success'),
      ...metrics.map((m) => sortHead(m, metricTitle(m))), el('th', { scope: 'col' }, el('span', { class: 'sr-only' }, 'fly')));
    const rows = page.cases.map((c) => {
      const marked = this.mark && this.mark.case === c.case && this.mark.controller === c.controller_index;
      return el('tr', { 'data-case': c.case, 'data-controller-index': c.controller_index, 'data-status': c.status, class: marked ? 'marked' : '' },
        el('td', { class: 'num' }, fmtInt(c.case)), el('td', {}, c.controller),
        ...params.map((p) => el('td', { class: 'num', 'data-value': JSON.stringify(c.params?.[p] ?? null) }, fmtParam(p, c.params?.[p]))),
        el('td', {}, el('span', { class: `st st-${c.status}`, title: c.error ?? '' }, c.status),
          c.status !== 'completed' && Number.isFinite(c.sim_time) ? el('span', { class: 'muted' }, ` at ${fmtSeconds(c.sim_time)} s`) : null),
        el('td', {}, c.success ? 'yes' : 'no'),
        ...metrics.map((m) => el('td', { class: 'num', 'data-metric': m, 'data-value': c.metrics?.[m] ?? '' }, fmtMetric(m, c.metrics?.[m]))),
        el('td', {}, el('button', { type: 'button', 'data-fly': '', 'data-testid': 'fly', class: 'fly',
          'aria-label': `fly case ${c.case} with ${c.controller} as a run`, title: 'fly this case again as a run, with full telemetry, in the Live view' }, 'fly ▶')));
    });
    const a = page.total ? page.offset + 1 : 0;
    const b = page.offset + page.cases.length;
    this.table.replaceChildren(
      el('caption', { class: 'sr-only' }, `flights of sweep ${s.name || s.id}, sorted by ${this.sort} ${this.order === 'asc' ? 'ascending' : 'descending'}`),
      el('thead', {}, head),
      el('tbody', {}, rows.length ? rows : el('tr', {}, el('td', { colspan: String(5 + params.length + metrics.length), class: 'muted' }, 'no flights match'))));
    this.range.textContent = `${fmtInt(a)}–${fmtInt(b)} of ${fmtInt(page.total)}`;
    this.prev.disabled = page.offset <= 0;
    this.next.disabled = b >= page.total;
  }

  async #fly(btn) {
    const tr = btn.closest('tr');
    btn.disabled = true;
    try {
      await this.on.fly(Number(tr.dataset.case), Number(tr.dataset.controllerIndex), Number(this.pace.value));
    } finally {
      btn.disabled = false;
    }
  }
}
