// "What differs, in numbers": for the headline metrics of a comparison (the tracking RMSE of x, y,
// z and ψ, the chattering), the lowest and the highest run and how far apart they are, so runs
// whose curves lie on one another (four footprints of uncertainty, T1 against IT2) still read as
// "4.9 % apart" rather than "no difference".
import { el, fmt, fmtMetric } from '../core/format.js';
import { metricLabel } from '../runs/labels.js';

const kHeadline = ['rmse/x', 'rmse/y', 'rmse/z', 'rmse/psi', 'chattering'];

/** The spread of one metric over the runs: {min, max, lo, hi (run indexes), apart (fraction of min)} or null. */
export function spread(values) {
  const ok = values.map((v, i) => [v, i]).filter(([v]) => typeof v === 'number' && Number.isFinite(v));
  if (ok.length < 2) return null;
  let [lo, hi] = [ok[0], ok[0]];
  for (const p of ok) { if (p[0] < lo[0]) lo = p; if (p[0] > hi[0]) hi = p; }
  const apart = lo[0] !== 0 ? (hi[0] - lo[0]) / Math.abs(lo[0]) : hi[0] === 0 ? 0 : Infinity;
  return { min: lo[0], max: hi[0], lo: lo[1], hi: hi[1], apart };
}

/** The section: one line per headline metric the comparison has. */
export function numbersSummary(cmp, runs) {
  const ids = cmp.ids ?? runs.map((r) => r.id);
  const byId = new Map(runs.map((r) => [r.id, r]));
  const name = (i) => byId.get(ids[i])?.short ?? ids[i];
  const items = [];
  for (const k of kHeadline) {
    const s = spread(cmp.metrics?.[k] ?? []);
    if (!s) continue;
    // From a lowest of 0 a ratio says nothing ("∞ apart"): the difference does.
    const apart = Number.isFinite(s.apart) ? `${fmt(100 * s.apart, 2)} % apart` : `${fmtMetric(k, s.max - s.min)} apart`;
    const text = s.apart < 0.005
      ? `${metricLabel(k)}: the same to 0.5 % (${fmtMetric(k, s.min)})`
      : `${metricLabel(k)}: lowest ${fmtMetric(k, s.min)} (${name(s.lo)}), highest ${fmtMetric(k, s.max)} (${name(s.hi)}): ${apart}`;
    items.push(el('li', { 'data-metric': k, 'data-min': String(s.min), 'data-max': String(s.max), 'data-apart': String(s.apart) }, text));
  }
  if (!items.length) return null;
  return el('section', { class: 'compare-summary', 'data-testid': 'compare-summary' },
    el('h3', {}, 'what differs, in numbers'), el('ul', {}, items));
}
