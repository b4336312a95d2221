// The OpenAPI document against the server: the served document is valid OpenAPI 3.1, real
// responses match their schemas, and on a bad-input corpus generated field by field from the
// run-config schema (wrong type, out of range, unknown sibling) schema and server both reject,
// naming the same JSON Pointer.
//   node tests/api/openapi_contract_test.mjs <octosim> <repo root>
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

import { resolve } from 'node:path';
import { startOctosim } from '../node/octosim_server.mjs';
const [bin, rootArg] = process.argv.slice(2);
const root = resolve(rootArg);
const require = createRequire(join(root, 'package.json'));
const Ajv2020 = require('ajv/dist/2020').default;
const addFormats = require('ajv-formats');

let checks = 0, failures = 0;
const check = (ok, what) => {
  checks++;
  if (!ok) {
    failures++;
    console.log(`FAIL ${what}`);
  }
};

const dir = mkdtempSync(join(tmpdir(), 'octosim-contract-'));
const { proc: server, port, base } = await startOctosim(bin, ['--db', join(dir, 'c.db'), '--run-rate', '0', '--workers', '2',
  '--lessons', join(root, 'lessons')]);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

try {
  const doc = await (await fetch(`${base}/api/openapi.json`)).json();
  // 1. The document is OpenAPI 3.1 (the official schema of the specification).
  // ajv resolves the meta-schema's `$dynamicRef: "#meta"` to the enclosing definition instead of
  // the schema-object definition that carries `$dynamicAnchor: meta`; with the default dialect
  // the two mean the same, so the static reference is put in its place.
  const oas = JSON.parse(readFileSync(join(root, 'node_modules/@apidevtools/openapi-schemas/schemas/v3.1/schema.json'), 'utf8')
    .replaceAll('"$dynamicRef": "#meta"', '"$ref": "#/$defs/schema"'));
  // Formats off: this edition of the schema wants an absolute server URL, where the
  // specification's text allows the relative "/" we serve (the API is wherever the server is).
  const meta = new Ajv2020({ strict: false, allErrors: true, validateFormats: false });
  const validDoc = meta.validate(oas, doc);
  check(validDoc, `served document is valid OpenAPI 3.1: ${JSON.stringify(meta.errors?.slice(0, 3))}`);
  check(JSON.stringify(doc) === JSON.stringify(JSON.parse(readFileSync(join(root, 'api/openapi.yaml')))),
    'served document equals api/openapi.yaml');

  const ajv = new Ajv2020({ strict: false, allErrors: false });
  addFormats(ajv);
  ajv.addSchema(doc, 'oas');
  const schemaOf = (name) => ajv.getSchema(`oas#/components/schemas/${name}`);

  // 2. Real responses match their schemas.
  const post = async (body) => fetch(`${base}/api/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  const created = await post({ scenario: 'hover', controller: { type: 'pid' }, duration: 3 });
  check(created.status === 201, `POST /api/runs 201 (${created.status})`);
  const createdBody = await created.json();
  const id = createdBody.id;
  const live = await post({ scenario: 'paper', pace: 1 });
  const liveId = (await live.json()).id;
  for (let i = 0; i < 100; i++) {
    const r = await (await fetch(`${base}/api/runs/${id}`)).json();
    if (r.status === 'completed') break;
    await sleep(50);
  }
  const second = (await (await post({ scenario: 'hover', controller: { type: 'smc' }, duration: 2 })).json()).id;
  await sleep(1500);
  const responses = [
    ['RunCreated', createdBody],
    ['Health', '/api/health'],
    ['Scenarios', '/api/scenarios'],
    ['Controllers', '/api/controllers'],
    ['TelemetryColumns', '/api/telemetry/columns'],
    ['RunList', '/api/runs'],
    ['Run', `/api/runs/${id}`],
    ['Run', `/api/runs/${liveId}`],
    ['Telemetry', `/api/runs/${id}/telemetry?format=json&every=10`],
    ['Compare', `/api/compare?ids=${id},${second}`],
    ['ClassView', '/api/class'],
    ['LessonList', '/api/lessons'],
    ['Lesson', '/api/lessons/estimation-fdi'],
  ];
  for (const [name, what] of responses) {
    const body = typeof what === 'string' ? await (await fetch(`${base}${what}`)).json() : what;
    const validate = schemaOf(name);
    check(!!validate, `schema ${name} exists`);
    if (validate) check(validate(body), `${typeof what === 'string' ? what : 'POST /api/runs'} matches ${name}: ${JSON.stringify(validate.errors)}`);
  }
  const sent = await fetch(`${base}/api/class/commands`, { method: 'POST', headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ command: 'gust', accel: [1, 0, 0], duration: 0.5 }) });
  const sentBody = await sent.json();
  check(sent.status === 200 && schemaOf('Broadcast')(sentBody) && sentBody.sent >= 1,
    `POST /api/class/commands matches Broadcast: ${sent.status} ${JSON.stringify(sentBody)} ${JSON.stringify(schemaOf('Broadcast').errors)}`);
  const problem = await post({ duration: -1 });
  const problemBody = await problem.json();
  check(schemaOf('Problem')(problemBody), `a 400 matches Problem: ${JSON.stringify(schemaOf('Problem').errors)}`);
  // A query parameter's problem names it by "parameter", never by an empty pointer, and matches
  // the schema's FieldError (one of pointer or parameter); so does a body's repeated key.
  for (const [what, path] of [['limit', '/api/runs?limit=0'], ['format', `/api/runs/${id}/telemetry?format=xml`],
    ['axis', `/api/runs/${id}/internals?axis=w&t=1`], ['points', '/api/class?points=0']]) {
    const body = await (await fetch(`${base}${path}`)).json();
    check(schemaOf('Problem')(body), `${path}: matches Problem: ${JSON.stringify(schemaOf('Problem').errors)}`);
    check(body.errors?.length === 1 && body.errors[0].parameter === what && !('pointer' in body.errors[0]),
      `${path}: names the parameter ${what}: ${JSON.stringify(body.errors)}`);
  }
  check(!schemaOf('Problem')({ type: 'x', title: 't', status: 400, detail: 'd', errors: [{ pointer: '', parameter: 'p', detail: 'd' }] }),
    'FieldError with both pointer and parameter is refused by the schema');
  const dup = await fetch(`${base}/api/runs`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: '{"duration":1,"duration":2}' });
  const dupBody = await dup.json();
  check(dup.status === 400 && schemaOf('Problem')(dupBody) && dupBody.errors?.[0]?.pointer === '/duration',
    `a repeated key is a 400 naming /duration: ${dup.status} ${JSON.stringify(dupBody)}`);
  await fetch(`${base}/api/runs/${liveId}/cancel`, { method: 'POST' });

  // 3. The bad-input corpus, generated from the run-config schema.
  const runConfig = doc.components.schemas.RunConfig;
  const cases = [];  // {doc, pointer, why}
  const setAt = (path, value) => {
    const out = {};
    let node = out;
    for (let i = 0; i < path.length - 1; i++) {
      const k = path[i], next = path[i + 1];
      node[k] = typeof next === 'number' ? [] : {};
      if (typeof next === 'number') node[k].push({});
      node = typeof next === 'number' ? node[k] : node[k];
      if (typeof next === 'number') { node = node[0]; i++; }
    }
    node[path[path.length - 1]] = value;
    return out;
  };
  const pointer = (path) => '/' + path.join('/');
  function walk(schema, path, prefix = {}) {
    if (schema.anyOf) return;  // the reference alternatives are walked one by one below
    if (schema.type === 'object' && schema.properties) {
      cases.push({ doc: Object.assign(setAt([...path, '__bogus'], 1), prefix), pointer: pointer([...path, '__bogus']), why: 'unknown sibling' });
      for (const [k, sub] of Object.entries(schema.properties)) walk(sub, [...path, k], prefix);
      return;
    }
    if (schema.type === 'array' && schema.items?.type === 'object') {
      walk(schema.items, [...path, 0], prefix);
      return;
    }
    const at = (v, why, p = path) => cases.push({ doc: setAt(path, v), pointer: pointer(p), why });
    if (path.length === 0) return;
    switch (schema.type) {
      case 'number':
      case 'integer':
        at('seven', 'wrong type');
        if (schema.type === 'integer') at(1.5, 'not an integer');
        if (schema.maximum !== undefined) at(schema.maximum * 2 + 1, 'above maximum');
        if (schema.minimum !== undefined) at(schema.minimum - 1, 'below minimum');
        if (schema.exclusiveMinimum !== undefined) at(schema.exclusiveMinimum, 'at the exclusive minimum');
        break;
      case 'boolean':
        at(1, 'wrong type');
        break;
      case 'string':
        at(5, 'wrong type');
        if (schema.enum) at('no_such_value', 'not in the enum');
        if (schema.maxLength) at('a'.repeat(schema.maxLength + 1), 'too long');
        break;
      case 'array':
        at('x', 'wrong type');
        if (schema.minItems) at(new Array(Math.max(0, schema.minItems - 1)).fill(0), 'too few items');
        if (schema.items?.maximum !== undefined && Array.isArray(schema.default)) {
          const v = [...schema.default];  // valid items but the last
          v[v.length - 1] = schema.items.maximum * 2 + 1;
          at(v, 'item above maximum', [...path, v.length - 1]);
        }
        break;
      default:
        break;
    }
  }
  walk(runConfig, []);
  // The reference: each alternative with its type set, so both sides judge the same shape.
  for (const alt of runConfig.properties.reference.anyOf) {
    const type = alt.properties.type.enum[0];
    const before = cases.length;
    walk({ ...alt, properties: Object.fromEntries(Object.entries(alt.properties).filter(([k]) => k !== 'type')) }, ['reference']);
    const validateAlt = ajv.compile(alt);
    for (const c of cases.slice(before)) {
      c.doc.reference.type = type;
      c.alt = validateAlt;  // judged by its own alternative, not by the anyOf of all of them
    }
  }
  // Single errors only: a scenario is needed for some fields to be allowed (it is the first key read).
  const validateConfig = schemaOf('RunConfig');
  let agreed = 0;
  for (const c of cases) {
    const v = c.alt ?? validateConfig;
    const schemaOk = v(c.alt ? c.doc.reference : c.doc);
    let schemaPointer = null;
    if (!schemaOk) {
      const e = v.errors[0];
      const at = (c.alt ? '/reference' : '') + e.instancePath;
      schemaPointer = e.keyword === 'additionalProperties' ? `${at}/${e.params.additionalProperty}` : at;
    }
    const r = await post(c.doc);
    const body = await r.json();
    const serverPointer = body.errors?.[0]?.pointer ?? null;
    const ok = !schemaOk && r.status === 400 && schemaPointer === c.pointer && serverPointer === c.pointer;
    check(ok, `${c.why} at ${c.pointer}: schema ${schemaOk ? 'accepts' : 'rejects at ' + schemaPointer}, server ${r.status} at ${serverPointer} (${JSON.stringify(c.doc)})`);
    if (ok) agreed++;
  }
  check(cases.length > 300, `the corpus is large (${cases.length} cases)`);
  const health = await fetch(`${base}/api/health`);
  check(health.status === 200, 'server still up after the corpus');
  console.log(`${agreed} of ${cases.length} generated bad inputs rejected by both at the same pointer`);
} finally {
  server.kill('SIGTERM');
  await sleep(300);
  rmSync(dir, { recursive: true, force: true });
}
console.log(`${checks} checks, ${failures} failures`);
console.log(`${checks - failures} passed, ${failures} failed`);
process.exit(failures ? 1 : 0);
