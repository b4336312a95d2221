// The run list (GET /api/runs, polled: name, created time, scenario, controller, status and live
// progress, a badge for runs that received commands or faults, the headline metric) and the
// selected run's details (metric cards, the full metrics tables with units, events, CSV link,
// cancel, delete, config). Both build their own DOM inside the containers the page gives them.
//
// Keyboard: the runs table is ONE tab stop (roving tabindex over its rows): ↑/↓ (Home/End,
// PageUp/PageDown) move between rows, Enter opens the run, Space ticks it for comparison. The
// row's checkbox and button stay clickable but are not tab stops, so Tab passes the whole list.
import { api, kFinished } from '../core/api.js';
import { kEventColors } from '../core/palette.js';
import { el, fmt, fmtIso, fmtMetric, fmtSeconds, fmtTime, fmtUnit, shortId } from '../core/format.js';
import { countEvents, eventBadge, eventsTable } from './events.js';
import { metricCards, metricsTables, positionRmse } from './metrics.js';
import { isTeacher, mayChange, myId, session, whyNot } from '../core/session.js';

const kPollMs = 1500;
const kPage = 50;         // runs listed at first, and added by "show older"
const kMaxListed = 1000;  // the most GET /api/runs returns at once
let uid = 0;              // ids for aria references, unique per page

/** The name people know a run by: its config's name, else its scenario. */
export function runLabel(s) {
  return s?.name || s?.scenario || 'custom';
}

/** The status as people read it: "running 49%", "queued", "completed". */
function statusText(s) {
  const pct = Math.round(100 * (s.progress ?? 0));
  return s.status === 'running' ? `running ${pct}%` : s.status;
}

/**
 * The element carrying a test id inside a page-given container: the container itself when it
 * already carries it, else a child built with it (and with `id` when no other element has it).
 */
export function ownOrInner(root, testid, id, tag = 'div') {
  if (root.dataset.testid === testid) return root;
  const e = el(tag, { 'data-testid': testid });
  if (id && !document.getElementById(id)) e.id = id;
  root.append(e);
  return e;
}

export class RunList {
  /**
   * @param {HTMLElement} listRoot an empty element (the sidebar); the compare button, the hint,
   *   the runs table and "show older" are built in it
   * @param {HTMLElement} detailsRoot an empty element (the main area); the run details go there
   * @param {{open?: (summary) => void, checked?: (ids) => void, deleted?: (id) => void,
   *          report?: (text, level) => void, compare?: (ids) => void}} on
   */
  constructor(listRoot, detailsRoot, on = {}) {
    this.on = { open() {}, checked() {}, deleted() {}, report() {}, compare() {}, ...on };
    this.rows = new Map();     // id -> {tr, summary}
    this.selected = null;
    this.current = null;       // the row that is the table's tab stop
    this.ticked = new Set();
    this.counts = new Map();   // id -> event counts seen in its details (when the summary has none)
    this.timer = 0;
    this.failing = false;
    this.limit = kPage;
    this.detailsSeq = 0;
    this.#buildList(listRoot);
    this.details = ownOrInner(detailsRoot, 'run-details', 'run-details');
    this.details.classList.add('run-details');
    this.#placeholder();
  }

  start() { this.refresh(); }

  /** Offers the "my runs" filter (students mode, once the student has a name). */
  setMine(available) {
    this.mineLabel.hidden = !available;
    if (!available && this.mine) { this.mine = false; this.mineBox.checked = false; this.refresh(); }
  }

  stop() { clearTimeout(this.timer); this.timer = 0; }

  /** Puts the keyboard focus on the list (its current row). */
  focus() {
    const r = this.rows.get(this.current);
    (r?.tr ?? this.compareBtn).focus();
  }

  summary(id) { return this.rows.get(id)?.summary ?? null; }

  async refresh() {
    clearTimeout(this.timer);
    try {
      const list = await api.listRuns(this.limit, this.mine ? { owner: 'me' } : {});
      if (this.failing) { this.failing = false; this.on.report('server reachable again'); }
      // Every answer says the server is there, also when the outage fell between two polls.
      this.on.reachable?.();
      this.#render(list.runs ?? []);
      // Older runs exist past this page: offer them (up to the most one request returns).
      this.more.hidden = !list.next_cursor || this.limit >= kMaxListed;
    } catch (e) {
      if (!this.failing) this.on.report(`run list: ${e.message}; retrying`, 'bad');
      this.failing = true;
    }
    this.timer = setTimeout(() => this.refresh(), kPollMs);
  }

