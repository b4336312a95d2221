// MCAP export (issue 13): a file made by `octosim run --mcap` and files downloaded from a running
// server (GET /api/runs/{id}/telemetry?format=mcap, zstd and uncompressed chunks) read back with
// npm's @mcap/core McapIndexedReader. Every message decodes as JSON valid against its channel's
// schema, and against @foxglove/schemas' own for the foxglove.* ones (whose schemas must have
// the same fields); message counts equal the recorded rows; log times increase and are the
// run's start + t; the summary statistics and chunk indexes agree with the records; the data
// section CRC is right; a truncated file is refused by the reader.
//   node mcap_test.mjs <octosim binary> <source tree>
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { check, failed, finish, sleep } from './check.mjs';
import { api, startOctosim } from './octosim_server.mjs';

const [octosim, root] = process.argv.slice(2);
if (!octosim || !root) {
  console.error('usage: node mcap_test.mjs <octosim binary> <source tree>');
  process.exit(2);
}
const require = createRequire(path.resolve(root, 'package.json'));
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');
const { decompress } = require('fzstd');
const foxglove = require('@foxglove/schemas/jsonschema');
const Ajv = require('ajv');

const decompressHandlers = { zstd: (buf, size) => decompress(buf, new Uint8Array(Number(size))) };
const ROW_TOPICS = ['/state', '/reference', '/thrusts', '/disturbance', '/plant', '/controller', '/tf'];

// A schema's fields without its prose: what must be the same as foxglove's own.
function shape(n) {
  if (Array.isArray(n)) return n.map(shape);
  if (!n || typeof n !== 'object') return n;
  const o = {};
  for (const k of Object.keys(n).sort()) {
    if (k === 'description' || k === '$comment') continue;
    if (k === 'oneOf') o[k] = n[k].map((x) => ({ title: x.title, const: x.const }));
    else if (k === 'required') o[k] = [...n[k]].sort();
    else if (k === 'properties') {
      o[k] = {};
      for (const p of Object.keys(n[k]).sort()) o[k][p] = shape(n[k][p]);
    } else o[k] = shape(n[k]);
  }
  return o;
}

function readable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => {
      if (offset + size > BigInt(buf.length)) throw new Error('read past the end');
      return buf.subarray(Number(offset), Number(offset + size));
    },
  };
}

