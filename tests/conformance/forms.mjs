// Every form one run takes, fetched as a user would: a server flight followed live by a
// dashboard stream viewer and a Foxglove viewer (both attached while the run waits in the queue,
// so they see it from its first row), its REST record, CSV, JSON and MCAP downloads (whole and
// sliced), and the same config flown by `octosim run` with --csv, --metrics and --mcap.
//
// A run waits in the queue because blockers hold what it would take: the server has one worker
// (one slot for pace-0 runs) and a CPU budget for paced runs far below one run's cost (a paced
// run still starts when no other paced run holds any), so a running paced hover run keeps every
// other paced run waiting and a paused pace-0 one every other pace-0 run; releasing the blocker
// of the run's class lets it start, with its viewers already subscribed.
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { sleep, withTimeout } from './harness.mjs';
import { startOctosim } from '../node/octosim_server.mjs';

const BLOCKERS = {
  paced: { scenario: 'hover', name: 'conformance blocker (paced)', duration: 3600, pace: 1, record_every: 1000, stream_hz: 1 },
  batch: { scenario: 'hover', name: 'conformance blocker (pace 0)', duration: 3600, pace: 0, record_every: 100000, stream_hz: 1 },
};
const classOf = (config) => ((config.pace ?? 0) > 0 ? 'paced' : 'batch');
const FINAL = ['completed', 'diverged', 'grounded', 'cancelled', 'failed', 'interrupted'];

/** A REST call: {status, json, text}; `raw` sends a body as it is (bad JSON, empty). */
export async function call(base, method, p, body, { raw = false } = {}) {
  const headers = body === undefined ? {} : { 'Content-Type': 'application/json' };
  const res = await fetch(base + p, { method, headers, body: body === undefined ? undefined : raw ? body : JSON.stringify(body) });
  const buf = Buffer.from(await res.arrayBuffer());
  const text = buf.toString('utf8');
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text, buf, headers: res.headers };
}

/**
 * A test's body on a server of its own: a crash in it is tallied (the run goes on to its verdict),
 * the server is stopped and the scratch folder removed whatever happened, then the tally's verdict.
 */
export async function withServer(ctx, tally, body) {
  let server;
  try {
    server = await Server.start(ctx);
    await body(server);
  } catch (e) {
    tally.crash('harness', e);
  } finally {
    tally.scope = '';
    if (server) await server.stop();
    ctx.cleanup();
  }
  tally.finish();
}

export class Server {
  static async start(ctx) {
    const s = new Server();
    s.ctx = ctx;
    s.srv = await startOctosim(ctx.octosim, ['--db', path.join(ctx.dir, 'octosim.db'), '--web', path.join(ctx.root, 'web'),
      '--workers', '1', '--cpu-budget', '0.000001', '--run-rate', '0', '--queue', '64']);
    s.base = s.srv.base;
    s.ws = s.base.replace('http', 'ws');
    s.blockers = {};
    return s;
  }

  api(method, p, body, opts) { return call(this.base, method, p, body, opts); }

  async metric(name) {
    const text = await (await fetch(`${this.base}/metrics`)).text();
    const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
    return m ? Number(m[1]) : NaN;
  }

  async waitStatus(id, statuses, ms = 60000) {
    const until = Date.now() + ms;
    for (;;) {
      const r = await this.api('GET', `/api/runs/${id}`);
      if (statuses.includes(r.json?.status)) return r.json;
      if (Date.now() > until) throw new Error(`run ${id} is ${r.json?.status}, never ${statuses.join('|')}`);
      await sleep(40);
    }
  }

