// The WebSocket contract (README, WebSocket): hello → frames → command → ack → end for a live run,
// hello + end for a finished one, errors for bad messages, Origin checks, and a slow viewer
// that reads nothing: the run completes, its frames are dropped (counted in /metrics), the
// server's memory stays bounded and other viewers keep receiving.
//   node ws_test.mjs <octosim binary> <source tree>
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { api as apiAt } from '../node/octosim_server.mjs';

const [octosim, root] = process.argv.slice(2);
if (!octosim || !root) {
  console.error('usage: node ws_test.mjs <octosim binary> <source tree>');
  process.exit(2);
}
const require = createRequire(path.resolve(root, 'package.json'));
const WebSocket = require('ws');

let failures = 0;
let checks = 0;
function check(what, ok, extra = '') {
  checks++;
  if (!ok) {
    failures++;
    console.error(`FAIL: ${what} ${extra}`);
  }
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function withTimeout(promise, ms, what) {
  let timer;
  return Promise.race([
    promise,
    new Promise((_, reject) => {
      timer = setTimeout(() => reject(new Error(`timeout: ${what}`)), ms);
    }),
  ]).finally(() => clearTimeout(timer));
}

const tmp = mkdtempSync(path.join(tmpdir(), 'octosim-ws-'));
const server = spawn(octosim, ['serve', '--host', '127.0.0.1', '--port', '0', '--db', path.join(tmp, 'db.sqlite'),
  '--web', path.join(tmp, 'none'), '--workers', '2', '--run-rate', '0'], { stdio: ['ignore', 'ignore', 'pipe'] });
let log = '';
const port = await withTimeout(new Promise((resolve, reject) => {
  server.stderr.on('data', (d) => {
    log += d;
    const m = /serving http:\/\/127\.0\.0\.1:(\d+)\//.exec(log);
    if (m) resolve(Number(m[1]));
  });
  server.on('exit', (code) => reject(new Error(`server exited ${code}: ${log}`)));
}), 10000, 'server start');
const base = `http://127.0.0.1:${port}`;
const wsBase = `ws://127.0.0.1:${port}`;

const api = (method, p, body) => apiAt(base, method, p, body);
async function waitStatus(id, statuses, ms = 30000) {
  const until = Date.now() + ms;
  while (Date.now() < until) {
    const r = await api('GET', `/api/runs/${id}`);
    if (statuses.includes(r.json?.status)) return r.json;
    await sleep(100);
  }
  throw new Error(`run ${id} never reached ${statuses}`);
}
async function metric(name) {
  const text = (await api('GET', '/metrics')).text;
  const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
  return m ? Number(m[1]) : NaN;
}
function rssKb(pid) {
  const m = /VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) : NaN;
}

/// A viewer that records every message; resolves `ended` on "end" (or close).
function viewer(id, options = {}) {
  const ws = new WebSocket(`${wsBase}/api/runs/${id}/stream`, options);
  const v = { ws, messages: [], frames: 0, rows: 0 };
  v.opened = new Promise((resolve, reject) => {
    ws.on('open', resolve);
    ws.on('unexpected-response', (_req, res) => reject(Object.assign(new Error('refused'), { statusCode: res.statusCode })));
    ws.on('error', reject);
  });
  v.ended = new Promise((resolve) => {
    ws.on('message', (data) => {
      const m = JSON.parse(data.toString());
      v.messages.push(m);
      if (m.type === 'frame') {
        v.frames++;
        v.rows += m.rows.length;
      }
      if (m.type === 'end') resolve(m);
    });
    ws.on('close', () => resolve(null));
  });
  v.next = (pred, ms = 10000) => withTimeout(new Promise((resolve) => {
    const seen = v.messages.find(pred);
    if (seen) return resolve(seen);
    const on = (data) => {
      const m = JSON.parse(data.toString());
      if (pred(m)) {
        ws.off('message', on);
        resolve(m);
      }
    };
    ws.on('message', on);
  }), ms, 'message');
  return v;
}

