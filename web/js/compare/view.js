// Comparison of two or more runs (a full-width view of the main area): which runs, a warning when
// they did not go through the same disturbances, faults, variations or commands, their tracking
// errors (x, y, z, ψ) and thrusts overlaid on a common time grid, their metrics side by side with
// units (GET /api/compare?ids=a,b,...), and what differs between them: the config fields (as JSON
// Pointer paths) whose values differ, and each run's events side by side. For adaptive runs, the
// type-reduced intervals of F̂ and ĝ of one axis overlaid (bands.js).
import uPlot from 'uplot';
import { api } from '../core/api.js';
import { fitAxisSize, rangeAtLeast, tickValues } from '../core/axes.js';
import { el, fmt, fmtIso, fmtMetric, fmtTime, fmtUnit, kDegPerRad, kMetricAxes, kMinus, kPerAxis, kScalars, shortId } from '../core/format.js';
import { Trace, wrapAngle } from '../core/telemetry.js';
import { eventsTable, kPhysicalKinds, kindName } from '../runs/events.js';
import { ownOrInner, runLabel } from '../runs/list.js';
import { bandSection } from './bands.js';
import { fieldInfo, fieldLabel, fieldShownValue, fieldUnitShown, labelsReady, metricLabel, metricMeaning, metricUnitShown } from '../runs/labels.js';
import { numbersSummary } from './summary.js';

const kRunColors = ['#3182ce', '#e53e3e', '#38a169', '#805ad5', '#dd6b20', '#319795', '#d53f8c', '#718096'];
const kGrid = 1500;       // points of the common time grid
const kMaxRows = 3000;    // rows fetched per run
const kPlotHeight = 200;
const kFont = '11px system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif';
// Lower is better for these (the best run's value is marked).
const kLowerBetter = /^(rmse|iae|ise|itae|max_abs_error|settling_time|overshoot)\/|^(chattering|chattering_commanded|chattering_applied|thrust_rms_from_hover|saturation_fraction|effort|energy|max_tilt)$/;

/** Linear interpolation of (t, v) at the grid; null past the run's end. */
function resample(t, v, grid) {
  const out = new Array(grid.length);
  let k = 0;
  const n = t.length;
  for (let i = 0; i < grid.length; i++) {
    const g = grid[i];
    if (n === 0 || g > t[n - 1] + 1e-9) { out[i] = null; continue; }
    while (k < n - 2 && t[k + 1] <= g) k++;
    const t0 = t[k], t1 = t[Math.min(k + 1, n - 1)];
    const w = t1 > t0 ? Math.max(0, Math.min(1, (g - t0) / (t1 - t0))) : 0;
    out[i] = v[k] + w * (v[Math.min(k + 1, n - 1)] - v[k]);
  }
  return out;
}

/** Small marks at the top of the plot, in each run's colour, where that run had an event. */
function eventMarks(runs) {
  return {
    hooks: {
      draw: [(u) => {
        const { ctx } = u;
        const { left, top, width, height } = u.bbox;
        const dpr = u.axes[0].font[1] / u.axes[0].font[2];
        ctx.save();
        runs.forEach((r, i) => {
          ctx.strokeStyle = r.color;
          ctx.fillStyle = r.color;
          ctx.globalAlpha = 0.55;
          ctx.lineWidth = Math.max(1, dpr);
          ctx.setLineDash([3 * dpr, 3 * dpr]);
          for (const e of r.events) {
            if (!kPhysicalKinds.includes(e.kind)) continue;
            const x = u.valToPos(e.t, 'x', true);
            if (!(x >= left && x <= left + width)) continue;
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, top + height);
            ctx.stroke();
            const y = top + i * 6 * dpr;
            ctx.beginPath();
            ctx.moveTo(x - 4 * dpr, y);
            ctx.lineTo(x + 4 * dpr, y);
            ctx.lineTo(x, y + 6 * dpr);
            ctx.closePath();
            ctx.globalAlpha = 1;
            ctx.fill();
            ctx.globalAlpha = 0.55;
          }
        });
        ctx.restore();
      }],
    },
  };
}

