// The comparisons every server flight goes through, shared by the conformance tests: its rows in
// the CSV and JSON downloads (whole and from/to), the stream viewer's rows, the server's MCAP
// files and the live Foxglove feed; its events and metrics in each server form. The reference is
// the JSON download for rows, GET /api/runs/{id} for events and metrics, the server's whole MCAP
// file for the topics that are not rows (/tf, /scene, /events).
import { parseCsv, readMcap, startNs, tNs } from './forms.mjs';
import {
  compareEvents, compareMetrics, compareRowTopics, compareRows, compareTopicSets, compareTopics, jsonEvents, logEvents,
  relativeStamps, sliceRows,
} from './compare.mjs';

/** The file's /tf and /scene as the README describes them, against the rows. */
export function checkFileShape(tally, form, file, ref, start) {
  const tf = file.messages.get('/tf') ?? [];
  const scene = file.messages.get('/scene') ?? [];
  tally.check(form, '/tf: one message a row', tf.length === ref.rows.length, `${tf.length} messages, ${ref.rows.length} rows`);
  const ci = (c) => ref.columns.indexOf(c);
  // /scene at the scene rows: recorded row n is one when n is a multiple of
  // round(kScenePeriod / row period), kScenePeriod = 0.1 s (export/foxglove_messages.hpp). Each has
  // the vehicle, then the paths' piece since the last scene row (left out while it has fewer than
  // 2 points, so the first scene row has the vehicle alone).
  const period = ref.rows.length > 1 ? ref.rows[1][0] - ref.rows[0][0] : 0.1;
  const every = Math.max(1, Math.round(0.1 / period));
  const want = [];
  for (let n = 0; n < ref.rows.length; n += every) want.push(tNs(ref.rows[n][0]));
  const perTime = new Map();
  for (const m of scene) perTime.set(m.logTime - start, (perTime.get(m.logTime - start) ?? 0) + 1);
  const got = [...perTime.keys()];
  tally.check(form, '/scene: at every scene row (one each 0.1 s)', got.length === want.length, `${got.length} scene times, expected ${want.length}`);
  for (let i = 0; i < Math.min(got.length, want.length); i++) {
    tally.value(form, `/scene time ${i}`, 'log time - start [ns]', got[i], want[i], '/scene period');
    tally.value(form, `/scene time ${i}`, 'messages (the vehicle, then the paths but at the first)', perTime.get(got[i]), i === 0 ? 1 : 2, '/scene period');
  }
  const sceneTimes = new Set(scene.map((m) => m.logTime));
  for (let i = 0; i < Math.min(tf.length, ref.rows.length); i++) {
    const r = ref.rows[i];
    const where = `/tf message ${i} (t=${r[0]})`;
    const ts = tf[i].json.transforms ?? [];
    const base = ts.find((x) => x.parent_frame_id === 'world' && x.child_frame_id === 'base_link');
    if (!tally.check(form, '/tf: world → base_link in every message', !!base, where)) continue;
    tally.value(form, where, 'translation.x', base.translation.x, r[ci('x')], '/tf translation');
    tally.value(form, where, 'translation.y', base.translation.y, r[ci('y')], '/tf translation');
    tally.value(form, where, 'translation.z', base.translation.z, r[ci('z')], '/tf translation');
    // The quaternion is computed from φ, θ, ψ (Z-Y-X), not copied: its last bits depend on the
    // order of the operations, so it is checked to 1e-12 here; the other forms compare it exactly.
    const [h1, h2, h3] = [r[ci('phi')] / 2, r[ci('theta')] / 2, r[ci('psi')] / 2];
    const q = {
      w: Math.cos(h1) * Math.cos(h2) * Math.cos(h3) + Math.sin(h1) * Math.sin(h2) * Math.sin(h3),
      x: Math.sin(h1) * Math.cos(h2) * Math.cos(h3) - Math.cos(h1) * Math.sin(h2) * Math.sin(h3),
      y: Math.cos(h1) * Math.sin(h2) * Math.cos(h3) + Math.sin(h1) * Math.cos(h2) * Math.sin(h3),
      z: Math.cos(h1) * Math.cos(h2) * Math.sin(h3) - Math.sin(h1) * Math.sin(h2) * Math.cos(h3),
    };
    for (const k of ['w', 'x', 'y', 'z']) tally.near(form, where, `rotation.${k}`, base.rotation[k], q[k], 1e-12, '/tf rotation');
    const rotors = ts.filter((x) => x.parent_frame_id === 'base_link').length;
    const withScene = sceneTimes.has(tf[i].logTime);
    tally.value(form, where, 'rotor transforms (8 with each /scene, else 0)', rotors, withScene ? 8 : 0, '/tf rotors');
  }
}

