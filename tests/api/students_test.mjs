// A lab class (`octosim serve --students --token T`, issue 22): identities without accounts and
// who may do what with whose runs, on every way in, against a real server:
//   - POST /api/session gives a signed HttpOnly SameSite cookie (400 naming /name for a bad
//     name), GET /api/session says the mode and who the caller is;
//   - student B cannot command, cancel or delete student A's run (403 not-owner naming Ada) over
//     REST, the run's WebSocket and the Foxglove feed's /commands; A can; the teacher's token
//     can; B still watches, lists and downloads A's run; ?owner=me and ?owner=<id> filter;
//   - a cookie with a changed byte, or sent from a foreign Origin, is no identity;
//   - per-student limits answer 429 with Retry-After naming the limit; 40 students behind one
//     address each launch (past the per-address burst of 30 of the other modes);
//   - sweeps are their owner's to cancel and delete; an import is the teacher's;
//   - the cookie outlives a restart on the same database and is refused by a server with
//     another database (another key); --students without --token exits 2 naming --token.
//   node students_test.mjs <octosim binary> <source tree>
import { spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { check, failed, finish, sleep, withTimeout } from '../node/check.mjs';
import { startOctosim } from '../node/octosim_server.mjs';

const [octosim, root] = process.argv.slice(2);
if (!octosim || !root) {
  console.error('usage: node students_test.mjs <octosim binary> <source tree>');
  process.exit(2);
}
const require = createRequire(path.resolve(root, 'package.json'));
const WebSocket = require('ws');
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const Ajv2020 = require('ajv/dist/2020').default;

const TOKEN = 'teacher-secret';
const tmp = mkdtempSync(path.join(tmpdir(), 'octosim-students-'));
const LIVE = { scenario: 'hover', duration: 60, pace: 1 };  // live for the whole test
const SHORT = { scenario: 'hover', duration: 0.05, pace: 0 };

// A REST call as someone: {cookie} a student's, {token} the teacher's, {origin}.
async function call(base, method, p, body, who = {}) {
  const headers = {};
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  if (who.cookie) headers.Cookie = `octosim_student=${who.cookie}`;
  if (who.token) headers.Authorization = `Bearer ${who.token}`;
  if (who.origin) headers.Origin = who.origin;
  const res = await fetch(base + p, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text, headers: res.headers };
}

async function identify(base, name) {
  const r = await call(base, 'POST', '/api/session', { name });
  const set = r.headers.get('set-cookie') ?? '';
  const m = /octosim_student=([^;]+)/.exec(set);
  return { r, set, cookie: m ? m[1] : '', id: r.json?.identity?.id, name: r.json?.identity?.name };
}

function isProblem(r, status, slug) {
  return r.status === status && (r.headers.get('content-type') ?? '').startsWith('application/problem+json') &&
    (!slug || r.json?.type === `urn:octosim:problem:${slug}`);
}

// The run's WebSocket as someone; resolves once hello came. msgs: every message.
async function stream(base, id, who = {}) {
  const headers = who.cookie ? { Cookie: `octosim_student=${who.cookie}` } : {};
  const q = who.token ? `?token=${who.token}` : '';
  const ws = new WebSocket(`${base.replace('http', 'ws')}/api/runs/${id}/stream${q}`, { headers });
  const s = { ws, msgs: [] };
  const hello = new Promise((resolve, reject) => {
    ws.on('message', (d) => {
      const m = JSON.parse(d.toString());
      s.msgs.push(m);
      if (m.type === 'hello') resolve(m);
    });
    ws.once('error', reject);
  });
  s.hello = await withTimeout(hello, 10000, 'stream hello');
  s.reply = (cid) => withTimeout((async () => {
    for (;;) {
      const m = s.msgs.find((x) => (x.type === 'ack' || x.type === 'error') && x.id === cid);
      if (m) return m;
      await sleep(20);
    }
  })(), 10000, `reply to ${cid}`);
  return s;
}

// A Foxglove viewer of the run as someone, publishing one command on /commands; resolves with
// the status that answers it.
// With `all`, on /api/foxglove (every live run), the command on /runs/{id}/commands.
async function foxglovePublish(base, id, command, who = {}, all = false) {
  const headers = who.cookie ? { Cookie: `octosim_student=${who.cookie}` } : {};
  const q = who.token ? `?token=${who.token}` : '';
  const where = all ? '/api/foxglove' : `/api/runs/${id}/foxglove`;
  const ws = new WebSocket(`${base.replace('http', 'ws')}${where}${q}`,
    [FoxgloveClient.SUPPORTED_SUBPROTOCOL], { headers });
  const client = new FoxgloveClient({ ws });
  client.on('error', () => {});
  const statuses = [];
  client.on('status', (s) => statuses.push(s));
  await withTimeout(new Promise((resolve) => client.on('serverInfo', resolve)), 10000, 'foxglove serverInfo');
  const ch = client.advertise({ topic: all ? `/runs/${id}/commands` : '/commands', encoding: 'json', schemaName: 'octosim.Command' });
  client.sendMessage(ch, new TextEncoder().encode(JSON.stringify(command)));
  const status = await withTimeout((async () => {
    for (;;) {
      if (statuses.length) return statuses[0];
      await sleep(20);
    }
  })(), 10000, 'foxglove status');
  ws.close();
  return status;
}

async function waitFinished(base, id) {
  for (let i = 0; i < 300; i++) {
    const r = await call(base, 'GET', `/api/runs/${id}`);
    if (r.json && !['queued', 'running'].includes(r.json.status)) return r.json;
    await sleep(50);
  }
  return null;
}

const servers = [];
async function start(db, extra = []) {
  const s = await startOctosim(octosim, ['--db', path.join(tmp, db), '--workers', '2', '--students', '--token', TOKEN, ...extra]);
  servers.push(s);
  return s;
}
async function stop(s) {
  const exited = new Promise((resolve) => s.proc.once('exit', resolve));
  s.proc.kill('SIGTERM');
  await withTimeout(exited, 10000, 'server exit');
}

try {
  // --students needs the teacher's token.
  const bare = spawnSync(octosim, ['serve', '--port', '0', '--db', path.join(tmp, 'x.db'), '--students'], { encoding: 'utf8', timeout: 10000 });
  check('--students without --token exits 2', bare.status === 2, `got ${bare.status}`);
  check('... naming --token', /--token/.test(bare.stderr), bare.stderr);

  const s1 = await start('class.db', ['--student-live-runs', '3', '--student-runs-per-minute', '6']);
  const base = s1.base;
  const none = await call(base, 'GET', '/api/session');
  check('GET /api/session without a cookie: mode students, no identity, the limits',
    none.status === 200 && none.json?.mode === 'students' && none.json?.identity === null &&
    none.json.limits?.live_runs === 3 && none.json.limits.runs_per_minute === 6, none.text);
  const teacherSession = await call(base, 'GET', '/api/session', undefined, { token: TOKEN });
  check('GET /api/session with the token: the teacher', teacherSession.json?.identity?.kind === 'teacher', teacherSession.text);

  // Names are checked.
  for (const [body, why] of [[{ name: '' }, 'empty'], [{ name: '   ' }, 'blank'], [{ name: 'x'.repeat(41) }, '41 characters'],
    [{ name: 'a\u0007b' }, 'a control character'], [{ name: 7 }, 'a number'], [{}, 'no name'], [{ name: 'Ada', nick: 'A' }, 'an unknown field']]) {
    const r = await call(base, 'POST', '/api/session', body);
    const pointer = body.nick ? '/nick' : '/name';
    check(`POST /api/session with ${why}: 400 naming ${pointer}`,
      isProblem(r, 400) && r.json?.errors?.[0]?.pointer === pointer && r.json.detail.startsWith(pointer), r.text);
  }
  // The answers match the served OpenAPI document's schemas.
  const ajv = new Ajv2020({ strict: false });
  ajv.addSchema(await (await fetch(`${base}/api/openapi.json`)).json(), 'oas');
  const valid = (name, value) => ajv.getSchema(`oas#/components/schemas/${name}`)(value);
  check('GET /api/session matches Session', valid('Session', none.json) && valid('Session', teacherSession.json));
  const ada = await identify(base, '  Ada  ');
  check('POST /api/session matches Session', valid('Session', ada.r.json), ada.r.text);
  check('POST /api/session: 201 with the student identity', ada.r.status === 201 && ada.r.json?.identity?.kind === 'student' &&
    ada.name === 'Ada' && /^[0-9a-f]{32}$/.test(ada.id ?? ''), ada.r.text);
  check('the cookie is HttpOnly, SameSite=Strict, Path=/, lives a school day or more',
    /HttpOnly/.test(ada.set) && /SameSite=Strict/.test(ada.set) && /Path=\//.test(ada.set) &&
    Number(/Max-Age=(\d+)/.exec(ada.set)?.[1]) >= 12 * 3600, ada.set);
  check('the cookie is base64url(payload).base64url(mac)', /^[A-Za-z0-9_-]+\.[A-Za-z0-9_-]{43}$/.test(ada.cookie), ada.cookie);
  const payload = JSON.parse(Buffer.from(ada.cookie.split('.')[0], 'base64url').toString());
  check('its payload holds the id, the name and the issue time', payload.id === ada.id && payload.name === 'Ada' &&
    Math.abs(payload.iat - Date.now() / 1000) < 60, JSON.stringify(payload));
  const bob = await identify(base, 'Bob');
  check('a second student gets another id', bob.r.status === 201 && bob.id && bob.id !== ada.id, bob.r.text);
  const me = await call(base, 'GET', '/api/session', undefined, { cookie: ada.cookie });
  check('GET /api/session with the cookie: that student', me.json?.identity?.id === ada.id && me.json.identity.name === 'Ada', me.text);

  // A changed byte, a foreign Origin: no identity.
  const c = ada.cookie;
  const k = c.indexOf('.') + 5;
  const tampered = c.slice(0, k) + (c[k] === 'A' ? 'B' : 'A') + c.slice(k + 1);
  const t1 = await call(base, 'GET', '/api/session', undefined, { cookie: tampered });
  check('a cookie with a changed byte is no identity', t1.json?.identity === null, t1.text);
  const t2 = await call(base, 'POST', '/api/runs', SHORT, { cookie: tampered });
  check('... and may not create a run (401)', isProblem(t2, 401, 'unauthorized'), t2.text);
  const t3 = await call(base, 'POST', '/api/runs', SHORT, { cookie: ada.cookie, origin: 'http://evil.example' });
  check('a cookie sent from a foreign Origin is no identity (401)', isProblem(t3, 401), t3.text);
  const anon = await call(base, 'POST', '/api/runs', SHORT);
  check('no identity: POST /api/runs is 401 telling to POST /api/session', isProblem(anon, 401, 'unauthorized') &&
    /POST \/api\/session/.test(anon.json?.detail ?? ''), anon.text);

  // A's run.
  const created = await call(base, 'POST', '/api/runs', LIVE, { cookie: ada.cookie });
  check('A creates a run: 201 with its owner', created.status === 201 && created.json?.owner?.id === ada.id &&
    created.json.owner.name === 'Ada', created.text);
  const runA = created.json?.id;
  check('the 201 matches RunCreated', valid('RunCreated', created.json));
  const got = await call(base, 'GET', `/api/runs/${runA}`);
  check('anyone reads it, with its owner', got.status === 200 && got.json?.owner?.name === 'Ada', got.text);
  const listed = await call(base, 'GET', '/api/runs', undefined, { cookie: bob.cookie });
  check('B lists it, with its owner', listed.json?.runs?.some((r) => r.id === runA && r.owner?.id === ada.id), listed.text);
  check('the list matches RunList', valid('RunList', listed.json) && valid('Run', got.json));
  const mine = await call(base, 'GET', '/api/runs?owner=me', undefined, { cookie: ada.cookie });
  check('?owner=me: A\'s runs', mine.json?.runs?.length === 1 && mine.json.runs[0].id === runA, mine.text);
  const bobs = await call(base, 'GET', '/api/runs?owner=me', undefined, { cookie: bob.cookie });
  check('?owner=me: none of B\'s', bobs.status === 200 && bobs.json?.runs?.length === 0, bobs.text);
  const byId = await call(base, 'GET', `/api/runs?owner=${ada.id}`);
  check('?owner=<id>: that student\'s, for anyone', byId.json?.runs?.length === 1 && byId.json.runs[0].id === runA, byId.text);
  const badOwner = await call(base, 'GET', '/api/runs?owner=ada');
  check('?owner=ada: 400 naming owner', isProblem(badOwner, 400, 'bad-parameter') && badOwner.json?.errors?.[0]?.parameter === 'owner', badOwner.text);
  const meAnon = await call(base, 'GET', '/api/runs?owner=me');
  check('?owner=me without an identity: 400 naming owner', isProblem(meAnon, 400) && meAnon.json?.errors?.[0]?.parameter === 'owner', meAnon.text);

  // B may not change it, over REST...
  const gust = { command: 'gust', accel: [1, 0, 0], duration: 0.1 };
  for (const [method, p, body, action] of [['POST', `/api/runs/${runA}/commands`, gust, 'command'],
    ['POST', `/api/runs/${runA}/commands`, { command: 'pause' }, 'command'],
    ['POST', `/api/runs/${runA}/cancel`, undefined, 'cancel'], ['DELETE', `/api/runs/${runA}`, undefined, 'delete']]) {
    const r = await call(base, method, p, body, { cookie: bob.cookie });
    check(`B ${method} ${p.replace(runA, '{id}')}: 403 not-owner naming Ada`, isProblem(r, 403, 'not-owner') &&
      r.json.detail.includes('"Ada"') && r.json.detail.includes(action), r.text);
  }
  // ... over the WebSocket (where B still watches) ...
  const sb = await stream(base, runA, { cookie: bob.cookie });
  check('B watches A\'s run: hello', sb.hello.run?.id === runA, JSON.stringify(sb.hello).slice(0, 200));
  sb.ws.send(JSON.stringify({ type: 'command', id: 'b1', ...gust }));
  const rb = await sb.reply('b1');
  check('B\'s command on the WebSocket: an error naming Ada', rb.type === 'error' && rb.detail.includes('"Ada"'), JSON.stringify(rb));
  await sleep(300);
  check('B keeps receiving frames', sb.msgs.filter((m) => m.type === 'frame').length > 0);
  // ... and on Foxglove's /commands.
  const fb = await foxglovePublish(base, runA, gust, { cookie: bob.cookie });
  check('B\'s Foxglove /commands publish: an error status naming Ada', fb.level === 2 && fb.message.includes('"Ada"'), JSON.stringify(fb));
  const fbAll = await foxglovePublish(base, runA, gust, { cookie: bob.cookie }, true);
  check('B\'s publish on /api/foxglove\'s /runs/{A\'s}/commands: an error status naming Ada', fbAll.level === 2 &&
    fbAll.message.includes('"Ada"') && fbAll.message.includes(runA), JSON.stringify(fbAll));
  const fAnon = await foxglovePublish(base, runA, gust);
  check('nobody\'s Foxglove publish: an error status telling to POST /api/session', fAnon.level === 2 &&
    /api\/session/.test(fAnon.message), JSON.stringify(fAnon));

  // A can, on every way in; so can the teacher.
  const ra = await call(base, 'POST', `/api/runs/${runA}/commands`, gust, { cookie: ada.cookie });
  check('A\'s REST command: 200', ra.status === 200, ra.text);
  const sa = await stream(base, runA, { cookie: ada.cookie });
  sa.ws.send(JSON.stringify({ type: 'command', id: 'a1', ...gust }));
  sa.ws.send(JSON.stringify({ type: 'command', id: 'a2', command: 'pace', value: 2 }));
  const ra1 = await sa.reply('a1'), ra2 = await sa.reply('a2');
  check('A\'s WebSocket commands: acknowledged, in order', ra1.type === 'ack' && ra2.type === 'ack' &&
    sa.msgs.indexOf(ra1) < sa.msgs.indexOf(ra2), JSON.stringify([ra1, ra2]));
  const fa = await foxglovePublish(base, runA, gust, { cookie: ada.cookie });
  check('A\'s Foxglove publish: applied', fa.level === 0 && /applied/.test(fa.message), JSON.stringify(fa));
  const faAll = await foxglovePublish(base, runA, gust, { cookie: ada.cookie }, true);
  check('A\'s publish on /api/foxglove: applied', faAll.level === 0 && /applied/.test(faAll.message), JSON.stringify(faAll));
  const rt = await call(base, 'POST', `/api/runs/${runA}/commands`, gust, { token: TOKEN });
  check('the teacher\'s REST command: 200', rt.status === 200, rt.text);
  const st = await stream(base, runA, { token: TOKEN });
  st.ws.send(JSON.stringify({ type: 'command', id: 't1', ...gust }));
  check('the teacher\'s WebSocket command (?token=): acknowledged', (await st.reply('t1')).type === 'ack');
  const ft = await foxglovePublish(base, runA, gust, { token: TOKEN });
  check('the teacher\'s Foxglove publish: applied', ft.level === 0, JSON.stringify(ft));
  for (const s of [sa, sb, st]) s.ws.close();
  await sleep(500);
  const ev = await call(base, 'GET', `/api/runs/${runA}`);
  check('the run recorded the 7 gusts of A and the teacher, none of B', ev.json?.event_counts?.gust === 7, JSON.stringify(ev.json?.event_counts));

  // Limits per student: 3 live at once, 6 per minute.
  const more = [];
  for (let i = 0; i < 2; i++) more.push(await call(base, 'POST', '/api/runs', LIVE, { cookie: ada.cookie }));
  check('A\'s second and third live runs: 201', more.every((r) => r.status === 201), more.map((r) => r.text).join(' '));
  const fourth = await call(base, 'POST', '/api/runs', LIVE, { cookie: ada.cookie });
  check('A\'s fourth live run: 429 naming the live limit, with Retry-After', isProblem(fourth, 429, 'student-limit') &&
    /3 runs live at once/.test(fourth.json.detail) && Number(fourth.headers.get('retry-after')) >= 1, fourth.text);
  const bobRun = await call(base, 'POST', '/api/runs', LIVE, { cookie: bob.cookie });
  check('B is not held to A\'s limit', bobRun.status === 201, bobRun.text);
  const cancelled = await call(base, 'POST', `/api/runs/${more[0].json.id}/cancel`, undefined, { cookie: ada.cookie });
  check('A cancels their own run: 202', cancelled.status === 202, cancelled.text);
  await waitFinished(base, more[0].json.id);
  const again = await call(base, 'POST', '/api/runs', SHORT, { cookie: ada.cookie });
  check('once one ended, A may launch again', again.status === 201, again.text);
  await waitFinished(base, again.json?.id);
  // 4 created so far in this minute (the refused one does not count): two more, then 429.
  for (let n = 5; n <= 6; n++) {
    const r = await call(base, 'POST', '/api/runs', SHORT, { cookie: ada.cookie });
    check(`A's run number ${n} this minute: 201`, r.status === 201, r.text);
    await waitFinished(base, r.json?.id);
  }
  const seventh = await call(base, 'POST', '/api/runs', SHORT, { cookie: ada.cookie });
  const retry = Number(seventh.headers.get('retry-after'));
  check('A\'s seventh run this minute: 429 naming the per-minute limit and when to retry',
    isProblem(seventh, 429, 'student-limit') && /6 runs per minute/.test(seventh.json.detail) &&
    retry >= 1 && retry <= 60 && seventh.json.detail.includes(`retry in ${retry} s`), seventh.text);

  // B downloads A's finished run; only A or the teacher deletes it.
  const finishedA = more[0].json.id;
  const csv = await call(base, 'GET', `/api/runs/${finishedA}/telemetry?format=csv`, undefined, { cookie: bob.cookie });
  check('B downloads A\'s telemetry', csv.status === 200 && csv.text.startsWith('t,'), csv.text.slice(0, 80));
  const mcap = await fetch(`${base}/api/runs/${finishedA}/telemetry?format=mcap`, { headers: { Cookie: `octosim_student=${bob.cookie}` } });
  check('B downloads A\'s run as MCAP', mcap.status === 200 && (await mcap.arrayBuffer()).byteLength > 0);
  const delB = await call(base, 'DELETE', `/api/runs/${finishedA}`, undefined, { cookie: bob.cookie });
  check('B may not delete A\'s finished run', isProblem(delB, 403, 'not-owner'), delB.text);
  const delA = await call(base, 'DELETE', `/api/runs/${finishedA}`, undefined, { cookie: ada.cookie });
  check('A deletes it: 204', delA.status === 204, delA.text);
  const delT = await call(base, 'POST', `/api/runs/${bobRun.json.id}/cancel`, undefined, { token: TOKEN });
  check('the teacher cancels B\'s run: 202', delT.status === 202, delT.text);

  // Sweeps: their owner's.
  const spec = { base: { scenario: 'hover', duration: 0.5 }, controllers: ['pid'], grid: { '/plant/mass': [1.0, 1.1, 1.2, 1.3] } };
  const sw = await call(base, 'POST', '/api/sweeps', spec, { cookie: ada.cookie });
  check('A creates a sweep: 202 with its owner', sw.status === 202 && sw.json?.owner?.name === 'Ada', sw.text);
  const swl = await call(base, 'GET', '/api/sweeps');
  check('the sweeps list shows its owner', swl.json?.sweeps?.some((x) => x.id === sw.json.id && x.owner?.id === ada.id), swl.text.slice(0, 300));
  for (const [method, p] of [['POST', `/api/sweeps/${sw.json.id}/cancel`], ['DELETE', `/api/sweeps/${sw.json.id}`]]) {
    const r = await call(base, method, p, undefined, { cookie: bob.cookie });
    check(`B ${method} ${p.replace(sw.json.id, '{id}')}: 403 naming Ada`, isProblem(r, 403, 'not-owner') && r.json.detail.includes('"Ada"'), r.text);
  }
  const imp = await fetch(`${base}/api/sweeps/import`, { method: 'POST', headers: { Cookie: `octosim_student=${bob.cookie}`, 'Content-Type': 'application/octet-stream' }, body: 'x' });
  check('a student may not import a sweep file (403)', imp.status === 403);
  const swc = await call(base, 'POST', `/api/sweeps/${sw.json.id}/cancel`, undefined, { cookie: ada.cookie });
  check('A cancels their sweep (202, or 409 if it already finished)', swc.status === 202 || swc.status === 409, swc.text);
  await sleep(300);
  const swd = await call(base, 'DELETE', `/api/sweeps/${sw.json.id}`, undefined, { token: TOKEN });
  check('the teacher deletes it: 204', swd.status === 204, swd.text);

  // 40 students behind one address each launch at once (more than the burst of 30 per address).
  const many = await Promise.all(Array.from({ length: 40 }, (_, i) => identify(base, `Student ${i + 1}`)));
  check('40 identities from one address', many.every((m) => m.r.status === 201), many.map((m) => m.r.status).join(','));
  const launched = await Promise.all(many.map((m) => call(base, 'POST', '/api/runs', SHORT, { cookie: m.cookie })));
  check('40 students from one address each launch: all 201', launched.every((r) => r.status === 201),
    launched.filter((r) => r.status !== 201).map((r) => `${r.status} ${r.text}`).slice(0, 3).join(' | '));
  check('each run is its student\'s', launched.every((r, i) => r.json?.owner?.id === many[i].id));

  // DELETE /api/session clears the cookie (a new name then gives a new identity).
  const cleared = await call(base, 'DELETE', '/api/session', undefined, { cookie: bob.cookie });
  check('DELETE /api/session: 204 clearing the cookie', cleared.status === 204 &&
    /^octosim_student=; Max-Age=0;.*HttpOnly/.test(cleared.headers.get('set-cookie') ?? ''), cleared.headers.get('set-cookie'));

  // A restart on the same database keeps the identities; another database's key refuses them.
  const renamed = await call(base, 'POST', '/api/session', { name: 'Ada L.' }, { cookie: ada.cookie });
  const renamedCookie = /octosim_student=([^;]+)/.exec(renamed.headers.get('set-cookie') ?? '')?.[1];
  check('a student renames themself: 200, same id', renamed.status === 200 && renamed.json?.identity?.id === ada.id &&
    renamed.json.identity.name === 'Ada L.', renamed.text);
  await stop(s1);
  const s2 = await start('class.db');
  const after = await call(s2.base, 'GET', '/api/session', undefined, { cookie: ada.cookie });
  check('after a restart on the same database the cookie is still valid', after.json?.identity?.id === ada.id, after.text);
  const after2 = await call(s2.base, 'GET', '/api/session', undefined, { cookie: renamedCookie });
  check('... the renamed one too', after2.json?.identity?.name === 'Ada L.', after2.text);
  const stillMine = await call(s2.base, 'DELETE', `/api/runs/${again.json.id}`, undefined, { cookie: bob.cookie });
  check('... and A\'s runs are still not B\'s', isProblem(stillMine, 403, 'not-owner'), stillMine.text);
  const stillA = await call(s2.base, 'DELETE', `/api/runs/${again.json.id}`, undefined, { cookie: ada.cookie });
  check('... but A\'s (204)', stillA.status === 204, stillA.text);
  await stop(s2);
  const s3 = await start('other.db');
  const foreign = await call(s3.base, 'GET', '/api/session', undefined, { cookie: ada.cookie });
  check('a server with another database (another key) refuses the cookie', foreign.json?.identity === null, foreign.text);
  const foreignRun = await call(s3.base, 'POST', '/api/runs', SHORT, { cookie: ada.cookie });
  check('... so it may not create a run there (401)', isProblem(foreignRun, 401), foreignRun.text);
  await stop(s3);

  // The other modes: no identities to give.
  const open = await startOctosim(octosim, ['--db', path.join(tmp, 'open.db'), '--workers', '1']);
  servers.push(open);
  const og = await call(open.base, 'GET', '/api/session');
  check('open mode: GET /api/session says so, no identity', og.json?.mode === 'open' && og.json.identity === null, og.text);
  const op = await call(open.base, 'POST', '/api/session', { name: 'Ada' });
  check('open mode: POST /api/session is 409 not-a-class', isProblem(op, 409, 'not-a-class'), op.text);
  const orun = await call(open.base, 'POST', '/api/runs', SHORT);
  check('open mode: a run has no owner', orun.status === 201 && orun.json?.owner === null, orun.text);
  await stop(open);
  const tok = await startOctosim(octosim, ['--db', path.join(tmp, 'token.db'), '--workers', '1', '--token', TOKEN]);
  servers.push(tok);
  const tg = await call(tok.base, 'GET', '/api/session', undefined, { token: TOKEN });
  check('token mode: the token is the teacher', tg.json?.mode === 'token' && tg.json.identity?.kind === 'teacher', tg.text);
  const tp = await call(tok.base, 'POST', '/api/session', { name: 'Ada' });
  check('token mode: POST /api/session is 409', isProblem(tp, 409, 'not-a-class'), tp.text);
  await stop(tok);
} catch (e) {
  failed(e);
} finally {
  for (const s of servers) if (s.proc.exitCode === null) s.proc.kill('SIGKILL');
  rmSync(tmp, { recursive: true, force: true });
}
finish('students_test');
