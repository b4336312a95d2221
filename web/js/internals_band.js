// The type-reduced intervals over time: for F̂ and for ĝ, the band [y_l, y_r] around the crisp
// value ½(y_l + y_r), from the snapshots seen (live: every internals message; replay: every time
// the playhead stopped at), with the step shown marked. Under the charts, the interval of the step
// shown as numbers with its switch points; the one of F̂ is data-testid tr-interval (data-yl,
// data-yr, data-t: the server's numbers), the one of ĝ tr-interval-g.
import uPlot from 'uplot';
import { axesFor, rangeAtLeast } from './plots.js';
import { short } from './internals_math.js';

const kMaxPoints = 4000;
const str = (v) => (v === null || v === undefined ? '' : String(v));
const kColors = { F: '#2b6cb0', g: '#2f855a' };

export class BandCharts {
  constructor(parent) {
    this.points = [];   // {t, F: {yl, yr, value}, g: {...}} in time order
    this.t = NaN;
    this.dirty = false;
    this.root = document.createElement('div');
    this.root.className = 'in-bands';
    this.charts = ['F', 'g'].map((w) => {
      const fig = document.createElement('figure');
      fig.className = 'in-band';
      const cap = document.createElement('figcaption');
      cap.textContent = w === 'F' ? 'F̂: band [y_l, y_r] around ½(y_l + y_r)' : 'ĝ: band [y_l, y_r] around ½(y_l + y_r)';
      const box = document.createElement('div');
      box.className = 'in-band-plot';
      box.setAttribute('role', 'img');
      box.setAttribute('aria-label', `the type-reduced interval of ${w === 'F' ? 'F̂' : 'ĝ'} over time`);
      const line = document.createElement('p');
      line.className = 'in-tr mono';
      line.setAttribute('data-testid', w === 'F' ? 'tr-interval' : 'tr-interval-g');
      line.dataset.yl = '';
      line.dataset.yr = '';
      line.dataset.t = '';
      line.setAttribute('aria-live', 'off');
      fig.append(cap, box, line);
      this.root.append(fig);
      return { w, fig, box, line, u: null };
    });
    parent.append(this.root);
  }

  /** Forgets the points (another run or axis). */
  clear() {
    this.points = [];
    this.t = NaN;
    this.dirty = true;
    for (const c of this.charts) {
      c.line.textContent = '';
      c.line.dataset.yl = c.line.dataset.yr = c.line.dataset.t = '';
    }
  }

  /** Adds a snapshot's intervals to the charts (kept in time order). */
  add(snap) {
    const tr = snap.type_reduced;
    if (!tr || !Number.isFinite(snap.t)) return;
    const p = { t: snap.t, F: tr.F ?? {}, g: tr.g ?? {} };
    const pts = this.points;
    if (!pts.length || pts.at(-1).t < p.t) pts.push(p);
    else {
      let i = pts.findIndex((q) => q.t >= p.t);
      if (pts[i].t === p.t) pts[i] = p; else pts.splice(i, 0, p);
    }
    if (pts.length > kMaxPoints) pts.splice(0, pts.length - kMaxPoints);
    this.dirty = true;
  }

  /** Shows the numbers of the step shown (and marks it on the charts). */
  show(snap) {
    const tr = snap.type_reduced;
    if (!tr) return;
    this.t = snap.t;
    this.dirty = true;
    for (const c of this.charts) {
      const x = tr[c.w] ?? {};
      c.line.dataset.yl = str(x.yl);
      c.line.dataset.yr = str(x.yr);
      c.line.dataset.kl = str(x.kl);
      c.line.dataset.kr = str(x.kr);
      c.line.dataset.value = str(x.value);
      c.line.dataset.t = str(snap.t);
      const sym = c.w === 'F' ? 'F̂' : 'ĝ';
      c.line.textContent = `${sym} = ${short(x.value, 6)} ∈ [y_l, y_r] = [${short(x.yl, 6)}, ${short(x.yr, 6)}] · switch points k_l = ${x.kl ?? '–'}, k_r = ${x.kr ?? '–'} of 49`;
    }
  }

  /** Redraws when something changed (called from the page's animation frame). */
  frame() {
    if (!this.dirty) return;
    this.dirty = false;
    for (const c of this.charts) {
      const data = [
        this.points.map((p) => p.t),
        this.points.map((p) => p[c.w].value ?? null),
        this.points.map((p) => p[c.w].yl ?? null),
        this.points.map((p) => p[c.w].yr ?? null),
      ];
      if (!c.u) {
        if (!c.box.clientWidth) { this.dirty = true; continue; }
        c.u = this.#make(c, data);
      } else {
        c.u.setData(data);
      }
    }
  }

  resize() {
    for (const c of this.charts) {
      if (!c.u) continue;
      const w = Math.max(160, c.box.clientWidth), h = Math.max(80, c.box.clientHeight);
      if (w !== c.u.width || h !== c.u.height) c.u.setSize({ width: w, height: h });
    }
  }

  destroy() {
    for (const c of this.charts) { c.u?.destroy(); c.u = null; }
  }

  #make(c, data) {
    const col = kColors[c.w];
    const axes = axesFor(c.w === 'F' ? 'F̂' : 'ĝ', 11);
    const opts = {
      width: Math.max(160, c.box.clientWidth),
      height: Math.max(80, c.box.clientHeight),
      legend: { show: false },
      cursor: { drag: { x: false, y: false, setScale: false }, points: { show: false } },
      scales: { x: { time: false }, y: { range: rangeAtLeast(1e-6) } },
      axes,
      series: [
        {},
        { label: 'crisp', stroke: col, width: 1.5, points: { show: false } },
        { label: 'y_l', stroke: col, width: 0.75, dash: [3, 3], points: { show: false } },
        { label: 'y_r', stroke: col, width: 0.75, dash: [3, 3], points: { show: false } },
      ],
      bands: [{ series: [3, 2], fill: `${col}33` }],
      hooks: {
        draw: [(u) => {
          if (!Number.isFinite(this.t)) return;
          const x = u.valToPos(this.t, 'x', true);
          const { top, height, left, width } = u.bbox;
          if (!(x >= left && x <= left + width)) return;
          u.ctx.save();
          u.ctx.strokeStyle = '#dd6b20';
          u.ctx.lineWidth = 2 * devicePixelRatio;
          u.ctx.beginPath();
          u.ctx.moveTo(x, top);
          u.ctx.lineTo(x, top + height);
          u.ctx.stroke();
          u.ctx.restore();
        }],
      },
    };
    return new uPlot(opts, data, c.box);
  }
}
