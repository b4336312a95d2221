// Conformance (issue 21): every telemetry row of a run is the same in every form. Each flight
// of scenarios.mjs is flown on a server, followed live from its first row by a dashboard stream
// viewer and a Foxglove viewer subscribed to every topic, and flown again by `octosim run` with
// the same config. Against the server's JSON download (the reference):
//   - the CSV download, the CLI's --csv, the stream's rows (hello history + frames; no frame
//     dropped), the CSV and JSON downloads between from and to;
//   - the MCAP files from the server (whole and from/to) and from the CLI, and the live
//     Foxglove feed: the same topics and schemas, one message a row on each row topic, each at
//     round(t · 1e9) ns after the run's start, each field the row's column bit for bit;
//   - /tf and /scene of the CLI's file and of the live feed against the server's file (times
//     relative to each start, stamps too); the server's file against its documented shape
//     (world → base_link every row, the rotors with each /scene, /scene every 0.1 s).
// A flight at the default stream rate (the stream thinned) checks that each row the stream and
// the live feed do carry is the stored one, message for message.
// Events and metrics are events_metrics_test's; live commands live_commands_test's.
//   node rows_test.mjs <octosim binary> <source tree>
import { Tally, isTimingKey, setup } from './harness.mjs';
import { downloads, flyOnCli, flyOnServer, parseCsv, readMcap, tNs, withServer } from './forms.mjs';
import { compareRowTopics, compareRows, compareTopicSets, compareTopics, relativeStamps } from './compare.mjs';
import { compareSchemas, compareServerRows, serverForms } from './checks.mjs';
import { SCENARIOS, THINNED } from './scenarios.mjs';

const ctx = setup('rows_test');
const tally = new Tally('conformance.rows_test');

async function flight(server, sc) {
  const f = await flyOnServer(server, sc.config, { foxglove: sc.live !== false });
  tally.check('server', 'the run waited in the queue while its viewers attached', f.queuedAtAttach === 'queued', f.queuedAtAttach);
  tally.check('server', 'the run completed', f.run.status === 'completed', `${f.run.status} ${f.run.error ?? ''}`);
  const d = await downloads(server, f.id, sc.slice);
  const forms = await serverForms(ctx, f, d, sc);
  const { ref, file, start } = forms;
  const expected = Math.floor(sc.config.duration / 0.001 / sc.config.record_every + 1e-9);
  tally.check('JSON (REST)', 'one row every record_every steps over the duration', Math.abs(ref.rows.length - expected) <= 1, `${ref.rows.length} rows, ~${expected} expected`);
  compareServerRows(tally, f, d, forms, sc);
  // every=3: the first row and every third after it.
  const every = { columns: ref.columns, rows: ref.rows.filter((_, i) => i % 3 === 0) };
  compareRows(tally, 'JSON (REST, every=3)', { columns: d.everyJson.columns, rows: d.everyJson.rows }, every);
  compareRowTopics(tally, 'MCAP (REST, every=3)', (await readMcap(ctx, d.everyMcap)).messages, every, start);
  // The run's columns are GET /api/telemetry/columns's (the CSV order), those the run records.
  const served = ((await server.api('GET', '/api/telemetry/columns')).json?.columns ?? []).map((c) => c.name);
  const order = ref.columns.map((c) => served.indexOf(c));
  tally.check('JSON (REST)', 'the columns are GET /api/telemetry/columns\' names, in its order',
    order.every((k, i) => k >= 0 && (i === 0 || k > order[i - 1])), `not served: ${ref.columns.filter((c) => !served.includes(c))}`);

  const cli = flyOnCli(ctx, sc.config, sc.name.replace(/\W+/g, '_'));
  tally.check('CLI', 'octosim run exits 0', cli.status === 0, `exit ${cli.status}: ${cli.stderr}`);
  if (cli.csv) compareRows(tally, 'CSV (CLI)', parseCsv(cli.csv), ref);
  else tally.check('CSV (CLI)', '--csv written', false);
  if (!cli.mcap) return tally.check('MCAP (CLI)', '--mcap written', false);
  const c = await readMcap(ctx, cli.mcap);
  const first = c.messages.get('/state')?.[0];
  const cliStart = first ? first.logTime - tNs(first.json.t) : 0n;
  compareTopicSets(tally, 'MCAP (CLI)', c.topics.keys(), file.topics.keys());
  compareSchemas(tally, 'MCAP (CLI)', c.schemas, file.schemas);
  compareRowTopics(tally, 'MCAP (CLI)', c.messages, ref, cliStart);
  compareTopics(tally, 'MCAP (CLI)', c.messages, cliStart, file.messages, start, ['/tf', '/scene']);
}

/**
 * The thinned flight: every stream row is the stored row at its t, and every live message is the
 * file's message on its topic at its log time (the file is the reference; the live feed sends
 * what it holds). A /scene's content is left out: its paths are drawn from the rows the feed saw.
 */
async function thinned(server) {
  const sc = THINNED;
  const f = await flyOnServer(server, sc.config);
  tally.check('server', 'the run completed', f.run.status === 'completed', `${f.run.status} ${f.run.error ?? ''}`);
  const d = await downloads(server, f.id, sc.slice);
  const forms = await serverForms(ctx, f, d, sc);
  const { ref, file, live, start } = forms;
  const byT = new Map(ref.rows.map((r) => [r[0], r]));
  tally.check('WebSocket stream rows (thinned)', 'the stream carries fewer rows than recorded', f.stream.rows.length < ref.rows.length / 2, `${f.stream.rows.length} of ${ref.rows.length}`);
  f.stream.rows.forEach((r, i) => {
    const want = byT.get(r[0]);
    if (!tally.check('WebSocket stream rows (thinned)', 'each row is a recorded row', !!want, `row ${i} at t=${r[0]}`)) return;
    r.forEach((v, j) => tally.value('WebSocket stream rows (thinned)', `row ${i} (t=${r[0]})`, ref.columns[j], v, want[j]));
  });
  for (const [topic, list] of live.messages) {
    const at = new Map((file.messages.get(topic) ?? []).map((m) => [m.logTime, m]));
    list.forEach((m, i) => {
      const where = `${topic} message ${i} (${m.logTime - start} ns after the start)`;
      const want = at.get(m.logTime);
      if (!tally.check('Foxglove live (thinned)', `${topic}: each message at a log time the file has on ${topic}`, !!want, where)) return;
      if (topic === '/scene') return;
      tally.deep('Foxglove live (thinned)', where, relativeStamps(m.json, start), relativeStamps(want.json, start), (p) => isTimingKey(p.split('/').pop()));
    });
  }
}

await withServer(ctx, tally, async (server) => {
  for (const sc of [...SCENARIOS, THINNED]) {
    tally.scope = sc.name;
    try {
      await (sc === THINNED ? thinned(server) : flight(server, sc));
    } catch (e) {
      tally.crash('harness', e);
    }
  }
});