  /** A running blocker of each class, so the next run created waits in the queue. */
  async fillSlots() {
    for (const [cls, config] of Object.entries(BLOCKERS)) {
      if (this.blockers[cls]) continue;
      const r = await this.api('POST', '/api/runs', config);
      if (r.status !== 201) throw new Error(`blocker refused: ${r.status} ${r.text}`);
      this.blockers[cls] = r.json.id;
      await this.waitStatus(r.json.id, ['running']);
      // A pace-0 blocker keeps its slot paused, without burning the worker the others share.
      if (cls === 'batch') {
        const p = await this.api('POST', `/api/runs/${r.json.id}/commands`, { id: 'hold', command: 'pause' });
        if (p.status !== 200) throw new Error(`blocker pause refused: ${p.status} ${p.text}`);
      }
    }
  }

  /** Lets the first queued run of `config`'s class start. */
  async releaseSlot(config) {
    const cls = classOf(config);
    const id = this.blockers[cls];
    delete this.blockers[cls];
    await this.api('POST', `/api/runs/${id}/cancel`);
  }

  /** Frees the pace-0 slot its paused blocker holds: a sweep's flights share that slot too. */
  async releaseBatch() {
    if (this.blockers.batch) await this.releaseSlot({ pace: 0 });
  }

  async stop() {
    for (const id of Object.values(this.blockers)) await this.api('POST', `/api/runs/${id}/cancel`).catch(() => {});
    this.srv.proc.kill('SIGTERM');
    await new Promise((r) => { this.srv.proc.once('exit', r); setTimeout(r, 3000); });
  }
}

/** A dashboard viewer of /api/runs/{id}/stream: every message by type, in order. */
function streamViewer(ctx, url) {
  const WebSocket = ctx.require('ws');
  const ws = new WebSocket(url);
  const v = { ws, hello: null, rows: [], frames: 0, events: [], acks: [], errors: [], end: null, onFrame: null };
  v.opened = new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  v.helloSeen = new Promise((resolve) => { v.gotHello = resolve; });
  v.ended = new Promise((resolve) => { v.gotEnd = resolve; });
  ws.on('message', (data) => {
    const m = JSON.parse(String(data));
    if (m.type === 'hello') {
      v.hello = m;
      v.rows.push(...m.history);
      v.events.push(...(m.run?.events ?? m.events ?? []).map((e) => ({ ...e, from: 'hello' })));
      v.gotHello(m);
    } else if (m.type === 'frame') {
      v.frames++;
      v.rows.push(...m.rows);
      if (v.onFrame) v.onFrame(m);
    } else if (m.type === 'event') v.events.push(m);
    else if (m.type === 'ack') v.acks.push(m);
    else if (m.type === 'error') v.errors.push(m);
    else if (m.type === 'end') { v.end = m; v.gotEnd(m); }
  });
  v.send = (obj) => ws.send(JSON.stringify(obj));
  return v;
}

/** A Foxglove viewer (FoxgloveClient) that subscribes to every channel once advertised. */
function foxgloveViewer(ctx, url) {
  const WebSocket = ctx.require('ws');
  const { FoxgloveClient } = ctx.require('@foxglove/ws-protocol');
  const ws = new WebSocket(url, ['foxglove.sdk.v1']);
  const client = new FoxgloveClient({ ws });
  const v = { ws, client, channels: new Map(), bySub: new Map(), messages: new Map(), statuses: [], times: [] };
  const decoder = new TextDecoder();
  v.advertised = new Promise((resolve) => {
    client.on('advertise', (channels) => {
      for (const c of channels) {
        v.channels.set(c.topic, c);
        v.bySub.set(client.subscribe(c.id), c.topic);
        v.messages.set(c.topic, []);
      }
      resolve(channels);
    });
  });
  v.metricsSeen = new Promise((resolve) => { v.gotMetrics = resolve; });
  client.on('message', (m) => {
    const topic = v.bySub.get(m.subscriptionId);
    v.messages.get(topic).push({ logTime: m.timestamp, json: JSON.parse(decoder.decode(m.data)) });
    if (topic === '/metrics') v.gotMetrics();
  });
  client.on('status', (s) => v.statuses.push(s));
  client.on('time', (t) => v.times.push(t.timestamp));
  client.on('error', () => {});
  v.publish = (obj) => {
    if (!v.commands) v.commands = client.advertise({ topic: '/commands', encoding: 'json', schemaName: 'octosim.Command' });
    client.sendMessage(v.commands, new TextEncoder().encode(JSON.stringify(obj)));
  };
  return v;
}

