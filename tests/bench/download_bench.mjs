// Benchmark, not a test: prints figures and asserts nothing on time (issue #10, "big downloads
// next to a live stream").
//   node tests/bench/download_bench.mjs <octosim> <source tree> [--clients 8] [--watch 15]
//                                        [--json OUT.json]
// It starts its own server (temporary database, free port, --workers 2, --run-rate 0), creates
// one finished 120 s `paper` run recorded at every step (~123 MB of CSV), downloads it once alone,
// then, in three phases, watches a paced 1x `hover` run (stream_hz 30, duration 300 so that the
// run outlasts the window even when its start is delayed) over its WebSocket for --watch seconds
// from its hello, then cancels it:
//   none      no downloads;
//   identity  N clients each downloading the full CSV (GET /api/runs/{id}/telemetry?format=csv)
//             in a loop for the whole watch window, streamed and counted, never kept;
//   gzip      the same with `Accept-Encoding: gzip` (bytes counted as received on the wire; the
//             summary says whether the server answered with Content-Encoding: gzip).
// Measured in each phase:
//   - the watcher's longest gap between `frame` messages (wall time); the frame messages received
//     against window x stream_hz; the rows received, and the rows dropped: a gap in simulated
//     time between consecutive rows larger than 1.5/stream_hz counts round(gap/spacing) - 1,
//     spacing being the smallest gap in the quiet phase (rows sit on the run's recording grid, so
//     a 30 Hz stream of a run recorded every 10 ms carries a row every 40 ms); and the rows
//     expected in the window, window / spacing (the run is paced at 1x);
//   - how long POST /api/runs and the WebSocket's hello took (both go through the I/O threads);
//   - the server's peak RSS (VmHWM, reset through /proc/<pid>/clear_refs before each phase where
//     the kernel allows it) and its current RSS sampled every 200 ms;
//   - per download client: bytes, whole downloads, MB/s, time to first byte.
// The watcher runs in a worker thread with its own event loop (and measures that loop's own
// lag), so the downloads' parsing in this thread does not show up as frame gaps. The load
// generator shares the machine's cores with the server.
// The server may answer with Content-Length (the body formatted whole in memory) or chunked (a
// streamed body): both are handled.
import { writeFileSync } from 'node:fs';
import http from 'node:http';
import { createRequire } from 'node:module';
import path from 'node:path';
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import { api, loadAvg, postRun as post, procMem as procStatus, resetPeak, settle, sleep, startServer, textTable,
  waitFinished } from './bench_lib.mjs';

const postRun = async (base, config) => (await post(base, config)).id;

// `ws` from the checkout holding this script, else from the source tree given.
function loadWs(root) {
  for (const from of [import.meta.url, path.resolve(root ?? '.', 'package.json')]) {
    try { return createRequire(from)('ws'); } catch { /* try the next */ }
  }
  throw new Error('the npm package ws is not installed (npm ci in the source tree)');
}

if (!isMainThread) {
  await watcherThread(workerData);
} else {
  await main();
}

// ---------------------------------------------------------------------------------------------
// The watcher (worker thread): connects, records every frame's arrival time and rows' t.
async function watcherThread({ url, watchMs, helloDeadlineMs, root }) {
  const WebSocket = loadWs(root);
  const t0 = performance.now();
  let helloMs = null;
  let tIndex = 0;
  let windowStart = null;
  const arrivals = [];  // wall ms of each frame message, from hello
  const rowTimes = [];  // simulated t of each row received in frames
  let endMsg = null;
  let lagMax = 0;
  let last = performance.now();
  const lagTimer = setInterval(() => {
    const now = performance.now();
    lagMax = Math.max(lagMax, now - last - 10);
    last = now;
  }, 10);
  const ws = new WebSocket(url);
  await new Promise((resolve) => {
    let stop = setTimeout(resolve, helloDeadlineMs);  // no hello at all: give up
    ws.on('message', (data) => {
      const now = performance.now();
      let m;
      try { m = JSON.parse(data.toString()); } catch { return; }
      if (m.type === 'hello') {
        helloMs = now - t0;
        windowStart = now;
        tIndex = Math.max(0, (m.columns ?? []).indexOf('t'));
        clearTimeout(stop);
        stop = setTimeout(resolve, watchMs);
      } else if (m.type === 'frame') {
        arrivals.push(now - windowStart);
        for (const row of m.rows ?? []) rowTimes.push(row[tIndex]);
      } else if (m.type === 'end') {
        endMsg = m;
        clearTimeout(stop);
        resolve();
      }
    });
    ws.on('error', (e) => { parentPort.postMessage({ error: String(e) }); resolve(); });
    ws.on('close', () => resolve());
  });
  const windowMs = windowStart === null ? 0 : performance.now() - windowStart;
  clearInterval(lagTimer);
  ws.terminate();
  parentPort.postMessage({ helloMs, windowMs, arrivals, rowTimes, ended: endMsg?.status ?? null, lagMax });
}

