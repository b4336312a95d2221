// The one label table of the server (GET /api/labels, server/engine/labels.cpp): every metric
// ("rmse/x" → "RMSE x", m) and every config field ("/disturbances/wind_scale" → "wind scale", ×)
// with its human label and unit. Fetched once per page; until it has arrived (or if it cannot be)
// the lookups answer with the key itself, so nothing waits on it to draw, and views that build
// after data arrives await `labelsReady` first.
import { metricShownUnit } from '../core/format.js';

const metrics = new Map();
const fields = new Map();

export const labelsReady = (async () => {
  try {
    const r = await fetch('/api/labels');
    if (!r.ok) return false;
    const body = await r.json();
    for (const m of body.metrics ?? []) metrics.set(m.path, m);
    for (const f of body.fields ?? []) fields.set(f.pointer, f);
    return true;
  } catch {
    return false;
  }
})();

/** A metric's label: metricLabel('rmse/x') = 'RMSE x'; a path the table lacks reads as itself. */
export function metricLabel(path) { return metrics.get(path)?.label ?? path; }

/** How a metric is computed (for a title), '' when unknown. */
export function metricMeaning(path) { return metrics.get(path)?.meaning ?? ''; }

/** The unit a metric is shown in: the table's, fractions as %; the formatter's when the table lacks it. */
export function metricUnitShown(path) {
  const m = metrics.get(path);
  if (!m) return metricShownUnit(path);
  return m.unit === '1' ? '%' : m.unit;
}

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

/** A field's unit ('' when none or unknown). */
export function fieldUnit(pointer) { return fieldInfo(pointer)?.unit ?? ''; }

/** "wind scale [×]", "mass [kg]", "fault t [s]": the label with its unit. */
export function fieldTitle(pointer) {
  const u = fieldUnit(pointer);
  return u ? `${fieldLabel(pointer)} [${u}]` : fieldLabel(pointer);
}