/**
 * A config as JSON Pointer paths to its leaves: {"plant": {"mass": 1.6}} → "/plant/mass" = 1.6;
 * lists of objects by index ("/faults/0/rotor"), lists of plain values as one leaf
 * ("/disturbances/gusts/0/accel" = [2, 0, 0]); empty lists and objects have no leaves.
 */
export function flatten(v, path = '', out = new Map()) {
  if (Array.isArray(v)) {
    if (v.length === 0) return out;
    if (v.every((x) => x === null || typeof x !== 'object')) { out.set(path, v); return out; }
    v.forEach((x, i) => flatten(x, `${path}/${i}`, out));
  } else if (v && typeof v === 'object') {
    for (const k of Object.keys(v)) flatten(v[k], `${path}/${k.replace(/~/g, '~0').replace(/\//g, '~1')}`, out);
  } else {
    out.set(path, v);
  }
  return out;
}

/** The config fields whose values differ between the configs: [{path, values: [v | undefined, ...]}]. */
export function configDiff(configs) {
  const flat = configs.map((c) => flatten(c ?? {}));
  const paths = [];
  const seen = new Set();
  for (const f of flat) for (const p of f.keys()) if (!seen.has(p)) { seen.add(p); paths.push(p); }
  return paths
    .filter((p) => p !== '/name')  // the runs' names head the columns already
    .map((p) => ({ path: p, values: flat.map((f) => f.get(p)) }))
    .filter((d) => new Set(d.values.map((v) => (v === undefined ? '\u0000absent' : JSON.stringify(v)))).size > 1);
}

/** A setup field as the comparison's warning names it: a section for the reference, the initial state, the sensors. */
function setupName(pointer) {
  const top = pointer.split('/')[1];
  if (top === 'reference') return 'the reference (its setpoints and steps)';
  if (top === 'initial_state') return 'the initial state';
  if (top === 'sensors') return 'the sensors';
  if (top === 'duration') return 'the duration';
  return fieldLabel(pointer);
}

// A field's value in its shown unit (an angle in degrees, 6 digits: 0.5236 rad reads 30, not 29.999999999999996).
const shownField = (path, v, config) => {
  if (Array.isArray(v)) return v.every((x) => typeof x !== 'number') ? v : `[${v.map((x, i) => showValue(shownField(`${path}/${i}`, x, config))).join(', ')}]`;
  return typeof v === 'number' && fieldShownValue(path, v, config) !== v ? fmt(fieldShownValue(path, v, config), 6, { trim: true }) : v;
};
const showValue = (v) => (v === undefined ? '—' : typeof v === 'string' ? v : JSON.stringify(v).replace(/,/g, ', '));

/** "2 gusts (at 3.08 s and 5.13 s), a rotor fault at 5.17 s" or "none", from a run's events. */
export function describeEvents(events) {
  const byKind = new Map();
  for (const e of events) if (kPhysicalKinds.includes(e.kind)) {
    if (!byKind.has(e.kind)) byKind.set(e.kind, []);
    byKind.get(e.kind).push(e.t);
  }
  if (!byKind.size) return 'none';
  const at = (t) => fmtUnit(t, 's');
  return [...byKind].map(([k, ts]) => (ts.length === 1 ? `a ${kindName(k)} at ${at(ts[0])}`
    : `${ts.length} ${kindName(k, ts.length)} (at ${ts.slice(0, -1).map(at).join(', ')} and ${at(ts.at(-1))})`)).join(', ');
}

/** What disturbs a run by its config: "wind paper, torque paper, 1 scheduled gust (at 10.0 s)". */
export function describeDisturbances(cfg) {
  const d = cfg?.disturbances ?? {};
  const parts = [];
  if (d.wind && d.wind !== 'none') parts.push(`wind ${d.wind}`);
  if (d.torque && d.torque !== 'none') parts.push(`torque ${d.torque}`);
  const g = d.gusts ?? [];
  if (g.length) parts.push(`${g.length} scheduled ${g.length === 1 ? 'gust' : 'gusts'} (at ${g.map((x) => fmtUnit(x.t, 's')).join(', ')})`);
  return parts.length ? parts.join(', ') : 'no disturbances';
}

