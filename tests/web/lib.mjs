// Shared harness of the dashboard tests: an octosim server on a free 127.0.0.1 port with a temp
// database, Debian's Chromium driven by playwright-core (headless, SwiftShader WebGL, a fresh
// profile), console and network watchers, bounded waits, and cleanup on every exit path.
import { spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { createRequire } from 'node:module';

export const octosim = resolve(process.argv[2] ?? 'build/octosim');
export const root = resolve(process.argv[3] ?? '.');
const require = createRequire(join(root, 'package.json'));
const { chromium } = require('playwright-core');

export const shots = join(root, 'build', 'screenshots');
mkdirSync(shots, { recursive: true });

const cleanups = [];
export function atExit(fn) { cleanups.push(fn); }
async function cleanup() {
  while (cleanups.length) {
    const fn = cleanups.pop();
    try { await fn(); } catch { /* best effort */ }
  }
}

let failures = 0;
let current = '';
export function check(cond, what) {
  if (cond) { console.log(`  ok   ${what}`); return true; }
  failures++;
  console.log(`  FAIL ${what}`);
  return false;
}
export function info(...a) { console.log('  ..  ', ...a); }

/** Runs named steps; a throwing step fails the test but the rest still run when independent. */
export async function step(name, fn) {
  current = name;
  console.log(`# ${name}`);
  const t0 = Date.now();
  try {
    await fn();
  } catch (e) {
    failures++;
    console.log(`  FAIL ${name}: ${e?.stack ?? e}`);
  }
  console.log(`  (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
}

export async function finish() {
  await cleanup();
  console.log(failures ? `${failures} failure(s)` : 'all passed');
  process.exit(failures ? 1 : 0);
}

process.on('SIGINT', async () => { await cleanup(); process.exit(130); });
process.on('SIGTERM', async () => { await cleanup(); process.exit(143); });

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls fn until it returns a truthy value; throws after timeoutMs. */
export async function until(what, fn, timeoutMs = 15000, everyMs = 100) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < timeoutMs) {
    try {
      last = await fn();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(everyMs);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what} (last: ${last?.message ?? JSON.stringify(last)})`);
}

async function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.unref();
    s.on('error', rej);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => res(port));
    });
  });
}

