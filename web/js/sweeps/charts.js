// The sweep results' charts, drawn as SVG from the server's numbers (no plotting library): box
// plots of one metric per controller (from aggregates.controllers[].metrics[m]: whiskers p5–p95,
// box p25–p75, a median line, min and max dots, the mean a small diamond), the success rate per
// controller with its 95 % interval, the paired differences between controllers, and a scatter of
// a metric against a varied parameter, one colour per controller. Each mark carries its values as
// data attributes, each chart its value-to-pixel scale (data-domain / data-range), so what is
// drawn can be checked against the API; each chart also has a text alternative.
import { el, fmt, fmtInt, fmtMetric, kMinus, metricShownValue } from '../core/format.js';
import { fmtParam, paramShownValue, paramTitle } from './form.js';
import { metricTitle } from '../runs/labels.js';

export const kControllerColors = ['#3182ce', '#e53e3e', '#38a169', '#805ad5', '#dd6b20', '#319795', '#d53f8c', '#718096'];
export const controllerColor = (i) => kControllerColors[i % kControllerColors.length];
const kNs = 'http://www.w3.org/2000/svg';

function svg(tag, attrs = {}, ...children) {
  const e = document.createElementNS(kNs, tag);
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) e.setAttribute(k, String(v));
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return e;
}

/** "RMSE z [m]", "saturation [%]", "control steps": from the server's label table. */
export { metricTitle };

/** A metric's value as an axis tick: no unit (the axis title has it), in the unit it names (fractions as %, angles in degrees). */
function tickText(m, v) {
  return fmt(metricShownValue(m, v), 3, { trim: true });
}

/** Round ticks in the unit shown (k: the factor from the API's unit), as API values to place them. */
function shownTicks([lo, hi], k, n) {
  return niceTicks(lo * k, hi * k, n).map((t) => t / k);
}

/** Round tick values covering [lo, hi]. */
export function niceTicks(lo, hi, n = 5) {
  const span = hi - lo;
  if (!(span > 0) || !Number.isFinite(span)) return [lo];
  const raw = span / n;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const f = raw / mag;
  const step = (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : Number(v.toPrecision(12)));
  return out;
}

/** [lo, hi] padded by 5 %, never empty. */
function domain(values) {
  const f = values.filter((v) => typeof v === 'number' && Number.isFinite(v));
  if (!f.length) return [0, 1];
  let lo = Math.min(...f), hi = Math.max(...f);
  if (hi - lo <= Math.abs(hi) * 1e-12) {
    const d = Math.abs(hi) * 0.1 || 1;
    return [lo - d, hi + d];
  }
  const pad = (hi - lo) * 0.05;
  return [lo - pad, hi + pad];
}

/** A linear scale domain → range, with its inverse; the chart records both ends. */
function scale([d0, d1], [r0, r1]) {
  const s = (v) => r0 + ((v - d0) / (d1 - d0)) * (r1 - r0);
  s.domain = [d0, d1];
  s.range = [r0, r1];
  return s;
}
const px = (v) => Math.round(v * 100) / 100;

function yAxis(y, m, x0, x1) {
  const g = svg('g', { class: 'axis y' });
  for (const t of shownTicks(y.domain, metricShownValue(m, 1))) {
    const yy = px(y(t));
    g.append(svg('line', { x1: x0, x2: x1, y1: yy, y2: yy, class: 'grid' }),
      svg('text', { x: x0 - 4, y: yy, 'text-anchor': 'end', 'dominant-baseline': 'middle' }, tickText(m, t)));
  }
  return g;
}

/**
 * Box plots of metric m, one per controller: rows [{label, index, stats|null}].
 * Draws into `host` (its size), with a table of the same numbers under it.
 */
