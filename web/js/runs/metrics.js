// A run's metrics as the run list and the run details show them: the headline position RMSE, the
// metric cards and the full tables with units.
import { el, fmtDeg, fmtMetric, kAxisNames, kPerAxis, kScalars, metricShownUnit } from '../core/format.js';

/**
 * The run list's headline metric: the 3D position RMSE, √(rmse_x² + rmse_y² + rmse_z²), which is
 * exactly the RMS of the position error's norm ‖p − p_d‖ over the run. One number per run ranks
 * runs at a glance in a 340 px sidebar, where three per-axis numbers of different magnitudes
 * would not line up; the per-axis values are in the row's title and in the run's details.
 */
export function positionRmse(rmse) {
  if (!rmse || ![rmse.x, rmse.y, rmse.z].every((v) => typeof v === 'number' && Number.isFinite(v))) return null;
  return Math.hypot(rmse.x, rmse.y, rmse.z);
}

/** The headline metrics as cards: RMSE x, y, z, position, ψ, max tilt, thrusts, saturation, energy, realtime factor. */
export function metricCards(m) {
  const r = m.rmse ?? {};
  const pos = positionRmse(r);
  const card = (label, value, sub, title) => el('div', { class: 'card', title: title ?? null },
    el('div', { class: 'card-label' }, label), el('div', { class: 'card-value' }, value), sub ? el('div', { class: 'card-sub' }, sub) : null);
  const cards = [
    card('RMSE x', fmtMetric('rmse/x', r.x)),
    card('RMSE y', fmtMetric('rmse/y', r.y)),
    card('RMSE z', fmtMetric('rmse/z', r.z)),
    card('RMSE position', pos === null ? '–' : fmtMetric('rmse/x', pos), '√(x² + y² + z²)'),
    card('RMSE ψ', fmtMetric('rmse/psi', r.psi)),
    card('max tilt', fmtDeg(m.max_tilt), fmtMetric('max_tilt', m.max_tilt), 'acos(cos φ cos θ), the largest over the run'),
    card('min thrust', fmtMetric('min_thrust', m.min_thrust), 'a rotor, t ≥ 1 s'),
    card('max thrust', fmtMetric('max_thrust', m.max_thrust), 'a rotor, t ≥ 1 s'),
    card('saturation', fmtMetric('saturation_fraction', m.saturation_fraction), 'at a thrust limit'),
    card('energy', fmtMetric('energy', m.energy), '∫ΣF^1.5 dt'),
    card('realtime factor', fmtMetric('realtime_factor', m.realtime_factor), 'sim s per wall s'),
  ];
  return el('div', { class: 'cards', 'data-testid': 'metric-cards' }, cards);
}

/**
 * One run's metrics: the per-axis ones in a table with columns x y z φ θ ψ and the unit of each
 * row, then the scalars in their own two-column table (metric, value with unit). Both carry
 * data-testid="metrics"; every cell has its raw value in data-value.
 */
export function metricsTables(m) {
  const perAxis = [...kPerAxis.filter((k) => m[k] && typeof m[k] === 'object'),
    ...Object.keys(m).filter((k) => !kPerAxis.includes(k) && m[k] && typeof m[k] === 'object')];
  // Two per-axis tables, translation (x, y, z) and rotation (φ, θ, ψ): each has one unit per row
  // and four columns, so it fits a phone's width without a scroll bar.
  const cell = (k, v) => el('td', { class: 'num', 'data-value': v === null || v === undefined ? '' : String(v),
    title: v === null ? 'undefined for this axis (no reference step to settle after)' : null }, fmtMetric(k, v, 3, { unit: false }));
  const axisTable = (axes, probe, caption) => el('table', { class: 'metrics axes', 'data-testid': 'metrics' },
    el('caption', {}, caption),
    el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'metric'), el('th', { scope: 'col', class: 'unit' }, 'unit'),
      axes.map((a) => el('th', { scope: 'col', class: 'num' }, kAxisNames[a])))),
    el('tbody', {}, perAxis.map((k) => el('tr', { 'data-metric': k },
      el('th', { scope: 'row' }, el('span', { class: 'm-name' }, k), el('span', { class: 'm-unit', 'aria-hidden': 'true' }, metricShownUnit(k, probe))),
      el('td', { class: 'unit' }, metricShownUnit(k, probe) || '–'),
      axes.map((a) => cell(k, m[k][a]))))));
  const lin = axisTable(['x', 'y', 'z'], 'x', 'position x, y, z');
  const ang = axisTable(['phi', 'theta', 'psi'], 'phi', 'attitude φ, θ, ψ');
  const scalars = [...kScalars.filter((k) => k in m),
    ...Object.keys(m).filter((k) => !kScalars.includes(k) && (m[k] === null || typeof m[k] !== 'object'))];
  const scalarTable = el('table', { class: 'metrics scalars', 'data-testid': 'metrics' },
    el('thead', {}, el('tr', {}, el('th', { scope: 'col' }, 'metric'), el('th', { scope: 'col', class: 'num' }, 'value'))),
    el('tbody', {}, scalars.map((k) => el('tr', { 'data-metric': k },
      el('th', { scope: 'row' }, k),
      el('td', { class: 'num', 'data-value': String(m[k]) }, fmtMetric(k, m[k]),
        k === 'max_tilt' && typeof m[k] === 'number' ? el('span', { class: 'alt' }, ` (${fmtDeg(m[k])})`) : null)))));
  return el('div', { class: 'metrics-tables' }, el('div', { class: 'scroll-x' }, lin, ang), el('div', { class: 'scroll-x' }, scalarTable));
}

/** Back-compatible name: the metrics tables of a run. */
export const metricsTable = metricsTables;