  #buildList(root) {
    const n = ++uid;
    root.classList.add('runs-list');
    this.compareBtn = el('button', { type: 'button', 'data-testid': 'compare', class: 'compare-btn', disabled: true,
      'aria-describedby': `runs-hint-${n}` }, 'Compare selected');
    // In students mode: only the runs this browser's student owns (GET /api/runs?owner=me).
    this.mineBox = el('input', { type: 'checkbox', 'data-testid': 'runs-mine' });
    this.mineBox.addEventListener('change', () => { this.mine = this.mineBox.checked; this.refresh(); });
    this.mineLabel = el('label', { class: 'runs-mine', hidden: true, title: 'only the runs you launched' }, this.mineBox, ' my runs');
    this.compareBtn.addEventListener('click', () => { if (this.ticked.size >= 2) this.on.compare(this.#tickedInOrder()); });
    this.hint = el('span', { class: 'hint', id: `runs-hint-${n}`, 'aria-live': 'polite' }, 'tick two or more finished runs');
    this.body = el('tbody');
    this.table = el('table', { class: 'runs', 'data-testid': 'runs', 'aria-label': 'runs, newest first',
      'aria-describedby': `runs-keys-${n}` },
    el('colgroup', {}, el('col', { class: 'c-pick' }), el('col', { class: 'c-main' }), el('col', { class: 'c-state' })),
    el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, el('span', { class: 'sr-only' }, 'compare')),
      el('th', { scope: 'col' }, 'run'), el('th', { scope: 'col' }, 'status'))),
    this.body);
    this.empty = el('p', { class: 'hint runs-empty' }, 'no runs yet: launch one');
    this.more = el('button', { type: 'button', 'data-testid': 'runs-more', hidden: true }, `show ${kPage} older runs`);
    this.more.addEventListener('click', () => {
      this.limit = Math.min(this.limit + kPage, kMaxListed);
      this.refresh();
    });
    root.replaceChildren(
      el('div', { class: 'runs-actions' }, this.compareBtn, this.mineLabel, this.hint),
      el('div', { class: 'runs-wrap' }, this.table, this.empty),
      el('p', { class: 'hint runs-keys', id: `runs-keys-${n}` }, '↑ ↓ move · Enter opens · Space ticks for compare'),
      el('div', { class: 'runs-more' }, this.more));

    this.body.addEventListener('keydown', (ev) => this.#key(ev));
    this.body.addEventListener('focusin', (ev) => {
      const tr = ev.target.closest('tr[data-run-id]');
      if (tr) this.#rove(tr.dataset.runId, false);
    });
  }

  #key(ev) {
    const tr = ev.target.closest('tr[data-run-id]');
    if (!tr || ev.altKey || ev.ctrlKey || ev.metaKey) return;
    const onRow = ev.target === tr;  // a clicked checkbox or button keeps its own Space/Enter
    const rows = [...this.body.rows];
    const i = rows.indexOf(tr);
    const go = (j) => { const r = rows[Math.max(0, Math.min(rows.length - 1, j))]; if (r) this.#rove(r.dataset.runId, true); };
    switch (ev.key) {
      case 'ArrowDown': go(i + 1); break;
      case 'ArrowUp': go(i - 1); break;
      case 'Home': go(0); break;
      case 'End': go(rows.length - 1); break;
      case 'PageDown': go(i + 10); break;
      case 'PageUp': go(i - 10); break;
      case 'Enter':
        if (!onRow) return;
        this.select(tr.dataset.runId, true);
        break;
      case ' ': {
        if (!onRow) return;
        const box = tr.querySelector('input[type=checkbox]');
        if (box.disabled) this.on.report('only finished runs with metrics can be compared', 'warn');
        else { box.checked = !box.checked; box.dispatchEvent(new Event('change')); }
        break;
      }
      default: return;
    }
    ev.preventDefault();
  }

