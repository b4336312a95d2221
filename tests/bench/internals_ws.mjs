// The cost of one viewer asking for controller internals (issue 14), measured on a server:
// the paper run (120 s) flown with one WebSocket viewer that asks for x's internals
// (?internals=x, at most 10 Hz of wall-clock time) and with one that does not, interleaved, at
// pace 0 (flat out) and at pace 20 (6 s of wall clock, about 60 internals messages). Reports the
// runs' cpu_time_s and wall_time_s (the engine's own measure of the threads that flew them) and
// the whole server process's CPU time over each run (/proc, 10 ms ticks).
//   node tests/bench/internals_ws.mjs <octosim binary> <source tree> [rounds]
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { api, startServer } from './bench_lib.mjs';

const [bin, root, roundsArg] = process.argv.slice(2);
const rounds = Number(roundsArg || 5);
const require = createRequire(path.resolve(root, 'package.json'));
const WebSocket = require('ws');
const server = await startServer(bin, root, ['--run-rate', '0']);
const wsBase = server.base.replace('http', 'ws');

// The server process's CPU seconds (user + system), from /proc.
const ticks = 100;  // USER_HZ
function processCpu() {
  const f = readFileSync(`/proc/${server.proc.pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return (Number(f[11]) + Number(f[12])) / ticks;
}

async function fly(pace, internals) {
  const cpu0 = processCpu();
  // Created paced so the viewer is there from the start; then set to its pace.
  const created = await api(server.base, 'POST', '/api/runs', { scenario: 'paper', pace: 0.01 });
  const id = created.json.id;
  let got = 0;
  await new Promise((resolve, reject) => {
    const ws = new WebSocket(`${wsBase}/api/runs/${id}/stream${internals ? '?internals=x' : ''}`);
    ws.on('error', reject);
    ws.on('message', (data) => {
      const m = JSON.parse(data.toString());
      if (m.type === 'hello') ws.send(JSON.stringify({ type: 'command', id: 'p', command: 'pace', value: pace }));
      if (m.type === 'internals') got++;
      if (m.type === 'end') { ws.close(); resolve(); }
    });
  });
  let run;
  for (;;) {
    run = (await api(server.base, 'GET', `/api/runs/${id}`)).json;
    if (run.status === 'completed') break;
    await new Promise((r) => setTimeout(r, 50));
  }
  return { cpu: run.metrics.cpu_time_s, wall: run.metrics.wall_time_s, got, proc: processCpu() - cpu0 };
}

const median = (a) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };
for (const pace of [0, 20]) {
  const res = { off: [], on: [] };
  for (let i = 0; i < rounds; i++) {
    res.off.push(await fly(pace, false));
    res.on.push(await fly(pace, true));
  }
  for (const k of ['off', 'on']) {
    const r = res[k];
    console.log(`pace ${pace}, internals ${k}: cpu_time_s median ${median(r.map((x) => x.cpu)).toFixed(4)} ` +
      `(min ${Math.min(...r.map((x) => x.cpu)).toFixed(4)}), compute wall median ${median(r.map((x) => x.wall)).toFixed(4)}, ` +
      `internals messages median ${median(r.map((x) => x.got))}, server process CPU median ${median(r.map((x) => x.proc)).toFixed(2)} s`);
  }
}
await server.stop();
