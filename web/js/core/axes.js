// The uPlot axes every chart of the dashboard shares (the run's plots, the comparison, the
// controller panel's bands): tick labels with a real minus sign, a y margin sized to its widest
// label, a y range never too narrow for uPlot to tick.
import uPlot from 'uplot';
import { kMinus } from './format.js';

/** Decimals that show a tick increment exactly (0.0005 → 4, 2.5 → 1, 10 → 0). */
function tickDecimals(incr) {
  for (let d = 0; d < 15; d++) {
    const s = incr * 10 ** d;
    // Whole, and not by rounding to 0 (5e-7 is not "0 decimals").
    if (Math.round(s) !== 0 && Math.abs(s - Math.round(s)) < 1e-6 * Math.max(1, Math.abs(s))) return d;
  }
  return 15;
}

/** Tick labels with the increment's decimals and a real minus sign ("−0.0005", never "−0"). */
export function tickValues(u, splits, axisIdx, space, incr) {
  const d = tickDecimals(incr);
  return splits.map((v) => {
    if (v === null || v === undefined) return '';
    const s = Math.abs(v).toFixed(d);
    return Number(s) === 0 ? '0' : v < 0 ? kMinus + s : s;
  });
}

/**
 * The y axis's width from its widest tick label, measured with the canvas's own font (so
 * "−0.0005" is never clipped; a fixed 50 px cut the minus sign off), plus the tick and the gap.
 * uPlot calls it again while sizes change; the third call settles.
 */
export function fitAxisSize(u, values, axisIdx, cycleNum) {
  const axis = u.axes[axisIdx];
  if (cycleNum > 1) return axis._size;
  const base = (axis.ticks?.show === false ? 0 : axis.ticks?.size ?? 10) + (axis.gap ?? 5) + 4;
  if (!values?.length) return base + 36;
  const [font, px, css] = axis.font;
  u.ctx.save();
  u.ctx.font = font;
  let w = 0;
  for (const v of values) if (v) w = Math.max(w, u.ctx.measureText(String(v)).width);
  u.ctx.restore();
  return Math.ceil(base + (w * css) / px);
}

/**
 * A y range at least minSpan wide: uPlot finds no axis increment for a span like 1e-20 (a state
 * that is zero but for rounding), and would throw while drawing. symmetric: centred on 0, so two
 * scales of signed errors (mm on the left, ° on the right) share their zero line.
 */
/** The least 1, 2 or 5 × 10^k at or above x > 0. */
export function niceAbove(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  for (const m of [1, 2, 5, 10]) if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

export function rangeAtLeast(minSpan, symmetric = false) {
  return (u, min, max) => {
    if (!Number.isFinite(min) || !Number.isFinite(max)) return [-minSpan, minSpan];
    if (symmetric) {
      const m = Math.max(Math.abs(min), Math.abs(max), minSpan / 2);
      let [, hi] = uPlot.rangeNum(-m, m, 0.1, true);
      // A short chart (presentation mode's, a phone's) has room for one increment each side of
      // 0: end the range on a 1-2-5 number, itself an increment, so ±hi are ticks and "0" is
      // never the only one.
      if (u?.bbox && u.bbox.height / (devicePixelRatio || 1) < 90) hi = niceAbove(hi);
      return [-hi, hi];
    }
    if (max - min < minSpan) {
      const c = (min + max) / 2;
      min = c - minSpan / 2;
      max = c + minSpan / 2;
    }
    return uPlot.rangeNum(min, max, 0.1, true);
  };
}

/**
 * The y ticks' least spacing: uPlot's 30 px, less on a short chart (presentation mode's, a
 * phone's) so that it still gets two or three ticks, never closer than a label's digits are
 * tall (about 0.75 of the font size; 0.85 leaves a gap).
 */
function ySpace(px) {
  return (u, axisIdx, min, max, dim) => Math.max(Math.ceil(0.85 * px), Math.min(30, dim / 3));
}

/**
 * Axis options shared by the run plots and the comparison; unit2 adds a right-hand axis on the
 * scale 'y2' (the tracking errors' ψ in degrees beside x, y, z in mm).
 */
export function axesFor(unit, px = 12, unit2 = null) {
  const font = `${px}px system-ui, "DejaVu Sans", sans-serif`;
  const labelFont = `bold ${font}`;
  const space = ySpace(px);
  const axes = [
    { label: 't [s]', labelSize: px + 4, size: px + 16, font, labelFont, values: tickValues },
    { label: unit ? `[${unit}]` : null, labelSize: unit ? px + 4 : 0, size: fitAxisSize, space, font, labelFont, values: tickValues },
  ];
  if (unit2) {
    axes.push({ scale: 'y2', side: 1, grid: { show: false }, label: `[${unit2}]`, labelSize: px + 4, size: fitAxisSize,
      space, font, labelFont, values: tickValues });
  }
  return axes;
}
