// uPlot time plots of a trace, one chart per panel: x, y, z against their references, the
// tracking errors, ψ, φ and θ against theirs, the eight thrusts with the saturation limit, the
// adaptive estimates ĝ, F̂ when the controller has them, and the estimation error when the run
// has an estimator. Like PlotJuggler and Foxglove: the whole trace is always drawn; one playhead
// (a vertical line) is shared by every chart and the 3D view, and clicking or dragging on a chart
// moves it. The y-axis margin is sized to its widest tick label, every axis has its unit, angles
// are in degrees (the API's radians converted here), and events are small marks along the top
// edge with a tooltip (the events panel lists them and filters the kinds drawn). Columnar data
// straight from the Trace; the caller decides when to redraw (paced, decoupled from arrival).
import uPlot from 'uplot';
import { axesFor, rangeAtLeast } from '../core/axes.js';
import { degreesInText, fmt, kDegPerRad, kMinus } from '../core/format.js';
import { kAxisColors, kAxisSymbols, kRotorColors, kSaturatedColor } from '../core/palette.js';
import { wrapAngle } from '../core/telemetry.js';
import { justAfter } from './events.js';
import { eventMarks, markAt } from './marks.js';

const kMaxPlotted = 20000;  // points per series a chart draws
const kAxes = ['x', 'y', 'z', 'phi', 'theta', 'psi'];
const kSym = kAxisSymbols;
const kAngles = new Set(['phi', 'theta', 'psi']);