/** Starts `octosim serve` on a free port with a temp database; stopped at exit. */
export async function startServer({ extra = [], port: fixed } = {}) {
  const dir = mkdtempSync(join(tmpdir(), 'octosim-web-'));
  atExit(() => rmSync(dir, { recursive: true, force: true }));
  const port = fixed ?? await freePort();
  const db = join(dir, 'web.db');
  const launch = () => {
    const p = spawn(octosim, ['serve', '--host', '127.0.0.1', '--port', String(port), '--db', db,
      '--web', join(root, 'web'), '--workers', '4', '--run-rate', '1000', ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
    let log = '';
    p.stdout.on('data', (d) => { log += d; });
    p.stderr.on('data', (d) => { log += d; });
    p.log = () => log;
    return p;
  };
  const srv = { port, db, base: `http://127.0.0.1:${port}`, proc: launch() };
  const stop = async () => {
    const p = srv.proc;
    if (!p || p.exitCode !== null) return;
    p.kill('SIGTERM');
    const done = await Promise.race([new Promise((r) => p.once('exit', () => r(true))), sleep(5000).then(() => false)]);
    if (!done) p.kill('SIGKILL');
  };
  srv.stop = stop;
  srv.restart = async () => {
    await stop();
    srv.proc = launch();
    await waitHealthy(srv);
  };
  atExit(stop);
  await waitHealthy(srv);
  return srv;
}

async function waitHealthy(srv) {
  await until('the server to answer /api/health', async () => {
    if (srv.proc.exitCode !== null) throw new Error(`octosim exited ${srv.proc.exitCode}: ${srv.proc.log()}`);
    const r = await fetch(`${srv.base}/api/health`);
    return r.ok;
  }, 15000, 100);
}

/** REST helpers against the test's server. */
export function rest(srv) {
  const j = async (method, path, body) => {
    const r = await fetch(srv.base + path, { method, headers: body ? { 'Content-Type': 'application/json' } : {},
      body: body ? JSON.stringify(body) : undefined });
    const text = await r.text();
    const json = text ? JSON.parse(text) : null;
    if (!r.ok) throw new Error(`${method} ${path}: ${r.status} ${text}`);
    return json;
  };
  return {
    get: (p) => j('GET', p),
    post: (p, b) => j('POST', p, b),
    run: (id) => j('GET', `/api/runs/${id}`),
    telemetry: (id, q = '') => j('GET', `/api/runs/${id}/telemetry?format=json${q}`),
    launch: (cfg) => j('POST', '/api/runs', cfg),
    waitFinished: async (id, timeoutMs = 60000) => until(`run ${id} to finish`, async () => {
      const r = await j('GET', `/api/runs/${id}`);
      return ['completed', 'diverged', 'grounded', 'cancelled', 'failed', 'interrupted'].includes(r.status) ? r : null;
    }, timeoutMs, 200),
  };
}

export const kChromiumArgs = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
  '--disable-renderer-backgrounding', '--disable-background-timer-throttling', '--disable-backgrounding-occluded-windows'];

/**
 * Chromium with a fresh profile; every request that does not go to the test server is recorded
 * and aborted; console errors and page errors are recorded.
 */
export async function openBrowser(srv, { viewport = { width: 1500, height: 1000 }, webgl = true } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'octosim-chromium-'));
  atExit(() => rmSync(profile, { recursive: true, force: true }));
  const args = webgl ? kChromiumArgs : [...kChromiumArgs.filter((a) => !/swiftshader|angle/.test(a)), '--disable-webgl', '--disable-3d-apis'];
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.OCTOSIM_CHROMIUM ?? '/usr/bin/chromium',
    headless: true, args, viewport, timeout: 30000,
  });
  atExit(() => context.close());
  const outside = [];
  const consoleErrors = [];
  await context.route('**/*', (route) => {
    const u = new URL(route.request().url());
    if (u.origin === srv.base || (u.protocol === 'data:')) return route.continue();
    outside.push(route.request().url());
    return route.abort();
  });
  const page = context.pages()[0] ?? await context.newPage();
  page.setDefaultTimeout(15000);
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.stack ?? e.message}`));
  page.on('websocket', (ws) => { if (!ws.url().startsWith(srv.base.replace('http', 'ws'))) outside.push(ws.url()); });
  return { context, page, outside, consoleErrors };
}

/** The dashboard loaded and ready (scenarios in the form). */
export async function loadDashboard(page, srv) {
  await page.goto(srv.base + '/', { waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0);
}

/** Reads the state the page exposes: view3d's time and pose, plots' rows, the thrust bars. */
export async function shown(page) {
  return page.evaluate(() => {
    const v = document.querySelector('[data-testid="view3d"]').dataset;
    const num = (s) => (s === undefined || s === '' ? NaN : Number(s));
    return {
      run: v.run, t: num(v.t), x: num(v.x), y: num(v.y), z: num(v.z), psi: num(v.psi), wind: num(v.wind), webgl: v.webgl,
      rows: num(document.querySelector('[data-testid="plots"]').dataset.rows),
      F: Array.from({ length: 8 }, (_, j) => num(document.querySelector(`[data-testid="thrust-${j + 1}"]`).dataset.value)),
      status: document.querySelector('[data-testid="status"]').textContent,
      state: document.querySelector('[data-testid="run-state"]')?.textContent ?? '',
    };
  });
}

/** A canvas-level screenshot hash, to tell two views apart. */
export async function screenshot(page, name, locator) {
  const path = join(shots, name);
  const buf = await (locator ?? page).screenshot({ path });
  return buf;
}