// ---------------------------------------------------------------------------------------------
function parseArgs(argv) {
  const [bin, root, ...rest] = argv;
  if (!bin || !root) {
    console.error('usage: node download_bench.mjs <octosim> <source tree> [--clients 8] [--watch 15] [--json OUT.json]');
    process.exit(2);
  }
  const opt = { bin, root, clients: 8, watch: 15, json: null };
  for (let i = 0; i < rest.length; i++) {
    const k = rest[i];
    if (k === '--clients') opt.clients = Number(rest[++i]);
    else if (k === '--watch') opt.watch = Number(rest[++i]);
    else if (k === '--json') opt.json = rest[++i];
    else { console.error(`unknown argument ${k}`); process.exit(2); }
  }
  return opt;
}

// One streamed GET: resolves with {bytes, ttfbMs, ms, encoding, complete}.
function download(port, p, { gzip, agent, onBytes, signal }) {
  return new Promise((resolve) => {
    const t0 = performance.now();
    let bytes = 0;
    let ttfbMs = null;
    let encoding = null;
    let status = null;
    let done = false;
    const finish = (complete, error = null) => {
      if (done) return;
      done = true;
      resolve({ bytes, ttfbMs, ms: performance.now() - t0, encoding, status, complete, error });
    };
    const req = http.get({
      host: '127.0.0.1', port, path: p, agent,
      headers: gzip ? { 'Accept-Encoding': 'gzip' } : { 'Accept-Encoding': 'identity' },
    }, (res) => {
      status = res.statusCode;
      encoding = res.headers['content-encoding'] ?? 'identity';
      res.on('data', (chunk) => {
        if (ttfbMs === null) ttfbMs = performance.now() - t0;
        bytes += chunk.length;
        onBytes?.(chunk.length);
      });
      res.on('end', () => finish(status === 200));
      res.on('error', (e) => finish(false, String(e)));
      res.on('aborted', () => finish(false, 'aborted'));
    });
    req.on('error', (e) => finish(false, String(e)));
    const onAbort = () => { req.destroy(); finish(false); };
    signal?.addEventListener('abort', onAbort, { once: true });
    req.on('close', () => signal?.removeEventListener('abort', onAbort));
  });
}

// A client downloading `p` again and again until `signal` aborts.
async function downloadLoop(port, p, gzip, signal) {
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  const stats = { bytes: 0, complete: 0, ttfb: [], encodings: new Set(), statuses: new Set(), errors: 0, t0: performance.now() };
  while (!signal.aborted) {
    const r = await download(port, p, { gzip, agent, signal });
    stats.bytes += r.bytes;
    if (r.ttfbMs !== null) stats.ttfb.push(r.ttfbMs);
    if (r.encoding) stats.encodings.add(r.encoding);
    if (r.status !== null) stats.statuses.add(r.status);
    if (r.complete) stats.complete++;
    else if (!signal.aborted) { stats.errors++; await sleep(100); }
  }
  stats.ms = performance.now() - stats.t0;
  agent.destroy();
  return stats;
}

function watch(port, runId, watchMs, root) {
  return new Promise((resolve, reject) => {
    const w = new Worker(new URL(import.meta.url), {
      workerData: { url: `ws://127.0.0.1:${port}/api/runs/${runId}/stream`, watchMs, helloDeadlineMs: 180000, root },
    });
    w.once('message', (m) => (m.error ? reject(new Error(m.error)) : resolve(m)));
    w.once('error', reject);
  });
}

