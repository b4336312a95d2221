// classroom_bench's real dashboards: Debian's Chromium driven by playwright-core (headless,
// SwiftShader WebGL, a fresh profile each, as tests/web/lib.mjs does), each a student that
// launches its own paced run from the page (with its own cookie in students mode), opens it in
// the dashboard and reports the animation frame rate, the stream's frame rate as the page
// received it, and whether the 3D view shows its own run (view3d's data-run).
import { chmodSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { round, sleep } from './bench_lib.mjs';
import { epoch } from './classroom_clients.mjs';
import { pct } from './classroom_report.mjs';

// The flags of tests/web/lib.mjs's kChromiumArgs (that module starts a test harness on import).
const kChromiumArgs = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
  '--disable-renderer-backgrounding', '--disable-background-timer-throttling', '--disable-backgrounding-occluded-windows'];

// Opens a dashboard, ready (scenarios loaded), as student `name`, its Chromium at `nice`: a
// student's browser runs on the student's laptop, not on the server's cores, so here it yields
// them to the server (SwiftShader draws the 3D view on the CPU). Three things make it yield:
// the nice of its session's autogroup (Playwright starts the browser in a session of its own,
// and the kernel shares the CPU between autogroups whatever their processes' nice), the nice of
// its processes, and no CAP_SYS_NICE (run as root, Chromium raises its display threads to -8).
// Returns its handle.
export async function openDashboard(root, base, name, studentsMode, nice = 0) {
  const require = createRequire(path.join(root, 'package.json'));
  const { chromium } = require('playwright-core');
  const profile = mkdtempSync(path.join(tmpdir(), 'octosim-bench-chromium-'));
  let executablePath = process.env.OCTOSIM_CHROMIUM ?? '/usr/bin/chromium';
  if (nice > 0) {
    const wrapper = path.join(profile, 'chromium-nice.sh');
    writeFileSync(wrapper, `#!/bin/sh\necho ${nice} > /proc/self/autogroup 2>/dev/null\nexec setpriv --bounding-set -sys_nice --inh-caps -sys_nice nice -n ${nice} ${JSON.stringify(executablePath)} "$@"\n`);
    chmodSync(wrapper, 0o755);
    executablePath = wrapper;
  }
  const context = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true, args: kChromiumArgs, viewport: { width: 1280, height: 720 }, timeout: 60000,
  });
  const page = context.pages()[0] ?? await context.newPage();
  page.setDefaultTimeout(60000);
  const d = { name, context, page, profile, errors: [], rec: null, frames: 0, gaps: [], last: 0, runId: null };
  page.on('pageerror', (e) => d.errors.push(e.message));
  page.on('websocket', (ws) => {
    ws.on('framereceived', ({ payload }) => {
      if (!d.runId || !ws.url().includes(`/api/runs/${d.runId}/stream`)) return;
      if (typeof payload !== 'string' || !payload.includes('"type":"frame"')) return;
      const now = performance.now();
      if (d.frames++ > 0) d.gaps.push(now - d.last);
      d.last = now;
    });
  });
  await page.goto(`${base}/api/health`);
  if (studentsMode) {
    const s = await page.evaluate(async (n) => {
      const r = await fetch('/api/session', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ name: n }) });
      return r.status;
    }, name);
    if (s !== 200 && s !== 201) throw new Error(`dashboard ${name}: POST /api/session answered ${s}`);
  }
  await page.goto(`${base}/`, { waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0 && window.octosim);
  return d;
}

// At `at` (epoch s): the page POSTs the run itself (answering 429/503 by Retry-After, as the
// Launch button's user would by pressing again) and opens it in the dashboard. `rec` has the
// fields of a student's record that start latencies are computed from.
export async function launchFromDashboard(d, at, until, config) {
  await sleep(Math.max(0, (at - epoch()) * 1000));
  const rec = { i: d.name, browser: true, id: null, r429: 0, r503: 0, postError: null, tPost: epoch(), helloStatus: null,
    wsOpened: false, wsRefused: null, frames: 0, gaps: [], acks: [], commandsSent: 0, commandErrors: [], endStatus: null,
    finalStatus: null, startLatencyS: null, waitedForSlot: false };
  d.rec = rec;
  const got = await d.page.evaluate(async ({ cfg, untilMs }) => {
    let r429 = 0, r503 = 0;
    for (;;) {
      const r = await fetch('/api/runs', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(cfg) });
      if (r.status === 201) return { id: (await r.json()).id, r429, r503 };
      if (r.status !== 429 && r.status !== 503) return { error: `${r.status} ${(await r.text()).slice(0, 200)}`, r429, r503 };
      if (r.status === 429) r429++; else r503++;
      const wait = 1000 * Number(r.headers.get('retry-after') ?? 1);
      if (Date.now() + wait > untilMs) return { error: 'gave up', r429, r503 };
      await new Promise((res) => setTimeout(res, wait));
    }
  }, { cfg: config, untilMs: until * 1000 });
  rec.r429 = got.r429;
  rec.r503 = got.r503;
  if (!got.id) { rec.postError = got.error; return rec; }
  rec.id = d.runId = got.id;
  await d.page.evaluate(async (id) => {
    window.octosimPerf.reset();
    window.octosim.open(await (await fetch(`/api/runs/${id}`)).json());
  }, got.id);
  d.openedAt = performance.now();
  return rec;
}

// What the dashboard showed, read while its run is still live (or just ended).
export async function readDashboard(d) {
  if (!d.rec?.id) return { shows_own_run: false, error: d.rec?.postError ?? 'no run' };
  const got = await d.page.evaluate(() => {
    const v = document.querySelector('[data-testid="view3d"]').dataset;
    return { perf: window.octosimPerf.summary(), run: v.run, t: Number(v.t), webgl: v.webgl };
  });
  const spanS = (performance.now() - d.openedAt) / 1000;
  return {
    run: d.rec.id,
    view_run: got.run,
    shows_own_run: got.run === d.rec.id,
    shows_its_telemetry: got.run === d.rec.id && got.t > 0,
    view_t_s: round(got.t, 2),
    webgl: got.webgl,
    raf_fps: round((1000 * got.perf.frames) / got.perf.spanMs, 1),
    work_p95_ms: round(got.perf.workP95Ms, 2),
    stream_frames: d.frames,
    stream_frames_per_s: round(d.frames / spanS, 1),
    stream_gap_ms_p99: round(pct(d.gaps, 0.99), 1),
    stream_gap_ms_max: round(pct(d.gaps, 1), 1),
    page_errors: d.errors.slice(0, 3),
  };
}

export async function closeDashboard(d) {
  try { await d.context.close(); } catch { /* already gone */ }
  rmSync(d.profile, { recursive: true, force: true });
}
