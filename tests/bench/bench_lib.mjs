// Helpers shared by the Node benchmarks in tests/bench/ (download_bench, soak_bench): start and
// stop a server of our own, REST calls, run creation that honours 503/429 + Retry-After, waiting
// on a run with a deadline, and the server's memory from /proc.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { api, startOctosim } from '../node/octosim_server.mjs';

export { api };

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A server on a free port with a temporary database: {proc, pid, port, base, dir, db, stop()}.
export async function startServer(bin, root, extra = []) {
  const dir = mkdtempSync(path.join(tmpdir(), 'octosim-bench-'));
  const db = path.join(dir, 'bench.db');
  const { proc, port, base } = await startOctosim(bin, ['--host', '127.0.0.1', '--db', db, '--workers', '2',
    '--migrations', path.join(root, 'db'), '--web', path.join(root, 'web'), ...extra]);
  const stop = async () => {
    if (proc.exitCode === null && proc.signalCode === null) {
      const exited = new Promise((r) => proc.once('exit', r));
      proc.kill('SIGTERM');
      await Promise.race([exited, sleep(15000)]);
      if (proc.exitCode === null && proc.signalCode === null) {
        proc.kill('SIGKILL');
        await exited;
      }
    }
    rmSync(dir, { recursive: true, force: true });
  };
  return { proc, pid: proc.pid, port, base, dir, db, stop };
}


// POST /api/runs; on 503 (queue full) or 429 (rate) waits Retry-After and tries again.
// Returns {id, refused}: refused counts the 503/429 answers met on the way.
export async function postRun(base, config, deadlineMs = 300000) {
  const until = Date.now() + deadlineMs;
  let refused = 0;
  for (;;) {
    const r = await api(base, 'POST', '/api/runs', config);
    if (r.status === 201) return { id: r.json.id, refused };
    if ((r.status === 503 || r.status === 429) && Date.now() < until) {
      refused++;
      await sleep(1000 * Number(r.headers.get('retry-after') ?? 1));
      continue;
    }
    throw new Error(`POST /api/runs ${r.status}: ${r.text.slice(0, 300)}`);
  }
}

// Polls GET /api/runs/{id} until the run is neither queued nor running; throws past the deadline.
// A 404 is a run that finished and that retention has deleted since: {id, status: 'deleted'}.
export async function waitFinished(base, id, deadlineMs = 120000, pollMs = 100) {
  const until = Date.now() + deadlineMs;
  while (Date.now() < until) {
    const r = await api(base, 'GET', `/api/runs/${id}`);
    if (r.status === 404) return { id, status: 'deleted' };
    if (r.status === 200 && r.json && !['queued', 'running'].includes(r.json.status)) return r.json;
    await sleep(pollMs);
  }
  throw new Error(`run ${id} not finished after ${deadlineMs} ms`);
}

// The fields of /proc/PID/stat from the 3rd (state) on: after the command name, which may
// itself hold ") ".
export function statFields(pid) {
  const s = readFileSync(`/proc/${pid}/stat`, 'utf8');
  return s.slice(s.lastIndexOf(')') + 2).split(' ');
}

// utime + stime of one process (all its threads) in seconds (USER_HZ: 1/100 s on Linux).
export function cpuSeconds(pid) {
  const f = statFields(pid);
  return (Number(f[11]) + Number(f[12])) / 100;
}

// Resident memory of a process in MB: rss (VmRSS, now) and hwm (VmHWM, the peak).
export function procMem(pid) {
  const s = readFileSync(`/proc/${pid}/status`, 'utf8');
  const kb = (k) => Number(new RegExp(`${k}:\\s+(\\d+)`).exec(s)?.[1] ?? NaN);
  return { rss: kb('VmRSS') / 1024, hwm: kb('VmHWM') / 1024 };
}

// Resets VmHWM to the current VmRSS (Linux >= 4.0, a process of our own); false if refused.
export function resetPeak(pid) {
  try { writeFileSync(`/proc/${pid}/clear_refs`, '5'); return true; } catch { return false; }
}

// The 1-minute load average, to tell a quiet machine from a busy one in the figures.
export function loadAvg() {
  try { return Number(readFileSync('/proc/loadavg', 'utf8').split(' ')[0]); } catch { return null; }
}

// Waits (up to deadlineMs) until GET /api/health answers within fastMs twice in a row: the server
// has worked off what an earlier phase left it. Returns the ms waited.
export async function settle(base, deadlineMs = 120000, fastMs = 50) {
  const t0 = performance.now();
  let fast = 0;
  while (fast < 2 && performance.now() - t0 < deadlineMs) {
    const t = performance.now();
    try { await api(base, 'GET', '/api/health'); } catch { /* retry */ }
    fast = performance.now() - t < fastMs ? fast + 1 : 0;
    await sleep(100);
  }
  return performance.now() - t0;
}

// Waits (up to deadlineMs) until GET /api/health reports nothing queued and nothing running.
export async function waitIdle(base, deadlineMs = 600000, pollMs = 200) {
  const until = Date.now() + deadlineMs;
  while (Date.now() < until) {
    const h = (await api(base, 'GET', '/api/health')).json;
    if (h && h.queue_depth === 0 && h.active_runs === 0) return;
    await sleep(pollMs);
  }
  throw new Error(`runs still queued or running after ${deadlineMs} ms`);
}

export const round = (x, d = 1) => (Number.isFinite(x) ? +x.toFixed(d) : null);

// Least-squares line through points [[x, y], ...]: {slope, intercept}.
export function linearFit(points) {
  const n = points.length;
  if (n < 2) return { slope: NaN, intercept: NaN };
  const mx = points.reduce((a, p) => a + p[0], 0) / n;
  const my = points.reduce((a, p) => a + p[1], 0) / n;
  let sxy = 0, sxx = 0;
  for (const [x, y] of points) { sxy += (x - mx) * (y - my); sxx += (x - mx) ** 2; }
  const slope = sxy / sxx;
  return { slope, intercept: my - slope * mx };
}

// A text table, columns right-aligned.
export function textTable(rows) {
  const w = rows[0].map((_, j) => Math.max(...rows.map((r) => String(r[j]).length)));
  return rows.map((r) => r.map((c, j) => String(c).padStart(w[j])).join('  ')).join('\n');
}