function frameFigures(w, hz, nominalSpacing) {
  let maxGap = 0;
  for (let i = 1; i < w.arrivals.length; i++) maxGap = Math.max(maxGap, w.arrivals[i] - w.arrivals[i - 1]);
  // The rows of a frame are the recorded rows thinned to about 1/stream_hz apart on the run's
  // recording grid, so their spacing can exceed 1/hz a little (40 ms for a run recorded every
  // 10 ms at 30 Hz); losses only widen gaps, so the spacing is the smallest gap seen (not below
  // 0.9/hz, so that a final flush does not count), in the quiet phase when one is given. A gap
  // larger than 1.5/hz is rows lost, round(gap / spacing) - 1 of them.
  const times = w.rowTimes;
  const gaps = [];
  for (let i = 1; i < times.length; i++) gaps.push(times[i] - times[i - 1]);
  const spacing = nominalSpacing ?? (gaps.length ? Math.max(0.9 / hz, Math.min(...gaps)) : 1 / hz);
  let dropped = 0;
  let maxSimGap = 0;
  for (const gap of gaps) {
    maxSimGap = Math.max(maxSimGap, gap);
    if (gap > 1.5 / hz) dropped += Math.max(1, Math.round(gap / spacing) - 1);
  }
  const span = times.length ? times[times.length - 1] - times[0] : 0;
  return {
    window_s: +(w.windowMs / 1000).toFixed(2),
    hello_ms: w.helloMs === null ? null : +w.helloMs.toFixed(1),
    first_frame_after_hello_ms: w.arrivals.length ? +w.arrivals[0].toFixed(1) : null,
    max_frame_gap_ms: +maxGap.toFixed(1),
    frame_messages: w.arrivals.length,
    frame_messages_at_hz: Math.floor((w.windowMs / 1000) * hz),
    rows_received: times.length,
    rows_dropped_in_gaps: dropped,
    // Paced at 1x, the run records window / spacing rows while we watch; what did not come was
    // dropped in gaps, before the first row or after the last.
    rows_expected_in_window: Math.floor(w.windowMs / (1000 * spacing)),
    row_spacing_ms: +(1000 * spacing).toFixed(1),
    max_sim_gap_ms: +(1000 * maxSimGap).toFixed(1),
    sim_seconds_covered: +span.toFixed(2),
    run_ended_in_window: w.ended,
    watcher_loop_max_lag_ms: +w.lagMax.toFixed(1),
  };
}

async function phase(ctx, name, clients, gzip) {
  const { pid, port, base, csvPath, opt } = ctx;
  const hz = 30;
  const peakReset = resetPeak(pid);
  const rss0 = procStatus(pid).rss;
  const samples = [];
  const t0 = performance.now();
  const sampler = setInterval(() => {
    try { samples.push([+((performance.now() - t0) / 1000).toFixed(2), +procStatus(pid).rss.toFixed(1)]); } catch { /* gone */ }
  }, 200);
  const ctl = new AbortController();
  const loops = [];
  for (let i = 0; i < clients; i++) loops.push(downloadLoop(port, csvPath, gzip, ctl.signal));
  if (clients > 0) await sleep(2000);  // the downloads under way before the run starts
  const tPost = performance.now();
  // 300 s rather than hover's 20 s: on a server whose I/O threads are busy, the POST and the
  // WebSocket's hello can take many seconds, and the window must still fall inside the run.
  const runId = await postRun(base, { scenario: 'hover', pace: 1, stream_hz: hz, duration: 300 });
  const postMs = performance.now() - tPost;
  const w = await watch(port, runId, opt.watch * 1000, opt.root);
  ctl.abort();
  const dl = await Promise.all(loops);
  clearInterval(sampler);
  const st = procStatus(pid);
  const frames = frameFigures(w, hz, ctx.spacing);
  ctx.spacing ??= frames.row_spacing_ms / 1000;  // the quiet phase's, for the loaded ones
  await api(base, 'POST', `/api/runs/${runId}/cancel`);
  await waitFinished(base, runId, 120000);
  // A server that formats whole bodies keeps formatting the aborted downloads: let it finish
  // before the next phase.
  const settleMs = await settle(base);
  const perClient = dl.map((s) => ({
    bytes: s.bytes,
    whole_downloads: s.complete,
    mb_per_s: +(s.bytes / 1e6 / (s.ms / 1000)).toFixed(2),
    ttfb_ms_mean: s.ttfb.length ? +(s.ttfb.reduce((a, b) => a + b, 0) / s.ttfb.length).toFixed(0) : null,
    ttfb_ms_max: s.ttfb.length ? +Math.max(...s.ttfb).toFixed(0) : null,
    content_encoding: [...s.encodings].join(',') || null,
    statuses: [...s.statuses].join(','),
    errors: s.errors,
  }));
  const rssValues = samples.map((s) => s[1]);
  return {
    phase: name,
    clients,
    accept_gzip: gzip,
    post_run_ms: +postMs.toFixed(1),
    ...frames,
    rss_mb_at_start: +rss0.toFixed(1),
    rss_mb_max_sampled: rssValues.length ? Math.max(...rssValues) : null,
    rss_mb_at_end: +st.rss.toFixed(1),
    peak_rss_mb_vmhwm: +st.hwm.toFixed(1),
    peak_reset_before_phase: peakReset,
    settle_after_ms: Math.round(settleMs),
    load_avg_1min_at_end: loadAvg(),
    downloads: clients ? {
      total_mb_per_s: +perClient.reduce((a, c) => a + c.mb_per_s, 0).toFixed(2),
      total_bytes: perClient.reduce((a, c) => a + c.bytes, 0),
      whole_downloads: perClient.reduce((a, c) => a + c.whole_downloads, 0),
      response_gzip: perClient.some((c) => (c.content_encoding ?? '').includes('gzip')),
      per_client: perClient,
    } : null,
    rss_timeline_mb_each_s: samples.filter((_, i) => i % 5 === 0).map((x) => x[1]),
  };
}