  /** Makes a run's row the table's one tab stop (and focuses it). */
  #rove(id, focus) {
    if (!this.rows.has(id)) return;
    if (this.current !== id) {
      this.rows.get(this.current)?.tr.setAttribute('tabindex', '-1');
      this.current = id;
    }
    const tr = this.rows.get(id).tr;
    tr.setAttribute('tabindex', '0');
    if (focus) tr.focus();
  }

  #tickedInOrder() {
    // In the order they were ticked: "run 1" of the comparison is the first one ticked.
    return [...this.ticked].filter((id) => this.rows.has(id));
  }

  #checked() {
    const ids = this.#tickedInOrder();
    this.compareBtn.disabled = ids.length < 2;
    this.hint.textContent = ids.length === 0 ? 'tick two or more finished runs'
      : ids.length === 1 ? '1 run ticked: tick one more' : `${ids.length} runs ticked`;
    this.on.checked(ids);
  }

  #render(runs) {
    const hadFocus = this.body.contains(document.activeElement);
    const seen = new Set();
    let prev = null;
    for (const s of runs) {
      if (this.mine && s.owner?.id !== myId()) continue;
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
      if (s.id === this.selected) this.#liveDetails(s, old);
    }
    let lostCurrent = false;
    for (const [id, r] of this.rows) {
      if (!seen.has(id)) {
        if (id === this.current) lostCurrent = true;
        r.tr.remove();
        this.rows.delete(id);
        this.ticked.delete(id);
      }
    }
    if (lostCurrent || !this.rows.has(this.current)) {
      this.current = null;
      const first = this.rows.get(this.selected)?.tr ?? this.body.rows[0];
      if (first) this.#rove(first.dataset.runId, false);
    }
    // Focus lost with a removed row (or a delete from the details): back on the list.
    if (hadFocus && (document.activeElement === document.body || !document.activeElement)) {
      this.rows.get(this.current)?.tr.focus();
    }
    this.empty.hidden = this.rows.size > 0;
    this.#checked();
    this.#fetchCounts(runs);
  }

  /**
   * Servers that do not send `event_counts` in the summary yet: a finished run's events never
   * change, so they are read once from its details (two at a time), for the badge.
   */
  #fetchCounts(runs) {
    this.countQueue ??= [];
    this.counting ??= new Set();
    for (const s of runs) {
      if (s.event_counts || !kFinished.has(s.status) || this.counts.has(s.id) || this.counting.has(s.id)) continue;
      this.counting.add(s.id);
      this.countQueue.push(s.id);
    }
    const next = async () => {
      const id = this.countQueue.shift();
      if (!id) return;
      try {
        if (this.rows.has(id)) {
          const run = await api.run(id);
          this.counts.set(id, countEvents(run.events));
          const r = this.rows.get(id);
          if (r) this.#fillRow(r.tr, r.summary);
        }
      } catch { /* the badge waits for the next poll */ } finally {
        this.counting.delete(id);
      }
      await next();
    };
    while ((this.countWorkers ?? 0) < 2 && this.countQueue.length) {
      this.countWorkers = (this.countWorkers ?? 0) + 1;
      next().finally(() => { this.countWorkers--; });
    }
  }

  #makeRow(s) {
    const box = el('input', { type: 'checkbox', tabindex: '-1', 'data-testid': 'compare-pick' });
    box.addEventListener('change', () => {
      if (box.checked) this.ticked.add(s.id); else this.ticked.delete(s.id);
      this.#fillRow(this.rows.get(s.id).tr, this.rows.get(s.id).summary);
      this.#checked();
    });
    const pick = el('td', { class: 'pick' }, box);
    pick.addEventListener('click', (ev) => {
      ev.stopPropagation();  // ticking is not opening
      if (ev.target === pick && !box.disabled) box.click();
    });
    const open = el('button', { type: 'button', class: 'open', tabindex: '-1', 'data-testid': 'run-open' }, 'watch');
    open.addEventListener('click', (ev) => { ev.stopPropagation(); this.select(s.id, true); });
    const tr = el('tr', { 'data-run-id': s.id, 'data-testid': 'run-row', tabindex: '-1' },
      pick,
      el('td', { class: 'main' },
        el('div', { class: 'l1' }, el('span', { class: 'run-name' }), el('time', { class: 'run-time', 'data-testid': 'run-time' })),
        el('div', { class: 'l2' }, el('span', { class: 'run-sc' }), el('span', { class: 'run-id mono' }, shortId(s.id))),
        el('div', { class: 'l3' }, el('span', { class: 'run-metric mono' }), el('span', { class: 'badges', 'data-testid': 'run-badge' }))),
      el('td', { class: 'state' },
        el('div', { class: 'chips' }, el('span', { class: 'st' }), el('span', { class: 'st st-paused', hidden: true }, 'paused')),
        el('div', { class: 'progress' }, el('i')),
        open));
    tr.addEventListener('click', () => this.select(s.id, true));
    return tr;
  }

  #fillRow(tr, s) {
    const finished = kFinished.has(s.status);
    const label = runLabel(s);
    const when = fmtTime(s.created_at);
    tr.dataset.status = s.status;
    tr.dataset.progress = String(s.progress ?? 0);
    tr.dataset.paused = String(!!s.paused);
    tr.querySelector('.run-name').textContent = label;
    tr.querySelector('.run-name').title = s.name ? `name: ${s.name}` : 'unnamed run: its scenario';
    const time = tr.querySelector('.run-time');
    time.textContent = when;
    time.dateTime = fmtIso(s.created_at);
    time.title = `created ${fmtIso(s.created_at)}`;
    tr.querySelector('.run-sc').textContent = `${s.scenario || 'custom'} · ${s.controller}${s.owner ? ` · ${s.owner.name}` : ''}`;
    tr.dataset.owner = s.owner?.name ?? '';
    tr.querySelector('.run-id').title = s.id;

    const st = tr.querySelector('.st');
    st.className = `st st-${s.status}`;
    st.textContent = statusText(s);
    tr.querySelector('.st-paused').hidden = !(s.status === 'running' && s.paused);
    const pct = Math.round(100 * (s.progress ?? 0));
    tr.querySelector('.progress > i').style.width = `${pct}%`;
    tr.querySelector('.progress').hidden = finished;

    const r = s.metrics?.rmse;
    const pos = positionRmse(r);
    const metric = tr.querySelector('.run-metric');
    metric.textContent = pos !== null ? `pos RMSE ${fmtMetric('rmse/x', pos)}`
      : finished ? 'no metrics' : s.status === 'running' ? `t = ${fmtSeconds(s.sim_time)} s` : '';
    metric.title = pos === null ? '' : `position RMSE √(x² + y² + z²) = ${fmtMetric('rmse/x', pos)}; x ${fmtMetric('rmse/x', r.x)}, y ${fmtMetric('rmse/y', r.y)}, z ${fmtMetric('rmse/z', r.z)}${typeof r.psi === 'number' ? `, ψ ${fmtMetric('rmse/psi', r.psi)}` : ''}`;
    if (pos !== null) metric.dataset.value = String(pos); else delete metric.dataset.value;

    const counts = s.event_counts ?? this.counts.get(s.id) ?? null;
    const b = eventBadge(counts);
    const badges = tr.querySelector('.badges');
    const sig = b ? `${b.text}|${b.title}` : '';
    if (badges.dataset.sig !== sig) {
      badges.dataset.sig = sig;
      badges.replaceChildren();
      badges.title = b?.title ?? '';
      if (b) {
        badges.append(el('span', { class: `badge${b.physical ? '' : ' muted'}`,
          style: b.physical ? `--kind:${kEventColors[b.kinds[0]] ?? 'var(--warn)'}` : null }, b.text));
      }
    }

    const verb = finished ? 'replay' : 'watch';
    const open = tr.querySelector('.open');
    open.textContent = verb;
    const what = `run ${s.name ? `${s.name} (${shortId(s.id)})` : shortId(s.id)}, ${s.scenario || 'custom'}, ${s.controller}`;
    open.setAttribute('aria-label', `${verb} ${what}`);
    const box = tr.querySelector('input[type=checkbox]');
    box.disabled = !finished || !s.metrics;
    box.checked = this.ticked.has(s.id);
    box.setAttribute('aria-label', `compare ${what}`);
    tr.classList.toggle('selected', s.id === this.selected);
    tr.classList.toggle('ticked', this.ticked.has(s.id));
    tr.setAttribute('aria-label', [what, when && `created ${when}`, statusText(s) + (s.paused && s.status === 'running' ? ', paused' : ''),
      pos !== null && `position RMSE ${fmtMetric('rmse/x', pos)}`, b?.title,
      this.ticked.has(s.id) && 'ticked for compare', s.id === this.selected && 'shown'].filter(Boolean).join(', '));
    if (s.id === this.selected) tr.setAttribute('aria-current', 'true'); else tr.removeAttribute('aria-current');
  }

  /** Selects a run: highlights it, shows its details and (open) tells the page to show it. */
  select(id, open = false) {
    this.selected = id;
    for (const [rid, r] of this.rows) {
      r.tr.classList.toggle('selected', rid === id);
      this.#fillRow(r.tr, r.summary);
    }
    if (this.rows.has(id)) this.#rove(id, false);
    this.showDetails(id);
    if (open) {
      const s = this.summary(id) ?? { id, status: 'queued' };
      this.on.open(s);
    }
  }

  #placeholder() {
    const d = this.details;
    this.#setRun('');
    d.replaceChildren(el('p', { class: 'hint details-empty' }, 'Select a run in the list to see its metrics, events and config.'));
  }

  #setRun(id) {
    this.details.dataset.run = id;
    // The page's own #run-details (when it is our container) names the run too.
    const p = this.details.parentElement;
    if (p?.id === 'run-details' && p !== this.details) p.dataset.run = id;
  }

  /** The newest time streamed of the live run shown: its details' "t = …" follows it between polls. */
  streamedTo(id, t) {
    if (!Number.isFinite(t)) return;
    this.streamed = { id, t };
    if (this.details.dataset.run !== id) return;
    const n = this.details.querySelector('.sim-time');
    const text = fmtSeconds(t);
    if (n && n.textContent !== text) n.textContent = text;
  }

  /** The selected run's summary changed (poll): update its live parts, rebuild when its status changed. */
  #liveDetails(s, old) {
    const d = this.details;
    if (d.dataset.run !== s.id) return;
    if (old.status !== s.status || (!old.metrics && s.metrics)) { this.showDetails(s.id); return; }
    const t = d.querySelector('.sim-time');
    const streamed = this.streamed?.id === s.id && !kFinished.has(s.status) ? this.streamed.t : -Infinity;
    if (t) t.textContent = fmtSeconds(Math.max(s.sim_time ?? 0, streamed));
    const st = d.querySelector('.run-sub .st');
    if (st) st.textContent = statusText(s);
    const p = d.querySelector('.run-sub .st-paused');
    if (p) p.hidden = !s.paused;
    if (!kFinished.has(s.status)) this.#refreshEvents(s.id);
  }

  async #refreshEvents(id) {
    let run;
    try { run = await api.run(id); } catch { return; }
    if (this.details.dataset.run !== id) return;
    const sec = this.details.querySelector('.events-section');
    if (!sec || Number(sec.dataset.count) === (run.events?.length ?? 0)) return;
    sec.replaceWith(this.#eventsSection(run.events));
    this.counts.set(id, countEvents(run.events));
    const r = this.rows.get(id);
    if (r) this.#fillRow(r.tr, r.summary);
  }

  async showDetails(id) {
    const seq = ++this.detailsSeq;
    let run;
    try {
      run = await api.run(id);
    } catch (e) {
      if (seq === this.detailsSeq && this.selected === id) {
        this.#setRun(id);
        this.details.replaceChildren(el('p', { class: 'err' }, `run ${id}: ${e.message}`));
      }
      return;
    }
    if (seq !== this.detailsSeq || this.selected !== id) return;
    this.counts.set(id, countEvents(run.events));
    const row = this.rows.get(id);
    if (row) this.#fillRow(row.tr, row.summary);
    const d = this.details;
    const wasOpen = d.dataset.run === id && !!d.querySelector('details.config[open]');
    d.hidden = false;
    this.#setRun(id);
    const m = run.metrics;
    const finished = kFinished.has(run.status);
    const mine = mayChange(run);
    const del = el('button', { type: 'button', class: 'danger', 'data-testid': 'run-delete', disabled: !finished || !mine,
      title: mine ? null : whyNot(run), 'aria-label': `delete run ${shortId(id)}` }, 'delete');
    let armed = 0;
    del.addEventListener('click', async () => {
      if (!armed) {
        del.textContent = 'really delete?';
        del.classList.add('armed');
        armed = setTimeout(() => { armed = 0; del.textContent = 'delete'; del.classList.remove('armed'); }, 3000);
        return;
      }
      clearTimeout(armed);
      try {
        await api.deleteRun(id);
        this.on.report(`deleted ${id}`);
        this.selected = null;
        this.#placeholder();
        this.on.deleted(id);
        this.refresh();
        this.rows.get(this.current)?.tr.focus();
      } catch (e) {
        this.on.report(`delete: ${e.message}`, 'bad');
      }
    });
    const cancel = el('button', { type: 'button', 'data-testid': 'run-cancel', disabled: finished || !mine,
      title: mine ? null : whyNot(run), 'aria-label': `cancel run ${shortId(id)}` }, 'cancel');
    cancel.addEventListener('click', async () => {
      try { await api.cancelRun(id); this.refresh(); } catch (e) { this.on.report(`cancel: ${e.message}`, 'bad'); }
    });
    const csv = el('a', { href: api.csvUrl(id), download: `octosim-${id}.csv`, class: 'button', 'data-testid': 'run-csv' }, 'CSV telemetry');
    // The run as an MCAP file for Foxglove, Lichtblick or PlotJuggler (README: Open a run in Foxglove).
    const mcap = el('a', { href: `/api/runs/${encodeURIComponent(id)}/telemetry?format=mcap`, download: `octosim-${id}.mcap`,
      class: 'button', 'data-testid': 'run-mcap', title: 'for Foxglove, Lichtblick or PlotJuggler' }, 'MCAP');
    // While it flies, the run is also a live Foxglove WebSocket source: its URL, to paste into
    // Foxglove's, Lichtblick's or PlotJuggler's "open connection" (README: Live in Foxglove).
    // Not offered to a class's students: an address to paste elsewhere is the teacher's business.
    const live = (run.status === 'running' || run.status === 'queued') && (session.mode !== 'students' || isTeacher());
    const wsUrl = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/api/runs/${encodeURIComponent(id)}/foxglove`;
    const foxglove = el('label', { class: 'foxglove-url', hidden: !live, title: 'a live Foxglove WebSocket source: paste it into Open connection' },
      'Foxglove ', el('input', { type: 'text', readonly: true, value: wsUrl, size: Math.min(60, wsUrl.length),
        'data-testid': 'run-foxglove', 'aria-label': 'the live run as a Foxglove WebSocket URL' }));
    const created = run.timings?.created_at ?? run.created_at;
    const parts = [
      el('div', { class: 'run-head' },
        el('h2', { class: 'run-title' }, runLabel(run)),
        el('div', { class: 'run-sub' },
          el('span', { class: `st st-${run.status}` }, statusText(run)),
          el('span', { class: 'st st-paused', hidden: !(run.status === 'running' && run.paused) }, 'paused'),
          el('span', {}, `${run.scenario || 'custom'} · ${run.controller}`),
          run.owner ? el('span', { class: 'run-owner', 'data-testid': 'run-owner' }, `by ${run.owner.name}`) : null,
          created ? el('time', { datetime: fmtIso(created), title: fmtIso(created) }, fmtTime(created)) : null,
          el('span', { class: 'mono run-id', title: 'run id' }, id)),
        el('p', { class: 'run-progress' }, 't = ', el('span', { class: 'sim-time mono' }, fmtSeconds(run.sim_time)),
          ` s of ${fmt(run.config?.duration, 4, { trim: true })} s simulated`,
          m && typeof m.wall_time_s === 'number' ? ` in ${fmtUnit(m.wall_time_s, 's')} of wall time` : ''),
        run.error ? el('p', { class: 'err' }, run.error) : null),
      el('div', { class: 'actions' }, csv, mcap, foxglove, cancel, del),
    ];
    if (m) {
      parts.push(metricCards(m));
      parts.push(el('h3', {}, 'metrics'), metricsTables(m));
    } else {
      parts.push(el('p', { class: 'hint' }, finished ? 'no metrics for this run' : 'metrics appear when the run ends'));
    }
    parts.push(this.#eventsSection(run.events));
    parts.push(el('details', { class: 'config', open: wasOpen }, el('summary', {}, 'config (JSON)'),
      el('pre', { 'data-testid': 'run-config' }, JSON.stringify(run.config, null, 2))));
    d.replaceChildren(...parts);
  }

  #eventsSection(events) {
    const evs = events ?? [];
    return el('section', { class: 'events-section', 'data-count': String(evs.length) },
      el('h3', {}, `events (${evs.length})`),
      evs.length ? eventsTable(evs) : el('p', { class: 'hint' }, 'no events: no commands, faults or variations'));
  }
}