/** A file cut between from and to holds the whole file's row messages in [from, to], and only those. */
export function checkSliceSpan(tally, form, slice, start, from, to) {
  let outside = 0;
  let first = '';
  for (const [topic, list] of slice.messages)
    for (const m of list) {
      const rel = m.logTime - start;
      if (rel < tNs(from) || rel > tNs(to)) {
        outside++;
        first ||= `${topic} at ${rel} ns`;
      }
    }
  tally.check(form, `every message between from=${from} and to=${to}`, outside === 0, `${outside} outside, first ${first}`);
}

/**
 * /tf's world → base_link of a slice against the whole file's for the rows in the window (one
 * /tf message a row; the rotors come with the slice's own scenes).
 */
export function compareSliceTf(tally, form, slice, whole, ref, start, from, to) {
  const pick = (m) => relativeStamps(m.json.transforms.find((x) => x.child_frame_id === 'base_link'), start);
  const inWindow = (whole.messages.get('/tf') ?? []).filter((m, i) => ref.rows[i] && ref.rows[i][0] >= from && ref.rows[i][0] <= to);
  const got = slice.messages.get('/tf') ?? [];
  tally.check(form, '/tf: the whole file\'s messages in the window', got.length === inWindow.length, `${got.length} vs ${inWindow.length}`);
  for (let i = 0; i < Math.min(got.length, inWindow.length); i++) {
    const where = `/tf message ${i} (reference at ${inWindow[i].logTime - start} ns)`;
    tally.value(form, where, 'log time', got[i].logTime, inWindow[i].logTime, '/tf log time');
    tally.deep(form, where, pick(got[i]), pick(inWindow[i]));
  }
}

export function compareSchemas(tally, form, got, ref) {
  for (const [topic, s] of ref) {
    const g = got.get(topic);
    if (!g) continue; // the topic sets are compared on their own
    tally.value(form, topic, 'schema name', g.name, s.name, 'schema name');
    tally.value(form, topic, 'schema text', g.text, s.text, 'schema text');
  }
}

/** The live feed's messages and schemas in the shape readMcap gives a file's. */
export function liveForm(fox) {
  return {
    messages: new Map([...fox.messages].map(([topic, list]) => [topic, list.map((m) => ({ logTime: m.logTime, json: m.json }))])),
    schemas: new Map([...fox.channels].map(([topic, c]) => [topic, { name: c.schemaName, text: c.schema }])),
    topics: new Map([...fox.channels].map(([topic, c]) => [topic, c.schemaName])),
  };
}

/** A server flight's forms, read: {ref (the JSON rows), sref (those in the slice), file, slice, live, start}. */
export async function serverForms(ctx, f, d, sc) {
  const ref = { columns: d.json.columns, rows: d.json.rows };
  return {
    ref,
    sref: sliceRows(ref, sc.slice.from, sc.slice.to),
    file: await readMcap(ctx, d.mcap),
    slice: await readMcap(ctx, d.sliceMcap),
    live: liveForm(f.fox),
    start: startNs(f.run.timings.started_at),
  };
}

/** A server flight's rows in every server form. `f` from flyOnServer, `d` from downloads, `forms` from serverForms. */
export function compareServerRows(tally, f, d, forms, sc) {
  const { ref, sref, file, slice, live, start } = forms;
  tally.check('WebSocket stream rows', 'no message dropped for the viewers (octosim_websocket_dropped_frames_total)',
    f.droppedAfter === f.droppedBefore, `${f.droppedAfter - f.droppedBefore} dropped`);
  tally.check('JSON (REST)', 'as many rows as the run says it recorded', ref.rows.length === f.run.telemetry_rows, `${ref.rows.length} vs telemetry_rows ${f.run.telemetry_rows}`);
  compareRows(tally, 'CSV (REST)', parseCsv(d.csv), ref);
  compareRows(tally, 'WebSocket stream rows', { columns: f.stream.hello.columns, rows: f.stream.rows }, ref);
  tally.check('WebSocket stream rows', 'the hello of a queued run has no history', f.stream.hello.history.length === 0, `${f.stream.hello.history.length} rows`);
  // The hello's run carries the whole config, as GET /api/runs/{id} has it.
  const hello = f.stream.hello.run ?? {};
  tally.deep('stream hello config', 'hello.run', Object.fromEntries(Object.keys(f.run.config).map((k) => [k, hello[k]])), f.run.config);
  tally.value('stream hello config', 'hello.run', 'id', hello.id, f.id, 'id');
  compareRows(tally, 'CSV (REST, from/to)', parseCsv(d.sliceCsv), sref);
  compareRows(tally, 'JSON (REST, from/to)', { columns: d.sliceJson.columns, rows: d.sliceJson.rows }, sref);

  compareRowTopics(tally, 'MCAP (REST)', file.messages, ref, start);
  checkFileShape(tally, 'MCAP (REST)', file, ref, start);

  compareTopicSets(tally, 'MCAP (REST, from/to)', slice.topics.keys(), file.topics.keys());
  compareRowTopics(tally, 'MCAP (REST, from/to)', slice.messages, sref, start);
  checkSliceSpan(tally, 'MCAP (REST, from/to)', slice, start, sc.slice.from, sc.slice.to);
  compareSliceTf(tally, 'MCAP (REST, from/to)', slice, file, ref, start, sc.slice.from, sc.slice.to);

  if (sc.live === false) return;
  compareTopicSets(tally, 'Foxglove live', live.topics.keys(), file.topics.keys());
  compareSchemas(tally, 'Foxglove live', live.schemas, file.schemas);
  compareRowTopics(tally, 'Foxglove live', live.messages, ref, start);
  compareTopics(tally, 'Foxglove live', live.messages, start, file.messages, start, ['/tf', '/scene']);
  const lastTime = f.fox.times.at(-1);
  tally.check('Foxglove live', 'the last Time message is the last row\'s time', lastTime === start + tNs(ref.rows.at(-1)[0]),
    `${lastTime === undefined ? 'none' : lastTime - start} ns vs ${tNs(ref.rows.at(-1)[0])} ns after the start`);
}

