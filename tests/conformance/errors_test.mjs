// Conformance (issue 21): the same bad input gives the same error from REST and from the command
// line, and the documented exit code (README, "Command line": 0 completed, 3 diverged, 2 bad
// config or arguments, 1 any other failure such as I/O).
//   - each bad run config is POSTed to /api/runs as it is (400, problem+json: detail, errors
//     [{pointer, detail}]) and written to a file given to `octosim run` (exit 2, one line on
//     stderr, "octosim: bad config: <detail>"); the two details must be the same text and name
//     the same pointers. The CLI may put the file's name before a document-level error;
//   - --set overrides and --scenario against the same fields POSTed;
//   - exit codes: a missing config file (exit 1), `octosim compare` when every run diverged (exit 3,
//     naming them), a flag that does nothing without its partner (exit 2), a bad OCTOSIM_SIMD (exit 2);
//   - query parameters: each 400 names its parameter in its errors (the `parameter` field of
//     FieldError, or its pointer);
//   - numbers in every message in their shortest round-trip text (no 120.000000, 2e+05, ...).
//   node errors_test.mjs <octosim binary> <source tree>
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { Tally, setup } from './harness.mjs';
import { octosim, withServer } from './forms.mjs';

const ctx = setup('errors_test');
const tally = new Tally('conformance.errors_test');

const deep = (n) => '['.repeat(n) + ']'.repeat(n);
// name, the document's text
const BAD = [
  ['unknown field', '{"plant": {"mas": 1.6}}'],
  ['wrong type', '{"duration": "long"}'],
  ['out of range', '{"plant": {"mass": -1}}'],
  ['out of range in a list', '{"faults": [{"t": 1, "rotor": 9, "effectiveness": 0}]}'],
  ['two errors at once', '{"duration": 0, "controller": {"type": "fuzzy"}}'],
  ['unknown scenario', '{"scenario": "nope"}'],
  ['bad JSON', '{"duration": 5,}'],
  ['a number too large for a double', '{"duration": 1e400}'],
  ['nested too deep', `{"plant": ${deep(40)}}`],
  ['not an object', '[1, 2]'],
  ['duplicate key', '{"duration": 5, "duration": 6}'],
  ['duplicate key, nested', '{"plant": {"mass": 1.5, "mass": 2}}'],
  ['empty body / empty file', ''],
];

/**
 * Numbers written with more digits than their shortest round-trip text has (120.000000,
 * 2.0800000000000001, 1.50): a token's significant digits against those of the double it reads
 * as (toExponential() gives the shortest mantissa).
 */
function badNumbers(msg) {
  const sig = (tok) => {
    let m = tok.replace(/^-/, '').replace(/e.*$/i, '');
    if (!m.includes('.')) m = m.replace(/0+$/, '');
    return m.replace('.', '').replace(/^0+/, '').length;
  };
  return [...msg.matchAll(/(?<![\w.])-?\d+\.\d+(?:e[+-]?\d+)?(?![\w.])/gi)].map((m) => m[0])
    .filter((tok) => sig(tok) > Number(tok).toExponential().replace(/e.*$/, '').replace('.', '').replace(/^-/, '').length);
}
function checkNumbers(form, what, msg) {
  const bad = badNumbers(msg ?? '');
  tally.check(form, 'numbers in the shortest round-trip text', bad.length === 0, `${what}: ${bad.join(', ')} in "${msg}"`);
}

/** The CLI's one line: "octosim: bad config: DETAIL" (DETAIL maybe after "FILE: "). */
function cliDetail(stderr, file) {
  const line = stderr.trim();
  const m = /^octosim: bad config: (.*)$/s.exec(line);
  if (!m) return { line, detail: null };
  let detail = m[1];
  if (file && detail.startsWith(`${file}: `)) detail = detail.slice(file.length + 2);
  return { line, detail };
}

/** The pointers a "ptr: why; ptr: why" detail names, in order. */
const pointersOf = (detail) => (detail ?? '').split('; ').map((p) => (/^(\/[^:]*):/.exec(p) ?? [null, ''])[1]);

