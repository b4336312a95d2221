// One FLS input of the controller panel: its seven interval type-2 sets drawn as upper (solid) and
// lower (dashed) curves with the footprint of uncertainty shaded between them (computed here from
// the snapshot's fou, centres and σ), the input's current value as a moving marker, and its
// grades in each set. The marker (data-testid mf-marker-<input>) carries the server's numbers:
// data-value, data-lower-<k>, data-upper-<k> (String(number), full precision) and data-t.
import { shownUnit } from '../core/format.js';
import { sampleSets, setsRange, short } from './math.js';

export const kSetNames = ['NB', 'NM', 'NS', 'ZE', 'PS', 'PM', 'PB'];
const kSetColors = ['#2b6cb0', '#3182ce', '#38a169', '#4a5568', '#d69e2e', '#dd6b20', '#c53030'];
const el = (tag, cls, attrs = {}) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
};
// A grade as read in the table (the marker's data- attributes keep the full number).
const grade = (g) => (!Number.isFinite(g) ? '–' : g === 0 ? '0' : g < 1e-3 ? '<.001' : g.toFixed(3).replace(/^0/, ''));
const str = (v) => (v === null || v === undefined ? '' : String(v));

export class SetsView {
  /** @param {HTMLElement} parent  where the figure goes */
  constructor(parent) {
    this.fig = el('figure', 'in-set');
    this.cap = el('figcaption', 'in-set-cap');
    this.plot = el('div', 'in-set-plot', { role: 'img' });
    this.base = el('canvas', 'in-set-base');
    this.dots = el('canvas', 'in-set-dots');
    this.marker = el('div', 'mf-marker');
    this.marker.append(el('span', 'mf-marker-line'));
    this.plot.append(this.base, this.dots, this.marker);
    this.table = el('table', 'in-grades');
    const head = el('tr');
    head.append(el('th', '', { scope: 'col' }));
    for (const n of kSetNames) { const th = el('th', '', { scope: 'col' }); th.textContent = n; head.append(th); }
    const row = (label, title) => {
      const tr = el('tr');
      const th = el('th', '', { scope: 'row', title });
      th.textContent = label;
      tr.append(th);
      const cells = kSetNames.map(() => { const td = el('td', 'mono'); tr.append(td); return td; });
      return { tr, cells };
    };
    this.upperRow = row('μ̄', 'upper grade');
    this.lowerRow = row('μ̲', 'lower grade');
    const thead = el('thead'); thead.append(head);
    const tbody = el('tbody'); tbody.append(this.upperRow.tr, this.lowerRow.tr);
    this.table.append(thead, tbody);
    this.fig.append(this.cap, this.plot, this.table);
    parent.append(this.fig);
    this.name = '';
    this.shape = '';   // the key of the sets drawn (fou, centres, σ, size)
    this.range = [0, 1];
  }

