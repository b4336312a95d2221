// Benchmark, not a test: prints figures and asserts nothing on time (issue #10, "memory grows
// with the number of runs").
//   node tests/bench/soak_bench.mjs <octosim> <source tree> [--runs 2000] [--inflight 4]
//                                    [--burst 100] [--no-soak] [--no-burst] [--json OUT.json]
// 1. Soak: a server with retention on (--max-db-mb 50, --run-rate 0, --workers 2) is sent
//    --runs short runs ({"scenario":"hover","duration":5,"record_every":1}) at a steady rate:
//    --inflight runs are kept queued or running at any time (a new one is posted as one
//    finishes), which keeps the queue far from full; a 503/429 is answered by waiting its
//    Retry-After and posting again (counted). The server's RSS (VmRSS) and the database's size
//    (file + WAL) are sampled every 100 runs finished. Reported: the least-squares slope of RSS
//    over the last 1000 runs (MB per 1000 runs), its max - min, and the RSS after 20 s idle.
// 2. Burst: on a fresh server each time (same flags, --queue 256 so that all are accepted),
//    --burst runs posted at once, all of the same length, so they finish close together; done
//    twice on the same server, for runs of 5 s and then of 20 s simulated (every step recorded
//    either way), to see whether the cost grows with the runs' length. A burst is over when
//    /api/health shows nothing queued or running and /metrics nothing waiting for the store
//    writer. Reported: RSS before, right after each burst is over, its peak (VmHWM) and 20 s
//    later (after the 15 s a finished run's history is kept for late viewers, on the server of
//    issue #10).
import { statSync, writeFileSync } from 'node:fs';
import { api, linearFit, loadAvg, postRun, procMem, resetPeak, round, sleep, startServer, textTable,
  waitFinished, waitIdle } from './bench_lib.mjs';

function parseArgs(argv) {
  const [bin, root, ...rest] = argv;
  if (!bin || !root) {
    console.error('usage: node soak_bench.mjs <octosim> <source tree> [--runs 2000] [--inflight 4] [--burst 100] ' +
      '[--no-soak] [--no-burst] [--json OUT.json]');
    process.exit(2);
  }
  const opt = { bin, root, runs: 2000, inflight: 4, burst: 100, soak: true, bursts: true, json: null };
  for (let i = 0; i < rest.length; i++) {
    const k = rest[i];
    if (k === '--runs') opt.runs = Number(rest[++i]);
    else if (k === '--inflight') opt.inflight = Number(rest[++i]);
    else if (k === '--burst') opt.burst = Number(rest[++i]);
    else if (k === '--no-soak') opt.soak = false;
    else if (k === '--no-burst') opt.bursts = false;
    else if (k === '--json') opt.json = rest[++i];
    else { console.error(`unknown argument ${k}`); process.exit(2); }
  }
  return opt;
}

const SHORT = { scenario: 'hover', duration: 5, record_every: 1 };
const SERVER_FLAGS = ['--max-db-mb', '50', '--run-rate', '0'];

function dbMb(db) {
  let bytes = 0;
  for (const f of [db, `${db}-wal`]) {
    try { bytes += statSync(f).size; } catch { /* not there */ }
  }
  return bytes / 1e6;
}

async function soak(opt) {
  const s = await startServer(opt.bin, opt.root, SERVER_FLAGS);
  try {
    const samples = [{ runs: 0, rss_mb: round(procMem(s.pid).rss), db_mb: round(dbMb(s.db)), s: 0 }];
    let posted = 0, finished = 0, refused = 0, notCompleted = 0;
    const t0 = performance.now();
    const statuses = {};
    async function lane() {
      while (posted < opt.runs) {
        posted++;
        const r = await postRun(s.base, SHORT);
        refused += r.refused;
        const run = await waitFinished(s.base, r.id, 300000, 50);
        statuses[run.status] = (statuses[run.status] ?? 0) + 1;
        if (run.status !== 'completed') notCompleted++;
        finished++;
        if (finished % 100 === 0) {
          const sample = { runs: finished, rss_mb: round(procMem(s.pid).rss), db_mb: round(dbMb(s.db)),
            s: round((performance.now() - t0) / 1000) };
          samples.push(sample);
          process.stderr.write(`  ${sample.runs} runs: RSS ${sample.rss_mb} MB, db ${sample.db_mb} MB, ${sample.s} s\n`);
        }
      }
    }
    await Promise.all(Array.from({ length: opt.inflight }, lane));
    const elapsed = (performance.now() - t0) / 1000;
    const peak = procMem(s.pid).hwm;
    const last = samples.filter((x) => x.runs >= opt.runs - 1000);
    const fit = linearFit(last.map((x) => [x.runs, x.rss_mb]));
    const lastRss = last.map((x) => x.rss_mb);
    await sleep(20000);
    const idle = procMem(s.pid).rss;
    const health = (await api(s.base, 'GET', '/api/health')).json;
    const listed = (await api(s.base, 'GET', '/api/runs?limit=1000')).json;
    return {
      runs: opt.runs,
      inflight: opt.inflight,
      elapsed_s: round(elapsed),
      runs_per_s: round(opt.runs / elapsed),
      refused_503_429: refused,
      statuses,
      runs_kept_by_retention: listed?.runs?.length ?? null,
      db_mb_at_end: round(dbMb(s.db)),
      last_1000: {
        from_runs: last[0]?.runs ?? null,
        slope_mb_per_1000_runs: round(fit.slope * 1000, 2),
        rss_min_mb: round(Math.min(...lastRss)),
        rss_max_mb: round(Math.max(...lastRss)),
        max_minus_min_mb: round(Math.max(...lastRss) - Math.min(...lastRss)),
      },
      peak_rss_mb_vmhwm: round(peak),
      rss_mb_after_20s_idle: round(idle),
      server_health_after: health ? { queue_depth: health.queue_depth, active_runs: health.active_runs } : null,
      samples,
    };
  } finally {
    await s.stop();
  }
}

