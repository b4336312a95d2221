// uPlot time plots of a trace, one chart per panel: x, y, z against their references, ψ, φ and θ
// against theirs, the eight thrusts with the saturation limit, and the adaptive estimates ĝ, F̂
// when the controller has them. Like PlotJuggler and Foxglove: the whole trace is always drawn;
// one playhead (a vertical line) is shared by every chart and the 3D view, and clicking or
// dragging on a chart moves it. The y-axis margin is sized to its widest tick label, every axis
// has its unit, and events are small marks along the top edge with a tooltip (the events panel
// lists them and filters the kinds drawn). Columnar data straight from the Trace; the caller
// decides when to redraw (paced, decoupled from arrival).
import uPlot from 'uplot';
import { axesFor, rangeAtLeast } from '../core/axes.js';
import { kMinus } from '../core/format.js';
import { kAxisColors, kAxisSymbols, kEventColors, kRotorColors, kSaturatedColor } from '../core/palette.js';

const kMaxPlotted = 20000;  // points per series a chart draws
const kAxes = ['x', 'y', 'z', 'phi', 'theta', 'psi'];
const kSym = kAxisSymbols;

/** Chart definitions (panel id, title, y unit, series); a chart whose columns are all missing is left out. */
export function chartSpecs() {
  const pair = (a) => [
    { col: a, label: kSym[a], stroke: kAxisColors[a] },
    { col: `${a}_d`, label: `${kSym[a]}_d`, stroke: kAxisColors[a], dash: [6, 4], width: 1 },
  ];
  return [
    { id: 'plot-position', title: 'Position x, y, z vs reference (dashed)', unit: 'm', series: [...pair('x'), ...pair('y'), ...pair('z')] },
    { id: 'plot-attitude', title: 'Roll φ, pitch θ vs φ_d, θ_d (dashed)', unit: 'rad', series: [...pair('phi'), ...pair('theta')] },
    { id: 'plot-yaw', title: 'Yaw ψ vs ψ_d (dashed)', unit: 'rad', series: pair('psi') },
    { id: 'plot-thrusts', title: 'Rotor thrusts F1…F8 (dashed red: limit)', unit: 'N', limit: true,
      series: kRotorColors.map((s, j) => ({ col: `F${j + 1}`, label: `F${j + 1}`, stroke: s, width: 1 })) },
    { id: 'plot-ghat', title: 'Adaptive estimates ĝ (θ_g)', unit: 'ÿ per unit u',
      series: kAxes.map((a) => ({ col: `ghat_${a}`, label: `ĝ_${kSym[a]}`, stroke: kAxisColors[a] })) },
    { id: 'plot-Fhat', title: 'Adaptive estimates F̂ (θ_F)', unit: 'm/s², rad/s²',
      series: kAxes.map((a) => ({ col: `Fhat_${a}`, label: `F̂_${kSym[a]}`, stroke: kAxisColors[a] })) },
    // Runs with an estimator: what the controller flew on against the truth, with the filter's
    // own 3σ (dashed, ±): a consistent filter keeps its error inside.
    { id: 'plot-estimation', title: 'Estimation error x̂ − x, ŷ − y, ẑ − z and ±3σ (dashed)', unit: 'm',
      series: ['x', 'y', 'z'].flatMap((a) => [
        { col: `est_${a}`, minus: a, label: `${kSym[a]}\u0302 − ${kSym[a]}`.normalize('NFC'), stroke: kAxisColors[a] },
        { col: `var_${a}`, scale: 3, sqrt: true, label: `3σ_${kSym[a]}`, stroke: kAxisColors[a], dash: [4, 4], width: 1 },
        { col: `var_${a}`, scale: -3, sqrt: true, label: `−3σ_${kSym[a]}`, stroke: kAxisColors[a], dash: [4, 4], width: 1 },
      ]) },
  ];
}