// Reads `buf` through the indexed reader and checks it. `expect`: {rows, events, startNs, csv}.
async function checkFile(label, buf, expect) {
  const reader = await McapIndexedReader.Initialize({ readable: readable(buf), decompressHandlers });
  check(`${label}: header names the library`, /^octosim \d/.test(reader.header.library), reader.header.library);
  check(`${label}: profile is empty`, reader.header.profile === '');

  const ajv = new Ajv({ allErrors: true, strict: false });
  const validators = new Map();
  const theirs = new Map();
  const topics = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    check(`${label}: ${ch.topic} is json with a jsonschema`, ch.messageEncoding === 'json' && schema.encoding === 'jsonschema');
    const parsed = JSON.parse(new TextDecoder().decode(schema.data));
    check(`${label}: ${ch.topic}'s schema title is its name`, parsed.title === schema.name, `${parsed.title} ${schema.name}`);
    validators.set(id, ajv.compile(parsed));
    topics.set(id, ch.topic);
    if (schema.name.startsWith('foxglove.')) {
      const ref = foxglove[schema.name.slice('foxglove.'.length)];
      check(`${label}: @foxglove/schemas has ${schema.name}`, !!ref);
      if (ref) {
        check(`${label}: ${schema.name} has foxglove's fields`, JSON.stringify(shape(parsed)) === JSON.stringify(shape(ref)));
        theirs.set(id, ajv.compile(ref));
      }
    }
  }
  for (const t of [...ROW_TOPICS, '/scene', '/events', '/metrics'])
    check(`${label}: has ${t}`, [...topics.values()].includes(t));

  const counts = new Map();
  const lastTime = new Map();
  let total = 0n;
  let minT = null;
  let maxT = null;
  let invalid = 0;
  let invalidTheirs = 0;
  let decreasing = 0;
  let timeMismatch = 0;
  let csvMismatch = 0;
  let stateIndex = 0;
  let controllerIndex = 0;
  let intervalMismatch = 0;
  let firstError = '';
  let sceneRows = 0;
  let rotorTfs = 0;
  for await (const m of reader.readMessages()) {
    total++;
    const topic = topics.get(m.channelId);
    counts.set(topic, (counts.get(topic) ?? 0) + 1);
    if (minT === null || m.logTime < minT) minT = m.logTime;
    if (maxT === null || m.logTime > maxT) maxT = m.logTime;
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    if (!validators.get(m.channelId)(msg)) {
      invalid++;
      firstError ||= `${topic}: ${JSON.stringify(validators.get(m.channelId).errors).slice(0, 300)}`;
    }
    const ref = theirs.get(m.channelId);
    if (ref && !ref(msg)) {
      invalidTheirs++;
      firstError ||= `${topic} (foxglove): ${JSON.stringify(ref.errors).slice(0, 300)}`;
    }
    check(`${label}: publish_time = log_time`, m.publishTime === m.logTime);
    const prev = lastTime.get(topic);
    // /scene: the vehicle and then the paths at one scene row's time.
    if (prev !== undefined && (m.logTime < prev || (m.logTime === prev && topic !== '/scene')) && topic !== '/events') decreasing++;
    if (topic === '/scene' && msg.entities.some((x) => x.id === 'vehicle')) sceneRows++;
    if (topic === '/tf' && msg.transforms.length === 9) rotorTfs++;
    lastTime.set(topic, m.logTime);
    if (topic === '/state') {
      // log_time = round(start · 1e9) + round(t · 1e9), summed in integers: exact.
      const expectNs = expect.startNs + BigInt(Math.round(msg.t * 1e9));
      if (m.logTime !== expectNs) timeMismatch++;
      if (expect.csv) {
        const row = expect.csv[stateIndex];
        if (!row || row.t !== msg.t || row.x !== msg.x || row.z !== msg.z || row.psi !== msg.psi) csvMismatch++;
      }
      stateIndex++;
    }
    if (topic === '/controller' && expect.csv) {
      // The type-reduced intervals [y_l, y_r] of F̂ and ĝ, as the CSV has them, around the crisp values.
      const row = expect.csv[controllerIndex++];
      for (const a of ['x', 'y', 'z', 'phi', 'theta', 'psi']) {
        for (const w of ['Fhat', 'ghat']) {
          const yl = msg[`${w}_yl_${a}`], yr = msg[`${w}_yr_${a}`];
          if (!row || yl !== row[`${w}_yl_${a}`] || yr !== row[`${w}_yr_${a}`] || msg[`${w}_${a}`] !== 0.5 * (yl + yr)) intervalMismatch++;
        }
      }
    }
  }
  check(`${label}: every message valid against its channel's schema`, invalid === 0, `${invalid} invalid; ${firstError}`);
  check(`${label}: foxglove.* messages valid against @foxglove/schemas`, invalidTheirs === 0, `${invalidTheirs}; ${firstError}`);
  check(`${label}: log times increase on each topic`, decreasing === 0, `${decreasing} decreasing`);
  check(`${label}: log_time = start + t`, timeMismatch === 0, `${timeMismatch} off`);
  if (expect.csv) check(`${label}: /state equals the CSV rows, bit for bit`, csvMismatch === 0 && stateIndex === expect.csv.length, `${csvMismatch}`);
  if (expect.csv) check(`${label}: /controller has the CSV's intervals [y_l, y_r] of F̂ and ĝ, F̂ and ĝ their midpoints`,
    intervalMismatch === 0 && controllerIndex === expect.csv.length, `${intervalMismatch} off`);
  for (const t of ROW_TOPICS) check(`${label}: ${t} has one message a row`, counts.get(t) === expect.rows, `${counts.get(t)} vs ${expect.rows}`);
  check(`${label}: /events has the run's events`, (counts.get('/events') ?? 0) === expect.events, `${counts.get('/events')} vs ${expect.events}`);
  check(`${label}: /metrics once`, counts.get('/metrics') === 1);
  check(`${label}: /scene every 0.1 s`, counts.get('/scene') > 0 && counts.get('/scene') < expect.rows);
  check(`${label}: /tf's rotor transforms with each scene row`, rotorTfs === sceneRows && sceneRows > 0, `${rotorTfs} vs ${sceneRows}`);

  // The summary against what was read.
  const st = reader.statistics;
  check(`${label}: statistics.messageCount`, st.messageCount === total, `${st.messageCount} vs ${total}`);
  check(`${label}: statistics times`, st.messageStartTime === minT && st.messageEndTime === maxT);
  check(`${label}: statistics channel and schema counts`, st.channelCount === reader.channelsById.size && st.schemaCount === reader.schemasById.size);
  check(`${label}: statistics.chunkCount`, st.chunkCount === reader.chunkIndexes.length);
  for (const [id, topic] of topics)
    check(`${label}: channel_message_counts of ${topic}`, Number(st.channelMessageCounts.get(id) ?? 0n) === (counts.get(topic) ?? 0));

  // Each chunk index against its chunk: read the chunk's bytes alone and its message indexes.
  let indexed = 0n;
  let chunkProblems = 0;
  for (const ci of reader.chunkIndexes) {
    const at = Number(ci.chunkStartOffset);
    if (buf[at] !== 0x06) { chunkProblems++; continue; }
    // The chunk record by hand: times, sizes, CRC of the uncompressed records, then its messages.
    const c = at + 9;
    const startTime = buf.readBigUInt64LE(c);
    const endTime = buf.readBigUInt64LE(c + 8);
    const uncompressedSize = buf.readBigUInt64LE(c + 16);
    const crc = buf.readUInt32LE(c + 24);
    const compLen = buf.readUInt32LE(c + 28);
    const compression = buf.subarray(c + 32, c + 32 + compLen).toString();
    const recLen = Number(buf.readBigUInt64LE(c + 32 + compLen));
    const recAt = c + 40 + compLen;
    let records = buf.subarray(recAt, recAt + recLen);
    if (compression === 'zstd') records = Buffer.from(decompress(records, new Uint8Array(Number(uncompressedSize))));
    if (recAt + recLen - at !== Number(ci.chunkLength) || startTime !== ci.messageStartTime || endTime !== ci.messageEndTime ||
        uncompressedSize !== ci.uncompressedSize || BigInt(recLen) !== ci.compressedSize || compression !== ci.compression ||
        BigInt(records.length) !== uncompressedSize || zlib.crc32(records) !== crc) chunkProblems++;
    const inChunk = [];
    for (let r = 0; r < records.length; r += 9 + Number(records.readBigUInt64LE(r + 1)))
      if (records[r] === 0x05) inChunk.push({ channelId: records.readUInt16LE(r + 9), logTime: records.readBigUInt64LE(r + 15) });
    if (inChunk.length && (inChunk.reduce((a, m) => (m.logTime < a ? m.logTime : a), inChunk[0].logTime) !== ci.messageStartTime ||
        inChunk.reduce((a, m) => (m.logTime > a ? m.logTime : a), 0n) !== ci.messageEndTime)) chunkProblems++;
    let fromIndex = 0;
    for (const [channelId, off] of ci.messageIndexOffsets) {
      const mi = new McapStreamReader({ noMagicPrefix: true });
      const len = Number(buf.readBigUInt64LE(Number(off) + 1)) + 9;
      mi.append(buf.subarray(Number(off), Number(off) + len));
      const rec = mi.nextRecord();
      if (!rec || rec.type !== 'MessageIndex' || rec.channelId !== channelId) { chunkProblems++; continue; }
      fromIndex += rec.records.length;
      if (rec.records.length !== inChunk.filter((m) => m.channelId === channelId).length) chunkProblems++;
    }
    if (fromIndex !== inChunk.length) chunkProblems++;
    indexed += BigInt(inChunk.length);
  }
  check(`${label}: chunk indexes point at their chunks and agree with them`, chunkProblems === 0, `${chunkProblems} problems`);
  check(`${label}: the chunks hold every message`, indexed === total);

  // The data section CRC (DataEnd), over every byte before DataEnd.
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  check(`${label}: DataEnd just before the summary`, buf[dataEnd] === 0x0f);
  check(`${label}: data section CRC`, reader.dataSectionCrc === zlib.crc32(buf.subarray(0, dataEnd)) && reader.dataSectionCrc !== 0);

  // A truncated file is refused, wherever it is cut.
  for (const cut of [buf.length - 1, buf.length - 40, Math.floor(buf.length / 2)]) {
    let threw = false;
    try {
      const r = await McapIndexedReader.Initialize({ readable: readable(buf.subarray(0, cut)), decompressHandlers });
      for await (const m of r.readMessages()) void m;
    } catch {
      threw = true;
    }
    check(`${label}: cut at ${cut} of ${buf.length} is detected`, threw);
  }
  return { reader, counts };
}