export function boxPlot(host, tableHost, rows, m) {
  const W = Math.max(240, host.clientWidth || 480);
  const H = Math.max(150, host.clientHeight || 240);
  const ml = 58, mr = 10, mt = 10, mb = 34;
  const all = rows.flatMap((r) => (r.stats ? [r.stats.min, r.stats.max] : []));
  const y = scale(domain(all), [H - mb, mt]);
  const band = (W - ml - mr) / Math.max(1, rows.length);
  const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: 'sw-chart', 'data-testid': 'boxplot', 'data-metric': m,
    'data-domain': y.domain.join(','), 'data-range': y.range.join(','), role: 'img',
    'aria-label': `box plots of ${metricTitle(m)} per controller (whiskers 5th to 95th percentile, box 25th to 75th, line the median, dots min and max); the numbers are in the table below` });
  root.append(yAxis(y, m, ml, W - mr));
  root.append(svg('text', { x: 12, y: (H - mb + mt) / 2, class: 'axis-title', transform: `rotate(-90 12 ${(H - mb + mt) / 2})`, 'text-anchor': 'middle' }, metricTitle(m)));
  rows.forEach((r, i) => {
    const cx = ml + band * (i + 0.5);
    const bw = Math.min(60, band * 0.5);
    const color = controllerColor(r.index);
    root.append(svg('text', { x: cx, y: H - mb + 16, 'text-anchor': 'middle', class: 'ctl-label' }, r.label));
    const s = r.stats;
    if (!s || !(s.n > 0)) {
      root.append(svg('text', { x: cx, y: (H - mb + mt) / 2, 'text-anchor': 'middle', class: 'muted' }, 'no values'));
      return;
    }
    const g = svg('g', { class: 'box', 'data-testid': 'box', 'data-controller': r.label, 'data-controller-index': r.index,
      'data-n': s.n, 'data-min': s.min, 'data-p5': s.p5, 'data-p25': s.p25, 'data-p50': s.p50, 'data-p75': s.p75, 'data-p95': s.p95,
      'data-max': s.max, 'data-mean': s.mean, style: `--c: ${color}` });
    g.append(svg('title', {}, `${r.label}: n ${s.n}, median ${fmtMetric(m, s.p50)}, box ${fmtMetric(m, s.p25)} to ${fmtMetric(m, s.p75)}, ` +
      `whiskers ${fmtMetric(m, s.p5)} to ${fmtMetric(m, s.p95)}, min ${fmtMetric(m, s.min)}, max ${fmtMetric(m, s.max)}, mean ${fmtMetric(m, s.mean)}`));
    g.append(svg('line', { x1: cx, x2: cx, y1: px(y(s.p5)), y2: px(y(s.p25)), class: 'whisker' }),
      svg('line', { x1: cx, x2: cx, y1: px(y(s.p75)), y2: px(y(s.p95)), class: 'whisker' }),
      svg('line', { x1: cx - bw / 4, x2: cx + bw / 4, y1: px(y(s.p5)), y2: px(y(s.p5)), class: 'whisker cap' }),
      svg('line', { x1: cx - bw / 4, x2: cx + bw / 4, y1: px(y(s.p95)), y2: px(y(s.p95)), class: 'whisker cap' }));
    const top = y(s.p75), bot = y(s.p25);
    g.append(svg('rect', { x: px(cx - bw / 2), y: px(top), width: px(bw), height: px(Math.max(1, bot - top)), class: 'iqr' }));
    g.append(svg('line', { x1: px(cx - bw / 2), x2: px(cx + bw / 2), y1: px(y(s.p50)), y2: px(y(s.p50)), class: 'median', 'data-testid': 'median' }));
    const my = y(s.mean);
    g.append(svg('path', { d: `M${px(cx)} ${px(my - 4)} l4 4 l-4 4 l-4 -4 z`, class: 'mean' }));
    g.append(svg('circle', { cx, cy: px(y(s.min)), r: 3, class: 'extreme' }), svg('circle', { cx, cy: px(y(s.max)), r: 3, class: 'extreme' }));
    root.append(g);
  });
  host.replaceChildren(root);

  if (tableHost) {
    const cols = ['n', 'min', 'p5', 'p25', 'p50', 'p75', 'p95', 'max', 'mean', 'sd'];
    const head = { p50: 'median', p5: 'p5', p25: 'p25', p75: 'p75', p95: 'p95' };
    tableHost.replaceChildren(el('table', { class: 'sw-table sw-stats', 'data-testid': 'box-table' },
      el('caption', { class: 'sr-only' }, `${metricTitle(m)} per controller`),
      el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'controller'), ...cols.map((c) => el('th', { scope: 'col', class: 'num' }, head[c] ?? c)))),
      el('tbody', {}, ...rows.map((r) => el('tr', { 'data-controller': r.label },
        el('th', { scope: 'row' }, el('span', { class: 'swatch', style: `--c: ${controllerColor(r.index)}` }), r.label),
        ...cols.map((c) => el('td', { class: 'num' }, r.stats ? (c === 'n' ? fmtInt(r.stats.n) : fmtMetric(m, r.stats[c])) : '–')))))));
  }
  return root;
}

