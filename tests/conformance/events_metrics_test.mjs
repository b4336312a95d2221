// Conformance (issue 21): a run's events and metrics are the same in every form. Each flight of
// scenarios.mjs (and a run that diverges) is flown on a server, followed live from its first row
// by a stream viewer and a Foxglove viewer, and flown again by `octosim run`; then:
//   - events (kind, text, time) against GET /api/runs/{id}'s: the stream's event messages, the
//     CLI's JSON, /events of the server's MCAP file (whole, and from/to: only the events in the
//     window), of the CLI's file and of the live feed (times as round(t · 1e9) ns after the
//     run's start; the foxglove.Log messages themselves, level included, against the server's file);
//   - metrics against GET /api/runs/{id}'s, every leaf bit for bit but the timing figures: the
//     CLI's JSON and --metrics file, the stream's end, /metrics of each MCAP file and of the live
//     feed (once, last, stamped with the last row's time), and a one-case sweep of the same
//     config, from `octosim sweep run` + `sweep report --json` and from POST /api/sweeps;
//   - the status and the error of a diverged run in each form; the timing figures' names are
//     the same everywhere, and on a paced run wall_time_s is the wall-clock time.
//   node events_metrics_test.mjs <octosim binary> <source tree>
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { Tally, isTimingKey, setup, sleep } from './harness.mjs';
import { Server, downloads, flyOnCli, flyOnServer, octosim, readMcap, tNs } from './forms.mjs';
import { compareEvents, compareMetrics, compareTopics, jsonEvents, logEvents, metricAt, metricPaths } from './compare.mjs';
import { checkMetricsMessage, compareServerEventsMetrics, serverForms } from './checks.mjs';
import { SCENARIOS } from './scenarios.mjs';

const ctx = setup('events_metrics_test');
const tally = new Tally('conformance.events_metrics_test');

// A run that diverges: two rotors of one arm lost at 2 s, the allocator not told; the tilt passes
// 80° at about 3.2 s.
const DIVERGED = {
  name: 'diverged (two rotors lost)',
  config: { scenario: 'rotor_failure', duration: 6, pace: 4, record_every: 20, stream_hz: 240,
    faults: [3, 4].map((rotor) => ({ t: 2, rotor, effectiveness: 0, known_to_allocator: false })) },
  slice: { from: 1, to: 3 }, events: ['fault'], diverges: true,
};