/** /metrics: one message, the last in the file, stamped with the last row's time; its run object. */
export function checkMetricsMessage(tally, form, list, order, lastRowT, start, run) {
  if (!tally.check(form, '/metrics: one message', list?.length === 1, `${list?.length ?? 0} messages`)) return null;
  const m = list[0];
  tally.value(form, '/metrics', 'log time - start [ns] (the last row\'s t)', m.logTime - start, tNs(lastRowT), '/metrics time');
  if (order) {
    const last = order.at(-1);
    tally.check(form, '/metrics is the last message of the file', last?.topic === '/metrics', `the last is ${last?.topic} at ${last ? last.logTime - start : '?'} ns`);
    const later = order.filter((x) => x.logTime > m.logTime);
    tally.check(form, 'no message after /metrics in log time', later.length === 0,
      `${later.length} later, first ${later[0]?.topic} at ${later[0] ? later[0].logTime - start : ''} ns, /metrics at ${m.logTime - start} ns`);
  }
  for (const k of Object.keys(run)) tally.value(form, '/metrics run', k, m.json.run?.[k], run[k], `/metrics run/${k}`);
  return m.json.metrics;
}

/**
 * A server flight's events and metrics in every server form (the stream, the MCAP files whole
 * and from/to, the live feed). `forms` from serverForms. Returns the reference events.
 */
export function compareServerEventsMetrics(tally, f, forms, sc) {
  const { file, slice, live, start, ref: rows, sref } = forms;
  const ref = jsonEvents(f.run.events ?? []);
  for (const kind of sc.events) tally.check('REST events', `a ${kind} event inside the window`, ref.some((e) => e.kind === kind), JSON.stringify(ref));
  compareEvents(tally, 'stream events', jsonEvents(f.stream.events.filter((e) => e.from !== 'hello')), ref);
  compareEvents(tally, 'MCAP (REST) /events', logEvents(file.messages.get('/events') ?? [], start), ref);
  compareEvents(tally, 'MCAP (REST, from/to) /events', logEvents(slice.messages.get('/events') ?? [], start),
    ref.filter((e) => e.t >= sc.slice.from && e.t <= sc.slice.to));
  if (sc.live !== false) {
    compareEvents(tally, 'Foxglove live /events', logEvents(live.messages.get('/events') ?? [], start), ref);
    compareTopics(tally, 'Foxglove live /events', live.messages, start, file.messages, start, ['/events']);
  }

  const status = f.run.status;
  tally.value('stream end', 'the run', 'status', f.stream.end?.status, status, 'status');
  const metrics = f.run.metrics;
  if (!tally.check('REST metrics', 'GET /api/runs/{id} has metrics', metrics && typeof metrics === 'object')) return ref;
  const run = { id: f.id, name: f.run.config.name, scenario: f.run.config.scenario, controller: f.run.config.controller.type, status };
  const lastT = rows.rows.at(-1)?.[0] ?? 0;
  compareMetrics(tally, 'stream end metrics', f.stream.end?.metrics, metrics);
  compareMetrics(tally, 'MCAP (REST) /metrics', checkMetricsMessage(tally, 'MCAP (REST) /metrics', file.messages.get('/metrics'), file.fileOrder, lastT, start, run), metrics);
  compareMetrics(tally, 'MCAP (REST, from/to) /metrics', checkMetricsMessage(tally, 'MCAP (REST, from/to) /metrics', slice.messages.get('/metrics'),
    slice.fileOrder, sref.rows.at(-1)?.[0] ?? 0, start, run), metrics);
  if (sc.live !== false)
    compareMetrics(tally, 'Foxglove live /metrics', checkMetricsMessage(tally, 'Foxglove live /metrics', live.messages.get('/metrics'), null, lastT, start, run), metrics);
  return ref;
}