// The /events messages of a file, in log-time order: what a viewer's Log panel shows.
async function eventsOf(buf) {
  const reader = await McapIndexedReader.Initialize({ readable: readable(buf), decompressHandlers });
  const start = (await reader.readMessages({ topics: ['/state'] }).next()).value;
  const startNs = start.logTime - BigInt(Math.round(JSON.parse(new TextDecoder().decode(start.data)).t * 1e9));
  const out = [];
  for await (const m of reader.readMessages({ topics: ['/events'] })) {
    const e = JSON.parse(new TextDecoder().decode(m.data));
    out.push({ t: Number(m.logTime - startNs) / 1e9, name: e.name, level: e.level, message: e.message });
  }
  return out;
}

// Every message of a file in the order written (not the index's order), with its topic.
function messagesInFileOrder(buf) {
  const r = new McapStreamReader({ decompressHandlers });
  r.append(buf);
  const channels = new Map();
  const out = [];
  for (let rec; (rec = r.nextRecord()); ) {
    if (rec.type === 'Channel') channels.set(rec.id, rec.topic);
    if (rec.type === 'Message') out.push({ topic: channels.get(rec.channelId), logTime: rec.logTime, json: JSON.parse(new TextDecoder().decode(rec.data)) });
  }
  return out;
}