/** A fraction as a percentage for people: "92.0 %". */
const pct = (v) => (typeof v === 'number' ? `${fmt(100 * v, 3)} %` : '–');

/** Success rate per controller with its 95 % interval, and the flights' outcomes. */
export function successRates(host, controllers, rule) {
  const list = el('ul', { class: 'sw-success', 'data-testid': 'success-rates' });
  controllers.forEach((c, i) => {
    const [lo, hi] = c.success_ci95 ?? [null, null];
    const has = typeof c.success_rate === 'number';
    list.append(el('li', { 'data-testid': 'success-rate', 'data-controller': c.label, 'data-rate': has ? String(c.success_rate) : '',
      'data-lo': lo ?? '', 'data-hi': hi ?? '', style: `--c: ${controllerColor(i)}` },
    el('div', { class: 'sw-sr-head' }, el('span', { class: 'sw-sr-label' }, el('span', { class: 'swatch' }), c.label),
      el('strong', { class: 'sw-sr-rate num' }, pct(c.success_rate)),
      el('span', { class: 'muted num' }, has ? `95 % CI ${pct(lo)} – ${pct(hi)}` : 'no flights yet')),
    el('div', { class: 'sw-sr-track', role: 'img', 'aria-label': `${c.label}: success rate ${pct(c.success_rate)}, 95 % interval ${pct(lo)} to ${pct(hi)}` },
      el('div', { class: 'sw-sr-fill', style: `width: ${has ? 100 * c.success_rate : 0}%` }),
      has && lo !== null ? el('div', { class: 'sw-sr-ci', style: `left: ${100 * lo}%; width: ${100 * Math.max(0, hi - lo)}%` }) : null),
    el('div', { class: 'sw-sr-counts muted' },
      `${fmtInt(c.successes ?? 0)} of ${fmtInt(c.flights ?? 0)} flights a success · completed ${fmtInt(c.completed ?? 0)}, ` +
      `diverged ${fmtInt(c.diverged ?? 0)}, grounded ${fmtInt(c.grounded ?? 0)}, crashed ${fmtInt(c.crashed ?? 0)}` +
      (c.causes && (c.diverged ?? 0) + (c.grounded ?? 0) > 0
        ? ` · why lost (true plant): infeasible ${fmtInt(c.causes.infeasible ?? 0)}, saturated ${fmtInt(c.causes.saturated ?? 0)}, ` +
          `grounded ${fmtInt(c.causes.grounded ?? 0)}, unstable ${fmtInt(c.causes.unstable ?? 0)}`
        : ''))));
  });
  host.replaceChildren(list, el('p', { class: 'hint' }, `A success: ${rule}.`));
}