const eventSignature = (events) => events.filter((e) => kPhysicalKinds.includes(e.kind))
  .map((e) => `${e.kind}@${Math.round(e.t * 1000)}:${e.detail ?? ''}`).join('|');

export class Compare {
  /**
   * @param {HTMLElement} root the view the comparison is built in (full width of the main area)
   * @param {(text, level) => void} report
   */
  constructor(root, report) {
    this.root = root;
    this.report = report ?? (() => {});
    this.view = ownOrInner(root, 'compare-result', 'compare-result', 'section');
    this.view.classList.add('compare-view');
    this.view.dataset.runs = '';
    this.charts = [];
    this.ids = [];
    this.seq = 0;
    this.frame = 0;
    if (typeof ResizeObserver === 'function') {
      this.observer = new ResizeObserver(() => {
        cancelAnimationFrame(this.frame);
        this.frame = requestAnimationFrame(() => this.resize());
      });
      this.observer.observe(root);
    }
    this.#placeholder();
  }

  #placeholder() {
    this.view.replaceChildren(el('p', { class: 'hint compare-empty' },
      'Tick two or more finished runs in the list and press "Compare selected".'));
  }

  async show(ids) {
    const seq = ++this.seq;
    this.destroy();
    this.ids = ids.slice();
    this.view.hidden = false;
    this.view.dataset.runs = '';
    this.view.setAttribute('aria-busy', 'true');
    this.view.replaceChildren(el('h2', {}, `comparing ${ids.length} runs…`));
    let cmp, runs;
    try {
      [cmp, runs] = await Promise.all([api.compare(ids).then(async (c) => { await labelsReady; return c; }), Promise.all(ids.map(async (id, i) => {
        const run = await api.run(id);
        const every = Math.max(1, Math.ceil((run.telemetry_rows ?? 0) / kMaxRows));
        const tel = await api.telemetry(id, { every });
        const tr = new Trace(tel.columns, tel.rows.length);
        tr.append(tel.rows);
        return { id, i, run, tr, color: kRunColors[i % kRunColors.length], events: run.events ?? [] };
      }))]);
    } catch (e) {
      if (seq !== this.seq) return;
      this.view.removeAttribute('aria-busy');
      this.view.replaceChildren(el('h2', {}, 'compare'), el('p', { class: 'err' }, e.message));
      this.report(`compare: ${e.message}`, 'bad');
      return;
    }
    if (seq !== this.seq) return;
    for (const r of runs) {
      r.short = `${r.i + 1} · ${runLabel(r.run)}`;
      r.label = `${r.short} · ${r.run.controller}`;
    }

    const head = el('div', { class: 'compare-head' }, el('h2', {}, `Compare ${ids.length} runs`),
      el('button', { type: 'button', 'data-testid': 'compare-close', onclick: () => this.close() }, 'close'));
    const plots = el('div', { class: 'compare-plots' });
    const thrustSel = el('select', { 'data-testid': 'compare-thrust', 'aria-label': 'thrust shown' },
      el('option', { value: '0' }, 'Σ F (total thrust)'),
      Array.from({ length: 8 }, (_, j) => el('option', { value: String(j + 1) }, `F${j + 1} (rotor ${j + 1})`)));
    this.view.replaceChildren(
      head,
      this.#legend(runs),
      this.#warnings(runs),
      numbersSummary(cmp, runs),
      el('div', { class: 'actions' }, el('label', {}, 'thrust plotted ', thrustSel)),
      plots,
      el('div', { class: 'compare-lower' },
        el('section', { class: 'compare-diff' }, el('h3', {}, 'what differs'), this.#configDiff(runs), this.#events(runs)),
        el('section', { class: 'compare-metrics' }, el('h3', {}, 'metrics'),
          el('p', { class: 'hint compare-best-legend', 'data-testid': 'compare-best-legend' },
            el('span', { class: 'best-sample' }, 'bold green'), ': the best of these runs (the smallest value, for the metrics where less is better)'),
          el('div', { class: 'scroll-x', tabindex: '0', role: 'region', 'aria-label': 'metrics' }, this.#table(cmp, runs)))));
    this.view.dataset.runs = ids.join(',');
    this.view.removeAttribute('aria-busy');
    this.#plots(plots, runs, thrustSel);
    this.report(`comparing ${ids.join(', ')}`);
  }

  #legend(runs) {
    return el('ol', { class: 'compare-runs' }, runs.map((r) => {
      const created = r.run.timings?.created_at ?? r.run.created_at;
      return el('li', { 'data-run': r.id },
        el('span', { class: 'swatch', style: `background:${r.color}` }),
        el('b', {}, r.short), ` · ${r.run.scenario || 'custom'} · ${r.run.controller}`,
        created ? el('span', { class: 'muted' }, ` · `, el('time', { datetime: fmtIso(created) }, fmtTime(created))) : null,
        el('span', { class: 'muted mono', title: r.id }, ` ${shortId(r.id)}`),
        r.run.status !== 'completed' ? el('span', { class: `st st-${r.run.status}` }, r.run.status) : null);
    }));
  }

  /** Warns when the runs did not go through the same events or disturbance settings. */
  #warnings(runs) {
    const lines = [];
    const sigs = runs.map((r) => eventSignature(r.events));
    if (new Set(sigs).size > 1) {
      // Runs with something first, then the clean ones: "run 2 had …; run 1 none".
      const order = [...runs].sort((a, b) => (describeEvents(a.events) === 'none') - (describeEvents(b.events) === 'none') || a.i - b.i);
      lines.push(`Not a like-for-like comparison: the runs went through different events. ${order.map((r) => {
        const d = describeEvents(r.events);
        return `run ${r.short} had ${d}`;
      }).join('; ')}.`);
    }
    const dist = runs.map((r) => describeDisturbances(r.run.config));
    if (new Set(dist).size > 1) {
      lines.push(`Their disturbance settings differ: ${runs.map((r, k) => `run ${r.short}: ${dist[k]}`).join('; ')}.`);
    }
    const other = configDiff(runs.map((r) => r.run.config))
      .map((d) => d.path)
      .filter((p) => /^\/(plant|reference|initial_state|sensors|duration|dt_plant|dt_control|seed)(\/|$)/.test(p));
    // Named by what a person set: one name for a section's many fields (a reference's steps).
    const names = [...new Set(other.map(setupName))];
    if (names.length) {
      lines.push(`Their setups differ too: ${names.slice(0, 4).join(', ')}${names.length > 4 ? ` and ${names.length - 4} more` : ''} (see "what differs").`);
    }
    if (!lines.length) return el('p', { class: 'compare-same hint', 'data-testid': 'compare-warning', 'data-level': 'ok' },
      'Same events and disturbance settings in every run.');
    return el('div', { class: 'compare-warning', role: 'note', 'data-testid': 'compare-warning', 'data-level': 'warn' },
      lines.map((l) => el('p', {}, '⚠ ', l)));
  }

  #plots(container, runs, thrustSel) {
    const tmax = Math.max(...runs.map((r) => r.tr.lastTime));
    const grid = Array.from({ length: kGrid }, (_, i) => (tmax * i) / (kGrid - 1));
    const series = (fn) => runs.map((r) => resample(r.tr.column('t'), fn(r.tr), grid));
    const err = (a) => (tr) => {
      const m = tr.column(a), d = tr.column(`${a}_d`);
      const out = new Float64Array(tr.length);
      // ψ's in degrees (the API's radians converted here), x, y, z's in mm, as Live and Replay show them.
      for (let i = 0; i < tr.length; i++) out[i] = a === 'psi' ? kDegPerRad * wrapAngle(m[i] - d[i]) : 1000 * (m[i] - d[i]);
      return out;
    };
    const thrust = (which) => (tr) => {
      if (which > 0) return tr.column(`F${which}`);
      const out = new Float64Array(tr.length);
      for (let j = 1; j <= 8; j++) { const f = tr.column(`F${j}`); for (let i = 0; i < tr.length; i++) out[i] += f[i]; }
      return out;
    };
    const marks = eventMarks(runs);
    const mk = (id, title, yLabel, data, range) => {
      const div = el('div', { class: 'plot', 'data-plot': id });
      container.appendChild(div);
      const u = new uPlot({
        title, width: this.#width(div), height: kPlotHeight,
        cursor: { sync: { key: 'octosim-compare' } },
        scales: { x: { time: false }, y: { range } },
        axes: [
          { label: 't [s]', labelSize: 16, size: 30, font: kFont, labelFont: kFont, values: tickValues },
          { label: yLabel, labelSize: 18, labelFont: kFont, font: kFont, size: fitAxisSize, values: tickValues },
        ],
        series: [{ label: 't [s]', value: (_, v) => (v == null ? '–' : fmt(v, 4)) },
          ...runs.map((r) => ({ label: r.label, stroke: r.color, width: 1.5, points: { show: false },
            value: (_, v) => (v == null ? '–' : fmt(v, 3)) }))],
        plugins: [marks],
      }, [grid, ...data], div);
      this.charts.push({ u, div });
      return u;
    };
    for (const [a, sym, unit] of [['x', 'x', 'mm'], ['y', 'y', 'mm'], ['z', 'z', 'mm'], ['psi', 'ψ', '°']]) {
      mk(`error-${a}`, `tracking error ${sym} − ${sym}_d`, `${sym} − ${sym}_d [${unit}]`, series(err(a)), rangeAtLeast(a === 'psi' ? 1e-4 : 1e-3));
    }
    const tu = mk('thrust', 'thrust Σ F', 'Σ F [N]', series(thrust(0)), (u, min, max) => uPlot.rangeNum(Math.min(0, min), max, 0.1, true));
    const band = bandSection(container, {
      runs, grid, resample, font: kFont, height: kPlotHeight, width: (div) => this.#width(div),
      plugins: [marks], sync: 'octosim-compare',
    });
    if (band) this.charts.push(band);
    thrustSel.addEventListener('change', () => {
      const j = Number(thrustSel.value);
      tu.setData([grid, ...series(thrust(j))]);
      const name = j ? `F${j}` : 'Σ F';
      tu.root.querySelector('.u-title').textContent = `thrust ${name}`;
      tu.axes[1].label = `${name} [N]`;
      tu.redraw(false, true);
    });
  }

  #width(div) {
    const w = Math.floor(div.clientWidth) - 8;
    return w > 100 ? w : 600;
  }

  #table(cmp, runs) {
    const ids = cmp.ids ?? runs.map((r) => r.id);
    const all = Object.keys(cmp.metrics ?? {});
    const order = [];
    for (const k of kPerAxis) for (const a of kMetricAxes) if (all.includes(`${k}/${a}`)) order.push(`${k}/${a}`);
    for (const k of kScalars) if (all.includes(k)) order.push(k);
    for (const k of all) if (!order.includes(k)) order.push(k);
    let family = '';
    const rows = order.map((k) => {
      const vals = cmp.metrics[k];
      const fam = k.split('/')[0];
      const first = fam !== family;
      family = fam;
      const finite = vals.map((v) => (typeof v === 'number' && Number.isFinite(v) ? Math.abs(v) : Infinity));
      // The best (smallest |value|) where lower is better; ties are all marked, all-equal rows none.
      const min = Math.min(...finite);
      const marked = kLowerBetter.test(k) && ids.length > 1 && min < Infinity && new Set(finite).size > 1;
      return el('tr', { 'data-metric': k, class: first ? 'family' : null },
        el('th', { scope: 'row', title: `${k}${metricMeaning(k) ? `: ${metricMeaning(k)}` : ''}` }, metricLabel(k)),
        el('td', { class: 'unit' }, metricUnitShown(k) || ''),
        vals.map((v, i) => {
          const best = marked && finite[i] === min;
          return el('td', { class: `num${best ? ' best' : ''}`, 'data-value': v === null || v === undefined ? '' : String(v),
            title: best ? 'best of these runs' : null }, fmtMetric(k, v, 3, { unit: false }));
        }));
    });
    const byId = new Map(runs.map((r) => [r.id, r]));
    const head = el('tr', {}, el('th', { scope: 'col' }, 'metric'), el('th', { scope: 'col', class: 'unit' }, 'unit'),
      ids.map((id) => {
        const r = byId.get(id);
        return el('th', { scope: 'col', class: 'num run-col', 'data-run': id, title: id, style: r ? `--run:${r.color}` : null },
          el('span', { class: 'run-col-name' }, r?.short ?? id), el('span', { class: 'run-col-ctl' }, r?.run.controller ?? ''));
      }));
    return el('table', { class: 'compare-table', 'data-testid': 'compare-table' }, el('thead', {}, head), el('tbody', {}, rows));
  }

  #configDiff(runs) {
    const diff = configDiff(runs.map((r) => r.run.config));
    if (!diff.length) return el('p', { class: 'hint', 'data-testid': 'config-diff' }, 'The configs are the same (but for their names).');
    return el('div', { class: 'scroll-x', tabindex: '0', role: 'region', 'aria-label': 'configuration differences' }, el('table', { class: 'config-diff', 'data-testid': 'config-diff' },
      el('caption', {}, `config fields that differ (${diff.length})`),
      el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'field'),
        runs.map((r) => el('th', { scope: 'col', 'data-col-run': r.id, style: `--run:${r.color}` }, r.short)))),
      el('tbody', {}, diff.map((d) => el('tr', { 'data-path': d.path },
        el('th', { scope: 'row', title: `${d.path}${fieldInfo(d.path)?.meaning ? `: ${fieldInfo(d.path).meaning}` : ''}` },
          fieldLabel(d.path), fieldUnitShown(d.path, runs[0].run.config) ? el('span', { class: 'unit' }, ` [${fieldUnitShown(d.path, runs[0].run.config)}]`) : null,
          // The pointer too, small: what a config file or a sweep names the field by.
          fieldInfo(d.path) ? el('span', { class: 'ptr mono' }, d.path) : null),
        d.values.map((v) => el('td', { class: v === undefined ? 'absent' : null, 'data-value': v === undefined ? null : JSON.stringify(v) },
          showValue(shownField(d.path, v, runs[0].run.config)))))))));
  }

  #events(runs) {
    return el('div', { class: 'compare-events', 'data-testid': 'compare-events', style: `--cols:${runs.length}` },
      runs.map((r) => el('div', { class: 'events-col', 'data-run': r.id },
        el('h4', {}, el('span', { class: 'swatch', style: `background:${r.color}` }), `events of ${r.short}`),
        r.events.length ? eventsTable(r.events) : el('p', { class: 'hint' }, 'none'))));
  }

  /** Fits the charts to the view's width (also called by a ResizeObserver on root). */
  resize() {
    for (const c of this.charts) {
      const w = Math.floor(c.div.clientWidth) - 8;
      if (w > 100 && Math.abs(w - c.u.width) > 1) c.u.setSize({ width: w, height: kPlotHeight });
    }
  }

  /** Ends the comparison: the view is emptied and a bubbling "compare-close" event tells the page. */
  close() {
    this.seq++;
    this.destroy();
    this.ids = [];
    this.view.dataset.runs = '';
    this.#placeholder();
    this.root.dispatchEvent(new CustomEvent('compare-close', { bubbles: true }));
  }

  destroy() {
    for (const c of this.charts) c.u.destroy();
    this.charts = [];
  }
}
