// classroom_bench's figures: percentiles, the summary of what the students, the background work
// and the server saw, the text table and the verdict against issue 22's targets.
import { round, textTable } from './bench_lib.mjs';

// The targets, in one place: the verdict and the table's last column read them.
export const kTargets = {
  start_p99_s: 1,
  queued: 0,
  gap_p99_ms: 150,
  gap_max_ms: 250,
  dropped: 0,
  ack_p99_ms: 100,
};

// Nearest-rank percentile of numbers (Infinity allowed: a run that never started); null if none.
export function pct(xs, p) {
  if (!xs.length) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil(p * s.length) - 1))];
}

function dist(xs, digits = 1) {
  const f = (x) => (x === null ? null : x === Infinity ? 'never' : round(x, digits));
  return { n: xs.length, p50: f(pct(xs, 0.5)), p99: f(pct(xs, 0.99)), max: f(pct(xs, 1)) };
}

// One object of figures from the students' records (see classroom_clients.mjs) and the rest.
export function summarise({ opt, mode, students, background, server, clients, browsers, wallS, loadStart, loadEnd }) {
  const created = students.filter((s) => s.id);
  const started = created.filter((s) => Number.isFinite(s.startLatencyS));
  // Start latency from the student's first POST; a created run that never started within the
  // bench's wall limit counts as never (it is the worst figure, not a missing one).
  const startLat = created.map((s) => (Number.isFinite(s.startLatencyS) ? s.startLatencyS : Infinity));
  const watched = created.filter((s) => s.wsOpened);
  const gapsAll = watched.flatMap((s) => s.gaps);
  const perViewerP99 = watched.filter((s) => s.gaps.length).map((s) => pct(s.gaps, 0.99));
  const acks = students.flatMap((s) => s.acks);
  const sent = students.reduce((a, s) => a + s.commandsSent, 0);
  const count = (f) => students.filter(f).length;
  const statuses = {};
  for (const s of created) statuses[s.finalStatus ?? 'unknown'] = (statuses[s.finalStatus ?? 'unknown'] ?? 0) + 1;
  const refusedWs = students.filter((s) => s.wsRefused);
  const wsRefusals = {};
  for (const s of refusedWs) {
    const ra = s.wsRefused.retryAfter === null ? 'no Retry-After' : `Retry-After ${s.wsRefused.retryAfter} s`;
    const k = `${s.wsRefused.status} (${ra}) ${s.wsRefused.detail}`;
    wsRefusals[k] = (wsRefusals[k] ?? 0) + 1;
  }
  return {
    bench: 'classroom_bench',
    mode,
    options: { students: opt.students, duration_s: opt.duration, pace0: opt.pace0, sweep_flights: opt.sweep,
      chromium: opt.chromium, stream_hz: opt.streamHz, max_wall_s: opt.maxWall, seed: opt.seed, server_args: opt.serverArgs },
    machine: { cores: server.cores, load_avg_1min_at_start: loadStart, load_avg_1min_at_end: loadEnd },
    wall_s: round(wallS),
    students: {
      n: students.length,
      created: created.length,
      never_created: students.length - created.length,
      post_429: students.reduce((a, s) => a + s.r429, 0),
      post_503: students.reduce((a, s) => a + s.r503, 0),
      students_who_met_429_or_503: count((s) => s.r429 + s.r503 > 0),
      post_errors: students.filter((s) => s.postError).map((s) => s.postError).slice(0, 5),
      started: started.length,
      not_started_within_wall: created.length - started.length,
      hello_said_queued: count((s) => s.helloStatus === 'queued'),
      waited_for_a_slot: count((s) => s.waitedForSlot),
      start_latency_s: dist(startLat, 3),
      start_latency_started_s: dist(started.map((x) => x.startLatencyS), 3),
      statuses,
      ws_opened: watched.length,
      ws_refused: refusedWs.length,
      ws_refusals: wsRefusals,
      ws_refused_runs_completed: refusedWs.filter((s) => s.finalStatus === 'completed').length,
      streams_ended: count((s) => s.endStatus),
      frames: watched.reduce((a, s) => a + s.frames, 0),
      viewers_without_frames: watched.filter((s) => s.frames === 0).length,
      frame_gap_ms: dist(gapsAll, 1),
      worst_viewer_gap_p99_ms: perViewerP99.length ? round(Math.max(...perViewerP99), 1) : null,
      viewers_over_gap_p99_target: perViewerP99.filter((x) => x > kTargets.gap_p99_ms).length,
      commands_sent: sent,
      acks: acks.length,
      command_errors: students.reduce((a, s) => a + s.commandErrors.length, 0),
      command_error_samples: [...new Set(students.flatMap((s) => s.commandErrors))].slice(0, 3),
      ack_latency_ms: dist(acks, 1),
    },
    background,
    server: server.figures,
    clients,
    browsers,
  };
}