function parseCsv(text) {
  const lines = text.trim().split('\n');
  const cols = lines[0].split(',');
  return lines.slice(1).map((l) => {
    const v = l.split(',').map(Number);
    return Object.fromEntries(cols.map((c, i) => [c, v[i]]));
  });
}

const dir = mkdtempSync(path.join(tmpdir(), 'octosim-mcap-'));
let server;
try {
  // 1. octosim run --mcap (and --csv, to compare), zstd and uncompressed; rotor 3 fails at 30 s.
  const args = ['run', '--scenario', 'rotor_failure', '--set', 'duration=32', '--record-every', '20'];
  const out = JSON.parse(
    execFileSync(octosim, [...args, '--mcap', path.join(dir, 'run.mcap'), '--csv', path.join(dir, 'run.csv')], { encoding: 'utf8' }),
  );
  const csv = parseCsv(readFileSync(path.join(dir, 'run.csv'), 'utf8'));
  check('run: 1600 rows', csv.length === 1600, `${csv.length}`);
  const file = readFileSync(path.join(dir, 'run.mcap'));
  // The start is the moment the run began: take it from the first /state message, then check
  // every other against it (and that it is now-ish).
  const probe = await McapIndexedReader.Initialize({ readable: readable(file), decompressHandlers });
  const first = (await probe.readMessages({ topics: ['/state'] }).next()).value;
  const startNs = first.logTime - BigInt(Math.round(csv[0].t * 1e9));
  check('run: the start is the wall clock', Math.abs(Number(startNs) / 1e9 - Date.now() / 1000) < 600);
  const fromRun = await checkFile('run', file, { rows: csv.length, events: out.events.length, startNs, csv });
  check('run: chunks are zstd', fromRun.reader.chunkIndexes.every((c) => c.compression === 'zstd'));
  check('run: more than one chunk', fromRun.reader.chunkIndexes.length > 1);
  check('run: the fault is an event', out.events.some((e) => e.kind === 'fault'));
  execFileSync(octosim, [...args, '--mcap', path.join(dir, 'plain.mcap'), '--mcap-compression', 'none']);
  const plain = readFileSync(path.join(dir, 'plain.mcap'));
  const fromPlain = await checkFile('run, uncompressed', plain, { rows: csv.length, events: out.events.length,
    startNs: (await (await McapIndexedReader.Initialize({ readable: readable(plain) })).readMessages({ topics: ['/state'] }).next()).value.logTime - BigInt(Math.round(csv[0].t * 1e9)) });
  check('run, uncompressed: chunks are not compressed', fromPlain.reader.chunkIndexes.every((c) => c.compression === ''));
  check('run: zstd is smaller', file.length * 2 < plain.length, `${file.length} vs ${plain.length}`);
  check('run: no profile by default', fromRun.reader.header.profile === '' && /^octosim /.test(fromRun.reader.header.library),
    JSON.stringify(fromRun.reader.header));
  execFileSync(octosim, [...args, '--mcap', path.join(dir, 'fox.mcap'), '--mcap-profile', 'foxglove']);
  const fox = await McapIndexedReader.Initialize({ readable: readable(readFileSync(path.join(dir, 'fox.mcap'))), decompressHandlers });
  check('run: --mcap-profile foxglove in the Header', fox.header.profile === 'foxglove', JSON.stringify(fox.header));
  let refused = null;
  try { execFileSync(octosim, [...args, '--mcap', path.join(dir, 'x.mcap'), '--mcap-profile', 'ros2'], { stdio: 'pipe' }); } catch (e) { refused = e; }
  check('run: --mcap-profile ros2 exits 2 naming the flag', refused?.status === 2 && /--mcap-profile/.test(String(refused.stderr) + String(refused.stdout)),
    `${refused?.status} ${refused?.stderr}`);

  // 1b. A run on estimated states: its file has /navigation, a message a row, with the CSV's
  // readings, estimate, covariance and NEES (imu_gnss: the GNSS velocity columns too).
  execFileSync(octosim, ['run', '--scenario', 'hover', '--set', 'duration=2', '--set', 'sensors.model=imu_gnss',
    '--set', 'estimator.type=ekf', '--record-every', '10', '--mcap', path.join(dir, 'nav.mcap'), '--csv', path.join(dir, 'nav.csv')]);
  const navCsv = parseCsv(readFileSync(path.join(dir, 'nav.csv'), 'utf8'));
  const navFile = readFileSync(path.join(dir, 'nav.mcap'));
  const navProbe = await McapIndexedReader.Initialize({ readable: readable(navFile), decompressHandlers });
  const navStart = (await navProbe.readMessages({ topics: ['/state'] }).next()).value.logTime - BigInt(Math.round(navCsv[0].t * 1e9));
  const navRead = await checkFile('estimated run', navFile, { rows: navCsv.length, events: 0, startNs: navStart, csv: navCsv });
  const navCols = Object.keys(navCsv[0]).filter((c) => /^(meas_|est_|var_|nees$)/.test(c));
  let navCount = 0, navOff = 0;
  for await (const m of navRead.reader.readMessages({ topics: ['/navigation'] })) {
    const msg = JSON.parse(new TextDecoder().decode(m.data));
    const row = navCsv[navCount++];
    if (!row || msg.t !== row.t || navCols.some((c) => msg[c] !== row[c] && !(Number.isNaN(row[c]) && msg[c] === null))) navOff++;
  }
  check('estimated run: /navigation has a message a row', navCount === navCsv.length, `${navCount} vs ${navCsv.length}`);
  check(`estimated run: /navigation's ${navCols.length} fields equal the CSV's`, navCols.length === 50 && navOff === 0, `${navOff} rows differ`);
  const plainTopics = [...fromRun.reader.channelsById.values()].map((c) => c.topic);
  check('a run without an estimator has no /navigation', !plainTopics.includes('/navigation'), plainTopics.join(','));

  // 2. The same run on a server, downloaded.
  server = await startOctosim(octosim, ['--db', path.join(dir, 'octosim.db'), '--web', path.join(root, 'web')]);
  const created = await api(server.base, 'POST', '/api/runs', { scenario: 'rotor_failure', duration: 32, record_every: 20 });
  check('server: run created', created.status === 201 || created.status === 202, `${created.status}`);
  const id = created.json.id;
  let run;
  for (let i = 0; i < 600; i++) {
    run = (await api(server.base, 'GET', `/api/runs/${id}`)).json;
    if (run.status === 'completed') break;
    await sleep(100);
  }
  check('server: run completed', run.status === 'completed', run.status);
  const nEvents = run.events.length;
  check('server: the fault is an event', run.events.some((e) => e.kind === 'fault'));
  const startedAt = run.timings.started_at ?? run.timings.created_at;
  for (const q of ['', '&compression=zstd', '&compression=none']) {
    const res = await fetch(`${server.base}/api/runs/${id}/telemetry?format=mcap${q}`, { headers: { 'Accept-Encoding': 'gzip' } });
    check(`server${q}: 200`, res.status === 200, `${res.status}`);
    check(`server${q}: application/vnd.mcap`, res.headers.get('content-type') === 'application/vnd.mcap');
    check(`server${q}: not gzipped`, !res.headers.get('content-encoding'));
    check(`server${q}: a download`, /filename=".*\.mcap"/.test(res.headers.get('content-disposition') ?? ''));
    const buf = Buffer.from(await res.arrayBuffer());
    const got = await checkFile(`server${q}`, buf, { rows: run.telemetry_rows, events: nEvents, startNs: BigInt(Math.round(startedAt * 1e9)) });
    check(`server${q}: as many rows as the run's`, run.telemetry_rows === 1600, `${run.telemetry_rows}`);
    check(`server${q}: compression`, got.reader.chunkIndexes.every((c) => c.compression === (q.endsWith('none') ? '' : 'zstd')));
  }
  // Finding 1 (issue 21): the server's /events carry the event's text, as the CLI's file of the
  // same config does (not {"detail": ...} JSON).
  {
    const serverFile = Buffer.from(await (await fetch(`${server.base}/api/runs/${id}/telemetry?format=mcap`)).arrayBuffer());
    const fromServer = await eventsOf(serverFile);
    const fromCli = await eventsOf(file);
    const key = (e) => `${e.t.toFixed(6)}|${e.name}|${e.level}|${e.message}`;
    console.log(`/events compared, server file vs CLI file: ${fromServer.length} vs ${fromCli.length}`);
    check('server /events = CLI /events (time, name, level, text)', fromServer.length > 0 &&
      JSON.stringify(fromServer.map(key)) === JSON.stringify(fromCli.map(key)),
      `${JSON.stringify(fromServer)} vs ${JSON.stringify(fromCli)}`);
    check('server /events text is the API\'s event detail', fromServer.every((e, i) => e.message === run.events[i]?.detail),
      `${JSON.stringify(fromServer.map((e) => e.message))} vs ${JSON.stringify(run.events.map((e) => e.detail))}`);
  }

  // Finding 3 (issue 21): a slice holds only what lies in [from, to]; /metrics comes last,
  // stamped at the end of what the slice holds (its last row, or a later event); log times in
  // order as written.
  for (const [from, to] of [[10, 20], [25, 31]]) {
    const label = `server from=${from}&to=${to}`;
    const buf = Buffer.from(await (await fetch(`${server.base}/api/runs/${id}/telemetry?format=mcap&from=${from}&to=${to}`)).arrayBuffer());
    const all = messagesInFileOrder(buf);
    const startNs = BigInt(Math.round(startedAt * 1e9));
    const rel = (m) => Number(m.logTime - startNs) / 1e9;
    const states = all.filter((m) => m.topic === '/state');
    const events = all.filter((m) => m.topic === '/events');
    const metrics = all.filter((m) => m.topic === '/metrics');
    const want = run.events.filter((e) => e.t >= from && e.t <= to);
    check(`${label}: rows within the slice`, states.length > 0 && states[0].json.t >= from && states.at(-1).json.t <= to,
      `${states[0]?.json.t}..${states.at(-1)?.json.t}`);
    check(`${label}: the events within [from, to], and only those`, events.length === want.length &&
      events.every((m, i) => m.json.name === want[i].kind && m.json.message === want[i].detail && rel(m) >= from && rel(m) <= to),
      `${JSON.stringify(events.map((m) => [rel(m), m.json.name]))} vs ${JSON.stringify(want.map((e) => [e.t, e.kind]))}`);
    check(`${label}: no message outside [from, to]`, all.every((m) => rel(m) >= from - 1e-9 && rel(m) <= to + 1e-9),
      JSON.stringify(all.filter((m) => rel(m) < from - 1e-9 || rel(m) > to + 1e-9).map((m) => [m.topic, rel(m)]).slice(0, 5)));
    let unordered = 0;
    for (let i = 1; i < all.length; i++) if (all[i].logTime < all[i - 1].logTime) unordered++;
    check(`${label}: log times in order as written`, unordered === 0, `${unordered} out of order`);
    const end = Math.max(states.at(-1)?.json.t ?? -Infinity, ...events.map(rel));
    check(`${label}: /metrics once, last, at the end of the slice (t = ${end})`, metrics.length === 1 && all.at(-1).topic === '/metrics' &&
      metrics[0].logTime === startNs + BigInt(Math.round(end * 1e9)), `${metrics.length} at ${metrics[0] && rel(metrics[0])}`);
  }

  const foxRes = await fetch(`${server.base}/api/runs/${id}/telemetry?format=mcap&profile=foxglove`);
  const foxServer = await McapIndexedReader.Initialize({ readable: readable(Buffer.from(await foxRes.arrayBuffer())), decompressHandlers });
  check('server: profile=foxglove in the Header', foxServer.header.profile === 'foxglove', JSON.stringify(foxServer.header));
  const badProfile = await api(server.base, 'GET', `/api/runs/${id}/telemetry?format=mcap&profile=ros1`);
  check('server: profile=ros1 is a 400 naming it', badProfile.status === 400 && /profile/.test(badProfile.json?.detail ?? ''), badProfile.text);
  const csvProfile = await api(server.base, 'GET', `/api/runs/${id}/telemetry?format=csv&profile=foxglove`);
  check('server: profile without mcap is a 400', csvProfile.status === 400 && /profile/.test(csvProfile.json?.detail ?? ''), csvProfile.text);
  const bad = await api(server.base, 'GET', `/api/runs/${id}/telemetry?format=mcap&compression=lz4`);
  check('server: compression=lz4 is a 400 naming it', bad.status === 400 && /compression/.test(bad.json?.detail ?? ''), bad.text);
  const notFound = await api(server.base, 'GET', '/api/runs/00000000000000/telemetry?format=mcap');
  check('server: unknown run is 404', notFound.status === 404, `${notFound.status}`);
} catch (e) {
  failed(e);
} finally {
  if (server) server.proc.kill('SIGTERM');
  rmSync(dir, { recursive: true, force: true });
}
finish('mcap_test');