/**
 * Flies `config` on the server with both viewers attached from the start (the Foxglove one
 * unless `foxglove` is false). `commands`:
 * [{at: simulated s, via: 'rest' | 'stream' | 'foxglove', body}], each sent once the stream
 * shows a row at or after `at`. Returns the flight: {id, created, run (GET after the end),
 * stream, fox, replies, droppedBefore, droppedAfter, queuedAtAttach}.
 */
export async function flyOnServer(server, config, { commands = [], foxglove = true, timeoutMs = 90000 } = {}) {
  const { ctx } = server;
  await server.fillSlots();
  const droppedBefore = await server.metric('octosim_websocket_dropped_frames_total');
  const created = await server.api('POST', '/api/runs', config);
  if (created.status !== 201) throw new Error(`POST /api/runs: ${created.status} ${created.text}`);
  const id = created.json.id;
  const stream = streamViewer(ctx, `${server.ws}/api/runs/${id}/stream`);
  const fox = foxglove ? foxgloveViewer(ctx, `${server.ws}/api/runs/${id}/foxglove`)
    : { messages: new Map(), channels: new Map(), times: [], statuses: [], advertised: null, metricsSeen: null, ws: { close() {} } };
  await withTimeout(stream.opened, 5000, 'stream open');
  await withTimeout(stream.helloSeen, 5000, 'stream hello');
  if (foxglove) await withTimeout(fox.advertised, 5000, 'foxglove advertise');
  await sleep(500); // the subscriptions reach the server before the run starts
  const queuedAtAttach = (await server.api('GET', `/api/runs/${id}`)).json?.status;
  const replies = [];
  const pending = [...commands];
  stream.onFrame = (m) => {
    const t = m.rows.at(-1)?.[0] ?? -1;
    while (pending.length && t >= pending[0].at) {
      const c = pending.shift();
      if (c.via === 'stream') stream.send({ type: 'command', ...c.body });
      else if (c.via === 'foxglove') fox.publish(c.body);
      else replies.push(server.api('POST', `/api/runs/${id}/commands`, c.body).then((r) => ({ ...c, reply: r })));
    }
  };
  await server.releaseSlot(created.json.config);
  const run = await server.waitStatus(id, FINAL, timeoutMs);
  await withTimeout(stream.ended, 10000, 'stream end');
  if (foxglove) await withTimeout(fox.metricsSeen, 10000, 'foxglove /metrics').catch(() => {});
  await sleep(200);
  const droppedAfter = await server.metric('octosim_websocket_dropped_frames_total');
  stream.ws.close();
  fox.ws.close();
  return { id, created, run, stream, fox, replies: await Promise.all(replies), droppedBefore, droppedAfter, queuedAtAttach, unsent: pending };
}

/** The run's downloads: CSV, JSON, MCAP whole, CSV/JSON/MCAP between from and to, JSON and MCAP with every=3. */
export async function downloads(server, id, slice) {
  const get = async (q) => {
    const r = await server.api('GET', `/api/runs/${id}/telemetry?${q}`);
    if (r.status !== 200) throw new Error(`telemetry?${q}: ${r.status} ${r.text.slice(0, 300)}`);
    return r;
  };
  const q = `from=${slice.from}&to=${slice.to}`;
  return {
    csv: (await get('format=csv')).text,
    json: (await get('format=json')).json,
    mcap: (await get('format=mcap')).buf,
    sliceCsv: (await get(`format=csv&${q}`)).text,
    sliceJson: (await get(`format=json&${q}`)).json,
    sliceMcap: (await get(`format=mcap&${q}`)).buf,
    everyJson: (await get('format=json&every=3')).json,
    everyMcap: (await get('format=mcap&every=3')).buf,
  };
}

