// Comparisons of one run's forms against a reference, value by value, through the Tally.
//
// What each form promises, and so how it is compared:
//   - the store keeps each row's doubles; the JSON download, the stream's rows and the MCAP
//     messages write them with nlohmann::json or std::to_chars, the CSV with std::to_chars: all
//     shortest round-trip text, so every number is compared bit for bit (Object.is);
//   - JSON has no NaN or infinity: the JSON forms write null, the CSV nan, inf, -inf; a null
//     matches a number that is not finite (harness.sameLeaf);
//   - MCAP and Foxglove times are integer nanoseconds: log_time = round(start · 1e9) +
//     round(t · 1e9) (export/mcap_export.hpp), so times relative to the run's start are compared
//     exactly as round(t · 1e9), never as doubles;
//   - timing figures (wall and CPU time, the real-time factor) differ from flight to flight and
//     are left out (harness.isTimingKey).
import { isTimingKey } from './harness.mjs';
import { tNs } from './forms.mjs';

/** Topics that are not one message a row of telemetry columns. */
export const NON_ROW_TOPICS = new Set(['/tf', '/scene', '/events', '/metrics']);

const fmtT = (t) => (typeof t === 'number' ? `t=${t}` : `t=?`);

/** Rows {columns, rows} against the reference rows, cell by cell; the count and the columns first. */
export function compareRows(tally, form, got, ref) {
  tally.check(form, 'same columns, in the same order', JSON.stringify(got.columns) === JSON.stringify(ref.columns),
    `${got.columns.length} columns [${got.columns.slice(0, 4)}...] vs reference ${ref.columns.length}` +
    ` (only here: ${got.columns.filter((c) => !ref.columns.includes(c))}; only in the reference: ${ref.columns.filter((c) => !got.columns.includes(c))})`);
  tally.check(form, 'as many rows as the reference', got.rows.length === ref.rows.length, `${got.rows.length} rows, reference ${ref.rows.length}`);
  const idx = got.columns.map((c) => ref.columns.indexOf(c));
  const n = Math.min(got.rows.length, ref.rows.length);
  for (let i = 0; i < n; i++) {
    const g = got.rows[i];
    const r = ref.rows[i];
    tally.check(form, 'row width', g.length === got.columns.length, `row ${i} (${fmtT(r[0])}) has ${g.length} values for ${got.columns.length} columns`);
    for (let j = 0; j < got.columns.length; j++) {
      if (idx[j] < 0) continue;
      tally.value(form, `row ${i} (${fmtT(r[0])})`, got.columns[j], g[j], r[idx[j]]);
    }
  }
}

/** The rows with from ≤ t ≤ to (the store's inclusive window). */
export function sliceRows(ref, from, to) {
  return { columns: ref.columns, rows: ref.rows.filter((r) => r[0] >= from && r[0] <= to) };
}

/**
 * The one-message-a-row topics of an MCAP file or live feed against the reference rows: each
 * message's fields are telemetry columns (named as in the CSV), each topic has one message a
 * row, and each message's time relative to `start` is round(t · 1e9). Every column must be in
 * some topic.
 */
export function compareRowTopics(tally, form, messages, ref, start) {
  const col = new Map(ref.columns.map((c, i) => [c, i]));
  const covered = new Set();
  for (const [topic, list] of messages) {
    if (NON_ROW_TOPICS.has(topic)) continue;
    tally.check(form, `${topic}: one message a row`, list.length === ref.rows.length, `${list.length} messages, ${ref.rows.length} rows`);
    const n = Math.min(list.length, ref.rows.length);
    for (let i = 0; i < n; i++) {
      const m = list[i];
      const r = ref.rows[i];
      const where = `${topic} message ${i} (${fmtT(r[0])})`;
      tally.value(form, where, 'log time - start [ns]', m.logTime - start, tNs(r[0]), `${topic} log time`);
      if (m.publishTime !== undefined) tally.value(form, where, 'publish time = log time', m.publishTime, m.logTime, `${topic} publish time`);
      for (const [k, v] of Object.entries(m.json)) {
        if (!col.has(k)) {
          tally.check(form, `${topic}: fields are telemetry columns`, false, `${where}: field ${k} is no column`);
          continue;
        }
        covered.add(k);
        tally.value(form, where, k, v, r[col.get(k)], `${topic}/${k}`);
      }
    }
  }
  const missing = ref.columns.filter((c) => !covered.has(c));
  tally.check(form, 'every telemetry column is in some topic', missing.length === 0 || ref.rows.length === 0, `not in any topic: ${missing.join(', ')}`);
}

/**
 * A message with its `timestamp` fields ({sec, nsec}, the foxglove.* times) made relative to
 * `start`, so files of flights that began at other moments compare (durations such as a scene
 * entity's `lifetime` stay as they are).
 */
