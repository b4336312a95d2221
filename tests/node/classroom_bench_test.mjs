// classroom_bench.mjs's smoke test: a class of 5 students (3 s runs, 1 pace-0 run, a 4-flight
// sweep, no Chromium) on the bench's own server. Checks counts, never times (the figures are the
// bench's, on whatever machine runs it): every student's run created and completed, its stream
// opened, framed and ended, both commands acknowledged, the background posted and flown.
//   node classroom_bench_test.mjs <octosim binary> <source tree>
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { check, failed, finish } from './check.mjs';

const [octosim, root] = process.argv.slice(2);
if (!octosim || !root) {
  console.error('usage: node classroom_bench_test.mjs <octosim binary> <source tree>');
  process.exit(2);
}
const dir = mkdtempSync(path.join(tmpdir(), 'octosim-classroom-'));
const out = path.join(dir, 'bench.json');
const n = 5;
try {
  const { code, stdout, stderr } = await new Promise((resolve) => {
    execFile(process.execPath, [path.join(root, 'tests/bench/classroom_bench.mjs'), octosim, root, '--students', String(n),
      '--duration', '3', '--pace0', '1', '--sweep', '4', '--chromium', '0', '--json', out],
    { timeout: 240000, maxBuffer: 64 << 20 }, (err, so, se) => resolve({ code: err ? (err.code ?? 1) : 0, stdout: so, stderr: se }));
  });
  check('the bench exits 0', code === 0, `(exit ${code}): ${stderr.slice(-2000)}`);
  check('it prints a verdict', /^verdict: /m.test(stdout), stdout.slice(-500));
  const sum = JSON.parse(readFileSync(out, 'utf8'));
  const s = sum.students;
  const eq = (what, got, want) => check(what, got === want, `: got ${JSON.stringify(got)}, want ${JSON.stringify(want)}`);
  eq('students', s.n, n);
  eq('runs created', s.created, n);
  eq('no POST refused', s.post_429 + s.post_503, 0);
  eq('runs started', s.started, n);
  check('every run completed', s.statuses.completed === n, JSON.stringify(s.statuses));
  eq('streams opened', s.ws_opened, n);
  eq('streams refused', s.ws_refused, 0);
  eq('streams ended', s.streams_ended, n);
  eq('viewers that got no frame', s.viewers_without_frames, 0);
  check('frame gaps measured', s.frame_gap_ms.n >= n && s.frame_gap_ms.n === s.frames - n, JSON.stringify(s.frame_gap_ms));
  eq('commands sent (a gust and a fault each)', s.commands_sent, 2 * n);
  eq('commands acknowledged', s.acks, 2 * n);
  eq('ack latencies measured', s.ack_latency_ms.n, 2 * n);
  eq('command errors', s.command_errors, 0);
  eq('start latencies measured', s.start_latency_s.n, n);
  check('every start latency is a time', typeof s.start_latency_s.max === 'number' && s.start_latency_s.max >= 0, JSON.stringify(s.start_latency_s));
  eq('pace-0 runs created', sum.background.pace0.created, 1);
  eq('pace-0 runs completed', sum.background.pace0.completed, 1);
  eq('sweep flights', sum.background.sweep.flights_total, 4);
  check('server CPU and peak RSS measured', sum.server.cpu_s > 0 && sum.server.peak_rss_mb > 0, JSON.stringify(sum.server));
  check('the dropped-frames counter read', Number.isInteger(sum.server.dropped_frames), JSON.stringify(sum.server.dropped_frames));
  check('the clients\' CPU measured', sum.clients.node_cpu_s > 0, JSON.stringify(sum.clients));
} catch (e) {
  failed(e);
} finally {
  rmSync(dir, { recursive: true, force: true });
}
finish('classroom_bench_test');
