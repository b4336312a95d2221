// What Foxglove viewers cost a run (not a test: prints numbers, asserts nothing on time).
//   node tests/bench/foxglove_fanout.mjs build/octosim [viewers=20] [pace=2] [duration=40] [rounds=3]
// The same paced `paper` run flown in turns on one server, alone and watched by `viewers`
// Foxglove clients (npm @foxglove/ws-protocol) on /api/runs/{id}/foxglove, each subscribed to
// every topic: the run's steps per CPU-second of the threads that flew it (its metrics'
// cpu_time_s), the server's whole CPU time per simulated second, and the messages delivered.
// The viewers run in this process and share the machine's cores.
import { createRequire } from 'node:module';
import { resolve } from 'node:path';
import { cpuSeconds, postRun, startServer, waitFinished } from './bench_lib.mjs';

const require = createRequire(resolve('package.json'));
const WebSocket = require('ws');
const { FoxgloveClient } = require('@foxglove/ws-protocol');

const bin = process.argv[2] ?? 'build/octosim';
const viewers = Number(process.argv[3] ?? 20);
const pace = Number(process.argv[4] ?? 2);
const duration = Number(process.argv[5] ?? 40);
const rounds = Number(process.argv[6] ?? 3);
const server = await startServer(bin, resolve('.'), ['--run-rate', '0']);
const { base } = server;

const config = { scenario: 'paper', pace, duration, stream_hz: 30 };

async function fly(n) {
  const { id } = await postRun(base, { ...config, name: `watched by ${n}` });
  let messages = 0;
  const clients = [];
  for (let i = 0; i < n; i++) {
    const ws = new WebSocket(`${base.replace('http', 'ws')}/api/runs/${id}/foxglove`, ['foxglove.sdk.v1']);
    const c = new FoxgloveClient({ ws });
    c.on('advertise', (channels) => { for (const ch of channels) c.subscribe(ch.id); });
    c.on('message', () => { messages++; });
    c.on('error', () => {});
    clients.push(ws);
  }
  const cpu0 = cpuSeconds(server.pid);
  const run = await waitFinished(base, id, 600000);
  const serverCpu = cpuSeconds(server.pid) - cpu0;
  for (const ws of clients) ws.terminate();
  return { run, messages, serverCpu };
}

try {
  const rate = (r) => r.run.metrics.steps / r.run.metrics.cpu_time_s;
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const perRound = [];
  for (let k = 0; k < rounds; k++) {
    // Alternate which goes first, so a drift in the machine's load falls on both.
    let a, w;
    if (k % 2 === 0) { a = await fly(0); w = await fly(viewers); } else { w = await fly(viewers); a = await fly(0); }
    perRound.push({
      alone: Math.round(rate(a)), watched: Math.round(rate(w)),
      cost_percent: +(100 * (1 - rate(w) / rate(a))).toFixed(1),
      server_cpu_s_per_sim_s: [+(a.serverCpu / duration).toFixed(4), +(w.serverCpu / duration).toFixed(4)],
      messages_per_viewer_per_sim_s: +(w.messages / Math.max(1, viewers) / duration).toFixed(1),
    });
  }
  console.log(JSON.stringify({
    viewers, pace, duration_s: duration, rounds: perRound,
    run_steps_per_cpu_s: 'the run\'s steps per CPU-second of the threads that flew it (metrics.cpu_time_s)',
    median_cost_percent: median(perRound.map((r) => r.cost_percent)),
  }, null, 2));
} finally {
  await server.stop();
}