function table(summary) {
  const rows = [['phase', 'clients', 'max gap ms', 'frames/at 30 Hz', 'rows recv/in window', 'dropped in gaps', 'hello ms', 'POST ms',
    'VmHWM MB', 'RSS end MB', 'MB/s/client', 'MB/s total', 'whole dl', 'gzip?']];
  for (const p of summary.phases) {
    const d = p.downloads;
    const per = d ? d.per_client.map((c) => c.mb_per_s) : [];
    rows.push([p.phase, String(p.clients), String(p.max_frame_gap_ms), `${p.frame_messages}/${p.frame_messages_at_hz}`,
      `${p.rows_received}/${p.rows_expected_in_window}`, String(p.rows_dropped_in_gaps), String(p.hello_ms), String(p.post_run_ms),
      String(p.peak_rss_mb_vmhwm), String(p.rss_mb_at_end),
      d ? `${Math.min(...per).toFixed(1)}-${Math.max(...per).toFixed(1)}` : '-', d ? String(d.total_mb_per_s) : '-',
      d ? String(d.whole_downloads) : '-', d ? (d.response_gzip ? 'yes' : 'no') : '-']);
  }
  const notes = summary.phases.filter((p) => p.run_ended_in_window || p.hello_ms === null)
    .map((p) => `note: in phase ${p.phase} ${p.hello_ms === null ? 'no hello came' : `the run ended (${p.run_ended_in_window}) inside the window`}: its frame figures are partial`);
  return [textTable(rows), ...notes].join('\n');
}

async function main() {
  const opt = parseArgs(process.argv.slice(2));
  loadWs(opt.root);  // fail early
  const server = await startServer(opt.bin, opt.root, ['--run-rate', '0']);
  const { pid, port, base } = server;
  try {
    const rssIdle = procStatus(pid).rss;
    const load0 = loadAvg();
    process.stderr.write('creating the 120 s paper run, recorded at every step...\n');
    const tCreate = performance.now();
    const paperId = await postRun(base, { scenario: 'paper', record_every: 1 });
    const paper = await waitFinished(base, paperId, 600000);
    if (paper.status !== 'completed') throw new Error(`the paper run ended ${paper.status}`);
    const createS = (performance.now() - tCreate) / 1000;
    const csvPath = `/api/runs/${paperId}/telemetry?format=csv`;
    process.stderr.write('one download alone...\n');
    const alone = await download(port, csvPath, { gzip: false });
    const aloneGz = await download(port, csvPath, { gzip: true });
    const ctx = { pid, port, base, csvPath, opt, spacing: null };
    const phases = [];
    for (const [name, clients, gzip] of [['none', 0, false], ['identity', opt.clients, false], ['gzip', opt.clients, true]]) {
      process.stderr.write(`phase ${name}: ${clients} download clients, watching ${opt.watch} s...\n`);
      phases.push(await phase(ctx, name, clients, gzip));
    }
    const summary = {
      bench: 'download_bench',
      binary: opt.bin,
      clients: opt.clients,
      watch_s: opt.watch,
      rss_mb_idle: +rssIdle.toFixed(1),
      load_avg_1min_at_start: load0,
      paper_run: { id: paperId, telemetry_rows: paper.telemetry_rows, created_and_finished_s: +createS.toFixed(1) },
      single_download_alone: {
        bytes: alone.bytes, ms: +alone.ms.toFixed(0), ttfb_ms: +(alone.ttfbMs ?? NaN).toFixed(0),
        mb_per_s: +(alone.bytes / 1e6 / (alone.ms / 1000)).toFixed(1), complete: alone.complete,
      },
      single_download_alone_gzip: {
        bytes: aloneGz.bytes, ms: +aloneGz.ms.toFixed(0), content_encoding: aloneGz.encoding,
        compression_ratio: +(aloneGz.bytes / alone.bytes).toFixed(3), complete: aloneGz.complete,
      },
      phases,
    };
    // Arrays of numbers on one line each.
    console.log(JSON.stringify(summary, null, 2).replace(/\[\s+([-\d.,\s]+?)\s+\]/g,
      (_, inner) => `[${inner.split(/,\s*/).join(', ')}]`));
    console.log();
    console.log(`paper run: ${paper.telemetry_rows} rows, CSV ${(alone.bytes / 1e6).toFixed(1)} MB; alone ` +
      `${summary.single_download_alone.mb_per_s} MB/s (first byte after ${summary.single_download_alone.ttfb_ms} ms); ` +
      `with Accept-Encoding: gzip the answer was ${aloneGz.encoding} (${(aloneGz.bytes / 1e6).toFixed(1)} MB)`);
    console.log(table(summary));
    if (opt.json) writeFileSync(opt.json, `${JSON.stringify(summary, null, 2)}\n`);
  } finally {
    await server.stop();
  }
}
