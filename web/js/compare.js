// Comparison of two or more runs: their tracking errors (x, y, z, ψ) and thrusts overlaid on a
// common time grid, and their metrics side by side (GET /api/compare?ids=a,b,...).
import uPlot from 'uplot';
import { api } from './api.js';
import { el, fmt } from './format.js';
import { plotWidth, rangeAtLeast } from './plots.js';
import { Trace, wrapAngle } from './telemetry.js';

const kRunColors = ['#3182ce', '#e53e3e', '#38a169', '#805ad5', '#dd6b20', '#319795', '#d53f8c', '#718096'];
const kGrid = 1500;       // points of the common time grid
const kMaxRows = 3000;    // rows fetched per run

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

export class Compare {
  constructor(root, report) {
    this.root = root;
    this.report = report;
    this.charts = [];
  }

  async show(ids) {
    this.destroy();
    this.root.hidden = false;
    this.root.dataset.runs = '';
    this.root.replaceChildren(el('h2', {}, `comparing ${ids.length} runs…`));
    let cmp, traces;
    try {
      cmp = await api.compare(ids);
      traces = await Promise.all(ids.map(async (id) => {
        const run = await api.run(id);
        const every = Math.max(1, Math.ceil((run.telemetry_rows ?? 0) / kMaxRows));
        const tel = await api.telemetry(id, { every });
        const tr = new Trace(tel.columns, tel.rows.length);
        tr.append(tel.rows);
        return { id, run, tr };
      }));
    } catch (e) {
      this.root.replaceChildren(el('h2', {}, 'compare'), el('p', { class: 'err' }, e.message));
      this.report(`compare: ${e.message}`, 'bad');
      return;
    }
    const label = (r, i) => `${i + 1}: ${r.run.scenario || 'custom'} · ${r.run.controller} (${r.id.slice(-6)})`;
    const tmax = Math.max(...traces.map((r) => r.tr.lastTime));
    const grid = Array.from({ length: kGrid }, (_, i) => (tmax * i) / (kGrid - 1));

    const series = (fn) => traces.map((r) => resample(r.tr.column('t'), fn(r.tr), grid));
    const err = (a) => (tr) => {
      const m = tr.column(a), d = tr.column(`${a}_d`);
      const out = new Float64Array(tr.length);
      for (let i = 0; i < tr.length; i++) out[i] = a === 'psi' ? wrapAngle(m[i] - d[i]) : m[i] - d[i];
      return out;
    };
    const thrust = (which) => (tr) => {
      if (which > 0) return tr.column(`F${which}`);
      const out = new Float64Array(tr.length);
      for (let j = 1; j <= 8; j++) { const f = tr.column(`F${j}`); for (let i = 0; i < tr.length; i++) out[i] += f[i]; }
      return out;
    };

    const head = el('div', { class: 'compare-head' }, el('h2', {}, `compare ${ids.length} runs`),
      el('button', { type: 'button', onclick: () => this.close() }, 'close'));
    const plots = el('div', { class: 'compare-plots' });
    const thrustSel = el('select', { 'data-testid': 'compare-thrust', 'aria-label': 'thrust shown' },
      el('option', { value: '0' }, 'Σ F (total thrust)'),
      Array.from({ length: 8 }, (_, j) => el('option', { value: String(j + 1) }, `F${j + 1}`)));
    this.root.replaceChildren(head, el('div', { class: 'actions' }, 'thrust: ', thrustSel), plots, this.#table(cmp, traces, label));
    this.root.dataset.runs = ids.join(',');

    const mk = (title, data) => {
      const div = el('div', { class: 'plot', 'data-plot': title });
      plots.appendChild(div);
      const u = new uPlot({
        title, width: plotWidth(div), height: 190,
        cursor: { sync: { key: 'octosim-compare' } },
        scales: { x: { time: false }, y: { range: rangeAtLeast(1e-3) } },
        axes: [{ label: 't [s]', labelSize: 16, size: 30 }, { size: 55 }],
        series: [{ label: 't' }, ...traces.map((r, i) => ({ label: label(r, i), stroke: kRunColors[i % kRunColors.length], width: 1.5,
          points: { show: false }, value: (u, v) => (v == null ? '–' : v.toFixed(4)) }))],
      }, [grid, ...data], div);
      this.charts.push({ u, div });
      return u;
    };
    for (const [a, name] of [['x', 'x − x_d [m]'], ['y', 'y − y_d [m]'], ['z', 'z − z_d [m]'], ['psi', 'ψ − ψ_d [rad]']])
      mk(`tracking error ${name}`, series(err(a)));
    const tu = mk('thrust [N]', series(thrust(0)));
    thrustSel.addEventListener('change', () => tu.setData([grid, ...series(thrust(Number(thrustSel.value)))]));
    this.report(`comparing ${ids.join(', ')}`);
  }

  #table(cmp, traces, label) {
    const ids = cmp.ids;
    const lower = (k) => /^(rmse|iae|ise|itae|max_abs_error|settling_time|overshoot)\//.test(k) ||
      ['chattering', 'saturation_fraction', 'effort', 'energy', 'max_tilt'].includes(k);
    const rows = Object.entries(cmp.metrics).map(([k, vals]) => {
      const finite = vals.map((v) => (typeof v === 'number' && Number.isFinite(v) ? Math.abs(v) : Infinity));
      const best = lower(k) && finite.some((v) => v < Infinity) ? finite.indexOf(Math.min(...finite)) : -1;
      return el('tr', {}, el('td', {}, k), vals.map((v, i) => el('td', { class: `num${i === best && ids.length > 1 ? ' best' : ''}` }, fmt(v, 4))));
    });
    const head = el('tr', {}, el('th', {}, 'metric'), traces.map((r, i) =>
      el('th', { 'data-run': r.id, style: `color:${kRunColors[i % kRunColors.length]}` }, label(r, i))));
    return el('table', { 'data-testid': 'compare-table' }, el('thead', {}, head), el('tbody', {}, rows));
  }

  resize() { for (const c of this.charts) c.u.setSize({ width: plotWidth(c.div), height: 190 }); }

  close() {
    this.destroy();
    this.root.hidden = true;
    this.root.dataset.runs = '';
    this.root.replaceChildren();
  }

  destroy() {
    for (const c of this.charts) c.u.destroy();
    this.charts = [];
  }
}
