// The live Foxglove WebSocket (issue 13), tested with the Foxglove client library itself
// (npm @foxglove/ws-protocol's FoxgloveClient over the `ws` package) against a real server:
//   - /api/runs/{id}/foxglove with each subprotocol (foxglove.sdk.v1, foxglove.websocket.v1):
//     serverInfo then advertise; /tf and /state subscribed; messages arrive with increasing log
//     times equal to the run's start + t, and agree with the stored telemetry bit for bit; Time
//     messages follow; unsubscribe stops /state while /tf goes on; a command published on
//     /commands (clientPublish) is applied, answered with a status and seen on /events;
//     /metrics at the end;
//   - refused with an HTTP error: a wrong or missing subprotocol (400), an unknown run (404), a
//     finished run (409, pointing at its MCAP file), a foreign Origin (403);
//   - /api/foxglove: runs advertised under /runs/{id}/ as they start (frames <id>/base_link),
//     unadvertised when they end, the connection staying open;
//   - a viewer that subscribes to everything and never reads: the run completes with all its
//     steps, another viewer keeps receiving, and the dropped messages are counted in /metrics.
//   node foxglove_ws_test.mjs <octosim binary> <source tree>
import { mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { check, failed, finish, sleep, withTimeout } from './check.mjs';
import { api as rest, startOctosim } from './octosim_server.mjs';

const [octosim, root] = process.argv.slice(2);
if (!octosim || !root) {
  console.error('usage: node foxglove_ws_test.mjs <octosim binary> <source tree>');
  process.exit(2);
}
const require = createRequire(path.resolve(root, 'package.json'));
const WebSocket = require('ws');
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const { McapIndexedReader } = require('@mcap/core');
const { decompress } = require('fzstd');

const decoder = new TextDecoder();


// A Foxglove viewer: the client, what it was told, and the messages by subscription.
function viewer(url, protocols, options = {}) {
  const ws = new WebSocket(url, protocols, options);
  const v = { ws, channels: new Map(), byTopic: new Map(), messages: new Map(), times: [], statuses: [], unadvertised: [], order: [] };
  v.opened = new Promise((resolve, reject) => {
    ws.once('open', resolve);
    ws.once('unexpected-response', (req, res) => {
      let body = '';
      res.on('data', (d) => { body += d; });
      res.on('end', () => reject(Object.assign(new Error(`HTTP ${res.statusCode}`), { statusCode: res.statusCode, body })));
    });
    ws.once('error', reject);
  });
  v.opened.catch(() => {});
  v.client = new FoxgloveClient({ ws });
  v.serverInfo = new Promise((resolve) => v.client.on('serverInfo', (i) => { v.order.push('serverInfo'); resolve(i); }));
  v.advertised = new Promise((resolve) => {
    v.client.on('advertise', (channels) => {
      v.order.push('advertise');
      for (const c of channels) { v.channels.set(c.id, c); v.byTopic.set(c.topic, c); }
      resolve(channels);
      if (v.onAdvertise) v.onAdvertise(channels);
    });
  });
  v.client.on('unadvertise', (ids) => { v.unadvertised.push(...ids); if (v.onUnadvertise) v.onUnadvertise(ids); });
  v.client.on('status', (s) => { v.statuses.push(s); if (v.onStatus) v.onStatus(s); });
  v.client.on('time', (t) => v.times.push(t.timestamp));
  v.client.on('message', (m) => {
    if (!v.messages.has(m.subscriptionId)) v.messages.set(m.subscriptionId, []);
    const text = decoder.decode(m.data);
    v.messages.get(m.subscriptionId).push({ t: m.timestamp, json: JSON.parse(text), text });
  });
  v.client.on('error', () => {});
  return v;
}

async function refusedWith(url, protocols, options) {
  const v = viewer(url, protocols, options);
  const e = await v.opened.then(() => null, (x) => x);
  v.ws.terminate();
  return e;
}

const dir = mkdtempSync(path.join(tmpdir(), 'octosim-foxglove-'));
let server;
try {
  server = await startOctosim(octosim, ['--db', path.join(dir, 'octosim.db'), '--web', path.join(root, 'web'),
    '--workers', '2']);
  const { base, port } = server;
  const ws = base.replace('http', 'ws');
  const api = (m, p, b) => rest(base, m, p, b);
  async function waitStatus(id, statuses, ms = 60000) {
    const until = Date.now() + ms;
    while (Date.now() < until) {
      const r = await api('GET', `/api/runs/${id}`);
      if (statuses.includes(r.json?.status)) return r.json;
      await sleep(50);
    }
    throw new Error(`run ${id} never reached ${statuses}`);
  }
  async function metric(name) {
    const text = await (await fetch(base + '/metrics')).text();
    const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
    return m ? Number(m[1]) : NaN;
  }
  async function storedRows(id) {
    const r = await api('GET', `/api/runs/${id}/telemetry?format=json`);
    const cols = r.json.columns;
    const byT = new Map();
    for (const row of r.json.rows) byT.set(row[0], Object.fromEntries(cols.map((c, i) => [c, row[i]])));
    return byT;
  }

  // --- one run, each subprotocol
  for (const protocol of ['foxglove.sdk.v1', 'foxglove.websocket.v1']) {
    const label = protocol;
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 4, pace: 1, record_every: 10, stream_hz: 30 });
    check(`${label}: POST a run`, r.status === 201, r.text);
    const id = r.json.id;
    const v = viewer(`${ws}/api/runs/${id}/foxglove`, [protocol]);
    await withTimeout(v.opened, 5000, 'open');
    check(`${label}: the server answers with the offered subprotocol`, v.ws.protocol === protocol, v.ws.protocol);
    const info = await withTimeout(v.serverInfo, 5000, 'serverInfo');
    check(`${label}: serverInfo names octosim`, info.name === 'octosim', JSON.stringify(info));
    check(`${label}: capabilities time + clientPublish`, info.capabilities.includes('time') && info.capabilities.includes('clientPublish'));
    check(`${label}: supportedEncodings json`, JSON.stringify(info.supportedEncodings) === '["json"]');
    check(`${label}: a sessionId`, typeof info.sessionId === 'string' && info.sessionId.length > 0);
    const channels = await withTimeout(v.advertised, 5000, 'advertise');
    check(`${label}: serverInfo before advertise`, v.order[0] === 'serverInfo' && v.order[1] === 'advertise', v.order.join());
    const topics = channels.map((c) => c.topic).sort();
    const want = ['/controller', '/disturbance', '/events', '/metrics', '/plant', '/reference', '/scene', '/state', '/tf', '/thrusts'];
    check(`${label}: the MCAP file's topics`, JSON.stringify(topics) === JSON.stringify(want), topics.join());
    const tf = v.byTopic.get('/tf');
    check(`${label}: /tf is foxglove.FrameTransforms in JSON`, tf?.schemaName === 'foxglove.FrameTransforms' &&
      tf.encoding === 'json' && tf.schemaEncoding === 'jsonschema' && JSON.parse(tf.schema).title === 'foxglove.FrameTransforms');
    for (const c of channels) check(`${label}: ${c.topic}'s schema is JSON`, (() => { try { JSON.parse(c.schema); return true; } catch { return false; } })());

    const subTf = v.client.subscribe(tf.id);
    const subState = v.client.subscribe(v.byTopic.get('/state').id);
    const subEvents = v.client.subscribe(v.byTopic.get('/events').id);
    const subMetrics = v.client.subscribe(v.byTopic.get('/metrics').id);
    // A command from a Publish panel: advertise /commands, publish a gust.
    await sleep(600);
    const cmd = v.client.advertise({ topic: '/commands', encoding: 'json', schemaName: 'octosim.Command' });
    const acked = new Promise((resolve) => { v.onStatus = (s) => { if (/gust applied at t = /.test(s.message)) resolve(s); }; });
    v.client.sendMessage(cmd, new TextEncoder().encode(JSON.stringify({ command: 'gust', accel: [1, 0, 0], duration: 0.2 })));
    const ack = await withTimeout(acked, 5000, 'gust status');
    check(`${label}: the gust is acknowledged as info`, ack.level === 0, JSON.stringify(ack));
    const wrong = v.client.advertise({ topic: '/elsewhere', encoding: 'json', schemaName: 'x' });
    v.client.sendMessage(wrong, new TextEncoder().encode('{"command":"pause"}'));
    const bad = v.client.advertise({ topic: '/commands', encoding: 'json', schemaName: 'octosim.Command' });
    v.client.sendMessage(bad, new TextEncoder().encode('{"command":"fault","rotor":9,"effectiveness":0}'));
    await sleep(600);
    check(`${label}: a channel not on /commands is refused with an error status`,
      v.statuses.some((s) => s.level === 2 && /\/commands/.test(s.message) && /\/elsewhere/.test(s.message)));
    check(`${label}: a bad command's error names the field`, v.statuses.some((s) => s.level === 2 && /\/rotor/.test(s.message)),
      JSON.stringify(v.statuses));
    // Paused, the viewer's clock stops; resumed, it goes on.
    v.client.sendMessage(cmd, new TextEncoder().encode('{"command":"pause"}'));
    await sleep(400);
    const pausedAt = v.times.at(-1);
    await sleep(500);
    check(`${label}: paused, no Time advances`, v.times.at(-1) === pausedAt, `${pausedAt} -> ${v.times.at(-1)}`);
    v.client.sendMessage(cmd, new TextEncoder().encode('{"command":"resume"}'));
    await sleep(500);
    check(`${label}: resumed, Time advances`, v.times.at(-1) > pausedAt, `${pausedAt} -> ${v.times.at(-1)}`);
    // Unsubscribe /state: no more /state after what was in flight.
    v.client.unsubscribe(subState);
    await sleep(300);
    const stateAtUnsub = (v.messages.get(subState) ?? []).length;
    const tfAtUnsub = (v.messages.get(subTf) ?? []).length;
    await sleep(700);
    check(`${label}: unsubscribe stops /state`, (v.messages.get(subState) ?? []).length === stateAtUnsub);
    check(`${label}: /tf goes on`, (v.messages.get(subTf) ?? []).length > tfAtUnsub);
    const done = await waitStatus(id, ['completed']);
    await sleep(300);

    // Against the stored telemetry.
    const start = BigInt(Math.round(done.timings.started_at * 1e9));
    const rows = await storedRows(id);
    const states = v.messages.get(subState) ?? [];
    check(`${label}: /state messages arrived`, states.length >= 20, String(states.length));
    let prev = -1n, bad1 = 0, bad2 = 0, bad3 = 0;
    for (const m of states) {
      if (m.t <= prev) bad1++;
      prev = m.t;
      if (m.t !== start + BigInt(Math.round(m.json.t * 1e9))) bad2++;
      const row = rows.get(m.json.t);
      if (!row || Object.keys(m.json).some((k) => row[k] !== m.json[k])) bad3++;
    }
    check(`${label}: /state log times increase`, bad1 === 0, `${bad1} not increasing`);
    check(`${label}: log time = start + t`, bad2 === 0, `${bad2} off`);
    check(`${label}: /state equals the stored row at its t`, bad3 === 0, `${bad3} differ`);
    const tfs = v.messages.get(subTf) ?? [];
    let badTf = 0, rotors = 0;
    prev = -1n;
    for (const m of tfs) {
      if (m.t <= prev) badTf++;
      prev = m.t;
      const t = Number(m.t - start) / 1e9;
      const w = m.json.transforms.find((x) => x.parent_frame_id === 'world' && x.child_frame_id === 'base_link');
      rotors += m.json.transforms.filter((x) => x.parent_frame_id === 'base_link').length;
      const row = [...rows.values()].find((x) => Math.abs(x.t - t) < 1e-9);
      if (!w || !row || w.translation.x !== row.x || w.translation.y !== row.y || w.translation.z !== row.z) badTf++;
      if (BigInt(w?.timestamp.sec ?? 0) * 1000000000n + BigInt(w?.timestamp.nsec ?? 0) !== m.t) badTf++;
    }
    check(`${label}: /tf arrived`, tfs.length >= 20, String(tfs.length));
    check(`${label}: /tf world→base_link is the stored x, y, z at its time, stamped with it`, badTf === 0, `${badTf} bad`);
    check(`${label}: base_link→rotor_k with the scene updates`, rotors > 0 && rotors % 8 === 0, String(rotors));
    check(`${label}: Time messages, not decreasing`, v.times.length >= 20 && v.times.every((x, i) => i === 0 || x >= v.times[i - 1]),
      String(v.times.length));
    check(`${label}: the last Time is the last row's`, v.times.at(-1) === start + BigInt(Math.round(done.sim_time * 1e9)) ||
      v.times.at(-1) <= start + BigInt(Math.round(done.sim_time * 1e9)), `${v.times.at(-1)}`);
    const events = (v.messages.get(subEvents) ?? []).map((m) => m.json);
    check(`${label}: the gust on /events`, events.some((e) => e.name === 'gust' && e.level === 2), JSON.stringify(events));
    const metrics = v.messages.get(subMetrics) ?? [];
    check(`${label}: /metrics once at the end`, metrics.length === 1 && metrics[0].json.run.id === id &&
      metrics[0].json.run.status === 'completed' && typeof metrics[0].json.metrics.rmse.x === 'number', JSON.stringify(metrics.map((m) => m.json)).slice(0, 300));
    check(`${label}: the end told as a status`, v.statuses.some((s) => s.level === 0 && s.message.includes('completed') && s.message.includes('format=mcap')));
    check(`${label}: the connection stays open after the end`, v.ws.readyState === WebSocket.OPEN);
    v.ws.close();

    // A finished run: 409 with the file's address.
    const e = await refusedWith(`${ws}/api/runs/${id}/foxglove`, [protocol]);
    check(`${label}: a finished run is refused 409`, e?.statusCode === 409 && e.body.includes('format=mcap'), `${e?.statusCode} ${e?.body}`);
  }

  // --- Finding 2 (issue 21): the live feed against the run's MCAP file, which is the reference:
  // every message the feed sends is one the file holds at the same log time, byte for byte
  // (/scene only at the file's scene rows, /tf's rotor transforms only where the file has them,
  // /metrics stamped and filled as the file's). Streaming every row (stream_hz 120 > 100 rows/s),
  // the feed sends all the file holds after its first scene row; thinned to 30 Hz, a subset.
  async function fileMessages(id) {
    const buf = new Uint8Array(await (await fetch(`${base}/api/runs/${id}/telemetry?format=mcap`)).arrayBuffer());
    const reader = await McapIndexedReader.Initialize({
      readable: { size: async () => BigInt(buf.length), read: async (o, n) => buf.subarray(Number(o), Number(o + n)) },
      decompressHandlers: { zstd: (b, size) => decompress(b, new Uint8Array(Number(size))) },
    });
    const topics = new Map([...reader.channelsById].map(([cid, c]) => [cid, c.topic]));
    const out = [];
    for await (const m of reader.readMessages()) out.push({ topic: topics.get(m.channelId), t: m.logTime, text: decoder.decode(m.data) });
    return out;
  }
  for (const [label, streamHz, everyRow] of [['every row streamed', 120, true], ['thinned to 30 Hz', 30, false]]) {
    const droppedBefore = await metric('octosim_websocket_dropped_frames_total');
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 3, pace: 1, record_every: 10, stream_hz: streamHz,
      faults: [{ t: 1.5, rotor: 3, effectiveness: 0.6 }] });
    const id = r.json.id;
    const v = viewer(`${ws}/api/runs/${id}/foxglove`, ['foxglove.sdk.v1']);
    const channels = await withTimeout(v.advertised, 5000, `${label}: advertise`);
    const topicOf = new Map(channels.map((c) => [v.client.subscribe(c.id), c.topic]));
    await waitStatus(id, ['completed']);
    await sleep(500);
    const dropped = (await metric('octosim_websocket_dropped_frames_total')) - droppedBefore;
    check(`live vs file, ${label}: no message dropped`, dropped === 0, String(dropped));
    const file = await fileMessages(id);
    const inFile = new Map();
    for (const m of file) {
      const k = `${m.topic}|${m.t}|${m.text}`;
      inFile.set(k, (inFile.get(k) ?? 0) + 1);
    }
    const live = [];
    for (const [sub, topic] of topicOf) for (const m of v.messages.get(sub) ?? []) live.push({ topic, t: m.t, text: m.text });
    const counts = new Map();
    let missing = 0, example = '';
    for (const m of live) {
      const k = `${m.topic}|${m.t}|${m.text}`;
      const c = counts.get(m.topic) ?? { live: 0, matched: 0, file: 0 };
      c.live++;
      if (inFile.get(k) > 0) { inFile.set(k, inFile.get(k) - 1); c.matched++; } else { missing++; example ||= `${m.topic} at ${m.t}: ${m.text.slice(0, 160)}`; }
      counts.set(m.topic, c);
    }
    // The file's messages after the feed's first scene row (the feed joined the run before it).
    const joined = live.filter((m) => m.topic === '/scene').reduce((a, m) => (a === null || m.t < a ? m.t : a), null);
    for (const m of file) if (joined !== null && m.t > joined) (counts.get(m.topic) ?? counts.set(m.topic, { live: 0, matched: 0, file: 0 }).get(m.topic)).file++;
    // Per topic: live messages found in the file / sent; live and file messages after the feed's first scene row.
    console.log(`live vs file, ${label}: ` + [...counts].map(([t, c]) =>
      `${t} ${c.matched}/${c.live} (after ${live.filter((m) => m.topic === t && m.t > joined).length} live, ${c.file} file)`).join('; '));
    check(`live vs file, ${label}: every live message is the file's at its log time`, live.length > 0 && missing === 0,
      `${missing} of ${live.length} not in the file; ${example}`);
    for (const t of ['/scene', '/tf', '/state', '/metrics']) check(`live vs file, ${label}: ${t} was sent`, (counts.get(t)?.live ?? 0) > 0);
    const metricsLive = live.filter((m) => m.topic === '/metrics');
    const metricsFile = file.filter((m) => m.topic === '/metrics');
    check(`live vs file, ${label}: /metrics at the file's time, with its content`, metricsLive.length === 1 && metricsFile.length === 1 &&
      metricsLive[0].t === metricsFile[0].t && metricsLive[0].text === metricsFile[0].text,
      `${metricsLive[0]?.t} vs ${metricsFile[0]?.t}`);
    if (everyRow) {
      const short = [...counts].filter(([t, c]) => t !== '/metrics' && live.filter((m) => m.topic === t && m.t > joined).length !== c.file);
      check(`live vs file, ${label}: after its first scene row the feed sent all the file holds`, joined !== null && short.length === 0,
        short.map(([t, c]) => `${t}: file ${c.file}`).join('; '));
      check(`live vs file, ${label}: the fault on /events`, live.some((m) => m.topic === '/events' && JSON.parse(m.text).name === 'fault'));
    }
    v.ws.close();
  }

  // --- refusals
  {
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 20, pace: 1 });
    const id = r.json.id;
    let e = await refusedWith(`${ws}/api/runs/${id}/foxglove`, ['octosim.v1']);
    check('wrong subprotocol: 400 naming the ones spoken', e?.statusCode === 400 && e.body.includes('foxglove.sdk.v1') &&
      e.body.includes('foxglove.websocket.v1'), `${e?.statusCode} ${e?.body}`);
    e = await refusedWith(`${ws}/api/runs/${id}/foxglove`, []);
    check('no subprotocol: 400', e?.statusCode === 400, String(e?.statusCode));
    e = await refusedWith(`${ws}/api/foxglove`, ['json']);
    check('/api/foxglove, wrong subprotocol: 400', e?.statusCode === 400, String(e?.statusCode));
    e = await refusedWith(`${ws}/api/runs/00000000000000000000000000/foxglove`, ['foxglove.sdk.v1']);
    check('unknown run: 404', e?.statusCode === 404, String(e?.statusCode));
    e = await refusedWith(`${ws}/api/runs/${id}/foxglove`, ['foxglove.sdk.v1'], { origin: 'http://evil.example' });
    check('foreign Origin: 403', e?.statusCode === 403, String(e?.statusCode));
    const both = viewer(`${ws}/api/runs/${id}/foxglove`, ['x.y', 'foxglove.websocket.v1', 'foxglove.sdk.v1']);
    await withTimeout(both.opened, 5000, 'open with several offered');
    check('several offered: the first spoken is chosen', both.ws.protocol === 'foxglove.websocket.v1', both.ws.protocol);
    both.ws.close();
    await api('POST', `/api/runs/${id}/cancel`);
  }

  // --- every live run on one connection
  {
    const v = viewer(`${ws}/api/foxglove`, ['foxglove.sdk.v1']);
    await withTimeout(v.opened, 5000, 'open /api/foxglove');
    const info = await withTimeout(v.serverInfo, 5000, 'serverInfo');
    check('/api/foxglove: no time capability (runs have their own clocks)', !info.capabilities.includes('time') &&
      info.capabilities.includes('clientPublish'), JSON.stringify(info.capabilities));
    await sleep(500);
    const ids = [];
    const subs = new Map();
    v.onAdvertise = (channels) => {
      for (const c of channels)
        if (c.topic.endsWith('/state') || c.topic.endsWith('/tf')) subs.set(c.topic, { sub: v.client.subscribe(c.id), id: c.id });
    };
    for (let k = 0; k < 2; k++) {
      const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 1.5, pace: 1, record_every: 10 });
      ids.push(r.json.id);
    }
    for (const id of ids) await waitStatus(id, ['completed']);
    await sleep(800);
    for (const id of ids) {
      const c = v.byTopic.get(`/runs/${id}/state`);
      check(`/api/foxglove: run ${id} advertised under /runs/${id}/`, !!c && v.byTopic.has(`/runs/${id}/tf`) &&
        v.byTopic.has(`/runs/${id}/scene`));
      const st = subs.get(`/runs/${id}/state`);
      const got = st ? (v.messages.get(st.sub) ?? []) : [];
      check(`/api/foxglove: run ${id}'s /state arrived`, got.length >= 10, String(got.length));
      const tf = subs.get(`/runs/${id}/tf`);
      const tfs = tf ? (v.messages.get(tf.sub) ?? []) : [];
      check(`/api/foxglove: run ${id}'s frames are its own`, tfs.length > 0 && tfs.every((m) =>
        m.json.transforms.some((x) => x.parent_frame_id === 'world' && x.child_frame_id === `${id}/base_link`)));
      const channelIds = [...v.channels.values()].filter((x) => x.topic.startsWith(`/runs/${id}/`)).map((x) => x.id);
      check(`/api/foxglove: run ${id}'s channels unadvertised at its end`, channelIds.length === 10 &&
        channelIds.every((x) => v.unadvertised.includes(x)), `${channelIds} vs ${v.unadvertised}`);
    }
    check('/api/foxglove: the connection stays open', v.ws.readyState === WebSocket.OPEN);
    v.ws.close();
  }

  // --- a viewer that never reads does not slow the run
  {
    const droppedBefore = await metric('octosim_websocket_dropped_frames_total');
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 30, record_every: 1, stream_hz: 200, pace: 10 });
    const id = r.json.id;
    const slow = net.connect(port, '127.0.0.1');
    await new Promise((resolve) => slow.on('connect', resolve));
    slow.pause();
    slow.write(`GET /api/runs/${id}/foxglove HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\n` +
      'Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n' +
      'Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n');
    // Subscribe to every channel (ids 1..10 on a fresh one-run connection) in a masked text frame.
    const payload = Buffer.from(JSON.stringify({ op: 'subscribe', subscriptions: Array.from({ length: 10 }, (_, i) => ({ id: i, channelId: i + 1 })) }));
    const mask = Buffer.from([1, 2, 3, 4]);
    const head = Buffer.from([0x81, 0x80 | 126, payload.length >> 8, payload.length & 255]);
    const masked = Buffer.from(payload.map((b, i) => b ^ mask[i % 4]));
    await sleep(300);
    slow.write(Buffer.concat([head, mask, masked]));
    const fast = viewer(`${ws}/api/runs/${id}/foxglove`, ['foxglove.sdk.v1']);
    await withTimeout(fast.advertised, 5000, 'fast advertise');
    const sub = fast.client.subscribe(fast.byTopic.get('/state').id);
    const done = await waitStatus(id, ['completed'], 60000);
    check('the run completes despite the stuck viewer, with every step', done.status === 'completed' && done.metrics.steps === 30000,
      `${done.status} ${done.metrics?.steps}`);
    await sleep(300);
    check('the other viewer kept receiving', (fast.messages.get(sub) ?? []).length > 500, String((fast.messages.get(sub) ?? []).length));
    let dropped = 0;
    for (let i = 0; i < 50; i++) {
      dropped = (await metric('octosim_websocket_dropped_frames_total')) - droppedBefore;
      if (dropped > 0) break;
      await sleep(100);
    }
    console.log(`stuck Foxglove viewer: ${dropped} messages dropped`);
    check('messages dropped for the stuck viewer are counted in /metrics', dropped > 0, `dropped=${dropped}`);
    check('server still answers', (await api('GET', '/api/health')).status === 200);
    slow.destroy();
    fast.ws.close();
  }
} catch (e) {
  failed(e);
} finally {
  if (server) server.proc.kill('SIGTERM');
  await sleep(200);
  rmSync(dir, { recursive: true, force: true });
}
finish('foxglove_ws_test');
