// The one label table of the server (GET /api/labels, server/engine/labels.cpp): every metric
// ("rmse/x" → "RMSE x", m) and every config field ("/disturbances/wind_scale" → "wind scale", ×)
// with its human label and unit. Fetched once per page; until it has arrived (or if it cannot be)
// the lookups answer with the key itself, so nothing waits on it to draw, and views that build
// after data arrives await `labelsReady` first.
import { metricShownUnit, shownUnit, useServedUnits } from '../core/format.js';

const metrics = new Map();
const fields = new Map();

export const labelsReady = (async () => {
  try {
    const r = await fetch('/api/labels');
    if (!r.ok) return false;
    const body = await r.json();
    for (const m of body.metrics ?? []) metrics.set(m.path, m);
    for (const f of body.fields ?? []) fields.set(f.pointer, f);
    useServedUnits([...metrics.values()].filter((m) => typeof m.unit === 'string').map((m) => [m.path, m.unit]));
    return true;
  } catch {
    return false;
  }
})();

/** A metric's label: metricLabel('rmse/x') = 'RMSE x'; a path the table lacks reads as itself. */
export function metricLabel(path) { return metrics.get(path)?.label ?? path; }

/** How a metric is computed (for a title), '' when unknown. */
export function metricMeaning(path) { return metrics.get(path)?.meaning ?? ''; }

/**
 * The unit a metric is shown in: the table's (format.js reads it once it has arrived), fractions
 * as %, radians as degrees, so it is the unit fmtMetric scales the value to.
 */
export function metricUnitShown(path) { return metricShownUnit(path); }

/** "RMSE x [m]", "saturation [%]", "control steps"; × (a ratio) is left out, as a count's none. */
export function metricTitle(path) {
  const u = metricUnitShown(path);
  return u && u !== '×' ? `${metricLabel(path)} [${u}]` : metricLabel(path);
}

function lookup(pointer) {
  if (fields.has(pointer)) return { f: fields.get(pointer), item: null };
  // List items: a numeric segment is the list's index (*), but the last one may be an element
  // of a fixed-length array ("/disturbances/gusts/0/accel/1").
  const parts = String(pointer).split('/');
  for (let keep = parts.length - 1; keep >= -1; keep--) {
    let item = null;
    const p = parts.map((s, i) => {
      if (!/^\d+$/.test(s) || i === keep) return s;
      item ??= Number(s);
      return '*';
    }).join('/');
    if (fields.has(p)) return { f: fields.get(p), item };
  }
  return { f: null, item: null };
}

/** A config field's entry by its JSON Pointer, {pointer, label, unit, meaning}; null when unknown. */
export function fieldInfo(pointer) { return lookup(pointer).f; }

/** A field's label, "wind scale"; a list item's with its number, "t (faults 1)"; the pointer itself when unknown. */
export function fieldLabel(pointer) {
  const { f, item } = lookup(pointer);
  if (!f) return pointer;
  return item === null ? f.label : f.label.replace(/\)$/, ` ${item + 1})`);
}

/** A field's unit as the API takes it ('' when none or unknown): "rad" for an angle. */
export function fieldUnit(pointer) { return fieldInfo(pointer)?.unit ?? ''; }

// Frequencies given in rad/s (the command filter's natural frequency, the detector's bandwidth):
// ω in rad/s is how control texts write a frequency, not an angle turning, so it keeps its unit.
const kFrequency = /(^|\/)(wn|bandwidth)$/;

/**
 * How the dashboard shows a field: {unit, k}, its unit and the factor from the API's value
 * (angles in degrees: "/setpoint/.../psi" in rad → "°", k = 180/π); the API keeps radians, so
 * what a form sends is the shown value / k.
 */
export function fieldShown(pointer, config) {
  const u = apiUnit(String(pointer), config);
  if (kFrequency.test(String(pointer))) return { unit: u, k: 1 };
  // A whole fixed array ("m, m, m, rad"): each element's unit shown; the values are scaled per element.
  if (u.includes(', ')) return { unit: u.split(', ').map((e) => shownUnit(e).unit).join(', '), k: 1 };
  return shownUnit(u);
}

// The unit of one number where the table gives several: an element of a fixed array ("m, m, m,
// rad" for /reference/target/3 is rad), or a step's "m or rad" by the axis it steps (in config).
function apiUnit(pointer, config) {
  const u = fieldUnit(pointer);
  const parts = pointer.split('/');
  const last = parts[parts.length - 1];
  if (u.includes(', ') && /^\d+$/.test(last)) return u.split(', ')[Number(last)] ?? u;
  if (u === 'm or rad' && config) {
    const axis = parts.slice(1, -1).reduce((o, k) => o?.[k], config)?.axis;
    if (typeof axis === 'string') return ['phi', 'theta', 'psi'].includes(axis) ? 'rad' : 'm';
  }
  return u;
}

/** A field's unit as shown ('' when none or unknown): "°" for an angle. */
export function fieldUnitShown(pointer, config) { return fieldShown(pointer, config).unit; }

/** A field's API value in its shown unit (numbers only; anything else as it is). */
export function fieldShownValue(pointer, v, config) { return typeof v === 'number' ? v * fieldShown(pointer, config).k : v; }

/** "wind scale [×]", "mass [kg]", "fault t [s]", "max tilt [°]": the label with its shown unit. */
export function fieldTitle(pointer) {
  const u = fieldUnitShown(pointer);
  return u ? `${fieldLabel(pointer)} [${u}]` : fieldLabel(pointer);
}