/** "completed and |x|, |y|, |z| error ≤ 0.1 m after 5 s", from the spec's success rule. */
export function successRule(spec) {
  const m = spec?.success?.max_abs_error ?? {};
  const axes = Object.keys(m);
  if (!axes.length) return 'the flight completed';
  const same = axes.every((a) => m[a] === m[axes[0]]) && axes.every((a) => ['x', 'y', 'z'].includes(a));
  if (same) return `the flight completed and its max |error| of ${axes.join(', ')} after 5 s is at most ${fmtMetric(`max_abs_error/${axes[0]}`, m[axes[0]])}`;
  return `the flight completed and its max |error| after 5 s is at most ${axes.map((a) => `${fmtMetric(`max_abs_error/${a}`, m[a])} in ${a}`).join(', ')}`;
}

/** The paired differences a − b (mean, 95 % interval, n) of every metric, one column per pair. */
export function pairedTable(host, paired, metrics, chosen) {
  if (!paired?.length) {
    host.replaceChildren(el('p', { class: 'hint' }, 'One controller: nothing to pair.'));
    return;
  }
  const signed = (m, v) => (typeof v === 'number' && v > 0 ? `+${fmtMetric(m, v)}` : fmtMetric(m, v));
  host.replaceChildren(el('div', { class: 'sw-scroll' }, el('table', { class: 'sw-table sw-paired', 'data-testid': 'paired-table' },
    el('caption', { class: 'hint' }, 'Paired differences on the same cases (a − b): the mean, and its 95 % interval; bold where the interval excludes 0.'),
    el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'metric'),
      ...paired.map((p) => el('th', { scope: 'col', class: 'num' }, `${p.a} ${kMinus} ${p.b}`)))),
    el('tbody', {}, ...metrics.map((m) => el('tr', { 'data-metric': m, class: m === chosen ? 'chosen' : '' },
      el('th', { scope: 'row' }, metricTitle(m)),
      ...paired.map((p) => {
        const d = p.metrics?.[m];
        if (!d || typeof d.mean !== 'number') return el('td', { class: 'num muted' }, '–');
        const [lo, hi] = d.ci95 ?? [null, null];
        const sig = typeof lo === 'number' && typeof hi === 'number' && (lo > 0 || hi < 0);
        return el('td', { class: `num${sig ? ' sig' : ''}`, 'data-mean': d.mean, 'data-n': d.n,
          title: `${p.a} ${kMinus} ${p.b}, ${d.n} pairs: mean ${signed(m, d.mean)}, sd ${fmtMetric(m, d.sd)}` },
        signed(m, d.mean), el('span', { class: 'muted' }, ` [${signed(m, lo)}, ${signed(m, hi)}]`));
      })))))));
}

/**
 * Metric m of every flight against parameter `param` (a pointer of the cases' params, or 'case'),
 * one colour per controller. Numeric parameters on a linear axis; others as categories.
 * Returns the number of points drawn.
 */