/** The error of one bad input from both sides (the tally's scope names the input). */
function compareError(rest, cli, file) {
  const form = 'REST vs CLI';
  tally.check('REST', '400', rest.status === 400, `${rest.status} ${rest.text.slice(0, 200)}`);
  tally.check('REST', 'application/problem+json', /problem\+json/.test(rest.headers.get('content-type') ?? ''), rest.headers.get('content-type'));
  tally.check('CLI', 'exit 2 (bad config)', cli.status === 2, `exit ${cli.status}, stderr ${JSON.stringify(cli.stderr.trim())}`);
  const c = cliDetail(cli.stderr, file);
  tally.check('CLI', 'one line on stderr, "octosim: bad config: ..."', c.detail !== null && !c.line.includes('\n'), JSON.stringify(c.line));
  if (rest.status !== 400) return; // nothing to compare the CLI's error with
  tally.value(form, 'the error', 'detail', c.detail, rest.json?.detail, 'detail');
  const restPointers = JSON.stringify((rest.json?.errors ?? []).map((e) => e.pointer));
  tally.value(form, 'the error', 'pointers', JSON.stringify(pointersOf(c.detail)), restPointers, 'pointers');
  tally.value('REST', 'the error', 'pointers its detail names (the whole document is "", RFC 6901)', JSON.stringify(pointersOf(rest.json?.detail)), restPointers, 'pointers');
  for (const e of rest.json?.errors ?? [])
    tally.check('REST', 'detail is the errors\' "pointer: detail"s', (rest.json.detail ?? '').includes(e.pointer ? `${e.pointer}: ${e.detail}` : e.detail), JSON.stringify(rest.json));
  checkNumbers('REST', 'detail', rest.json?.detail);
  checkNumbers('CLI', 'stderr', c.detail);
}

