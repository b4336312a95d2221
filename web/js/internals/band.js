// The type-reduced intervals over time: for F̂ and for ĝ, the band [y_l, y_r] around the crisp
// value, both from the telemetry (Fhat_<axis>, Fhat_yl_<axis>, Fhat_yr_<axis>, ...: every row, the
// whole run in a replay) and from the snapshots seen (live: every internals message; replay: every
// step the playhead stopped at), with the step shown marked. A run recorded before the interval
// columns existed has its band from the snapshots alone (dots where they are sparse). Under the charts, the interval of the step
// shown as numbers with its switch points; the one of F̂ is data-testid tr-interval (data-yl,
// data-yr, data-t: the server's numbers), the one of ĝ tr-interval-g.
import uPlot from 'uplot';
import { axesFor, rangeAtLeast } from '../core/axes.js';
import { short } from './math.js';

const kMaxPoints = 4000;
const kMaxRows = 600;   // telemetry rows drawn for the crisp value (the charts are a few hundred px wide)
const kJoin = 1.5;      // [s] snapshots closer than this are joined into one band
const str = (v) => (v === null || v === undefined ? '' : String(v));
const kColors = { F: '#2b6cb0', g: '#2f855a' };

export class BandCharts {
  constructor(parent) {
    this.points = [];   // {t, F: {yl, yr, value}, g: {...}} in time order
    this.t = NaN;
    this.trace = null;
    this.axis = '';
    this.real = { F: [], g: [] };
    this.drawMs = 0;
    this.drawT0 = 0;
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
      return { w, fig, cap, box, line, u: null };
    });
    parent.append(this.root);
  }

  /** The telemetry of the run shown and the axis (for the crisp values). */
  setTrace(trace, axis) {
    this.trace = trace;
    this.axis = axis;
    // In the controller's units, as the laws beside them (an angle's F̂ in rad/s², not degrees: the
    // laws' ½(y_l + y_r) must read the same numbers).
    const ang = ['phi', 'theta', 'psi'].includes(axis);
    const unit = { F: ang ? 'rad/s², as the laws' : 'm/s²', g: ang ? '1/(kg m²)' : axis === 'z' ? '1/kg' : 'm/s² per unit tilt' };
    for (const c of this.charts) {
      c.cap.textContent = `${c.w === 'F' ? 'F̂' : 'ĝ'} [${unit[c.w]}]: band [y_l, y_r] around ½(y_l + y_r)`;
    }
    this.dirty = true;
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
      c.line.textContent = `${sym} = ${short(x.value, 6)} ∈ [y_l, y_r] = [${short(x.yl, 6)}, ${short(x.yr, 6)}] · switch points k_l = ${x.kl ?? '–'}, k_r = ${x.kr ?? '–'} of the 49 rules`;
    }
  }

  /** The time the charts spent drawing since the last call [ms]. */
  takeDrawMs() {
    const ms = this.drawMs;
    this.drawMs = 0;
    return ms;
  }

  /** Redraws when something changed (called from the page's animation frame); true if it did. */
  frame() {
    if (!this.dirty) return false;
    this.dirty = false;
    for (const c of this.charts) {
      const data = this.#data(c.w);
      if (!c.u) {
        if (!c.box.clientWidth) { this.dirty = true; continue; }
        c.u = this.#make(c, data);
      } else {
        c.u.setData(data);
      }
    }
    return true;
  }

  // The union of the telemetry's (sampled) times and the snapshots' times, each series null where
  // it has no value (uPlot wants one x for all series; spanGaps joins them).
  #data(w) {
    const tr = this.trace;
    const col = `${w === 'F' ? 'Fhat' : 'ghat'}_${this.axis}`;
    const n = tr?.length ?? 0;
    const tt = n && tr.has(col) ? tr.sample('t', n, kMaxRows) : new Float64Array(0);
    const tv = n && tr.has(col) ? tr.sample(col, n, kMaxRows) : new Float64Array(0);
    const bands = n && tr.has(`${col.slice(0, 4)}_yl_${this.axis}`);
    const tl = bands ? tr.sample(`${col.slice(0, 4)}_yl_${this.axis}`, n, kMaxRows) : null;
    const tu = bands ? tr.sample(`${col.slice(0, 4)}_yr_${this.axis}`, n, kMaxRows) : null;
    const fin = (v) => (Number.isFinite(v) ? v : null);
    const pts = this.points;
    const x = [], crisp = [], yl = [], yr = [];
    const real = this.real[w] = [];  // the indices of the lone snapshots (drawn as dots)
    let i = 0, j = 0;
    while (i < tt.length || j < pts.length) {
      const a = i < tt.length ? tt[i] : Infinity, b = j < pts.length ? pts[j].t : Infinity;
      const t = Math.min(a, b);
      x.push(t);
      const row = a === t ? i : -1;
      if (row >= 0) { crisp.push(fin(tv[i])); i++; } else crisp.push(null);
      if (b === t) {
        // A dot for a snapshot with no neighbour near enough to join it into a band.
        const near = (k) => k >= 0 && k < pts.length && Math.abs(pts[k].t - b) <= kJoin;
        if (!bands && !near(j - 1) && !near(j + 1)) real.push(x.length - 1);
        const q = pts[j][w];
        yl.push(q.yl ?? null); yr.push(q.yr ?? null);
        if (!tt.length) crisp[crisp.length - 1] = q.value ?? null;
        j++;
      } else if (row >= 0 && bands) { yl.push(fin(tl[row])); yr.push(fin(tu[row])); } else { yl.push(null); yr.push(null); }
    }
    // Between two snapshots at most kJoin apart the band is joined (interpolated at the rows in
    // between); farther apart (a replay's scattered stops) each stands alone as a dot.
    let last = -1;
    for (let k = 0; k < x.length; k++) {
      if (yl[k] === null && yr[k] === null) continue;
      if (last >= 0 && k - last > 1 && x[k] - x[last] <= kJoin) {
        for (let m = last + 1; m < k; m++) {
          const f = (x[m] - x[last]) / (x[k] - x[last]);
          yl[m] = yl[last] + f * (yl[k] - yl[last]);
          yr[m] = yr[last] + f * (yr[k] - yr[last]);
        }
      }
      last = k;
    }
    return [x, crisp, yl, yr];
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
    // Fixed axis sizes: measuring the tick labels on every redraw (10 a second) costs more than the
    // rest of the panel.
    const axes = axesFor(c.w === 'F' ? 'F̂' : 'ĝ', 11);
    axes[1].size = 62;
    const dots = () => this.real[c.w];
    const opts = {
      width: Math.max(160, c.box.clientWidth),
      height: Math.max(80, c.box.clientHeight),
      legend: { show: false },
      cursor: { drag: { x: false, y: false, setScale: false }, points: { show: false } },
      // At least a 1 % span about a steady value (ĝ = 9.81), 1e-4 about 0: the ticks then need
      // few decimals ("9.8", not "9.810000", which the fixed axis width cuts).
      scales: { x: { time: false }, y: { range: (u, min, max) => rangeAtLeast(Math.max(1e-4, 0.01 * Math.max(Math.abs(min), Math.abs(max))))(u, min, max) } },
      axes,
      series: [
        {},
        { label: 'crisp', stroke: col, width: 1.5, points: { show: false }, spanGaps: true },
        { label: 'y_l', stroke: col, width: 0.75, dash: [3, 3], points: { show: false, size: 5, fill: col, filter: dots } },
        { label: 'y_r', stroke: col, width: 0.75, dash: [3, 3], points: { show: false, size: 5, fill: col, filter: dots } },
      ],
      bands: [{ series: [3, 2], fill: `${col}33` }],
      hooks: {
        drawClear: [() => { this.drawT0 = performance.now(); }],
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
        }, () => { if (this.drawT0) this.drawMs += performance.now() - this.drawT0; this.drawT0 = 0; }],
      },
    };
    return new uPlot(opts, data, c.box);
  }
}