export function scatter(host, legendHost, cases, controllers, m, param, on = {}) {
  const W = Math.max(240, host.clientWidth || 480);
  const H = Math.max(150, host.clientHeight || 240);
  const ml = 58, mr = 10, mt = 10, mb = 36;
  const xOf = (c) => (param === 'case' ? c.case : c.params?.[param]);
  const raw = cases.map(xOf);
  const numeric = raw.every((v) => v === undefined || v === null || typeof v === 'number');
  const cats = numeric ? null : [...new Set(raw.map((v) => JSON.stringify(v ?? null)))];
  const xval = (c) => (numeric ? xOf(c) : cats.indexOf(JSON.stringify(xOf(c) ?? null)));
  const pts = cases.filter((c) => typeof c.metrics?.[m] === 'number' && Number.isFinite(c.metrics[m]) && typeof xval(c) === 'number');
  const x = scale(numeric ? domain(pts.map(xval)) : [-0.5, cats.length - 0.5], [ml, W - mr]);
  const y = scale(domain(pts.map((c) => c.metrics[m])), [H - mb, mt]);
  const root = svg('svg', { width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: 'sw-chart', 'data-testid': 'scatter', 'data-metric': m, 'data-param': param,
    'data-points': pts.length, 'data-missing': cases.length - pts.length, 'data-x-domain': x.domain.join(','), 'data-x-range': x.range.join(','),
    'data-domain': y.domain.join(','), 'data-range': y.range.join(','), role: 'img',
    'aria-label': `${metricTitle(m)} against ${param === 'case' ? 'the case' : paramTitle(param)}, ${pts.length} flights, one colour per controller` +
      `${cases.length > pts.length ? `; ${cases.length - pts.length} flights without a value are not drawn` : ''}` });
  root.append(yAxis(y, m, ml, W - mr));
  const gx = svg('g', { class: 'axis x' });
  const kx = param === 'case' ? 1 : paramShownValue(param, 1);
  const xt = numeric ? shownTicks(x.domain, kx, Math.max(2, Math.floor((W - ml) / 80))) : cats.map((_, i) => i);
  for (const t of xt) {
    const xx = px(x(t));
    gx.append(svg('line', { x1: xx, x2: xx, y1: mt, y2: H - mb, class: 'grid' }),
      svg('text', { x: xx, y: H - mb + 14, 'text-anchor': 'middle' }, numeric ? fmt(t * kx, 3, { trim: true }) : String(JSON.parse(cats[t]))));
  }
  root.append(gx);
  root.append(svg('text', { x: (ml + W - mr) / 2, y: H - 4, 'text-anchor': 'middle', class: 'axis-title' }, param === 'case' ? 'case' : paramTitle(param)));
  root.append(svg('text', { x: 12, y: (H - mb + mt) / 2, class: 'axis-title', transform: `rotate(-90 12 ${(H - mb + mt) / 2})`, 'text-anchor': 'middle' }, metricTitle(m)));
  const groups = controllers.map((c, i) => svg('g', { class: 'pts', 'data-controller': c, style: `--c: ${controllerColor(i)}` }));
  const titled = pts.length <= 3000;
  // Categories get a little deterministic jitter so that points on one value do not all overlap.
  const jitter = (c) => (numeric ? 0 : (((c.case * 7919 + c.controller_index * 104729) % 1000) / 1000 - 0.5) * 0.5);
  for (const c of pts) {
    const cx = px(x(xval(c) + jitter(c))), cy = px(y(c.metrics[m]));
    const dot = svg('circle', { cx, cy, r: 3, class: `pt${c.success === false ? ' fail' : ''}`, 'data-case': c.case, 'data-controller-index': c.controller_index,
      'data-x': xOf(c), 'data-y': c.metrics[m] });
    if (titled) dot.append(svg('title', {}, `case ${c.case}, ${c.controller}: ${metricTitle(m)} ${fmtMetric(m, c.metrics[m])}, ${param === 'case' ? 'case' : paramTitle(param).replace(/ \[[^\]]*\]$/, '')} ${param === 'case' ? c.case : fmtParam(param, xOf(c))}, ${c.status} (click: show in the case table)`));
    (groups[c.controller_index] ?? groups[0])?.append(dot);
  }
  root.append(...groups);
  if (on.pick) root.addEventListener('click', (ev) => {
    const d = ev.target.closest?.('circle.pt');
    if (d) on.pick(Number(d.dataset.case), Number(d.dataset.controllerIndex));
  });
  host.replaceChildren(root);
  legendHost?.replaceChildren(...controllers.map((c, i) => el('span', { class: 'sw-legend-item', style: `--c: ${controllerColor(i)}` },
    el('span', { class: 'swatch' }), c)), el('span', { class: 'sw-legend-item muted' }, el('span', { class: 'swatch ring' }), 'ringed: not a success'));
  return pts.length;
}