export function relativeStamps(v, start) {
  if (Array.isArray(v)) return v.map((x) => relativeStamps(x, start));
  if (v === null || typeof v !== 'object') return v;
  return Object.fromEntries(Object.entries(v).map(([k, x]) =>
    [k, k === 'timestamp' && x && typeof x === 'object' && 'sec' in x && 'nsec' in x
      ? `${BigInt(x.sec) * 1000000000n + BigInt(x.nsec) - start} ns after the start` : relativeStamps(x, start)]));
}

/**
 * Messages of `topics` against the reference's: the same topics, as many messages per topic,
 * the same times relative to each one's start, the same JSON (stamps relative too). `skip(topic,
 * path)` leaves paths out.
 */
export function compareTopics(tally, form, got, gotStart, ref, refStart, topics, skip = () => false) {
  for (const topic of topics) {
    const g = got.get(topic) ?? [];
    const r = ref.get(topic) ?? [];
    tally.check(form, `${topic}: as many messages as the reference`, g.length === r.length, `${g.length} messages, reference ${r.length}`);
    for (let i = 0; i < Math.min(g.length, r.length); i++) {
      const rel = r[i].logTime - refStart;
      const where = `${topic} message ${i} (reference at ${rel} ns)`;
      tally.value(form, where, 'log time - start [ns]', g[i].logTime - gotStart, rel, `${topic} log time`);
      tally.deep(form, where, relativeStamps(g[i].json, gotStart), relativeStamps(r[i].json, refStart), (p) => skip(topic, p), '', null);
    }
  }
}

/** The topic sets of two forms. */
export function compareTopicSets(tally, form, gotTopics, refTopics) {
  const g = [...gotTopics].sort();
  const r = [...refTopics].sort();
  tally.check(form, 'the same topics as the reference', JSON.stringify(g) === JSON.stringify(r),
    `only here: [${g.filter((x) => !r.includes(x))}], only in the reference: [${r.filter((x) => !g.includes(x))}]`);
}

// ---- events: {t (s) or ns (relative BigInt), kind, text} ----------------------------------------

const text = (d) => (typeof d === 'string' ? d : d === undefined ? undefined : JSON.stringify(d));

/** Events of a JSON form ({t, kind, detail}: REST, stream, the CLI's JSON). */
export const jsonEvents = (list) => list.map((e) => ({ t: e.t, kind: e.kind, text: text(e.detail) }));
/** Events of an MCAP file or the live feed (/events, foxglove.Log: name = kind, message = text). */
export const logEvents = (list, start) => list.map((m) => ({ ns: m.logTime - start, kind: m.json.name, text: m.json.message, level: m.json.level }));

/** Events against the reference events (a JSON form): count, then kind, text and time of each. */
export function compareEvents(tally, form, got, ref) {
  tally.check(form, 'as many events as the reference', got.length === ref.length,
    `${got.length} events [${got.map((e) => e.kind)}], reference ${ref.length} [${ref.map((e) => e.kind)}]`);
  for (let i = 0; i < Math.min(got.length, ref.length); i++) {
    const where = `event ${i} (${ref[i].kind} at t=${ref[i].t})`;
    tally.value(form, where, 'kind', got[i].kind, ref[i].kind, 'event kind');
    tally.value(form, where, 'text', got[i].text, ref[i].text, 'event text');
    if (got[i].ns !== undefined) tally.value(form, where, 'time - start [ns]', got[i].ns, tNs(ref[i].t), 'event time');
    else tally.value(form, where, 't', got[i].t, ref[i].t, 'event time');
  }
}

// ---- metrics -------------------------------------------------------------------------------------

/** Metrics against the reference's, leaf by leaf, timing figures left out. */
export function compareMetrics(tally, form, got, ref, where = 'metrics') {
  if (!tally.check(form, 'has metrics', got !== null && typeof got === 'object', `got ${JSON.stringify(got)?.slice(0, 100)}`)) return;
  tally.deep(form, where, got, ref, (p) => isTimingKey(p.split('/').pop()));
}

/** Every numeric (or null) leaf of a metrics object as "a/b" paths, as sweep specs name them. */
export function metricPaths(m, prefix = '') {
  const out = [];
  for (const [k, v] of Object.entries(m)) {
    const p = prefix ? `${prefix}/${k}` : k;
    if (v !== null && typeof v === 'object') out.push(...metricPaths(v, p));
    else if (typeof v === 'number' || typeof v === 'string' || v === null) out.push(p);  // verdict/cause is a word
  }
  return out;
}

export const metricAt = (m, p) => p.split('/').reduce((o, k) => (o && typeof o === 'object' ? o[k] : undefined), m);