  /** Shows one input of a snapshot: {name, unit, value, centers, sigma, grades}, fou, t. */
  set(input, fou, t) {
    if (input.name !== this.name) {
      this.name = input.name;
      this.marker.setAttribute('data-testid', `mf-marker-${input.name}`);
      this.table.setAttribute('aria-label', `grades of ${input.name} in its seven sets`);
    }
    this.input = input;
    this.fou = fou;
    // An angle's sets read in degrees, like every angle in the dashboard: the grades depend on
    // (x − c)/σ only (δ scales σ), so x, the centres and σ scaled alike are the same sets.
    this.shown = shownUnit(input.unit);
    const key = `${fou?.kind} ${fou?.delta} ${input.centers?.join(',')} ${input.sigma} ${input.unit} ${this.base.width}x${this.base.height}`;
    if (key !== this.shape) { this.shape = key; this.#drawSets(); }
    const m = this.marker.dataset;
    m.t = str(t);
    m.value = str(input.value);
    for (let k = 0; k < 7; k++) {
      this.marker.setAttribute(`data-upper-${k}`, str(input.grades?.upper?.[k]));
      this.marker.setAttribute(`data-lower-${k}`, str(input.grades?.lower?.[k]));
      const u = input.grades?.upper?.[k], l = input.grades?.lower?.[k];
      this.upperRow.cells[k].textContent = grade(u);
      this.lowerRow.cells[k].textContent = grade(l);
      this.upperRow.cells[k].classList.toggle('hot', u >= 0.1);
      this.lowerRow.cells[k].classList.toggle('hot', l >= 0.1);
    }
    this.fig.dataset.t = str(t);
    const { unit: su, k: ks } = this.shown;
    const unit = su ? (su.startsWith('°') ? su : ` ${su}`) : '';
    const shownValue = Number.isFinite(input.value) ? short(input.value * ks, 5) : short(input.value, 5);
    this.cap.textContent = `${input.name} = ${shownValue}${unit}`;
    this.cap.dataset.unit = su;
    const best = (input.grades?.upper ?? []).map((u, k) => [u, k]).sort((a, b) => b[0] - a[0])[0];
    this.plot.setAttribute('aria-label', `${input.name} is ${shownValue}${unit}` +
      (best ? `, most in set ${kSetNames[best[1]]} (upper grade ${short(best[0], 3)})` : ''));
    this.#drawMarker();
  }

  resize() {
    const r = this.plot.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(10, Math.round(r.width * dpr)), h = Math.max(10, Math.round(r.height * dpr));
    for (const c of [this.base, this.dots]) if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    if (this.input) this.set(this.input, this.fou, Number(this.fig.dataset.t));
  }

  #xToPx(x, w) { const [a, b] = this.range; return ((x - a) / (b - a)) * w; }

  #drawSets() {
    const c = this.base, ctx = c.getContext('2d');
    const { centers, sigma } = this.input;
    ctx.clearRect(0, 0, c.width, c.height);
    if (!Array.isArray(centers) || centers.length !== 7 || !(sigma > 0)) return;
    this.range = setsRange(centers, sigma);
    const W = c.width, H = c.height, top = 4 * (window.devicePixelRatio || 1), bottom = H - 14 * (window.devicePixelRatio || 1);
    const yOf = (m) => bottom - m * (bottom - top);
    const s = sampleSets(centers, sigma, this.fou, this.range, Math.min(400, Math.max(60, Math.round(W / 3))));
    const px = Array.from(s.x, (x) => this.#xToPx(x, W));
    ctx.lineWidth = Math.max(1, (window.devicePixelRatio || 1) * 1.2);
    for (let k = 0; k < 7; k++) {
      ctx.beginPath();
      for (let i = 0; i < px.length; i++) { const y = yOf(s.upper[k][i]); if (i) ctx.lineTo(px[i], y); else ctx.moveTo(px[i], y); }
      for (let i = px.length - 1; i >= 0; i--) ctx.lineTo(px[i], yOf(s.lower[k][i]));
      ctx.closePath();
      ctx.fillStyle = kSetColors[k];
      ctx.globalAlpha = 0.2;
      ctx.fill();
      ctx.globalAlpha = 1;
      ctx.strokeStyle = kSetColors[k];
      ctx.setLineDash([]);
      ctx.beginPath();
      for (let i = 0; i < px.length; i++) { const y = yOf(s.upper[k][i]); if (i) ctx.lineTo(px[i], y); else ctx.moveTo(px[i], y); }
      ctx.stroke();
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      for (let i = 0; i < px.length; i++) { const y = yOf(s.lower[k][i]); if (i) ctx.lineTo(px[i], y); else ctx.moveTo(px[i], y); }
      ctx.stroke();
    }
    ctx.setLineDash([]);
    // The axis: the centres' values under their sets.
    ctx.fillStyle = '#4a5568';
    ctx.font = `${11 * (window.devicePixelRatio || 1)}px system-ui, "DejaVu Sans", sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    for (let k = 0; k < 7; k += 1) ctx.fillText(kSetNames[k], this.#xToPx(centers[k], W), H);
    // The range drawn, at the two ends, in the unit shown (with it, so the axis says what it is in).
    const { unit, k } = this.shown ?? { unit: '', k: 1 };
    const end = (v) => `${short(v * k, 2)}${unit ? (unit.startsWith('°') ? unit : ` ${unit}`) : ''}`;
    this.ends = [end(this.range[0]), end(this.range[1])];
    this.fig.dataset.ends = this.ends.join(' … ');
    ctx.textAlign = 'left';
    ctx.fillText(this.ends[0], 2, H);
    ctx.textAlign = 'right';
    ctx.fillText(this.ends[1], W - 2, H);
  }

  #drawMarker() {
    const W = this.base.width, H = this.base.height;
    const v = this.input.value;
    const [a, b] = this.range;
    const off = Number.isFinite(v) ? (v < a ? 'left' : v > b ? 'right' : '') : 'none';
    const f = Number.isFinite(v) ? Math.max(0, Math.min(1, (v - a) / (b - a))) : 0;
    this.marker.style.left = `${(100 * f).toFixed(3)}%`;
    this.marker.dataset.off = off;
    const ctx = this.dots.getContext('2d');
    ctx.clearRect(0, 0, W, H);
    if (!Number.isFinite(v) || !this.input.centers) return;
    const dpr = window.devicePixelRatio || 1;
    const top = 4 * dpr, bottom = H - 14 * dpr;
    const x = f * W;
    // The grades drawn where the marker crosses each set (the server's grades, not ours).
    for (let k = 0; k < 7; k++) {
      for (const [g, fill] of [[this.input.grades?.upper?.[k], true], [this.input.grades?.lower?.[k], false]]) {
        if (!(g > 0.01)) continue;
        ctx.beginPath();
        ctx.arc(x, bottom - g * (bottom - top), 3.5 * dpr, 0, 2 * Math.PI);
        ctx.strokeStyle = kSetColors[k];
        ctx.lineWidth = 1.5 * dpr;
        ctx.fillStyle = fill ? kSetColors[k] : '#fff';
        ctx.fill();
        ctx.stroke();
      }
    }
  }
}
