// Conformance (issue 21): a sweep says the same of itself in each form and each step. One small
// spec is flown by `octosim sweep run` and by POST /api/sweeps; then:
//   - flying it again into the same folder flies nothing and the summary still counts the
//     recorded flights (completed, successes, diverged, crashed) as the first did;
//   - the server's case list takes the controller by name as by index, and ?aggregates=false
//     leaves the aggregates out (no key), while the default has them;
//   - importing the CLI's sweep.db, then importing it again (adding nothing), leaves the
//     sweep's finished_at, elapsed_s and rate as they were;
//   - a spec of ~100 KB flies from the command line and is accepted by POST /api/sweeps (a
//     refusal would need a problem type of octosim's own, not about:blank);
//   - `sweep merge` of two different specs exits 2 and leaves no OUT/sweep.db behind.
//   node sweeps_test.mjs <octosim binary> <source tree>
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { Tally, setup, sleep } from './harness.mjs';
import { octosim, withServer } from './forms.mjs';

const ctx = setup('sweeps_test');
const tally = new Tally('conformance.sweeps_test');

const spec = (name, extra = {}) => ({
  name, base: { scenario: 'hover', duration: 1.5 }, controllers: ['it2_adaptive', 'pid'],
  grid: { '/plant/mass': [1.5, 1.7] }, metrics: ['rmse/x', 'rmse/z', 'max_tilt', 'steps'], ...extra,
});
const SUMMARY_COUNTS = ['cases', 'flights', 'flights_recorded', 'completed', 'successes', 'diverged', 'crashed', 'status', 'spec_hash'];

function json(text) {
  try { return JSON.parse(text); } catch { return null; }
}

async function waitSweep(server, id) {
  for (let i = 0; i < 600; i++) {
    const s = await server.api('GET', `/api/sweeps/${id}?aggregates=false`);
    if (['completed', 'failed', 'cancelled'].includes(s.json?.status)) return s.json;
    await sleep(50);
  }
  throw new Error(`sweep ${id} never ended`);
}

