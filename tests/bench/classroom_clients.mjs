// classroom_bench's simulated clients: a student (POST a paced run, watch its stream, send a gust
// and a rotor fault at random times, time the acks), the background load (pace-0 runs and a
// sweep) and the identities they act under (open mode: none; students mode: a cookie per student
// from POST /api/session, the teacher's token for the background).
import { createRequire } from 'node:module';
import path from 'node:path';
import { sleep } from './bench_lib.mjs';

const require = createRequire(path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../package.json'));
const WebSocket = require('ws');
const kFrameType = Buffer.from('"type":"frame"');
const kTimeKey = Buffer.from('"t":');  // a frame's only key named t (its rows are bare arrays)

// Epoch seconds with sub-millisecond resolution: compared with the server's timings.started_at
// (the same machine's clock).
export const epoch = () => (performance.timeOrigin + performance.now()) / 1000;

// A small seeded generator (mulberry32), so that a run of the bench can be repeated.
export function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

// Headers for an identity: {cookie} (a student) or {token} (the teacher) or {} (open mode).
function authHeaders(who) {
  const h = {};
  if (who?.cookie) h.Cookie = who.cookie;
  if (who?.token) h.Authorization = `Bearer ${who.token}`;
  return h;
}

// A REST call as `who`: {status, json, text, headers}. The Origin is the server's own, as a
// dashboard's would be (a server that checks it for cookie-authenticated requests accepts it).
export async function call(base, method, p, body, who) {
  const headers = { Origin: base, ...authHeaders(who) };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(base + p, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text, headers: res.headers };
}

// The server's access mode from GET /api/session (200 with `mode`: open, token or students), or
// null from a server without that endpoint (404: open mode).
export async function sessionMode(base) {
  try {
    const r = await call(base, 'GET', '/api/session');
    return r.status === 200 && r.json && typeof r.json.mode === 'string' ? r.json.mode : null;
  } catch { return null; }
}

// A student identity: POST /api/session {name} and keep the octosim_student cookie it sets.
export async function newStudent(base, name) {
  for (let attempt = 0; ; attempt++) {
    const r = await call(base, 'POST', '/api/session', { name });
    if ((r.status === 429 || r.status === 503) && attempt < 20) {
      await sleep(1000 * Number(r.headers.get('retry-after') ?? 1));
      continue;
    }
    if (r.status !== 200 && r.status !== 201) throw new Error(`POST /api/session ${r.status}: ${r.text.slice(0, 300)}`);
    const set = r.headers.getSetCookie().find((c) => c.startsWith('octosim_student='));
    if (!set) throw new Error(`POST /api/session ${r.status} set no octosim_student cookie: ${r.headers.getSetCookie()}`);
    return { name, cookie: set.split(';')[0] };
  }
}

// POST /api/runs, answering 429/503 by waiting Retry-After and trying again (as a student
// pressing Launch again would) until `until` (epoch s). Counts what it met on the way.
async function postUntil(base, config, who, until, rec) {
  for (;;) {
    let r;
    try { r = await call(base, 'POST', '/api/runs', config, who); } catch (e) { rec.postError = String(e.message ?? e); return null; }
    if (r.status === 201) return r.json.id;
    if (r.status === 429 || r.status === 503) {
      if (r.status === 429) rec.r429++; else rec.r503++;
      const wait = Number(r.headers.get('retry-after') ?? 1);
      if (epoch() + wait > until) return null;
      await sleep(1000 * wait);
      continue;
    }
    rec.postError = `${r.status} ${r.text.slice(0, 200)}`;
    return null;
  }
}

// One simulated student. `at` is when (epoch s) it presses Launch; `until` when the bench stops
// waiting. Resolves to its record (the fields classroom_report.mjs reads).
export async function student(ctx, i, at, until) {
  const { base, opt } = ctx;
  const rand = rng(opt.seed * 100003 + i);
  const rec = { i, id: null, r429: 0, r503: 0, postError: null, tPost: null, helloStatus: null, wsOpened: false,
    wsRefused: null, frames: 0, gaps: [], firstFrameAt: null, acks: [], commandsSent: 0, commandErrors: [],
    endStatus: null, finalStatus: null, startLatencyS: null, waitedForSlot: false, otherMessages: {} };
  await sleep(Math.max(0, (at - epoch()) * 1000));
  rec.tPost = epoch();
  const config = { scenario: 'paper', pace: 1, duration: opt.duration, stream_hz: opt.streamHz, name: `student ${i}` };
  rec.id = await postUntil(base, config, ctx.identities[i], until, rec);
  if (!rec.id) return rec;
  await watch(ctx, rec, ctx.identities[i], until, rand);
  return rec;
}

// The run's stream: frame gaps, the two commands and their acks, the end.
function watch(ctx, rec, who, until, rand) {
  const { base, opt } = ctx;
  return new Promise((resolve) => {
    const ws = new WebSocket(`${base.replace('http', 'ws')}/api/runs/${rec.id}/stream`,
      { headers: authHeaders(who), origin: base, handshakeTimeout: 30000 });
    const sentAt = new Map();
    let last = 0;
    let done = false;
    const finish = () => {
      if (done) return;
      done = true;
      clearTimeout(giveUp);
      resolve();
    };
    const giveUp = setTimeout(() => { ws.terminate(); finish(); }, Math.max(0, (until - epoch()) * 1000));
    const send = (cmd) => {
      if (ws.readyState !== WebSocket.OPEN) return;
      const id = `${cmd.command}-${rec.i}`;
      sentAt.set(id, performance.now());
      rec.commandsSent++;
      ws.send(JSON.stringify({ type: 'command', id, ...cmd }));
    };
    // Two random moments of simulated time in the middle of the run: each command goes with the
    // first frame at or past its moment, so both land while the run flies, whenever the stream
    // opened and however the run kept its pace.
    const rotor = 1 + Math.floor(rand() * 8);
    const pending = [
      { at: opt.duration * (0.15 + 0.6 * rand()), cmd: { command: 'gust', accel: [1, 0, 0], duration: 0.5 } },
      { at: opt.duration * (0.15 + 0.6 * rand()), cmd: { command: 'fault', rotor, effectiveness: 0.5 } },
    ];
    const onFrameTime = (buf) => {
      const k = buf.indexOf(kTimeKey);
      if (k < 0) return;
      const t = parseFloat(buf.toString('latin1', k + kTimeKey.length, k + kTimeKey.length + 24));
      for (const p of pending) if (!p.sent && t >= p.at) { p.sent = true; send(p.cmd); }
    };
    ws.on('unexpected-response', (req, res) => {
      let body = '';
      res.on('data', (d) => { body += d; });
      res.on('end', () => {
        let detail = body.slice(0, 120);
        try { detail = JSON.parse(body).detail ?? detail; } catch { /* not JSON */ }
        rec.wsRefused = { status: res.statusCode, retryAfter: res.headers['retry-after'] ?? null, detail };
        finish();
      });
      res.on('error', finish);
    });
    ws.on('open', () => { rec.wsOpened = true; });
    ws.on('message', (buf) => {
      const now = performance.now();
      // Frames are most of the traffic: found by their type's bytes, not parsed.
      if (buf.indexOf(kFrameType) >= 0) {
        if (rec.frames++ === 0) rec.firstFrameAt = epoch(); else rec.gaps.push(now - last);
        onFrameTime(buf);
        last = now;
        return;
      }
      let m;
      try { m = JSON.parse(buf.toString()); } catch { return; }
      if (m.type === 'hello') rec.helloStatus = m.run?.status ?? null;
      else if (m.type === 'ack' && sentAt.has(m.id)) { rec.acks.push(now - sentAt.get(m.id)); sentAt.delete(m.id); }
      else if (m.type === 'error') rec.commandErrors.push(String(m.detail ?? m.title ?? JSON.stringify(m)).slice(0, 160));
      else if (m.type === 'end') rec.endStatus = m.status ?? 'unknown';
      else if (m.type !== 'event') rec.otherMessages[m.type] = (rec.otherMessages[m.type] ?? 0) + 1;
    });
    ws.on('error', () => {});
    ws.on('close', finish);
  });
}

// After the students: each run's final status and start latency from the server's own timings
// (started_at, in epoch seconds) against the student's first POST; waited = the gap between
// created_at and started_at (a run admitted at once starts within milliseconds).
// A student whose stream was refused did not see its run end: its run is waited for, until
// `until` (epoch s).
export async function settleRecords(ctx, records, until) {
  const lanes = 8;
  let next = 0;
  const lane = async () => {
    while (next < records.length) {
      const rec = records[next++];
      if (!rec.id) continue;
      let r = await call(ctx.base, 'GET', `/api/runs/${rec.id}`);
      while (rec.wsRefused && r.status === 200 && ['queued', 'running'].includes(r.json.status) && epoch() < until) {
        await sleep(250);
        r = await call(ctx.base, 'GET', `/api/runs/${rec.id}`);
      }
      if (r.status !== 200) { rec.finalStatus = `GET ${r.status}`; continue; }
      rec.finalStatus = r.json.status;
      const t = r.json.timings ?? {};
      if (Number.isFinite(t.started_at)) rec.startLatencyS = t.started_at - rec.tPost;
      rec.waitedForSlot = Number.isFinite(t.created_at)
        && (Number.isFinite(t.started_at) ? t.started_at : epoch()) - t.created_at > 0.25;
    }
  };
  await Promise.all(Array.from({ length: lanes }, lane));
}

// The background: `pace0` full `paper` runs at pace 0 and a sweep of `sweep` full `paper` flights
// (one controller, random masses), posted at `at` by the teacher (or anyone, in open mode).
export async function startBackground(ctx, at, until) {
  const { base, opt } = ctx;
  await sleep(Math.max(0, (at - epoch()) * 1000));
  const bg = { pace0: { posted: opt.pace0, ids: [], refused: 0 }, sweep: { id: null, status: null } };
  const rec = { r429: 0, r503: 0, postError: null };
  const runs = Array.from({ length: opt.pace0 }, (_, i) =>
    postUntil(base, { scenario: 'paper', pace: 0, name: `pace-0 ${i}` }, ctx.teacher, until, rec));
  if (opt.sweep > 0) {
    const spec = { name: `classroom bench: ${opt.sweep} flights`, base: { scenario: 'paper' }, controllers: ['it2_adaptive'],
      random: { n: opt.sweep, seed: opt.seed, draws: { '/plant/mass': { dist: 'uniform', min: 1.4, max: 1.8 } } },
      metrics: ['rmse/x', 'rmse/z'], telemetry: 'none' };
    const r = await call(base, 'POST', '/api/sweeps', spec, ctx.teacher);
    if (r.status === 202) bg.sweep.id = r.json.id;
    else bg.sweep.error = `${r.status} ${r.text.slice(0, 200)}`;
  }
  bg.pace0.ids = (await Promise.all(runs)).filter(Boolean);
  bg.pace0.refused = rec.r429 + rec.r503;
  bg.pace0.postError = rec.postError;
  return bg;
}

// The background's figures at the end of the students' phase; the sweep is then cancelled, so
// that the server stops promptly.
export async function finishBackground(ctx, bg) {
  const statuses = {};
  for (const id of bg.pace0.ids) {
    const r = await call(ctx.base, 'GET', `/api/runs/${id}`);
    const st = r.status === 200 ? r.json.status : `GET ${r.status}`;
    statuses[st] = (statuses[st] ?? 0) + 1;
  }
  const out = { pace0: { posted: bg.pace0.posted, created: bg.pace0.ids.length, refused: bg.pace0.refused,
    completed: statuses.completed ?? 0, statuses, post_error: bg.pace0.postError },
  sweep: { flights_done: null, flights_total: null, status: null, error: bg.sweep.error ?? null } };
  if (bg.sweep.id) {
    const r = await call(ctx.base, 'GET', `/api/sweeps/${bg.sweep.id}?aggregates=false`);
    if (r.status === 200) {
      out.sweep.flights_done = r.json.progress?.flights_done ?? null;
      out.sweep.flights_total = r.json.progress?.flights_total ?? null;
      out.sweep.status = r.json.status;
      out.sweep.rate_flights_per_s = r.json.progress?.rate_flights_per_s ?? null;
    }
    if (!['completed', 'cancelled', 'failed'].includes(out.sweep.status))
      await call(ctx.base, 'POST', `/api/sweeps/${bg.sweep.id}/cancel`, undefined, ctx.teacher);
  }
  return out;
}