/** A one-case sweep of `config`: the spec's metrics are every path the flight's metrics have but timing. */
function sweepSpec(config, ref) {
  const paths = metricPaths(ref).filter((p) => !isTimingKey(p.split('/').pop()) && !/^(estimation|fdi)\//.test(p));
  return {
    name: 'conformance one case', base: config, controllers: [config.controller?.type ?? 'it2_adaptive'],
    grid: { '/seed': [config.seed ?? 1] }, metrics: paths, success: {}, telemetry: 'none',
  };
}

function compareSweepMetrics(form, got, ref, paths) {
  for (const p of paths) tally.value(form, 'the case\'s metrics', p, got?.[p] === undefined ? metricAt(got, p) : got[p], metricAt(ref, p), p);
}

async function sweeps(server, sc, config, ref, status) {
  const spec = sweepSpec(config, ref);
  const dir = path.join(ctx.dir, `sweep-${sc.name.replace(/\W+/g, '_')}`);
  const file = `${dir}.json`;
  writeFileSync(file, JSON.stringify(spec));
  const run = octosim(ctx, ['sweep', 'run', file, '--out', dir, '--workers', '1']);
  tally.check('sweep (CLI)', 'octosim sweep run of one case exits 0', run.status === 0, `exit ${run.status}: ${run.stderr.trim()}`);
  const rep = octosim(ctx, ['sweep', 'report', dir, '--json']);
  let report = null;
  try { report = JSON.parse(rep.stdout); } catch { /* checked below */ }
  const cases = report?.cases ?? [];
  if (tally.check('sweep (CLI)', 'the report has one case', cases.length === 1, `${cases.length} cases; ${rep.stderr.trim()}`)) {
    tally.value('sweep (CLI)', 'the case', 'status', cases[0].status, status, 'status');
    compareSweepMetrics('sweep (CLI)', cases[0].metrics, ref, spec.metrics);
  }
  const posted = await server.api('POST', '/api/sweeps', spec);
  if (!tally.check('sweep (REST)', 'POST /api/sweeps accepts the spec', posted.status === 202, `${posted.status} ${posted.text.slice(0, 200)}`)) return;
  const id = posted.json.id;
  for (let i = 0; i < 600; i++) {
    const s = await server.api('GET', `/api/sweeps/${id}?aggregates=false`);
    if (['completed', 'failed', 'cancelled'].includes(s.json?.status)) break;
    await sleep(50);
  }
  const got = await server.api('GET', `/api/sweeps/${id}/cases`);
  const rows = got.json?.cases ?? got.json?.flights ?? [];
  if (tally.check('sweep (REST)', 'the sweep has one flight', rows.length === 1, got.text.slice(0, 200))) {
    tally.value('sweep (REST)', 'the case', 'status', rows[0].status, status, 'status');
    compareSweepMetrics('sweep (REST)', rows[0].metrics, ref, spec.metrics);
  }
}

async function flight(server, sc) {
  const f = await flyOnServer(server, sc.config, { foxglove: sc.live !== false });
  const want = sc.diverges ? 'diverged' : 'completed';
  tally.check('server', `the run ${want}`, f.run.status === want, `${f.run.status} ${f.run.error ?? ''}`);
  tally.check('server', 'the run waited in the queue while its viewers attached', f.queuedAtAttach === 'queued', f.queuedAtAttach);
  const d = await downloads(server, f.id, sc.slice);
  const forms = await serverForms(ctx, f, d, sc);
  const ref = compareServerEventsMetrics(tally, f, forms, sc);
  const { file, start } = forms;
  const lastT = forms.ref.rows.at(-1)?.[0] ?? 0;

  const cli = flyOnCli(ctx, sc.config, sc.name.replace(/\W+/g, '_'));
  tally.check('CLI', `octosim run exits ${sc.diverges ? 3 : 0} (README: 3 when the run diverged)`, cli.status === (sc.diverges ? 3 : 0), `exit ${cli.status}: ${cli.stderr.trim()}`);
  const cfile = cli.mcap ? await readMcap(ctx, cli.mcap) : null;
  const cfirst = cfile?.messages.get('/state')?.[0];
  const cliStart = cfirst ? cfirst.logTime - tNs(cfirst.json.t) : 0n;
  compareEvents(tally, 'CLI JSON events', jsonEvents(cli.json?.events ?? []), ref);
  if (cfile) {
    compareEvents(tally, 'MCAP (CLI) /events', logEvents(cfile.messages.get('/events') ?? [], cliStart), ref);
    compareTopics(tally, 'MCAP (CLI) /events', cfile.messages, cliStart, file.messages, start, ['/events']);
  }

  // --- status and error (the CLI's JSON names them as the server does)
  const status = f.run.status;
  tally.value('CLI JSON', 'the run', 'status', cli.json?.status, status, 'status');
  tally.value('CLI JSON', 'the run', 'error', cli.json?.error, f.run.error, 'error');
  if (sc.diverges) {
    tally.check('server', 'a diverged run says why', typeof f.run.error === 'string' && f.run.error.length > 0, JSON.stringify(f.run.error));
    tally.check('CLI', 'stderr says why it diverged', typeof f.run.error === 'string' && cli.stderr.includes(f.run.error), cli.stderr.trim());
  }

  // --- metrics
  const metrics = f.run.metrics;
  if (!metrics) return;
  const cliRun = { name: f.run.config.name, scenario: f.run.config.scenario, controller: f.run.config.controller.type, status };
  compareMetrics(tally, 'CLI JSON metrics', cli.json?.metrics, metrics);
  compareMetrics(tally, 'CLI --metrics file', cli.metricsFile?.metrics, metrics);
  if (cfile) compareMetrics(tally, 'MCAP (CLI) /metrics', checkMetricsMessage(tally, 'MCAP (CLI) /metrics', cfile.messages.get('/metrics'), cfile.fileOrder, lastT, cliStart, cliRun), metrics);

  // The timing figures are left out of the values, but each form names the same ones.
  const timingNames = (m) => JSON.stringify(metricPaths(m ?? {}).filter((p) => isTimingKey(p.split('/').pop())).sort());
  const named = [['CLI JSON metrics', cli.json?.metrics], ['MCAP (REST) /metrics', file.messages.get('/metrics')?.[0]?.json.metrics],
    ['stream end metrics', f.stream.end?.metrics]];
  if (sc.live !== false) named.push(['Foxglove live /metrics', forms.live.messages.get('/metrics')?.[0]?.json.metrics]);
  for (const [form, m] of named)
    tally.check(form, 'the timing figures have the same names as in GET /api/runs/{id}', timingNames(m) === timingNames(metrics), `${timingNames(m)} vs ${timingNames(metrics)}`);
  if (sc.paced) {
    // pace 1: the flight takes its duration in wall-clock time, and wall_time_s says so (finding 5).
    const wall = f.run.timings.wall_s;
    tally.check('REST metrics', 'a paced run: wall_time_s is the wall-clock time (timings.wall_s)',
      Math.abs(metrics.wall_time_s - wall) <= Math.max(0.25, 0.05 * wall), `wall_time_s ${metrics.wall_time_s} s, timings.wall_s ${wall} s`);
    tally.check('REST metrics', 'a paced run: realtime_factor is simulated ÷ wall-clock time (the pace)',
      Math.abs(metrics.realtime_factor - sc.config.duration / wall) <= 0.1 * sc.config.duration / wall, `realtime_factor ${metrics.realtime_factor}, duration / wall ${sc.config.duration / wall}`);
  }
  if (!sc.diverges) await sweeps(server, sc, sc.config, metrics, status);
}

let server;
try {
  server = await Server.start(ctx);
  for (const sc of [...SCENARIOS, DIVERGED]) {
    tally.scope = sc.name;
    try {
      await flight(server, sc);
    } catch (e) {
      tally.crash('harness', e);
    }
  }
} catch (e) {
  tally.crash('harness', e);
} finally {
  tally.scope = '';
  if (server) await server.stop();
  ctx.cleanup();
}
tally.finish();