/** A series' values from the trace, sampled: its column, less another (minus), or scale·√column. */
function seriesValues(tr, s, n, max) {
  const v = tr.sample(s.col, n, max);
  if (!s.minus && !s.sqrt) return v;
  const b = s.minus ? tr.sample(s.minus, n, max) : null;
  const out = new Float64Array(v.length);
  for (let i = 0; i < v.length; i++) out[i] = b ? v[i] - b[i] : (s.scale ?? 1) * Math.sqrt(v[i]);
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

/** Small triangles along the top edge at event times (no text, so labels never collide). */
function eventMarks(getEvents) {
  return {
    hooks: {
      draw: [(u) => {
        const evs = getEvents();
        if (!evs.length) return;
        const { ctx } = u;
        const { left, top, width } = u.bbox;
        const r = 5 * devicePixelRatio;
        ctx.save();
        for (const ev of evs) {
          const x = u.valToPos(ev.t, 'x', true);
          if (!(x >= left - 1 && x <= left + width + 1)) continue;
          ctx.fillStyle = kEventColors[ev.kind] ?? '#4a5568';
          ctx.beginPath();
          ctx.moveTo(x - r, top);
          ctx.lineTo(x + r, top);
          ctx.lineTo(x, top + 1.6 * r);
          ctx.closePath();
          ctx.fill();
        }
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
  return `t = ${ev.t.toFixed(2)} s · ${ev.kind}${ev.detail ? `: ${ev.detail}` : ''}`;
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
      const spec = { ...spec0, series: spec0.series.filter((s) => trace.has(s.col)) };
      const body = this.bodyOf(spec.id);
      if (!body) continue;
      this.on.empty?.(spec.id, spec.series.length === 0);
      this.on.title?.(spec.id, `${spec.title} [${spec.unit}]`);
      if (!spec.series.length) continue;
      const plugins = [eventMarks(() => this.#shownEvents())];
      if (spec.limit) plugins.push(limitLine(() => this.thrustMax));
      const yRange = spec.limit
        ? (u, min, max) => [Math.min(0, min), Math.max(max, this.thrustMax * 1.08)]
        : rangeAtLeast(0.01);
      const opts = {
        width: plotWidth(body),
        height: Math.max(80, body.clientHeight - 30),
        cursor: { sync: { key: 'octosim-run' }, drag: { x: false, y: false, setScale: false }, points: { show: false } },
        scales: { x: { time: false }, y: { range: yRange } },
        axes: axesFor(spec.unit, this.fontPx),
        legend: { live: true },
        series: [{ label: 't [s]', value: (u, v) => (v == null ? '–' : v.toFixed(2)) },
          ...spec.series.map((s) => ({ label: s.label, stroke: s.stroke, width: s.width ?? 1.5, dash: s.dash,
            points: { show: false }, value: (u, v) => legendValue(v, 3) }))],
        plugins,
      };
      const u = new uPlot(opts, this.#data(spec, 0), body);
      u.root.dataset.plot = spec.id;
      u.root.classList.add('plot');
      const head = document.createElement('div');
      head.className = 'playhead-line';
      u.over.appendChild(head);
      const c = { spec, u, body, head, hover: false, legend: u.root.querySelector('.u-legend') };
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
    for (const c of this.charts) c.u.destroy();
    this.charts = [];
    this.trace = null;
    this.rows = 0;
    this.t = NaN;
    this.root.dataset.rows = '0';
    this.root.dataset.t = '';
    this.tip.hidden = true;
  }

  #fit(c) {
    const h = Math.max(80, Math.floor(c.body.clientHeight - (c.legend?.offsetHeight ?? 24) - 2));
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
    u.over.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0) return;
      u.over.setPointerCapture(ev.pointerId);
      this.on.seek?.(timeAt(ev));
      const move = (e) => this.on.seek?.(timeAt(e));
      u.over.addEventListener('pointermove', move);
      u.over.addEventListener('pointerup', () => u.over.removeEventListener('pointermove', move), { once: true });
    });
    u.over.addEventListener('mousemove', (ev) => {
      const r = u.over.getBoundingClientRect();
      const x = ev.clientX - r.left;
      let best = null, bd = 7;
      if (ev.clientY - r.top < 24) {
        for (const e of this.#shownEvents()) {
          const d = Math.abs(u.valToPos(e.t, 'x') - x);
          if (d < bd) { bd = d; best = e; }
        }
      }
      if (!best) { this.tip.hidden = true; return; }
      this.tip.textContent = describeEvent(best);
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
