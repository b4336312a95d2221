// The compare view's type-reduced intervals: for one axis, F̂ (or ĝ) of every run that has them
// as its crisp value with the band [y_l, y_r] shaded in the run's colour (telemetry columns
// Fhat_<axis>, Fhat_yl_<axis>, Fhat_yr_<axis>; ghat_… the same), so runs flown with different
// footprints of uncertainty (and T1, whose band is a line) show what the footprint does to the
// estimate. Runs without estimates (smc, pid) or recorded before the interval columns are named
// and left out.
import uPlot from 'uplot';
import { fitAxisSize, rangeAtLeast, tickValues } from '../core/axes.js';
import { el, fmt, kDegPerRad } from '../core/format.js';

export const kBandAxes = [['x', 'x'], ['y', 'y'], ['z', 'z'], ['phi', 'φ'], ['theta', 'θ'], ['psi', 'ψ']];
// The angles' F̂ in degrees (the API's rad/s² × 180/π), as on the Live plot; ĝ's in the metrics' units.
const kUnits = {
  F: { x: 'm/s²', y: 'm/s²', z: 'm/s²', phi: '°/s²', theta: '°/s²', psi: '°/s²' },
  g: { x: 'm/s²', y: 'm/s²', z: '1/kg', phi: '1/(kg m²)', theta: '1/(kg m²)', psi: '1/(kg m²)' },
};
const kAngle = new Set(['phi', 'theta', 'psi']);
/** The factor from the API's value to the one shown. */
export const bandScale = (which, axis) => (which === 'F' && kAngle.has(axis) ? kDegPerRad : 1);

/** The columns of one estimate: crisp value and the two ends. */
export function bandColumns(which, axis) {
  const p = which === 'F' ? 'Fhat' : 'ghat';
  return { value: `${p}_${axis}`, yl: `${p}_yl_${axis}`, yr: `${p}_yr_${axis}` };
}

/**
 * Builds the section in `container`: its selects, the plot, the note of runs left out.
 * @param {{runs: object[], grid: number[], resample: Function, font: string, height: number,
 *          width: (div) => number, plugins: object[], sync: string}} o
 * @returns {{u: uPlot, div: HTMLElement} | null} the chart (for resize and destroy), null when no run has intervals
 */
