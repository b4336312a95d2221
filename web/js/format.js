// Number and metric formatting shared by the run list, details and comparison.
export function fmt(v, digits = 4) {
  if (v === null || v === undefined) return '–';
  if (typeof v !== 'number') return String(v);
  if (!Number.isFinite(v)) return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a < 1e-3 || a >= 1e6) return v.toExponential(digits - 2);
  return Number(v.toPrecision(digits)).toString();
}

export const kMetricAxes = ['x', 'y', 'z', 'phi', 'theta', 'psi'];
export const kPerAxis = ['rmse', 'iae', 'ise', 'itae', 'max_abs_error', 'settling_time', 'overshoot', 'ghat'];
export const kScalars = ['max_tilt', 'min_thrust', 'max_thrust', 'chattering', 'saturation_fraction', 'effort',
  'energy', 'steps', 'wall_time_s', 'realtime_factor'];

export function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'class') e.className = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c instanceof Node ? c : String(c));
  return e;
}