await withServer(ctx, tally, async (server) => {
  const fileA = path.join(ctx.dir, 'a.json');
  const outA = path.join(ctx.dir, 'a');
  writeFileSync(fileA, JSON.stringify(spec('conformance a')));

  // --- the summary of a rerun that has nothing left to fly (finding 8)
  const first = json(octosim(ctx, ['sweep', 'run', fileA, '--out', outA, '--workers', '1']).stdout);
  const again = octosim(ctx, ['sweep', 'run', fileA, '--out', outA, '--workers', '1']);
  const second = json(again.stdout);
  tally.scope = 'sweep run, then again';
  tally.check('sweep (CLI) summary', 'the second run exits 0', again.status === 0, `exit ${again.status}: ${again.stderr.trim()}`);
  for (const k of SUMMARY_COUNTS) tally.value('sweep (CLI) summary', 'the second run\'s summary', k, second?.[k], first?.[k], k);

  // --- the server's sweep: its cases by controller name or index, aggregates left out (finding 10)
  tally.scope = 'POST /api/sweeps';
  const posted = await server.api('POST', '/api/sweeps', spec('conformance a'));
  tally.check('sweep (REST)', 'POST /api/sweeps: 202', posted.status === 202, `${posted.status} ${posted.text.slice(0, 200)}`);
  const id = posted.json?.id;
  await waitSweep(server, id);
  const byIndex = await server.api('GET', `/api/sweeps/${id}/cases?controller=1`);
  const byName = await server.api('GET', `/api/sweeps/${id}/cases?controller=pid`);
  tally.check('sweep (REST)', '?controller=1 answers 200', byIndex.status === 200, `${byIndex.status} ${byIndex.text.slice(0, 160)}`);
  tally.check('sweep (REST)', '?controller=pid answers 200, as ?controller=1', byName.status === 200, `${byName.status} ${byName.text.slice(0, 160)}`);
  if (byName.status === 200 && byIndex.status === 200) tally.deep('sweep (REST)', '?controller=pid against ?controller=1', byName.json, byIndex.json);
  const without = await server.api('GET', `/api/sweeps/${id}?aggregates=false`);
  const withAgg = await server.api('GET', `/api/sweeps/${id}`);
  tally.check('sweep (REST)', '?aggregates=false leaves the key out', without.json && !('aggregates' in without.json), `aggregates: ${JSON.stringify(without.json?.aggregates)}`);
  tally.check('sweep (REST)', 'the default has the aggregates', withAgg.json?.aggregates && typeof withAgg.json.aggregates === 'object');
  const cliReport = json(octosim(ctx, ['sweep', 'report', outA, '--json']).stdout);
  const restCases = (await server.api('GET', `/api/sweeps/${id}/cases?limit=100`)).json?.cases ?? [];
  tally.check('sweep (REST)', 'as many flights as the CLI\'s report', restCases.length === (cliReport?.cases ?? []).length, `${restCases.length} vs ${cliReport?.cases?.length}`);
  for (const c of cliReport?.cases ?? []) {
    const r = restCases.find((x) => x.case === c.case && x.controller === c.controller);
    if (tally.check('sweep (REST)', 'each of the CLI\'s flights is on the server', !!r, `case ${c.case} controller ${c.controller}`))
      tally.deep('sweep (REST) vs CLI', `case ${c.case}, controller ${c.controller}`, r.metrics, c.metrics);
  }

  // --- importing the same file twice moves nothing (finding 7)
  tally.scope = 'POST /api/sweeps/import, twice';
  const db = readFileSync(path.join(outA, 'sweep.db'));
  const importIt = () => fetch(`${server.base}/api/sweeps/import`, { method: 'POST', headers: { 'Content-Type': 'application/vnd.sqlite3' }, body: db })
    .then(async (r) => ({ status: r.status, json: json(await r.text()) }));
  const i1 = await importIt();
  tally.check('sweep import', 'the first import: 201', i1.status === 201, JSON.stringify(i1));
  const imported = i1.json?.ids?.[0];
  const before = (await server.api('GET', `/api/sweeps/${imported}?aggregates=false`)).json;
  await sleep(1100); // a moved finished_at would show a second later
  const i2 = await importIt();
  tally.check('sweep import', 'the second import adds no flight', i2.status === 201 && i2.json?.flights_added === 0, JSON.stringify(i2));
  const after = (await server.api('GET', `/api/sweeps/${imported}?aggregates=false`)).json;
  tally.value('sweep import', 'the sweep after the second import', 'finished_at', after?.finished_at, before?.finished_at, 'finished_at');
  for (const k of ['elapsed_s', 'rate_flights_per_s', 'flights_done'])
    tally.value('sweep import', 'the sweep\'s progress after the second import', k, after?.progress?.[k], before?.progress?.[k], k);

  // --- a spec of ~100 KB: the command line flies it; so must the server (finding 9)
  tally.scope = 'a 100 KB spec';
  const big = spec('conformance big', { grid: undefined, random: { n: 1, seed: 3, draws: { '/plant/mass': { dist: 'choice', values: Array.from({ length: 12000 }, (_, i) => 1.5 + i * 1e-6) } } } });
  const bigFile = path.join(ctx.dir, 'big.json');
  writeFileSync(bigFile, JSON.stringify(big));
  const bigCli = octosim(ctx, ['sweep', 'run', bigFile, '--out', path.join(ctx.dir, 'big'), '--workers', '1']);
  tally.check('sweep (CLI)', `a ${Math.round(JSON.stringify(big).length / 1000)} KB spec flies`, bigCli.status === 0, `exit ${bigCli.status}: ${bigCli.stderr.trim()}`);
  const bigRest = await server.api('POST', '/api/sweeps', big);
  tally.check('sweep (REST)', 'POST /api/sweeps takes the spec the CLI flies', bigRest.status === 202, `${bigRest.status} type ${bigRest.json?.type} ${bigRest.json?.detail ?? ''}`);
  if (bigRest.status !== 202) tally.check('sweep (REST)', 'a refusal has a problem type of octosim\'s own', bigRest.json?.type !== 'about:blank', String(bigRest.json?.type));

  // --- merge of two different specs leaves nothing behind (finding 14)
  tally.scope = 'sweep merge of two specs';
  const fileB = path.join(ctx.dir, 'b.json');
  writeFileSync(fileB, JSON.stringify(spec('conformance b', { base: { scenario: 'hover', duration: 1 } })));
  octosim(ctx, ['sweep', 'run', fileB, '--out', path.join(ctx.dir, 'b'), '--workers', '1']);
  const merged = path.join(ctx.dir, 'merged');
  const m = octosim(ctx, ['sweep', 'merge', outA, path.join(ctx.dir, 'b'), '--out', merged]);
  tally.check('sweep (CLI)', 'merge of two specs exits 2, naming both hashes', m.status === 2 && (m.stderr.match(/[0-9a-f]{16}/g) ?? []).length >= 2, `exit ${m.status}: ${m.stderr.trim()}`);
  tally.check('sweep (CLI)', 'and leaves no OUT/sweep.db', !existsSync(path.join(merged, 'sweep.db')));
});