export function bandSection(container, o) {
  const shown = o.runs.filter((r) => r.tr.has(bandColumns('F', 'x').yl));
  const left = o.runs.filter((r) => !shown.includes(r));
  const note = left.length
    ? el('p', { class: 'hint', 'data-testid': 'compare-bands-left-out' },
      `Without type-reduced intervals (no estimates, or recorded before they were): ${left.map((r) => r.short).join(', ')}.`)
    : null;
  if (!shown.length) {
    container.append(el('section', { class: 'compare-bands', 'data-testid': 'compare-bands', 'data-runs': '' },
      el('h3', {}, 'type-reduced intervals'), note ?? el('p', { class: 'hint' }, 'No run has them.')));
    return null;
  }
  const axisSel = el('select', { 'data-testid': 'compare-band-axis', 'aria-label': 'axis of the interval shown' },
    kBandAxes.map(([a, sym]) => el('option', { value: a }, sym)));
  const whichSel = el('select', { 'data-testid': 'compare-band-which', 'aria-label': 'estimate whose interval is shown' },
    el('option', { value: 'F' }, 'F̂ (drift)'), el('option', { value: 'g' }, 'ĝ (gain)'));
  const div = el('div', { class: 'plot', 'data-plot': 'band' });
  // One entry per run (its colour, its name), not uPlot's three per run (value, y_l, y_r): the
  // shading is the interval, said once.
  const legend = el('ul', { class: 'band-legend', 'data-testid': 'compare-band-legend' },
    shown.map((r) => el('li', {}, el('span', { class: 'swatch', style: `background:${r.color}` }), r.short)),
    el('li', { class: 'muted' }, 'line: the estimate ½(y_l + y_r); shaded: its interval [y_l, y_r]'));
  const widthsLine = el('p', { class: 'band-widths', 'data-testid': 'compare-band-widths' });
  const section = el('section', { class: 'compare-bands', 'data-testid': 'compare-bands', 'data-runs': shown.map((r) => r.id).join(',') },
    el('h3', {}, 'type-reduced intervals [y_l, y_r] (shaded) around the estimate'),
    el('div', { class: 'actions' }, el('label', {}, 'axis ', axisSel), ' ', el('label', {}, 'estimate ', whichSel)),
    legend, div, widthsLine, note);
  container.append(section);

  const data = () => {
    const out = [o.grid];
    for (const r of shown) {
      const c = bandColumns(whichSel.value, axisSel.value);
      const k = bandScale(whichSel.value, axisSel.value);
      const t = r.tr.column('t');
      for (const name of [c.value, c.yl, c.yr]) {
        const v = o.resample(t, r.tr.column(name), o.grid);
        out.push(k === 1 ? v : v.map((x) => (x == null ? x : k * x)));
      }
    }
    return out;
  };
  const title = () => {
    const sym = kBandAxes.find(([a]) => a === axisSel.value)[1];
    return `${whichSel.value === 'F' ? 'F̂' : 'ĝ'}_${sym} and its interval`;
  };
  const yLabel = () => `${whichSel.value === 'F' ? 'F̂' : 'ĝ'} [${kUnits[whichSel.value][axisSel.value]}]`;
  const series = [{ label: 't [s]', value: (_, v) => (v == null ? '–' : fmt(v, 4)) }];
  const bands = [];
  shown.forEach((r, k) => {
    const v = (_, x) => (x == null ? '–' : fmt(x, 4));
    series.push({ label: r.label, stroke: r.color, width: 1.5, points: { show: false }, value: v });
    series.push({ label: `${r.short} y_l`, stroke: r.color, width: 0.5, dash: [3, 3], points: { show: false }, value: v });
    series.push({ label: `${r.short} y_r`, stroke: r.color, width: 0.5, dash: [3, 3], points: { show: false }, value: v });
    bands.push({ series: [3 * k + 3, 3 * k + 2], fill: `${r.color}2e` });
  });
  const u = new uPlot({
    title: title(), width: o.width(div), height: o.height,
    cursor: { sync: { key: o.sync } },
    scales: { x: { time: false }, y: { range: rangeAtLeast(1e-6) } },
    axes: [
      { label: 't [s]', labelSize: 16, size: 30, font: o.font, labelFont: o.font, values: tickValues },
      { label: yLabel(), labelSize: 18, labelFont: o.font, font: o.font, size: fitAxisSize, values: tickValues },
    ],
    series, bands, plugins: o.plugins, legend: { show: false },
  }, data(), div);
  // What is drawn, for tests and screen readers: each run's widest band on the grid.
  const describe = (d) => {
    const widths = shown.map((r, k) => {
      let w = 0;
      const lo = d[3 * k + 2], hi = d[3 * k + 3];
      for (let i = 0; i < lo.length; i++) if (lo[i] != null && hi[i] != null) w = Math.max(w, Math.abs(hi[i] - lo[i]));
      return w;
    });
    div.dataset.widths = JSON.stringify(widths);
    // The interval's mean width over the flight, per run: what the footprint changes, in numbers.
    const means = shown.map((r, k) => {
      let sum = 0, n = 0;
      const lo = d[3 * k + 2], hi = d[3 * k + 3];
      for (let i = 0; i < lo.length; i++) if (lo[i] != null && hi[i] != null) { sum += Math.abs(hi[i] - lo[i]); n++; }
      return n ? sum / n : null;
    });
    widthsLine.dataset.means = JSON.stringify(means);
    const unit = kUnits[whichSel.value][axisSel.value];
    widthsLine.textContent = `${title().replace(' and its interval', '')}: mean interval width ${shown.map((r, k) =>
      `${r.short} ${means[k] === 0 ? '0 (a line)' : `${fmt(means[k], 3)} ${unit}`}`).join(' · ')}; widest ${shown.map((r, k) => fmt(widths[k], 3)).join(', ')} ${unit}`;
    div.setAttribute('aria-label', `${title()}: widest interval ${shown.map((r, k) => `${r.short} ${fmt(widths[k], 3)}`).join(', ')}`);
  };
  describe(u.data);
  const update = () => {
    u.setData(data());
    describe(u.data);
    u.root.querySelector('.u-title').textContent = title();
    u.axes[1].label = yLabel();
    u.redraw(false, true);
    div.dataset.axis = axisSel.value;
    div.dataset.which = whichSel.value;
  };
  div.dataset.axis = axisSel.value;
  div.dataset.which = whichSel.value;
  axisSel.addEventListener('change', update);
  whichSel.addEventListener('change', update);
  return { u, div };
}
