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
import { downloads, flyOnCli, flyOnServer, octosim, readMcap, tNs, withServer } from './forms.mjs';
import { compareEvents, compareMetrics, compareTopics, jsonEvents, logEvents, metricAt, metricPaths } from './compare.mjs';
import { checkMetricsMessage, compareServerEventsMetrics, serverForms } from './checks.mjs';
import { SCENARIOS } from './scenarios.mjs';

const ctx = setup('events_metrics_test');
const tally = new Tally('conformance.events_metrics_test');

// A run that diverges: two rotors of one arm lost at 2 s, the allocator not told; the tilt passes
// 80° at about 3.2 s.
const DIVERGED = {
  name: 'diverged (two rotors lost)',
  config: { scenario: 'rotor_failure', duration: 6, pace: 3, record_every: 40, stream_hz: 240,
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

/** A CSV of one row per flight (sweep report --csv, results.csv): each metric column against the reference. */
function compareSweepCsv(form, text, ref, paths) {
  const [head, ...rows] = text.trim().split('\n');
  const cols = head.split(',');
  if (!tally.check(form, 'one row', rows.length === 1, `${rows.length} rows`)) return;
  const cells = rows[0].split(',');
  for (const p of paths) {
    const i = cols.indexOf(p);
    if (!tally.check(form, `a column ${p}`, i >= 0, head)) continue;
    const want = metricAt(ref, p);
    tally.value(form, 'the flight', p, cells[i] === '' ? null : Number(cells[i]), want, p);
  }
}

async function sweeps(server, sc, config, ref, status, runConfig) {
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
  await server.releaseBatch();
  const posted = await server.api('POST', '/api/sweeps', spec);
  if (!tally.check('sweep (REST)', 'POST /api/sweeps accepts the spec', posted.status === 202, `${posted.status} ${posted.text.slice(0, 200)}`)) return;
  const id = posted.json.id;
  for (let i = 0; i < 600; i++) {
    const s = await server.api('GET', `/api/sweeps/${id}?aggregates=false`);
    if (['completed', 'failed', 'cancelled'].includes(s.json?.status)) break;
    await sleep(50);
  }
  compareSweepCsv('sweep (CLI) report --csv', octosim(ctx, ['sweep', 'report', dir, '--csv']).stdout, ref, spec.metrics);
  compareSweepCsv('sweep (REST) results.csv', (await server.api('GET', `/api/sweeps/${id}/results.csv`)).text, ref, spec.metrics);
  const got = await server.api('GET', `/api/sweeps/${id}/cases`);
  const rows = got.json?.cases ?? got.json?.flights ?? [];
  if (tally.check('sweep (REST)', 'the sweep has one flight', rows.length === 1, got.text.slice(0, 200))) {
    tally.value('sweep (REST)', 'the case', 'status', rows[0].status, status, 'status');
    compareSweepMetrics('sweep (REST)', rows[0].metrics, ref, spec.metrics);
  }
  // The flight's run config (the fields it sets; the rest are the preset's) is the run's.
  const one = await server.api('GET', `/api/sweeps/${id}/cases/0/0`);
  const project = (ref, got) => (got && typeof got === 'object' && !Array.isArray(got) && ref && typeof ref === 'object'
    ? Object.fromEntries(Object.keys(got).map((k) => [k, project(ref[k], got[k])])) : ref);
  if (tally.check('sweep (REST)', 'GET …/cases/0/0 answers 200', one.status === 200, one.text.slice(0, 200)))
    tally.deep('sweep (REST) flight config', 'case 0', one.json.config, project(runConfig, one.json.config));
  // A run that has estimation or FDI metrics: a sweep of it can ask for them too.
  const extra = metricPaths(ref).filter((p) => /^(estimation|fdi)\//.test(p));
  if (extra.length) {
    const f2 = `${dir}-extra.json`;
    writeFileSync(f2, JSON.stringify({ ...spec, metrics: extra }));
    const r = octosim(ctx, ['sweep', 'run', f2, '--out', `${dir}-extra`, '--workers', '1']);
    tally.check('sweep (CLI)', `a spec of the run's ${extra.length} estimation and FDI metrics is accepted`, r.status === 0, `exit ${r.status}: ${r.stderr.trim().split('\n')[0]}`);
    if (r.status === 0) {
      const rep2 = JSON.parse(octosim(ctx, ['sweep', 'report', `${dir}-extra`, '--json']).stdout);
      compareSweepMetrics('sweep (CLI)', rep2.cases?.[0]?.metrics, ref, extra);
    }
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

  // The simulated time the run ended at: the stream's end, the CLI's t_end.
  tally.value('stream end', 'the run', 't (the run\'s sim_time)', f.stream.end?.t, f.run.sim_time, 'end t');
  tally.value('CLI JSON', 'the run', 't_end (the run\'s sim_time)', cli.json?.t_end, f.run.sim_time, 'end t');
  // An event's text that quotes its time quotes the event's t (shortest round-trip text).
  for (const e of ref) {
    const m = /at t = ([-\d.e+]+) s/.exec(e.text ?? '');
    if (m) tally.value('REST events', `${e.kind} at t=${e.t}`, 'the t its text quotes', Number(m[1]), e.t, 'time in the text');
  }

  // --- metrics
  const metrics = f.run.metrics;
  if (!metrics) return;
  // GET /api/runs lists it with a subset of its metrics, its status, error and event counts.
  const listed = (await server.api('GET', '/api/runs?limit=50')).json?.runs?.find((r) => r.id === f.id);
  if (tally.check('GET /api/runs (list)', 'the run is listed', !!listed)) {
    tally.value('GET /api/runs (list)', 'the run', 'status', listed.status, status, 'status');
    tally.value('GET /api/runs (list)', 'the run', 'error', listed.error, f.run.error, 'error');
    tally.deep('GET /api/runs (list)', 'event_counts', listed.event_counts, f.run.event_counts);
    const counts = {};
    for (const e of ref) counts[e.kind] = (counts[e.kind] ?? 0) + 1;
    tally.deep('GET /api/runs (list)', 'event_counts against the events', listed.event_counts, counts);
    for (const p of metricPaths(listed.metrics ?? {}))
      if (!isTimingKey(p.split('/').pop())) tally.value('GET /api/runs (list)', 'metrics', p, metricAt(listed.metrics, p), metricAt(metrics, p), p);
  }
  // GET /api/compare?ids=: each metric path → one value per run.
  const cmp = (await server.api('GET', `/api/compare?ids=${f.id}`)).json?.metrics ?? {};
  const paths = metricPaths(metrics).filter((p) => !isTimingKey(p.split('/').pop()));
  for (const p of paths) tally.value('GET /api/compare', 'metrics', p, cmp[p]?.[0], metricAt(metrics, p), p);
  tally.check('GET /api/compare', 'no metric path beyond the run\'s', Object.keys(cmp).every((p) => metricPaths(metrics).includes(p)),
    Object.keys(cmp).filter((p) => !metricPaths(metrics).includes(p)).join(', '));
  // octosim compare --json of the same config and controller.
  const cfgFile = path.join(ctx.dir, `${sc.name.replace(/\W+/g, '_')}.json`); // flyOnCli's
  const type = f.run.config.controller.type;
  const c = octosim(ctx, ['compare', cfgFile, '--scenario', sc.config.scenario, '--controllers', type, '--json']);
  let cj = null;
  try { cj = JSON.parse(c.stdout)[type]; } catch { /* checked below */ }
  tally.check('CLI compare --json', `exits ${sc.diverges ? 3 : 0}`, c.status === (sc.diverges ? 3 : 0), `exit ${c.status}: ${c.stderr.trim()}`);
  compareMetrics(tally, 'CLI compare --json', cj?.metrics, metrics);
  tally.value('CLI compare --json', 'the run', 'status', cj?.status, status, 'status');
  tally.value('CLI compare --json', 'the run', 'error', cj?.error, f.run.error, 'error');
  compareEvents(tally, 'CLI compare --json events', jsonEvents(cj?.events ?? []), ref);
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
  if (sc.diverges) return;
  await sweeps(server, sc, sc.config, metrics, status, f.run.config);
  // The controller internals at a recorded step, re-flown by the server and by the CLI.
  const at = forms.ref.rows[Math.floor(forms.ref.rows.length / 2)][0];
  const ri = await server.api('GET', `/api/runs/${f.id}/internals?axis=x&t=${at}`);
  const ci = octosim(ctx, ['run', cfgFile, '--internals', 'x', '--at', String(at)]);
  let cij = null;
  try { cij = JSON.parse(ci.stdout); } catch { /* checked below */ }
  if (tally.check('internals (REST vs CLI)', 'GET …/internals answers 200 and octosim run --internals exits 0', ri.status === 200 && ci.status === 0,
    `${ri.status} ${ri.text.slice(0, 120)}; exit ${ci.status} ${ci.stderr.trim()}`)) {
    const { run: _run, ...rest } = ri.json;
    tally.deep('internals (REST vs CLI)', `axis x at t=${at}`, cij, rest);
    tally.value('internals (REST vs CLI)', `axis x at t=${at}`, 'Octosim-Checked-Row-T', Number(ri.headers.get('octosim-checked-row-t')), at, 'checked row');
  }
}

await withServer(ctx, tally, async (server) => {
  for (const sc of [...SCENARIOS, DIVERGED]) {
    tally.scope = sc.name;
    try {
      await flight(server, sc);
    } catch (e) {
      tally.crash('harness', e);
    }
  }
});