const show = (x) => (x === null || x === undefined ? '-' : String(x));

// The verdict: each target with its figure and whether it is met (null: not measured).
export function verdict(sum) {
  const s = sum.students;
  const rows = [
    ['start latency p99', `${show(s.start_latency_s.p99)} s`, `<= ${kTargets.start_p99_s} s`,
      s.start_latency_s.p99 !== null && s.start_latency_s.p99 !== 'never' && s.start_latency_s.p99 <= kTargets.start_p99_s
        && s.never_created === 0],
    ['runs that waited for a slot', s.waited_for_a_slot, `${kTargets.queued}`, s.waited_for_a_slot <= kTargets.queued],
    ['frame gap p99 (worst viewer)', `${show(s.worst_viewer_gap_p99_ms)} ms`, `<= ${kTargets.gap_p99_ms} ms`,
      s.worst_viewer_gap_p99_ms === null ? null : s.worst_viewer_gap_p99_ms <= kTargets.gap_p99_ms],
    ['frame gap max', `${show(s.frame_gap_ms.max)} ms`, `<= ${kTargets.gap_max_ms} ms`,
      s.frame_gap_ms.max === null ? null : s.frame_gap_ms.max <= kTargets.gap_max_ms],
    ['frames dropped (server counter)', show(sum.server.dropped_frames), `${kTargets.dropped}`,
      sum.server.dropped_frames === null ? null : sum.server.dropped_frames <= kTargets.dropped],
    ['command ack p99', `${show(s.ack_latency_ms.p99)} ms`, `<= ${kTargets.ack_p99_ms} ms`,
      s.ack_latency_ms.p99 === null ? null : s.ack_latency_ms.p99 <= kTargets.ack_p99_ms && s.acks === s.commands_sent],
  ];
  const met = rows.every((r) => r[3] === true);
  return { rows, met };
}