/** `octosim run` on a file of `config`, with every output: {status, stdout JSON, csv, metricsFile, mcap}. */
export function flyOnCli(ctx, config, name) {
  const file = path.join(ctx.dir, `${name}.json`);
  writeFileSync(file, JSON.stringify(config));
  const out = (ext) => path.join(ctx.dir, `${name}.${ext}`);
  const r = spawnSync(ctx.octosim, ['run', file, '--csv', out('csv'), '--metrics', out('metrics.json'), '--mcap', out('mcap')],
    { encoding: 'utf8' });
  let json = null;
  try { json = JSON.parse(r.stdout); } catch { /* reported by the caller */ }
  const read = (ext, enc) => { try { return readFileSync(out(ext), enc); } catch { return null; } };
  const metricsText = read('metrics.json', 'utf8');
  return { status: r.status, stderr: r.stderr, json, csv: read('csv', 'utf8'), metricsFile: metricsText ? JSON.parse(metricsText) : null, mcap: read('mcap') };
}

/** Runs the binary: {status, stdout, stderr}. */
export function octosim(ctx, args, opts = {}) {
  const r = spawnSync(ctx.octosim, args, { encoding: 'utf8', cwd: ctx.dir, ...opts });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** A CSV document as {columns, rows}: numbers as the text gives them (nan, inf, -inf included). */
export function parseCsv(text) {
  const lines = text.split('\n');
  if (lines.at(-1) === '') lines.pop();
  const columns = lines[0].split(',');
  const num = (s) => (s === 'nan' ? NaN : s === 'inf' ? Infinity : s === '-inf' ? -Infinity : s === '' ? undefined : Number(s));
  return { columns, rows: lines.slice(1).map((l) => l.split(',').map(num)) };
}

/**
 * An MCAP file read with @mcap/core: {header, topics: topic -> schemaName, schemas: topic ->
 * {name, text}, messages: topic ->
 * [{logTime, publishTime, json}], order: [{topic, logTime}] in file order}.
 */
export async function readMcap(ctx, buf) {
  const { McapIndexedReader } = ctx.require('@mcap/core');
  const { decompress } = ctx.require('fzstd');
  const readable = {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({
    readable, decompressHandlers: { zstd: (b, size) => decompress(b, new Uint8Array(Number(size))) },
  });
  const topics = new Map();
  const schemas = new Map();
  const byId = new Map();
  const decoder = new TextDecoder();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    topics.set(ch.topic, schema?.name);
    schemas.set(ch.topic, { name: schema?.name, text: schema ? decoder.decode(schema.data) : undefined });
    byId.set(id, ch.topic);
  }
  const messages = new Map([...topics.keys()].map((t) => [t, []]));
  const order = [];
  for await (const m of reader.readMessages()) {
    const topic = byId.get(m.channelId);
    messages.get(topic).push({ logTime: m.logTime, publishTime: m.publishTime, json: JSON.parse(decoder.decode(m.data)) });
    order.push({ topic, logTime: m.logTime });
  }
  // readMessages orders by log time; the file's own order is what a streaming reader sees.
  const { McapStreamReader } = ctx.require('@mcap/core');
  const sr = new McapStreamReader({ decompressHandlers: { zstd: (b, size) => decompress(b, new Uint8Array(Number(size))) } });
  sr.append(buf);
  const fileOrder = [];
  for (let rec; (rec = sr.nextRecord());) if (rec.type === 'Message') fileOrder.push({ topic: byId.get(rec.channelId), logTime: rec.logTime });
  return { header: reader.header, topics, schemas, messages, order, fileOrder };
}

/** ns since the epoch of t = 0, as the server and the export compute it (mcap_export.hpp). */
export const startNs = (seconds) => BigInt(Math.round(seconds * 1e9));
/** The log-time offset of simulated time t. */
export const tNs = (t) => BigInt(Math.max(0, Math.round(t * 1e9)));