/** A colour at some opacity ("#e53e3e", 0.35 → "rgba(229, 62, 62, 0.35)"). */
export function fade(hex, alpha) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${n >> 16}, ${(n >> 8) & 255}, ${n & 255}, ${alpha})`;
}

/**
 * Chart definitions (panel id, title, y unit, series); a chart whose columns are all missing is
 * left out. A series is its column, less another (minus; angles wrapped), or mul·√column (sqrt),
 * times k (the unit shown: 1000 for mm, 180/π for degrees); scale 'y2' puts it on the right axis.
 * A reference is drawn wide and pale under its signal (2 px, full colour), so the two are told
 * apart by weight and contrast from the back of a room, and the reference still shows where the
 * signal leaves it (a gust).
 */
export function chartSpecs() {
  const pair = (a) => {
    const k = kAngles.has(a) ? kDegPerRad : 1;
    return [
      { col: `${a}_d`, k, label: `${kSym[a]}_d`, stroke: fade(kAxisColors[a], 0.38), width: 6 },
      { col: a, k, label: kSym[a], stroke: kAxisColors[a], width: 2 },
    ];
  };
  const error = (a) => ({ col: a, minus: `${a}_d`, wrap: a === 'psi', k: a === 'psi' ? kDegPerRad : 1000,
    scale: a === 'psi' ? 'y2' : 'y', label: `e_${kSym[a]}`, stroke: kAxisColors[a], width: 2.5 });
  const refs = ' (pale: reference)';
  return [
    { id: 'plot-position', title: `Position x, y, z${refs}`, unit: 'm', series: [...pair('x'), ...pair('y'), ...pair('z')],
      hint: 'x, y, z against their references' },
    // The lesson's central quantity: e = y − y_d (docs/model.md §7), in mm; ψ's in degrees on the right.
    { id: 'plot-error', title: 'Tracking error (actual − reference)', unit: 'mm', unit2: '°', unit2Of: 'ψ', symmetric: true, sig: 3,
      minSpan: 0.01, minSpan2: 0.01,
      series: ['x', 'y', 'z', 'psi'].map(error), hint: 'the tracking errors e_x, e_y, e_z [mm] and e_ψ [°]' },
    { id: 'plot-attitude', title: `Roll φ, pitch θ${refs}`, unit: '°', minSpan: 0.5, series: [...pair('phi'), ...pair('theta')],
      hint: 'roll and pitch against their references' },
    { id: 'plot-yaw', title: `Yaw ψ${refs}`, unit: '°', minSpan: 0.5, series: pair('psi'), hint: 'yaw against its reference' },
    { id: 'plot-thrusts', title: 'Rotor thrusts F1…F8 (dashed red: limit)', unit: 'N', limit: true,
      series: kRotorColors.map((s, j) => ({ col: `F${j + 1}`, label: `F${j + 1}`, stroke: s, width: 1.5 })),
      hint: 'the eight rotor thrusts' },
    // ĝ multiplies the control in ÿ = F̂ + ĝ·u (docs/model.md §7): a gain, in the controller's own
    // units, which differ by axis (u is a tilt for x, y, a thrust for z, a torque for the angles).
    { id: 'plot-ghat', title: 'Input gain ĝ learnt (θ_g)', unit: 'accel. per unit u', dec: 2,
      // The angles' as the metrics and Compare give them, 1/(kg m²): the angular acceleration per N·m.
      note: 'ĝ is the controller\'s estimate of g in ÿ = F + g·u: the acceleration one unit of its control u gives ' +
        '(x, y: m/s² per unit tilt; z: m/s² per N; φ, θ, ψ: 1/(kg m²), the angular acceleration per N·m).',
      series: kAxes.map((a) => ({ col: `ghat_${a}`, label: `ĝ_${kSym[a]}`, stroke: kAxisColors[a], width: 2 })),
      hint: 'the adaptive controller\'s input gains ĝ' },
    { id: 'plot-Fhat', title: 'Drift F̂ learnt (θ_F)', unit: 'm/s²', unit2: '°/s²', unit2Of: 'angles',
      series: kAxes.map((a) => ({ col: `Fhat_${a}`, k: kAngles.has(a) ? kDegPerRad : 1, scale: kAngles.has(a) ? 'y2' : 'y',
        label: `F̂_${kSym[a]}`, stroke: kAxisColors[a], width: 2 })),
      hint: 'the adaptive controller\'s drift estimates F̂' },
    // Runs with an estimator: what the controller flew on against the truth, with the filter's
    // own 3σ (dashed, ±): a consistent filter keeps its error inside. In mm: they are well under 1 m.
    { id: 'plot-estimation', title: 'Estimation error x̂ − x, ŷ − y, ẑ − z and ±3σ (dashed)', unit: 'mm', minSpan: 1e-3,
      series: ['x', 'y', 'z'].flatMap((a) => [
        { col: `est_${a}`, minus: a, k: 1000, label: `${kSym[a]}\u0302 − ${kSym[a]}`.normalize('NFC'), stroke: kAxisColors[a], width: 2 },
        { col: `var_${a}`, mul: 3, sqrt: true, k: 1000, label: `3σ_${kSym[a]}`, stroke: kAxisColors[a], dash: [5, 4], width: 1.5 },
        { col: `var_${a}`, mul: -3, sqrt: true, k: 1000, label: `−3σ_${kSym[a]}`, stroke: kAxisColors[a], dash: [5, 4], width: 1.5 },
      ]), hint: 'the estimator\'s errors against its ±3σ' },
  ];
}

/** A series' values from the trace, sampled, in the unit shown. */
export function seriesValues(tr, s, n, max) {
  const v = tr.sample(s.col, n, max);
  const k = s.k ?? 1;
  if (!s.minus && !s.sqrt && k === 1) return v;
  const b = s.minus ? tr.sample(s.minus, n, max) : null;
  const out = new Float64Array(v.length);
  for (let i = 0; i < v.length; i++) {
    let x = v[i];
    if (b) x = s.wrap ? wrapAngle(x - b[i]) : x - b[i];
    if (s.sqrt) x = (s.mul ?? 1) * Math.sqrt(x);
    out[i] = k * x;
  }
  return out;
}

export function plotWidth(el) {
  return Math.max(200, Math.floor(el.clientWidth) - 4);
}

/** A uPlot plugin drawing a horizontal limit line on the y scale. */
function limitLine(getLimit) {
  return {
    hooks: {
      draw: [(u) => {
        const v = getLimit();
        if (!(v > 0)) return;
        const y = u.valToPos(v, 'y', true);
        const { left, top, width, height } = u.bbox;
        if (!(y >= top && y <= top + height)) return;
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = kSaturatedColor;
        ctx.lineWidth = Math.max(1, devicePixelRatio);
        ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
        ctx.beginPath();
        ctx.moveTo(left, y);
        ctx.lineTo(left + width, y);
        ctx.stroke();
        ctx.restore();
      }],
    },
  };
}

/** A legend value: fixed decimals, a real minus sign, no "−0.000". */
export function legendValue(v, dec) {
  if (v == null || Number.isNaN(v)) return '–';
  const s = v.toFixed(dec);
  return /^-0\.?0*$/.test(s) ? s.slice(1) : s.replace(/^-/, kMinus);
}

export function describeEvent(ev) {
  return `t = ${ev.t.toFixed(2)} s · ${ev.kind}${ev.detail ? `: ${degreesInText(ev.detail)}` : ''}`;
}

export class Plots {
  /**
   * @param {HTMLElement} root  gets data-rows (rows plotted) and data-t (the playhead)
   * @param {(id: string) => HTMLElement|null} bodyOf  the panel body a chart lives in
   * @param {{seek: (t: number) => void, empty: (id: string, empty: boolean) => void,
   *          title: (id: string, text: string) => void}} on
   */
  constructor(root, bodyOf, on) {
    this.root = root;
    this.bodyOf = bodyOf;
    this.on = on;
    this.charts = [];   // {spec, u, body, head}
    this.trace = null;
    this.events = [];
    this.hiddenKinds = new Set(['pace']);
    this.thrustMax = 0;
    this.config = null;
    this.fontPx = 12;
    this.rows = 0;
    this.t = NaN;
    this.tip = document.createElement('div');
    this.tip.className = 'plot-tip';
    this.tip.hidden = true;
    document.body.appendChild(this.tip);
    // A cold start (no run shown) says what each box is for and how to fill it, not a blank box.
    this.hints = new Map();
    for (const spec of chartSpecs()) {
      const body = this.bodyOf(spec.id);
      if (!body) continue;
      const p = document.createElement('p');
      p.className = 'plot-hint hint';
      p.dataset.testid = 'plot-hint';
      p.textContent = `No run shown yet. Launch one from the sidebar, or pick one in the run list: ${spec.hint} plot here.`;
      body.appendChild(p);
      this.hints.set(spec.id, p);
    }
    // A legend rewraps when its chart's width changes: the chart's height follows it.
    this.legends = new ResizeObserver((entries) => {
      for (const e of entries) {
        const c = this.charts.find((x) => x.legend === e.target);
        if (c) this.#fit(c);
      }
    });
  }

  /** Builds the charts for a trace (its columns decide which) and a run config. */
  setup(trace, config) {
    this.destroy();
    this.trace = trace;
    this.config = config;
    this.thrustMax = config?.plant?.thrust_max ?? 0;
    for (const spec0 of chartSpecs()) {
      const spec = { ...spec0, series: spec0.series.filter((s) => trace.has(s.col) && (!s.minus || trace.has(s.minus))) };
      const body = this.bodyOf(spec.id);
      if (!body) continue;
      this.on.empty?.(spec.id, spec.series.length === 0);
      this.on.title?.(spec.id, `${spec.title} [${spec.unit}${spec.unit2 ? `; ${spec.unit2Of ?? 'angles'} ${spec.unit2} right` : ''}]`);
      this.#hint(spec.id, false);
      if (!spec.series.length) continue;
      const c = { spec, body, hover: false, marks: [] };
      const plugins = [eventMarks(() => this.#shownEvents(), c)];
      if (spec.limit) plugins.push(limitLine(() => this.thrustMax));
      const yRange = spec.limit
        ? (u, min, max) => [Math.min(0, min), Math.max(max, this.thrustMax * 1.08)]
        : rangeAtLeast(spec.minSpan ?? 0.01, spec.symmetric);
      const scales = { x: { time: false }, y: { range: yRange } };
      if (spec.unit2) scales.y2 = { range: rangeAtLeast(spec.minSpan2 ?? 0.01, spec.symmetric) };
      const dec = spec.dec ?? 3;
      const opts = {
        width: plotWidth(body),
        height: Math.max(80, body.clientHeight - 30),
        cursor: { sync: { key: 'octosim-run' }, drag: { x: false, y: false, setScale: false }, points: { show: false } },
        scales,
        axes: axesFor(spec.unit, this.fontPx, spec.unit2),
        legend: { live: true },
        series: [{ label: 't [s]', value: (u, v) => (v == null ? '–' : v.toFixed(2)) },
          ...spec.series.map((s) => ({ label: s.label, stroke: s.stroke, width: s.width ?? 1.5, dash: s.dash,
            scale: s.scale ?? 'y', points: { show: false }, value: (u, v) => (spec.sig && v != null ? fmt(v, spec.sig) : legendValue(v, dec)) }))],
        plugins,
      };
      if (spec.note) body.prepend(Object.assign(document.createElement('p'), { className: 'plot-note', textContent: spec.note }));
      const u = new uPlot(opts, this.#data(spec, 0), body);
      u.root.dataset.plot = spec.id;
      u.root.classList.add('plot');
      const head = document.createElement('div');
      head.className = 'playhead-line';
      u.over.appendChild(head);
      Object.assign(c, { u, head, legend: u.root.querySelector('.u-legend') });
      if (c.legend) this.legends.observe(c.legend);
      this.#interact(c);
      this.charts.push(c);
      this.#fit(c);
    }
    this.rows = 0;
    this.root.dataset.rows = '0';
  }

  setEvents(events) { this.events = (events ?? []).filter((e) => Number.isFinite(e.t)); this.#redraw(); }
  addEvent(ev) { if (Number.isFinite(ev.t)) { this.events.push(ev); this.#redraw(); } }
  /** Event kinds not drawn on the plots (pace changes by default). */
  setHiddenKinds(kinds) { this.hiddenKinds = new Set(kinds); this.#redraw(); }

  /** Plots the whole trace loaded so far. */
  update() {
    if (!this.trace) return;
    const n = this.trace.length;
    for (const c of this.charts) c.u.setData(this.#data(c.spec, n));
    this.rows = n;
    this.root.dataset.rows = String(n);
    this.#placeHeads();
  }

  /** Moves the playhead of every chart to simulated time t [s]. */
  setPlayhead(t) {
    if (t === this.t) return;
    this.t = t;
    this.root.dataset.t = Number.isFinite(t) ? String(t) : '';
    this.#placeHeads();
  }

  /** Larger type (presentation mode): the charts are rebuilt with the same data and playhead. */
  setFontScale(scale) {
    const px = Math.round(12 * scale);
    if (px === this.fontPx) return;
    this.fontPx = px;
    if (!this.trace) return;
    const { trace, config, events, t } = this;
    this.setup(trace, config);
    this.events = events;
    this.update();
    this.setPlayhead(t);
  }

  /** Sizes a chart to its panel (called when the panel is resized). */
  resize(id) {
    for (const c of this.charts) if (!id || c.spec.id === id) this.#fit(c);
  }

  destroy() {
    this.legends.disconnect();
    for (const c of this.charts) { c.u.destroy(); c.body.querySelector('.plot-note')?.remove(); }
    for (const id of this.hints.keys()) this.#hint(id, true);
    this.charts = [];
    this.trace = null;
    this.rows = 0;
    this.t = NaN;
    this.root.dataset.rows = '0';
    this.root.dataset.t = '';
    this.tip.hidden = true;
  }

  #hint(id, show) { const p = this.hints.get(id); if (p) p.hidden = !show; }

  #fit(c) {
    const note = c.body.querySelector('.plot-note')?.offsetHeight ?? 0;
    const h = Math.max(80, Math.floor(c.body.clientHeight - (c.legend?.offsetHeight ?? 24) - note - 2));
    const w = plotWidth(c.body);
    if (w !== c.u.width || h !== c.u.height) c.u.setSize({ width: w, height: h });
    this.#placeHead(c);
  }

  #placeHeads() { for (const c of this.charts) this.#placeHead(c); }

  // The line, and (while the pointer is elsewhere) the legend's values at the playhead.
  #placeHead(c) {
    const x = Number.isFinite(this.t) ? c.u.valToPos(this.t, 'x') : NaN;
    const inside = x >= 0 && x <= c.u.over.clientWidth;
    c.head.style.display = inside ? '' : 'none';
    if (inside) c.head.style.transform = `translateX(${x.toFixed(1)}px)`;
    if (!c.hover && Number.isFinite(this.t)) {
      const ts = c.u.data[0];
      let lo = 0, hi = ts.length - 1;
      if (hi >= 0) {
        while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (ts[mid] <= this.t) lo = mid; else hi = mid; }
        c.u.setLegend({ idx: ts[hi] <= this.t ? hi : lo }, false);
      }
    }
  }

  #shownEvents() { return this.events.filter((e) => !this.hiddenKinds.has(e.kind)); }

  // Press or drag on a chart: the playhead goes there. Hover near an event mark: its tooltip.
  #interact(c) {
    const { u } = c;
    const timeAt = (ev) => {
      const r = u.over.getBoundingClientRect();
      return u.posToVal(Math.max(0, Math.min(r.width, ev.clientX - r.left)), 'x');
    };
    const markUnder = (ev) => {
      const r = u.over.getBoundingClientRect();
      return markAt(c.marks, ev.clientX - r.left, ev.clientY - r.top);
    };
    u.over.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0) return;
      u.over.setPointerCapture(ev.pointerId);
      // On an event's mark: just after the event, where its effect shows (as the events list).
      const m = markUnder(ev);
      this.on.seek?.(m ? justAfter(this.trace, m.ev.t) : timeAt(ev));
      const move = (e) => this.on.seek?.(timeAt(e));
      u.over.addEventListener('pointermove', move);
      u.over.addEventListener('pointerup', () => u.over.removeEventListener('pointermove', move), { once: true });
    });
    u.over.addEventListener('mousemove', (ev) => {
      const m = markUnder(ev);
      if (!m) { this.tip.hidden = true; return; }
      this.tip.textContent = describeEvent(m.ev);
      this.tip.hidden = false;
      this.tip.style.left = `${Math.min(window.innerWidth - 260, ev.clientX + 12)}px`;
      this.tip.style.top = `${ev.clientY + 14}px`;
    });
    u.over.addEventListener('mouseenter', () => { c.hover = true; });
    u.over.addEventListener('mouseleave', () => { this.tip.hidden = true; c.hover = false; this.#placeHead(c); });
  }

  // A long watched run keeps every row in its trace, but the charts draw at most kMaxPlotted of
  // them (evenly spaced, the newest always), so a frame costs the same after an hour as after a
  // minute.
  #data(spec, n) {
    const tr = this.trace;
    return [tr.sample('t', n, kMaxPlotted), ...spec.series.map((s) => seriesValues(tr, s, n, kMaxPlotted))];
  }

  #redraw() { for (const c of this.charts) c.u.redraw(false); }
}
