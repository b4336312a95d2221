// The lessons' answer templates (lessons/README.md): text with {…} placeholders over a lesson's
// runs, filled from the student's own runs (GET /api/runs/{id}). Nothing is evaluated as code: a
// placeholder is a path, optionally a function of paths, optionally a unit, looked up by hand.
// The server checks the same grammar when it loads a lesson (server/service/lesson_template.cpp).

import { kMinus, timesTenTo } from '../core/format.js';

/** Each unit: the factor from the API's SI value, and the text after the number. */
export const kUnits = {
  m: [1, ' m'], cm: [100, ' cm'], mm: [1000, ' mm'], s: [1, ' s'], ms: [1000, ' ms'],
  rad: [1, ' rad'], mrad: [1000, ' mrad'], deg: [180 / Math.PI, '°'], '%': [100, ' %'], N: [1, ' N'], kg: [1, ' kg'],
};

/** Three significant digits, trailing zeros dropped, a real minus, ×10ⁿ outside 10⁻⁴…10⁶;
 *  integers in full. */
export function formatNumber(v) {
  if (!Number.isFinite(v)) return '–';
  if (Number.isInteger(v) && Math.abs(v) < 1e9) return (v < 0 ? kMinus : '') + String(Math.abs(v));
  const a = Math.abs(v);
  let s;
  if (a !== 0 && (a < 1e-4 || a >= 1e6)) {
    const [m, e] = a.toExponential(2).split('e');
    s = m.replace(/\.?0+$/, '') + timesTenTo(e);
  } else {
    s = String(Number(a.toPrecision(3)));
    if (s.includes('e')) s = a.toFixed(0);
  }
  return (v < 0 && s !== '0' ? kMinus : '') + s;
}

/** The value at `path` (run.root.field…) among `runs` ({key: {run, label}}); undefined when the
 *  run has no such value (not finished, another controller's metric, no such event). */
export function lookup(path, runs) {
  const [key, root, ...rest] = path.split('.');
  const run = runs[key]?.run;
  if (!run) return undefined;
  if (root === 'status' || root === 'sim_time') return run[root] ?? undefined;
  if (root === 'events') {
    const [kind, what] = rest;
    const list = (run.events ?? []).filter((e) => e.kind === kind);
    if (what === 'count') return list.length;
    return list.length ? (list[0][what] ?? undefined) : undefined;
  }
  if (root === 'event_counts') return run.event_counts?.[rest[0]] ?? 0;
  let v = run[root];
  for (const seg of rest) {
    if (v === null || typeof v !== 'object' || !Object.hasOwn(v, seg)) return undefined;
    v = v[seg];
  }
  return v === null ? undefined : v;
}

/** Splits a template into parts: {text} and {placeholder, paths, fn, unit}. Brace errors (which
 *  the server refuses anyway) are kept as text. */
export function parse(template) {
  const parts = [];
  let text = '';
  for (let i = 0; i < template.length; i++) {
    const c = template[i];
    if ((c === '{' || c === '}') && template[i + 1] === c) { text += c; i++; continue; }
    const end = c === '{' ? template.indexOf('}', i + 1) : -1;
    if (end < 0) { text += c; continue; }
    if (text) parts.push({ text });
    text = '';
    let body = template.slice(i + 1, end);
    let unit = '';
    let fn = '';
    const bar = body.indexOf('|');
    if (bar >= 0) { unit = body.slice(bar + 1); body = body.slice(0, bar); }
    const colon = body.indexOf(':');
    if (colon >= 0) { fn = body.slice(0, colon); body = body.slice(colon + 1); }
    parts.push({ placeholder: template.slice(i, end + 1), paths: body.split(','), fn, unit });
    i = end;
  }
  if (text) parts.push({ text });
  return parts;
}

function withUnit(v, unit) {
  if (typeof v !== 'number') return String(v);
  const [k, suffix] = kUnits[unit] ?? [1, ''];
  return formatNumber(v * k) + suffix;
}

/**
 * One placeholder's text from the runs: {text, value (a number, when it is one), missing: the
 * paths without a value}.
 */
export function evaluate(part, runs) {
  const values = part.paths.map((p) => lookup(p, runs));
  const missing = part.paths.filter((_, i) => values[i] === undefined);
  if (missing.length) return { text: '–', value: null, missing };
  const [a, b] = values;
  const num = values.every((v) => typeof v === 'number');
  const needsNumbers = part.fn && !num;
  if (needsNumbers) return { text: '–', value: null, missing: part.paths };
  switch (part.fn) {
    case '': return { text: withUnit(a, part.unit), value: typeof a === 'number' ? a : null, missing };
    case 'ratio': return b === 0 ? { text: '–', value: null, missing: [part.paths[1]] } : { text: `${formatNumber(a / b)}×`, value: a / b, missing };
    case 'diff': return { text: withUnit(a - b, part.unit), value: a - b, missing };
    case 'pct': {
      if (b === 0) return { text: '–', value: null, missing: [part.paths[1]] };
      const p = (a - b) / Math.abs(b);
      return { text: `${p > 0 ? '+' : ''}${formatNumber(p * 100)} %`, value: p, missing };
    }
    case 'cmp': return { text: a < b ? 'lower than' : a > b ? 'higher than' : 'equal to', value: null, missing };
    case 'lowest':
    case 'highest': {
      let best = 0;
      values.forEach((v, i) => { if (part.fn === 'lowest' ? v < values[best] : v > values[best]) best = i; });
      const key = part.paths[best].split('.')[0];
      return { text: runs[key]?.label ?? key, value: null, missing };
    }
    default: return { text: part.placeholder, value: null, missing };
  }
}

/** Fills `template` into `node` (textContent only, never HTML): each placeholder a span carrying
 *  its path, unit and raw value for whoever checks it. Returns the paths that had no value. */
export function render(node, template, runs) {
  node.replaceChildren();
  const missing = [];
  for (const part of parse(template)) {
    if (part.text !== undefined) { node.append(part.text); continue; }
    const r = evaluate(part, runs);
    const span = document.createElement('span');
    span.className = 'ls-val';
    span.textContent = r.text;
    span.dataset.placeholder = part.placeholder;
    if (r.value !== null) span.dataset.value = String(r.value);
    if (r.missing.length) {
      span.classList.add('missing');
      span.title = `no value yet for ${r.missing.join(', ')}`;
      missing.push(...r.missing);
    }
    node.append(span);
  }
  return missing;
}