// The text printed after the JSON: what was measured, then the verdict.
export function textReport(sum) {
  const s = sum.students, sv = sum.server, b = sum.background, c = sum.clients;
  const lines = [];
  lines.push(`classroom_bench: ${s.n} students (${sum.mode} mode), runs of ${sum.options.duration_s} s at pace 1, ` +
    `${sum.options.stream_hz} Hz; background ${sum.options.pace0} pace-0 runs and a ${sum.options.sweep_flights}-flight sweep; ` +
    `${sum.machine.cores} cores, load ${show(sum.machine.load_avg_1min_at_start)} -> ${show(sum.machine.load_avg_1min_at_end)}; ` +
    `${sum.wall_s} s wall (the class) + ${show(sum.setup_s)} s setup`);
  lines.push(textTable([
    ['', 'n', 'p50', 'p99', 'max'],
    ['start latency s (POST -> running)', s.start_latency_s.n, show(s.start_latency_s.p50), show(s.start_latency_s.p99), show(s.start_latency_s.max)],
    ['  of the runs that started', s.start_latency_started_s.n, show(s.start_latency_started_s.p50), show(s.start_latency_started_s.p99), show(s.start_latency_started_s.max)],
    ['frame gap ms (all viewers)', s.frame_gap_ms.n, show(s.frame_gap_ms.p50), show(s.frame_gap_ms.p99), show(s.frame_gap_ms.max)],
    ['command ack ms', s.ack_latency_ms.n, show(s.ack_latency_ms.p50), show(s.ack_latency_ms.p99), show(s.ack_latency_ms.max)],
  ]));
  lines.push(textTable([
    ['students', 'count'],
    ['runs created / never created', `${s.created} / ${s.never_created}`],
    ['POST answers 429 / 503 (students who met one)', `${s.post_429} / ${s.post_503} (${s.students_who_met_429_or_503})`],
    ['started / not started within the wall limit', `${s.started} / ${s.not_started_within_wall}`],
    ['hello said queued / waited > 250 ms for a slot', `${s.hello_said_queued} / ${s.waited_for_a_slot}`],
    ['final statuses', Object.entries(s.statuses).map(([k, v]) => `${k} ${v}`).join(', ') || '-'],
    ['streams opened / refused / ended', `${s.ws_opened} / ${s.ws_refused} / ${s.streams_ended}`],
    ['refusals', Object.entries(s.ws_refusals).map(([k, v]) => `${v} x ${k}`).join('; ') || '-'],
    ['refused viewers whose run completed', s.ws_refused ? `${s.ws_refused_runs_completed} of ${s.ws_refused}` : '-'],
    ['worst viewer gap p99 ms / viewers over 150 ms', `${show(s.worst_viewer_gap_p99_ms)} / ${s.viewers_over_gap_p99_target}`],
    ['commands sent / acked / errors', `${s.commands_sent} / ${s.acks} / ${s.command_errors}`],
  ]));
  lines.push(textTable([
    ['server and clients', 'value'],
    ['server CPU % per core (utime+stime / wall x cores)', show(sv.cpu_percent_per_core)],
    ['server CPU s, busiest 1 s window % per core', `${show(sv.cpu_s)}, ${show(sv.cpu_peak_1s_percent_per_core)}`],
    ['server peak RSS MB (VmHWM)', show(sv.peak_rss_mb)],
    ['frames dropped (server counter) / ws messages sent', `${show(sv.dropped_frames)} / ${show(sv.ws_messages_sent)}`],
    ['server 429 / 503 answers (all endpoints)', `${show(sv.http_429)} / ${show(sv.http_503)}`],
    ['health max queue depth / active runs / p99 health ms', `${show(sv.health_max.queue_depth)} / ${show(sv.health_max.active_runs)} / ${show(sv.health_latency_ms_p99)}`],
    ['bench process CPU % per core (Node clients)', show(c.node_cpu_percent_per_core)],
    ['Chromium processes CPU % per core', show(c.chromium_cpu_percent_per_core)],
    ['pace-0 runs completed / posted / 429+503', `${b.pace0.completed} / ${b.pace0.created} / ${b.pace0.refused}`],
    ['sweep flights done during the bench / total', `${show(b.sweep.flights_done)} / ${show(b.sweep.flights_total)}`],
  ]));
  if (sum.browsers.length) {
    lines.push(textTable([
      ['dashboard', 'view3d shows own run', 'at t s', 'rAF fps', 'stream frames/s', 'gap p99 ms', 'start s'],
      ...sum.browsers.map((x, i) => [i + 1, x.error ? `no run (${x.error})` : x.shows_own_run ? 'yes' : `no (${show(x.view_run)})`, show(x.view_t_s), show(x.raf_fps),
        show(x.stream_frames_per_s), show(x.stream_gap_ms_p99), show(x.start_latency_s)]),
    ]));
  }
  const v = verdict(sum);
  lines.push(textTable([
    ['target', 'measured', 'wanted', 'met'],
    ...v.rows.map((r) => [r[0], r[1], r[2], r[3] === null ? 'n/a' : r[3] ? 'yes' : 'NO']),
  ]));
  lines.push(`verdict: ${v.met ? 'every target met' : 'targets NOT met'}`);
  return { text: lines.join('\n\n'), met: v.met };
}