await withServer(ctx, tally, async (server) => {
  const runsBefore = (await server.api('GET', '/api/runs?limit=100')).json?.runs?.length ?? 0;
  for (const [what, text] of BAD) {
    tally.scope = what;
    const rest = await server.api('POST', '/api/runs', text, { raw: true });
    const file = path.join(ctx.dir, `${what.replace(/\W+/g, '_')}.json`);
    writeFileSync(file, text);
    const cli = octosim(ctx, ['run', file]);
    compareError(rest, cli, file);
    if (/duplicate/.test(what)) {
      const key = /"(\w+)": [^,]*, "\1"/.exec(text)[1];
      tally.check('REST', 'the error names the key', (rest.json?.detail ?? '').includes(key), rest.text.slice(0, 200));
      tally.check('CLI', 'the error names the key', cli.stderr.includes(key), cli.stderr.trim());
    }
  }
  tally.scope = '';
  const runsAfter = (await server.api('GET', '/api/runs?limit=100')).json?.runs?.length ?? 0;
  tally.check('REST', 'no bad input created a run', runsAfter === runsBefore, `${runsAfter - runsBefore} runs created`);

  // --set and --scenario name the same fields as the same values POSTed.
  for (const [set, body] of [[['--set', 'plant.mass=-1'], { plant: { mass: -1 } }], [['--set', 'plant.mas=1.6'], { plant: { mas: 1.6 } }],
    [['--set', 'duration=long'], { duration: 'long' }], [['--scenario', 'nope'], { scenario: 'nope' }],
    [['--controller', 'fuzzy'], { controller: { type: 'fuzzy' } }], [['--record-every', '0'], { record_every: 0 }]]) {
    tally.scope = set.join(' ');
    compareError(await server.api('POST', '/api/runs', body), octosim(ctx, ['run', ...set]), null);
  }
  tally.scope = '';

  // Bad sweep specs: POST /api/sweeps and `octosim sweep run` ("octosim: bad sweep spec: FILE: ...").
  const base = { base: { scenario: 'hover', duration: 1 }, controllers: ['pid'] };
  for (const [what, sp] of [
    ['sweep: too many cases', { ...base, random: { n: 200000, draws: { '/plant/mass': { dist: 'uniform', min: 1.4, max: 1.6 } } } }],
    ['sweep: an empty metrics list', { ...base, metrics: [] }],
    ['sweep: a bad value in a case', { ...base, grid: { '/plant/mass': [1.5, -1] } }],
    ['sweep: an unknown field', { ...base, gird: {} }]]) {
    tally.scope = what;
    const file = path.join(ctx.dir, `${what.replace(/\W+/g, '_')}.json`);
    writeFileSync(file, JSON.stringify(sp));
    const rest = await server.api('POST', '/api/sweeps', sp);
    const cli = octosim(ctx, ['sweep', 'run', file, '--out', path.join(ctx.dir, 'never')]);
    tally.check('REST', '400', rest.status === 400, `${rest.status} ${rest.text.slice(0, 160)}`);
    tally.check('CLI', 'exit 2 (a bad spec)', cli.status === 2, `exit ${cli.status}`);
    const lines = cli.stderr.trim().split('\n').map((l) => l.replace(/^octosim: bad sweep spec: /, '').replace(`${file}: `, ''));
    tally.value('REST vs CLI', 'the errors', 'details', JSON.stringify(lines), JSON.stringify((rest.json?.errors ?? []).map((e) => (e.pointer ? `${e.pointer}: ${e.detail}` : e.detail))), 'details');
    for (const l of lines) checkNumbers('CLI', 'stderr', l);
    checkNumbers('REST', 'detail', rest.json?.detail);
    if (/too many/.test(what)) tally.check('CLI', 'a count of cases is an integer', /\b200000 cases\b/.test(cli.stderr) && !/e\+/.test(cli.stderr), cli.stderr.trim());
  }
  tally.scope = '';

  // Exit codes of the README.
  const missing = octosim(ctx, ['run', path.join(ctx.dir, 'no-such.json')]);
  tally.check('CLI', 'a config file that does not exist: exit 1 (an I/O error)', missing.status === 1, `exit ${missing.status}: ${missing.stderr.trim()}`);
  tally.check('CLI', 'a config file that does not exist: the message names the file', missing.stderr.includes('no-such.json'), missing.stderr.trim());
  const diverge = ['--set', 'initial_state.phi=1.48', '--set', 'duration=1'];
  const cmp = octosim(ctx, ['compare', '--scenario', 'hover', '--controllers', 'pid,smc', ...diverge]);
  tally.check('CLI', 'compare, every run diverged: exit 3', cmp.status === 3, `exit ${cmp.status}`);
  tally.check('CLI', 'compare, every run diverged: stderr names each and why', /pid/.test(cmp.stderr) && /smc/.test(cmp.stderr) && /tilt|diverg/.test(cmp.stderr), JSON.stringify(cmp.stderr.trim()));
  const one = octosim(ctx, ['run', '--scenario', 'hover', ...diverge]);
  tally.check('CLI', 'run, diverged: exit 3', one.status === 3, `exit ${one.status}`);
  const lone = octosim(ctx, ['run', '--scenario', 'hover', '--set', 'duration=0.1', '--mcap-compression', 'none']);
  tally.check('CLI', '--mcap-compression without --mcap: exit 2 naming the flag', lone.status === 2 && lone.stderr.includes('--mcap'), `exit ${lone.status}: ${lone.stderr.trim()}`);
  const simd = octosim(ctx, ['run', '--scenario', 'hover', '--set', 'duration=0.1'], { env: { ...process.env, OCTOSIM_SIMD: 'bogus' } });
  tally.check('CLI', 'OCTOSIM_SIMD=bogus: exit 2 naming the variable', simd.status === 2 && simd.stderr.includes('OCTOSIM_SIMD'), `exit ${simd.status}: ${simd.stderr.trim()}`);
  const at = octosim(ctx, ['run', '--scenario', 'hover', '--internals', 'x', '--at', '500']);
  tally.check('CLI', '--at outside the run: exit 2 naming the flag', at.status === 2 && at.stderr.includes('--at'), `exit ${at.status}: ${at.stderr.trim()}`);
  checkNumbers('CLI', '--at 500', at.stderr.trim());

  // Query parameters: every problem names its parameter.
  const created = await server.api('POST', '/api/runs', { scenario: 'hover', duration: 0.5 });
  const id = created.json?.id;
  await server.waitStatus(id, ['completed']);
  for (const [name, p] of [['cursor', '/api/runs?cursor=zzz'], ['limit', '/api/runs?limit=0'], ['status', '/api/runs?status=flying'],
    ['format', `/api/runs/${id}/telemetry?format=xml`], ['from', `/api/runs/${id}/telemetry?from=abc`], ['to', `/api/runs/${id}/telemetry?from=2&to=1`],
    ['every', `/api/runs/${id}/telemetry?every=0`], ['compression', `/api/runs/${id}/telemetry?format=csv&compression=none`],
    ['axis', `/api/runs/${id}/internals?axis=w&t=0.1`], ['t', `/api/runs/${id}/internals?axis=x&t=abc`], ['ids', '/api/compare?ids=']]) {
    const r = await server.api('GET', p);
    const errors = r.json?.errors ?? [];
    tally.check('REST', `${p}: 400`, r.status === 400, `${r.status} ${r.text.slice(0, 160)}`);
    tally.check('REST', `${p}: the error names its parameter (FieldError.parameter or pointer)`,
      errors.length > 0 && errors.every((e) => e.parameter === name || e.pointer === name), JSON.stringify(errors));
    checkNumbers('REST', p, r.json?.detail);
  }
});