// Waits until /metrics shows no job waiting for the store writer (octosim_store_queue 0), so the
// memory is read once every row is written; null if the server has no such metric.
async function waitStoreDrained(base, deadlineMs = 600000) {
  const t0 = performance.now();
  while (performance.now() - t0 < deadlineMs) {
    const m = /^octosim_store_queue (\S+)$/m.exec((await api(base, 'GET', '/metrics')).text);
    if (!m) return null;
    if (Number(m[1]) === 0) return (performance.now() - t0) / 1000;
    await sleep(100);
  }
  throw new Error('the store writer still has work queued');
}

async function burstOnce(s, n, config) {
  resetPeak(s.pid);
  const before = procMem(s.pid).rss;
  const t0 = performance.now();
  const ids = await Promise.all(Array.from({ length: n }, () => postRun(s.base, config)));
  const postedS = (performance.now() - t0) / 1000;
  const refused = ids.reduce((a, r) => a + r.refused, 0);
  await waitIdle(s.base);
  const doneS = (performance.now() - t0) / 1000;
  const storeDrainS = await waitStoreDrained(s.base);
  const after = procMem(s.pid);
  // Retention may have deleted the oldest already (404: 'deleted').
  const runs = [];
  for (const r of ids) runs.push(await waitFinished(s.base, r.id, 60000));
  await sleep(20000);
  const settled = procMem(s.pid).rss;
  const statuses = {};
  for (const r of runs) statuses[r.status] = (statuses[r.status] ?? 0) + 1;
  return {
    rss_mb_before: round(before),
    rss_mb_after: round(after.rss),
    rss_mb_added: round(after.rss - before),
    peak_rss_mb_vmhwm: round(after.hwm),
    rss_mb_20s_later: round(settled),
    all_posted_s: round(postedS, 2),
    all_finished_s: round(doneS, 2),
    store_drained_after_s: storeDrainS === null ? null : round(storeDrainS, 2),
    refused_503_429: refused,
    telemetry_rows_each: runs.find((r) => r.telemetry_rows !== undefined)?.telemetry_rows ?? null,
    statuses,
  };
}

async function bursts(opt) {
  const out = [];
  for (const duration of [5, 20]) {
    const s = await startServer(opt.bin, opt.root, [...SERVER_FLAGS, '--queue', String(Math.max(256, opt.burst))]);
    try {
      const config = { ...SHORT, duration };
      process.stderr.write(`burst: ${opt.burst} runs of ${duration} s, twice...\n`);
      const first = await burstOnce(s, opt.burst, config);
      const second = await burstOnce(s, opt.burst, config);
      out.push({ runs: opt.burst, duration_s: duration, rss_mb_fresh_server: first.rss_mb_before, first, second });
    } finally {
      await s.stop();
    }
  }
  return out;
}

const opt = parseArgs(process.argv.slice(2));
const summary = { bench: 'soak_bench', binary: opt.bin, load_avg_1min_at_start: loadAvg() };
if (opt.soak) {
  process.stderr.write(`soak: ${opt.runs} runs of 5 s, ${opt.inflight} in flight, --max-db-mb 50...\n`);
  summary.soak = await soak(opt);
}
if (opt.bursts) summary.bursts = await bursts(opt);
summary.load_avg_1min_at_end = loadAvg();
console.log(JSON.stringify(summary, null, 2));
console.log();
if (summary.soak) {
  const k = summary.soak;
  console.log(`soak: ${k.runs} runs in ${k.elapsed_s} s (${k.runs_per_s}/s), ${k.refused_503_429} refused, ` +
    `db ${k.db_mb_at_end} MB at the end, ${k.runs_kept_by_retention} runs kept`);
  console.log(`      RSS over the last ${Math.min(1000, k.runs)} runs: ${k.last_1000.rss_min_mb}-${k.last_1000.rss_max_mb} MB, slope ` +
    `${k.last_1000.slope_mb_per_1000_runs} MB per 1000 runs; peak ${k.peak_rss_mb_vmhwm} MB; after 20 s idle ${k.rss_mb_after_20s_idle} MB`);
  console.log(textTable([['runs', 'RSS MB', 'db MB', 's'], ...k.samples.map((x) => [x.runs, x.rss_mb, x.db_mb, x.s])]));
  console.log();
}
if (summary.bursts) {
  const rows = [['burst', 'run length s', 'RSS before', 'after', 'added', 'VmHWM', '20 s later', 'finished in s', 'written in s']];
  for (const b of summary.bursts) {
    for (const [name, x] of [['1st', b.first], ['2nd', b.second]]) {
      rows.push([`${name} ${b.runs}`, b.duration_s, x.rss_mb_before, x.rss_mb_after, x.rss_mb_added, x.peak_rss_mb_vmhwm,
        x.rss_mb_20s_later, x.all_finished_s, x.store_drained_after_s ?? '-']);
    }
  }
  console.log(textTable(rows));
}
if (opt.json) writeFileSync(opt.json, JSON.stringify(summary, null, 2));