try {
  // --- a live run: hello, frames, a command and its ack, a bad message, end
  {
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 4, pace: 2, stream_hz: 30 });
    check('POST a paced run', r.status === 201, r.text);
    const id = r.json.id;
    const v = viewer(id);
    await withTimeout(v.opened, 5000, 'open');
    const hello = await v.next((m) => m.type === 'hello');
    check('hello first', v.messages[0].type === 'hello', JSON.stringify(v.messages[0]).slice(0, 200));
    check('hello carries the run config, id and status', hello.run.id === id && hello.run.duration === 4 &&
      ['queued', 'running'].includes(hello.run.status), JSON.stringify(hello.run).slice(0, 200));
    check('hello columns', Array.isArray(hello.columns) && hello.columns[0] === 't' && hello.columns.includes('F8'));
    check('hello history is rows', Array.isArray(hello.history));
    await v.next((m) => m.type === 'frame');
    v.ws.send(JSON.stringify({ type: 'command', id: 'c1', command: 'setpoint', x: 0.5, y: 0, z: 1.5, psi: 0 }));
    const ack = await v.next((m) => m.type === 'ack' && m.id === 'c1');
    check('ack for c1 with its time', typeof ack.t === 'number');
    v.ws.send('{"type":"command","id":"c2","command":"teleport"}');
    const err = await v.next((m) => m.type === 'error' && m.id === 'c2');
    check('error for an unknown command', typeof err.detail === 'string' && err.detail.length > 0);
    v.ws.send('not json at all');
    const err2 = await v.next((m) => m.type === 'error' && m.id === null);
    check('error for bad JSON, naming JSON', /JSON/.test(err2.detail), err2.detail);
    v.ws.send(JSON.stringify({ type: 'hello' }));
    await v.next((m) => m.type === 'error' && m.id === null && /command/.test(m.detail));
    const event = await v.next((m) => m.type === 'event' && m.kind === 'setpoint');
    check('the applied command is an event', typeof event.t === 'number');
    const end = await withTimeout(v.ended, 15000, 'end');
    check('end completed with metrics', end && end.status === 'completed' && end.metrics && end.metrics.steps === 4000,
      JSON.stringify(end).slice(0, 300));
    const frames = v.messages.filter((m) => m.type === 'frame');
    check('frames of rows', frames.length >= 5 && frames.every((f) => Array.isArray(f.rows) &&
      f.rows.every((row) => row.length === hello.columns.length)), `frames=${frames.length}`);
    const ts = frames.flatMap((f) => f.rows.map((row) => row[0]));
    check('frame rows in time order', ts.every((t, i) => i === 0 || t > ts[i - 1]));
    check('end is the last message', v.messages[v.messages.length - 1].type === 'end');
    v.ws.close();

    // --- the same run, finished: hello with the stored history, then end
    await waitStatus(id, ['completed']);
    const late = viewer(id);
    await withTimeout(late.opened, 5000, 'open late');
    const lateEnd = await withTimeout(late.ended, 5000, 'late end');
    const lateHello = late.messages[0];
    check('late viewer: hello then end', late.messages.length === 2 && lateHello.type === 'hello' && lateEnd.type === 'end');
    check('late hello: run, columns, history', lateHello.run.id === id && lateHello.run.status === 'completed' &&
      lateHello.columns.length === hello.columns.length && lateHello.history.length > 0 &&
      lateHello.history.length <= 4000 && lateHello.history[0].length === lateHello.columns.length);
    check('late end: status and metrics', lateEnd.status === 'completed' && lateEnd.metrics.steps === 4000);
    late.ws.send(JSON.stringify({ type: 'command', id: 'c9', command: 'pause' }));
    late.ws.close();
  }

  // --- refusals: unknown run, foreign Origin; same-origin and no-Origin clients are fine
  {
    const unknown = viewer('0000000000000000');
    const e = await unknown.opened.catch((x) => x);
    check('unknown run: 404', e?.statusCode === 404, String(e?.statusCode));
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 1 });
    await waitStatus(r.json.id, ['completed']);
    const foreign = viewer(r.json.id, { origin: 'http://evil.example' });
    const e2 = await foreign.opened.catch((x) => x);
    check('foreign Origin: 403', e2?.statusCode === 403, String(e2?.statusCode));
    const same = viewer(r.json.id, { origin: base });
    await withTimeout(same.opened, 5000, 'same-origin open');
    const end = await withTimeout(same.ended, 5000, 'same-origin end');
    check('same Origin: streams', end?.type === 'end');
  }

  // --- a slow viewer that reads nothing, a fast run, a normal viewer alongside
  {
    const droppedBefore = await metric('octosim_websocket_dropped_frames_total');
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 60, record_every: 1, stream_hz: 200, pace: 10 });
    check('POST a fast run', r.status === 201, r.text);
    const id = r.json.id;
    // The slow viewer: a raw socket that sends the upgrade and never reads.
    const slow = net.connect(port, '127.0.0.1');
    await new Promise((resolve) => slow.on('connect', resolve));
    slow.pause();
    slow.write(`GET /api/runs/${id}/stream HTTP/1.1\r\nHost: 127.0.0.1:${port}\r\nUpgrade: websocket\r\n` +
      'Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n');
    const fast = viewer(id);
    await withTimeout(fast.opened, 5000, 'fast open');
    const rssStart = rssKb(server.pid);
    const end = await withTimeout(fast.ended, 40000, 'fast end');
    check('the run completes despite the slow viewer', end?.status === 'completed', JSON.stringify(end)?.slice(0, 200));
    check('the other viewer kept receiving', fast.frames > 100 && fast.rows > 100, `frames=${fast.frames} rows=${fast.rows}`);
    console.log(`fast viewer: ${fast.frames} frames, ${fast.rows} rows`);
    const done = await waitStatus(id, ['completed']);
    check('stored as completed', done.status === 'completed' && done.metrics.steps === 60000);
    let dropped = 0;
    for (let i = 0; i < 50; i++) {
      dropped = (await metric('octosim_websocket_dropped_frames_total')) - droppedBefore;
      if (dropped > 0) break;
      await sleep(100);
    }
    console.log(`slow viewer: ${dropped} frames dropped`);
    check('frames dropped for the slow viewer are counted in /metrics', dropped > 0, `dropped=${dropped}`);
    const rssEnd = rssKb(server.pid);
    check('server memory bounded', rssEnd < 400 * 1024, `rss ${rssStart} -> ${rssEnd} kB`);
    const clients = await metric('octosim_websocket_clients');
    check('websocket clients gauge', clients >= 1, String(clients));
    const health = await api('GET', '/api/health');
    check('server still answers', health.status === 200);
    slow.destroy();
    fast.ws.close();
  }

  // --- shutdown: viewers of a live run are told "going away", the server exits 0
  {
    const r = await api('POST', '/api/runs', { scenario: 'hover', duration: 30, pace: 1 });
    await waitStatus(r.json.id, ['running']);
    const v = viewer(r.json.id);
    await withTimeout(v.opened, 5000, 'open before shutdown');
    const closed = new Promise((resolve) => v.ws.on('close', (code) => resolve(code)));
    const exited = new Promise((resolve) => server.on('exit', (code) => resolve(code)));
    const t0 = Date.now();
    server.kill('SIGTERM');
    const code = await withTimeout(closed, 5000, 'close on shutdown');
    check('going away (1001) on shutdown', code === 1001, String(code));
    const rc = await withTimeout(exited, 6000, 'exit');
    check('exit 0 within 5 s', rc === 0 && Date.now() - t0 < 5000, `rc=${rc} after ${Date.now() - t0} ms`);
  }
} catch (e) {
  failures++;
  console.error('FAIL:', e.message);
} finally {
  if (server.exitCode === null) server.kill('SIGKILL');
  rmSync(tmp, { recursive: true, force: true });
}
console.log(`${checks} checks, ${failures} failures`);
if (failures) console.error(log.split('\n').slice(-30).join('\n'));
process.exit(failures ? 1 : 0);
