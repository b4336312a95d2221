// Load figures for the server (not a test: prints numbers, asserts nothing on time).
//   node tests/bench/ws_fanout.mjs build/octosim [viewers=100]
// 1. steps per CPU-second of a pace-0 `paper` run alone, then while 100 viewers watch a paced run
//    at 30 Hz; 2. the server's CPU time per delivered frame; 3. its resident memory with 8 runs
//    and 100 viewers. The load generator (this process) shares the machine's cores.
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import WebSocket from 'ws';
import { startOctosim } from '../node/octosim_server.mjs';
import { cpuSeconds } from './bench_lib.mjs';

const bin = process.argv[2] ?? 'build/octosim';
const viewers = Number(process.argv[3] ?? 100);
const dir = mkdtempSync(join(tmpdir(), 'octosim-load-'));
const { proc: server, port, base } = await startOctosim(bin, ['--db', join(dir, 'load.db'), '--workers', '2', '--run-rate', '0', '--max-ws-clients', '1000']);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function post(config) {
  const r = await fetch(`${base}/api/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(config) });
  if (r.status !== 201) throw new Error(`POST ${r.status}: ${await r.text()}`);
  return (await r.json()).id;
}
async function finished(id) {
  for (;;) {
    const run = await (await fetch(`${base}/api/runs/${id}`)).json();
    if (!['queued', 'running'].includes(run.status)) return run;
    await sleep(50);
  }
}
function rssMb(pid) {
  return Number(/VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'))[1]) / 1024;
}
async function stepsPerCpuSecond() {
  const run = await finished(await post({ scenario: 'paper' }));
  return run.metrics.steps / run.metrics.cpu_time_s;
}

try {
  const alone = await stepsPerCpuSecond();
  const watched = await post({ scenario: 'paper', pace: 1, duration: 120, stream_hz: 30 });
  let frames = 0;
  const sockets = [];
  for (let i = 0; i < viewers; i++) {
    const ws = new WebSocket(`ws://127.0.0.1:${port}/api/runs/${watched}/stream`);
    ws.on('message', (m) => { if (m.toString().startsWith('{"progress"') || m.includes('"frame"')) frames++; });
    sockets.push(ws);
  }
  await sleep(2000);
  const cpu0 = cpuSeconds(server.pid), f0 = frames;
  const withViewers = await stepsPerCpuSecond();
  await sleep(Math.max(0, 5000));
  const cpuPerFrame = (cpuSeconds(server.pid) - cpu0) / Math.max(1, frames - f0);
  const framesInWindow = frames - f0;
  const extra = [];
  for (let i = 0; i < 7; i++) extra.push(await post({ scenario: 'paper', pace: 1, duration: 120, stream_hz: 30 }));
  await sleep(3000);
  const rss = rssMb(server.pid);
  console.log(JSON.stringify({
    viewers,
    steps_per_cpu_s_alone: Math.round(alone),
    steps_per_cpu_s_with_viewers: Math.round(withViewers),
    slowdown_percent: +(100 * (1 - withViewers / alone)).toFixed(1),
    frames_delivered_in_window: framesInWindow,
    server_cpu_ms_per_delivered_frame: +(1000 * cpuPerFrame).toFixed(4),
    rss_mb_8_runs_and_viewers: +rss.toFixed(1),
  }, null, 2));
  for (const ws of sockets) ws.terminate();
} finally {
  server.kill('SIGTERM');
  await sleep(500);
  rmSync(dir, { recursive: true, force: true });
}
