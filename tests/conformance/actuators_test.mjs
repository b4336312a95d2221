// Conformance (issue 24): the commanded thrusts F_cmd1..F_cmd8 and the applied F1..F8 say the
// same as the metrics made of them, in every form. A flight on real motors (the realistic_hover
// preset: rotor-speed model with lag, idle and top speed, rate limit, 400 Hz ESC, on the EKF)
// recorded at every control step is flown on a server and by `octosim run`; then, from the
// rows of the server's JSON download, of its CSV download and of the CLI's --csv, each of
//   chattering_commanded = mean |F_cmd,j(k) − F_cmd,j(k−1)|, chattering_applied (and the older
//   chattering, the same value) = mean |F_j(k) − F_j(k−1)|, thrust_mean = mean Σ F_j,
//   thrust_rms_from_hover = √(mean (F_j − m g / 8)²), min_thrust and max_thrust (t ≥ 1 s)
// is recomputed and compared with GET /api/runs/{id}'s metrics and the CLI's: the extremes bit for
// bit, the sums to a relative 1e-12 (the engine adds eight rotors at a time, in another order);
// the CLI's MCAP carries both sets of thrusts on /thrusts as the rows do. That the motors smooth
// (applied chattering below the commanded) and the ESC holds (F differs from F_cmd) is checked
// too, so the flight does exercise what it compares. The paced flights of scenarios.mjs (one of
// them realistic) compare the columns in every form (rows_test) and the metrics (events_metrics_test).
//   node actuators_test.mjs <octosim binary> <source tree>
import { Tally, setup } from './harness.mjs';
import { flyOnCli, flyOnServer, parseCsv, readMcap, tNs, withServer } from './forms.mjs';
import { compareRowTopics } from './compare.mjs';

const ctx = setup('actuators_test');
const tally = new Tally('conformance.actuators_test');
const G = 9.81; // the plant's g (the preset's default)

const FLIGHT = { scenario: 'realistic_hover', duration: 3, record_every: 1, pace: 0 };

/** The thrust metrics recomputed from rows {columns, rows}. */
function fromRows({ columns, rows }) {
  const at = (n) => columns.indexOf(n);
  const f = [...Array(8).keys()].map((j) => at(`F${j + 1}`));
  const c = [...Array(8).keys()].map((j) => at(`F_cmd${j + 1}`));
  const m = at('m');
  let cmd = 0, app = 0, sum = 0, dev = 0, min = Infinity, max = -Infinity, differ = 0;
  rows.forEach((r, k) => {
    for (let j = 0; j < 8; j++) {
      if (k > 0) {
        cmd += Math.abs(r[c[j]] - rows[k - 1][c[j]]);
        app += Math.abs(r[f[j]] - rows[k - 1][f[j]]);
      }
      sum += r[f[j]];
      const hover = (r[m] * G) / 8;
      dev += (r[f[j]] - hover) ** 2;
      if (r[0] >= 1) {
        min = Math.min(min, r[f[j]]);
        max = Math.max(max, r[f[j]]);
      }
      if (r[f[j]] !== r[c[j]]) differ++;
    }
  });
  const n = rows.length;
  return {
    found: f.every((i) => i >= 0) && c.every((i) => i >= 0) && m >= 0,
    differ,
    metrics: {
      chattering_commanded: cmd / ((n - 1) * 8),
      chattering_applied: app / ((n - 1) * 8),
      chattering: app / ((n - 1) * 8),
      thrust_mean: sum / n,
      thrust_rms_from_hover: Math.sqrt(dev / (n * 8)),
      min_thrust: min,
      max_thrust: max,
    },
  };
}

function compareRecomputed(form, rows, metrics) {
  const r = fromRows(rows);
  if (!tally.check(form, 'the rows have F1..F8, F_cmd1..F_cmd8 and m', r.found, rows.columns.join(','))) return;
  tally.check(form, 'one row a control step', rows.rows.length === Math.round(FLIGHT.duration / 0.001), `${rows.rows.length} rows`);
  tally.check(form, 'the ESC and the motors make the applied thrusts differ from the commanded', r.differ > rows.rows.length, `${r.differ} differing values`);
  tally.check(form, 'the motors smooth: applied chattering below the commanded', r.metrics.chattering_applied < r.metrics.chattering_commanded,
    `${r.metrics.chattering_applied} N vs ${r.metrics.chattering_commanded} N`);
  for (const [k, v] of Object.entries(r.metrics)) {
    if (k === 'min_thrust' || k === 'max_thrust') tally.value(form, 'recomputed from the rows', k, metrics?.[k], v);
    else tally.near(form, 'recomputed from the rows', k, metrics?.[k], v, 1e-12 * Math.abs(v), k);
  }
}

await withServer(ctx, tally, async (server) => {
  tally.scope = 'realistic_hover at every control step';
  try {
    const f = await flyOnServer(server, FLIGHT, { foxglove: false });
    tally.check('server', 'the run completed', f.run.status === 'completed', `${f.run.status} ${f.run.error ?? ''}`);
    const json = (await server.api('GET', `/api/runs/${f.id}/telemetry?format=json`)).json;
    const csv = parseCsv((await server.api('GET', `/api/runs/${f.id}/telemetry?format=csv`)).text);
    compareRecomputed('JSON (REST)', json, f.run.metrics);
    compareRecomputed('CSV (REST)', csv, f.run.metrics);
    const cli = flyOnCli(ctx, FLIGHT, 'realistic_hover');
    tally.check('CLI', 'octosim run exits 0', cli.status === 0, `exit ${cli.status}: ${cli.stderr}`);
    if (cli.csv) compareRecomputed('CSV (CLI)', parseCsv(cli.csv), cli.json?.metrics);
    if (cli.mcap) {
      const c = await readMcap(ctx, cli.mcap);
      const first = c.messages.get('/state')?.[0];
      const start = first ? first.logTime - tNs(first.json.t) : 0n;
      const thrusts = Object.keys(c.messages.get('/thrusts')?.[0]?.json ?? {});
      tally.check('MCAP (CLI)', '/thrusts carries F1..F8 and F_cmd1..F_cmd8', [...Array(8).keys()].every((j) => thrusts.includes(`F${j + 1}`) && thrusts.includes(`F_cmd${j + 1}`)), thrusts.join(','));
      compareRowTopics(tally, 'MCAP (CLI)', c.messages, json, start);
    } else {
      tally.check('MCAP (CLI)', '--mcap written', false);
    }
  } catch (e) {
    tally.crash('harness', e);
  }
});
