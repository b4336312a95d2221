// classroom_bench's view of the machine: the server's CPU time and memory from /proc, its
// /metrics counters, /api/health sampled once a second, and the CPU of this process's other
// children (the Chromium dashboards), which share the cores with the server.
import { readdirSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { api, cpuSeconds, procMem, round, sleep, statFields } from './bench_lib.mjs';
import { pct } from './classroom_report.mjs';

// utime + stime of every living descendant of `root` but `skip` (the server), in seconds.
export function descendantsCpuSeconds(root, skip) {
  const parent = new Map();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try { parent.set(Number(d), Number(statFields(d)[1])); } catch { /* gone */ }
  }
  let total = 0;
  for (const pid of parent.keys()) {
    if (pid === skip) continue;
    let p = parent.get(pid), hops = 0;
    while (p && p !== root && p !== skip && hops++ < 64) p = parent.get(p);
    if (p !== root) continue;
    try { total += cpuSeconds(pid); } catch { /* gone */ }
  }
  return total;
}

// The Prometheus counters the bench reports (null when the server has no such metric).
export async function metricsSnapshot(base) {
  const text = (await api(base, 'GET', '/metrics')).text;
  const one = (name) => {
    const m = new RegExp(`^${name} (\\S+)$`, 'm').exec(text);
    return m ? Number(m[1]) : null;
  };
  const code = (c) => {
    const m = new RegExp(`^octosim_http_requests_total\\{code="${c}"\\} (\\S+)$`, 'm').exec(text);
    return m ? Number(m[1]) : 0;
  };
  return {
    dropped: one('octosim_websocket_dropped_frames_total'),
    sent: one('octosim_websocket_messages_sent_total'),
    wsTotal: one('octosim_websocket_connections_total'),
    http429: code(429),
    http503: code(503),
  };
}

// Samples the server once a second until stop(): the CPU it used in each second, /api/health's
// numeric fields (their maxima: queue depth, active runs, and whatever budget a newer server
// reports) and how long /api/health took to answer.
export function startSampler(server) {
  const cores = availableParallelism();
  const samples = { cpu1s: [], healthMs: [], healthMax: {} };
  let running = true;
  const loop = (async () => {
    let prevCpu = cpuSeconds(server.pid), prevT = performance.now();
    while (running) {
      await sleep(1000);
      try {
        const c = cpuSeconds(server.pid), t = performance.now();
        samples.cpu1s.push((c - prevCpu) / ((t - prevT) / 1000) / cores);
        prevCpu = c; prevT = t;
        const h = (await api(server.base, 'GET', '/api/health')).json ?? {};
        samples.healthMs.push(performance.now() - t);
        for (const [k, v] of Object.entries(flatten(h))) {
          if (typeof v === 'number') samples.healthMax[k] = Math.max(samples.healthMax[k] ?? -Infinity, v);
        }
      } catch { /* the server is stopping */ }
    }
  })();
  return { cores, samples, stop: async () => { running = false; await loop; } };
}

function flatten(o, prefix = '') {
  const out = {};
  for (const [k, v] of Object.entries(o)) {
    if (v && typeof v === 'object' && !Array.isArray(v)) Object.assign(out, flatten(v, `${prefix}${k}.`));
    else out[prefix + k] = v;
  }
  return out;
}

// The server's figures over the students' phase, from what measure() took at its start and end.
export function serverFigures(server, sampler, before, after, wallS) {
  const cores = sampler.cores;
  const cpu = after.cpu - before.cpu;
  const diff = (k) => (after.metrics[k] === null || before.metrics[k] === null ? null : after.metrics[k] - before.metrics[k]);
  return {
    cores,
    figures: {
      cpu_s: round(cpu, 2),
      cpu_percent_per_core: round((100 * cpu) / (wallS * cores), 1),
      cpu_peak_1s_percent_per_core: sampler.samples.cpu1s.length ? round(100 * Math.max(...sampler.samples.cpu1s), 1) : null,
      peak_rss_mb: round(procMem(server.pid).hwm, 1),
      rss_mb_at_end: round(procMem(server.pid).rss, 1),
      dropped_frames: diff('dropped'),
      ws_messages_sent: diff('sent'),
      ws_connections: diff('wsTotal'),
      http_429: diff('http429'),
      http_503: diff('http503'),
      health_latency_ms_p99: round(pct(sampler.samples.healthMs, 0.99), 1),
      health_max: sampler.samples.healthMax,
    },
  };
}

export async function measure(server) {
  return { cpu: cpuSeconds(server.pid), metrics: await metricsSnapshot(server.base), t: performance.now() };
}
