// The live commands panel (web/js/live/commands.js) on its own, against a real server and a live run:
// a harness page (served by Playwright's router at the server's origin, so it loads the served
// web/js/live/commands.js and web/css/*.css and sends each command with POST /api/runs/{id}/commands)
// builds the panel in an empty div. Checked: labelled fields with units, no horizontal overflow
// at 340 and 420 px panels and on a 390 px phone, the selects' longest option fits, the tab
// order (pause/resume, pace, presets, then the forms), blank / non-numeric / out-of-range fields
// never sent (no request leaves the page) and marked with the server's range, a server refusal
// marks the field it names, pause shows PAUSED and disables itself (resume the other way round),
// the space and g shortcuts, "move to" acknowledged calls onTarget, the presets, and the panel
// off when no run is live. Screenshots in build/screenshots/commands-*.png.
//   node commands_test.mjs <octosim> <repo-root>
import { check, finish, info, openBrowser, rest, screenshot, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, context, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 460, height: 1100 }, webgl: false });

// The harness: an empty .panel handed to new Commands(root, {send, report, onTarget, onPausedChange}).
// window.sent: every body given to send; window.tamper(body) lets a test send what the page would
// not (to see the server's refusal come back).
const kHarness = `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>commands harness</title>
<link rel="stylesheet" href="/css/app.css"><link rel="stylesheet" href="/css/commands.css">
<style>body { padding: 10px; } #commands { width: var(--w, auto); }</style>
</head><body>
<div class="panel" id="commands"></div>
<script type="module">
import { Commands } from '/js/live/commands.js';
const q = new URLSearchParams(location.search);
const runId = q.get('run');
if (q.get('w')) document.getElementById('commands').style.setProperty('--w', q.get('w') + 'px');
Object.assign(window, { sent: [], targets: [], pausedChanges: [], reports: [], tamper: (b) => b, holdAcks: false, heldAcks: [] });
async function send(body) {
  window.sent.push(body);
  const r = await fetch('/api/runs/' + runId + '/commands', { method: 'POST',
    headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(window.tamper(body)) });
  const j = await r.json().catch(() => null);
  // A slow connection: the server acted, its ack is still on the way.
  if (window.holdAcks) await new Promise((release) => window.heldAcks.push(release));
  if (!r.ok) throw Object.assign(new Error(j?.detail ?? 'HTTP ' + r.status), { status: r.status, errors: j?.errors ?? [] });
  return j;
}
const c = new Commands(document.getElementById('commands'), { send,
  report: (text, level) => window.reports.push([text, level ?? '']),
  onTarget: (t) => window.targets.push(t), onPausedChange: (p) => window.pausedChanges.push(p) });
window.cmds = c;
if (q.get('live') !== '0') c.setEnabled(true);
// The page's keydown listener: shortcuts only when focus is not in a field (nor on a button for space/Enter).
document.addEventListener('keydown', (e) => {
  const t = e.target;
  if (t.closest?.('input, textarea, select, [contenteditable]')) return;
  if (t instanceof HTMLButtonElement && (e.key === ' ' || e.key === 'Enter')) return;
  if (c.shortcut(e.key)) e.preventDefault();
});
window.ready = true;
</script></body></html>`;
// Registered after openBrowser's catch-all route, so it takes precedence for this one URL.
await context.route(`${srv.base}/__commands_harness.html*`, (route) =>
  route.fulfill({ status: 200, contentType: 'text/html; charset=utf-8', body: kHarness }));

let posts = 0;  // command requests that left the page
page.on('request', (r) => { if (r.method() === 'POST' && /\/commands$/.test(new URL(r.url()).pathname)) posts++; });

const run = await api.launch({ scenario: 'hover', duration: 600, pace: 1 });
const runId = run.id;
info('run', runId);
await until('the run to be running', async () => (await api.run(runId)).status === 'running', 15000, 100);

async function open(q = '') {
  await page.goto(`${srv.base}/__commands_harness.html?run=${runId}${q}`, { waitUntil: 'load' });
  await page.waitForFunction(() => window.ready === true);
}
const tid = (id) => page.getByTestId(id);
const result = () => page.textContent('[data-testid="cmd-result"]');
const events = async (kind) => (await api.run(runId)).events.filter((e) => e.kind === kind);

/** Everything in the panel inside its box; nothing scrolls sideways; selects show their longest option. */
async function layout() {
  return page.evaluate(() => {
    const root = document.getElementById('commands');
    const rb = root.getBoundingClientRect();
    const out = [];
    for (const e of root.querySelectorAll('*')) {
      const b = e.getBoundingClientRect();
      if (!b.width) continue;
      if (b.left < rb.left - 0.5 || b.right > rb.right + 0.5) out.push(`${e.tagName.toLowerCase()}#${e.id || e.dataset.testid || ''} [${b.left.toFixed(0)}, ${b.right.toFixed(0)}]`);
      if (e.scrollWidth > e.clientWidth + 1 && !['INPUT', 'SELECT'].includes(e.tagName)) out.push(`${e.tagName.toLowerCase()}#${e.id} scrolls (${e.scrollWidth} > ${e.clientWidth})`);
    }
    const ctx = document.createElement('canvas').getContext('2d');
    const cut = [];
    for (const s of root.querySelectorAll('select')) {
      const cs = getComputedStyle(s);
      ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
      const widest = Math.max(...[...s.options].map((o) => ctx.measureText(o.text).width));
      const room = s.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 20;  // 20: the arrow
      if (widest > room) cut.push(`${s.id}: ${widest.toFixed(0)} px of text in ${room.toFixed(0)} px`);
    }
    return { width: rb.width, out, cut, page: document.documentElement.scrollWidth, viewport: innerWidth };
  });
}

await step('labelled fields with units, and the panel fits 340 and 420 px without overflow', async () => {
  for (const w of [340, 420]) {
    await open(`&w=${w}`);
    const l = await layout();
    check(Math.abs(l.width - w) < 1 && l.out.length === 0, `${w} px: nothing outside the panel or scrolling (${l.out.join(', ') || 'none'})`);
    check(l.cut.length === 0, `${w} px: every select shows its longest option (${l.cut.join(', ') || 'ok'})`);
    await screenshot(page, `commands-${w}.png`, page.locator('#commands'));
  }
  const labels = await page.evaluate(() => [...document.querySelectorAll('#commands input, #commands select')].map((e) => [e.id,
    [...document.querySelectorAll(`label[for="${e.id}"]`)].map((x) => x.textContent.trim()).join(' ')]));
  const unlabelled = labels.filter(([, t]) => !t);
  check(labels.length === 12 && unlabelled.length === 0, `every one of the 12 fields has a visible <label> (${unlabelled.map(([i]) => i).join(', ') || 'all'})`);
  const want = { 'c-gust-accel': 'm/s²', 'c-gust-dur': '[s]', 'c-fault-eff': '0–1', 'c-mass-scale': 'nominal', 'c-sp-x': '[m]', 'c-sp-y': '[m]', 'c-sp-z': '[m]', 'c-sp-psi': '°', 'c-sp-blend': '[s]' };
  const lab = Object.fromEntries(labels);
  const missing = Object.entries(want).filter(([id, u]) => !lab[id]?.includes(u));
  check(missing.length === 0, `labels carry units (${Object.keys(want).map((id) => lab[id]).join(' | ')})`);
  const dirs = await page.$$eval('#c-gust-dir option', (o) => o.map((x) => x.textContent));
  check(dirs.join(' ') === '+x −x +y −y +z −z', `gust directions ${dirs.join(' ')}`);
  const paces = await page.$$eval('#c-pace option', (o) => o.map((x) => `${x.value}:${x.textContent}`));
  check(paces.join('|') === '0.25:0.25×|0.5:0.5×|1:1× (real time)|2:2×|4:4×|10:10×|0:as fast as possible', `pace options ${paces.join(' | ')}`);
  const legends = await page.$$eval('#commands legend', (l) => l.map((x) => x.textContent));
  check(legends.join(',') === 'Gust,Rotor fault,Mass,Move to', `each command is a form with a legend (${legends})`);
  const hint = await page.textContent('.cmd-form-setpoint');
  check(/replaces the scenario's reference/.test(hint), '"Move to" says it replaces the scenario\'s reference');
  for (const name of ['pause the run', 'send gust', 'fail rotor', 'set mass', 'move to the target', 'lose rotor 3', 'gust +x 2 m/s² for 1 s', 'step x + 1 m']) {
    check(await page.getByRole('button', { name, exact: true }).count() === 1, `a button named "${name}"`);
  }
});

await step('on a 390 px phone nothing is wider than the screen', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await open();
  const l = await layout();
  check(l.page <= l.viewport && l.out.length === 0 && l.cut.length === 0,
    `page ${l.page} px in a ${l.viewport} px viewport; outside: ${l.out.join(', ') || 'none'}; cut: ${l.cut.join(', ') || 'none'}`);
  await screenshot(page, 'commands-390-phone.png', page.locator('#commands'));
  await page.setViewportSize({ width: 460, height: 1100 });
});

await step('tab order: pause/resume, pace, presets, then gust, fault, mass, move to', async () => {
  await open('&w=380');
  await page.evaluate(() => window.cmds.focus());
  const order = [];
  for (let k = 0; k < 20; k++) {
    order.push(await page.evaluate(() => { const a = document.activeElement; return a?.dataset?.testid || a?.id || a?.tagName; }));
    await page.keyboard.press('Tab');
  }
  info(order.join(' > '));
  const expected = ['cmd-pause', 'cmd-pace', 'cmd-preset-fault', 'cmd-preset-gust', 'c-gust-dir', 'c-gust-accel', 'c-gust-dur', 'cmd-gust',
    'c-fault-rotor', 'c-fault-eff', 'cmd-fault', 'c-mass-scale', 'cmd-mass', 'c-sp-x', 'c-sp-y', 'c-sp-z', 'c-sp-psi', 'c-sp-blend', 'cmd-setpoint'];
  check(JSON.stringify(order.slice(0, expected.length)) === JSON.stringify(expected),
    'focus() then Tab: pause, pace, two presets (step x + 1 m is off: no reference yet), the four forms');
  check(await tid('cmd-preset-step').isDisabled(), '"step x + 1 m" is disabled while the reference is unknown');
  await page.evaluate(() => window.cmds.setReference({ x: 0, y: 0, z: 1, psi: 0 }));
  check(!(await tid('cmd-preset-step').isDisabled()), '... and enabled once the page gives it');
});

await step('a blank, non-numeric or out-of-range field is never sent, and is marked with the range', async () => {
  await open('&w=340');
  const cases = [
    ['c-gust-accel', '', 'cmd-gust', /^strength: required, a number in \[0, 100\] m\/s²$/],
    ['c-gust-accel', 'abc', 'cmd-gust', /^strength: "abc" is not a number in \[0, 100\] m\/s²$/],
    ['c-gust-accel', '150', 'cmd-gust', /^strength: a number in \[0, 100\] m\/s², got 150$/],
    ['c-gust-dur', '0', 'cmd-gust', /^duration: a number in \[0\.001, 600\] s, got 0$/],
    ['c-fault-eff', '1.5', 'cmd-fault', /^effectiveness: a number in \[0, 1\], got 1\.5$/],
    ['c-fault-eff', '', 'cmd-fault', /^effectiveness: required/],
    ['c-mass-scale', '', 'cmd-mass', /^mass: required, a number in \[0\.1, 10\] × nominal$/],
    ['c-mass-scale', '20', 'cmd-mass', /^mass: a number in \[0\.1, 10\] × nominal, got 20$/],
    ['c-sp-x', '2000', 'cmd-setpoint', /^x: a number in \[-1000, 1000\] m, got 2000$/],
    ['c-sp-z', '-1', 'cmd-setpoint', /^z: a number in \[0, 1000\] m, got -1$/],
    ['c-sp-z', '', 'cmd-setpoint', /^z: required/],
    ['c-sp-psi', '200', 'cmd-setpoint', /^ψ: a number in \[-180, 180\]°, got 200$/],
    ['c-sp-blend', '0', 'cmd-setpoint', /^blend: a number in \[0\.01, 600\] s, got 0$/],
  ];
  for (const [id, value, button, why] of cases) {
    const before = posts;
    const sentBefore = await page.evaluate(() => window.sent.length);
    const original = await page.inputValue(`#${id}`);
    await page.fill(`#${id}`, value);
    await tid(button).click();
    await sleep(150);
    const s = await page.evaluate((i) => {
      const e = document.getElementById(i);
      const err = e.parentElement.querySelector('[data-testid="error"]');
      return { cls: e.classList.contains('invalid'), aria: e.getAttribute('aria-invalid'), err: err?.textContent ?? '', focus: document.activeElement === e,
        visible: !!err && err.getBoundingClientRect().height > 0 };
    }, id);
    const sent = (await page.evaluate(() => window.sent.length)) - sentBefore;
    check(posts === before && sent === 0 && s.cls && s.aria === 'true' && why.test(s.err) && s.visible && s.focus,
      `${id} = "${value}": nothing sent (${posts - before} requests), marked, focused, "${s.err}"`);
    await page.fill(`#${id}`, original);  // editing clears it
    const cleared = await page.evaluate((i) => {
      const e = document.getElementById(i);
      return !e.classList.contains('invalid') && !e.hasAttribute('aria-invalid') && e.parentElement.querySelector('[data-testid="error"]').textContent === '';
    }, id);
    if (!cleared) check(false, `${id}: editing clears the mark`);
  }
  check(true, 'editing each field cleared its mark');
  await page.fill('#c-gust-accel', '');
  await page.fill('#c-gust-dur', '');
  await tid('cmd-gust').click();
  const first = await page.evaluate(() => [document.activeElement.id, document.querySelectorAll('#commands .invalid').length]);
  check(first[0] === 'c-gust-accel' && first[1] === 2 && posts === 0, `two blanks: both marked, focus on the first (${first}), still nothing sent`);
  await screenshot(page, 'commands-340-invalid.png', page.locator('#commands'));
  check((await events('gust')).length === 0, 'the run received no gust');
});

await step('Enter in a field sends its form; the ack shows with the simulated time', async () => {
  await open('&w=340');
  await page.selectOption('#c-gust-dir', '0,1,0');
  await page.fill('#c-gust-accel', '3');
  await page.fill('#c-gust-dur', '1');
  await page.press('#c-gust-dur', 'Enter');
  const ev = await until('a gust event', async () => (await events('gust'))[0], 10000, 200);
  check(ev.detail === '[0, 3, 0] m/s^2 for 1 s', `the run got the gust typed: ${ev.detail}`);
  const text = await until('the ack', async () => { const t = await result(); return /applied/.test(t) ? t : null; }, 5000);
  check(/^gust: applied at t = \d+\.\d{3} s/.test(text), `cmd-result: ${text}`);
});

await step('a refusal from the server marks the field it names', async () => {
  await page.evaluate(() => { window.tamper = (b) => (b.command === 'mass' ? { ...b, scale: 50 } : b); });
  await page.fill('#c-mass-scale', '1.2');
  await tid('cmd-mass').click();
  const err = await until('the mass field marked', () => page.evaluate(() => {
    const e = document.getElementById('c-mass-scale');
    return e.classList.contains('invalid') ? e.parentElement.querySelector('[data-testid="error"]').textContent : null;
  }), 5000);
  check(/must be in \[0\.1, 10\], got 50/.test(err), `the server's detail next to the field: ${err}`);
  check(/^mass: refused: \/scale: must be in \[0\.1, 10\], got 50/.test(await result()), `cmd-result: ${await result()}`);
  await page.evaluate(() => { window.tamper = (b) => b; });
});

await step('pause: PAUSED shows, pause disables itself, resume is the one enabled; space toggles', async () => {
  check(await tid('cmd-paused').isHidden(), 'no PAUSED badge while running');
  check(!(await tid('cmd-pause').isDisabled()) && await tid('cmd-resume').isDisabled(), 'running: pause enabled, resume disabled');
  await tid('cmd-pause').focus();
  await page.keyboard.press('Enter');
  await until('PAUSED visible', () => tid('cmd-paused').isVisible(), 5000);
  check(await tid('cmd-pause').isDisabled() && !(await tid('cmd-resume').isDisabled()), 'paused: pause disabled, resume enabled');
  check(await page.evaluate(() => document.activeElement?.dataset.testid) === 'cmd-resume', 'focus moved to resume');
  check(JSON.stringify(await page.evaluate(() => window.pausedChanges)) === '[true]', 'onPausedChange(true)');
  check((await api.run(runId)).paused === true, 'the server says the run is paused');
  await screenshot(page, 'commands-paused.png', page.locator('#commands'));
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press(' ');
  await until('PAUSED hidden', () => tid('cmd-paused').isHidden(), 5000);
  check(!(await tid('cmd-pause').isDisabled()) && await tid('cmd-resume').isDisabled(), 'space resumed: pause enabled again');
  check((await api.run(runId)).paused === false, 'the server says the run runs');
  await page.keyboard.press(' ');
  await until('PAUSED again', () => tid('cmd-paused').isVisible(), 5000);
  check((await api.run(runId)).paused === true, 'space paused it again');
  await page.evaluate(() => window.cmds.setPaused(false));  // the page learned otherwise
  check(await tid('cmd-paused').isHidden() && await tid('cmd-resume').isDisabled(), 'setPaused(false) hides PAUSED');
  await page.evaluate(() => window.cmds.setPaused(true));
  await tid('cmd-resume').click();
  await until('resumed', async () => (await api.run(runId)).paused === false, 5000);
  const changes = await until('the resume ack', () => page.evaluate(() => (window.pausedChanges.length === 4 ? window.pausedChanges : null)), 5000)
    .catch(() => page.evaluate(() => window.pausedChanges));
  check(JSON.stringify(changes) === '[true,false,true,false]', `onPausedChange followed every ack (${JSON.stringify(changes)})`);
});

await step('a late ack: the run\'s pause event came first, so the next space resumes and the old ack changes nothing', async () => {
  await page.evaluate(() => { document.activeElement.blur(); window.holdAcks = true; window.sent.length = 0; });
  await page.keyboard.press(' ');
  await until('the server paused', async () => (await api.run(runId)).paused === true, 5000);
  await until('the pause ack held', () => page.evaluate(() => window.heldAcks.length === 1), 5000);
  await page.evaluate(() => window.cmds.setPaused(true));  // as the page's stream delivers the pause event
  await page.keyboard.press(' ');
  const sent = await until('the resume sent', () => page.evaluate(() => (window.sent.length === 2 ? window.sent.map((b) => b.command) : null)), 5000)
    .catch(() => page.evaluate(() => window.sent.map((b) => b.command)));
  check(JSON.stringify(sent) === '["pause","resume"]', `space during the late ack sent resume (${JSON.stringify(sent)})`);
  await until('the server resumed', async () => (await api.run(runId)).paused === false, 5000);
  await page.evaluate(() => window.cmds.setPaused(false));  // the resume event
  await page.evaluate(() => { window.holdAcks = false; for (const release of window.heldAcks.splice(0)) release(); });
  await sleep(300);
  check(await page.evaluate(() => window.cmds.paused) === false && await tid('cmd-paused').isHidden(),
    'the late pause ack did not mark the running run paused');
  check(!(await tid('cmd-pause').isDisabled()), 'pause is enabled: the next press pauses');
});

await step('g sends the gust form; the presets; pace', async () => {
  const n = (await events('gust')).length;
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press('g');
  await until('one more gust', async () => (await events('gust')).length === n + 1, 10000, 200);
  check(true, `g sent the gust form (${n + 1} gusts)`);
  await page.fill('#c-gust-accel', '');
  await page.evaluate(() => document.activeElement.blur());
  const before = posts;
  await page.keyboard.press('g');
  await sleep(300);
  check(posts === before && await page.evaluate(() => document.activeElement.id) === 'c-gust-accel', 'g with a blank strength sends nothing and focuses it');
  await page.fill('#c-gust-accel', '2');

  await tid('cmd-preset-fault').click();
  const fault = await until('a fault event', async () => (await events('fault'))[0], 10000, 200);
  check(fault.detail === 'rotor 3 effectiveness 0', `"lose rotor 3": ${fault.detail}`);
  await tid('cmd-preset-gust').click();
  await until('the preset gust', async () => (await events('gust')).some((e) => e.detail === '[2, 0, 0] m/s^2 for 1 s'), 10000, 200);
  check(true, '"gust +x 2 m/s² for 1 s" sent [2, 0, 0] for 1 s');

  await page.selectOption('[data-testid="cmd-pace"]', '2');
  await until('the pace ack', async () => /^pace: applied/.test(await result()), 5000);
  check((await api.run(runId)).events.some((e) => e.kind === 'pace'), 'the run has a pace event');
  await page.evaluate(() => window.cmds.setPace(3));
  check(await page.inputValue('#c-pace') === '3', 'setPace(3) shows a pace not in the list');
});

await step('move to: blend and ψ in degrees sent, onTarget on the ack, then "step x + 1 m"', async () => {
  await page.fill('#c-sp-x', '0.5');
  await page.fill('#c-sp-y', '-0.5');
  await page.fill('#c-sp-z', '1.5');
  await page.fill('#c-sp-psi', '90');
  await page.fill('#c-sp-blend', '3');
  await tid('cmd-setpoint').click();
  const sp = await until('a setpoint event', async () => (await events('setpoint'))[0], 10000, 200);
  // The event quotes each number as the shortest text that reads back exactly: 90° is π/2 rad.
  check(sp.detail === `x 0.5 m, y -0.5 m, z 1.5 m, psi ${Math.PI / 2} rad over 3 s`, `the run got it: ${sp.detail}`);
  const targets = await until('onTarget', () => page.evaluate(() => (window.targets.length ? window.targets : null)), 5000);
  check(JSON.stringify(targets) === '[{"x":0.5,"y":-0.5,"z":1.5}]', `onTarget(${JSON.stringify(targets)})`);
  await page.evaluate(() => window.cmds.setReference({ x: 0.5, y: -0.5, z: 1.5, psi: Math.PI / 2 }));
  await tid('cmd-preset-step').click();
  await until('a second setpoint', async () => (await events('setpoint')).length === 2, 10000, 200);
  const step2 = (await events('setpoint'))[1];
  check(step2.detail === `x 1.5 m, y -0.5 m, z 1.5 m, psi ${Math.PI / 2} rad over 2 s`, `"step x + 1 m": ${step2.detail}`);
});

await step('no live run: everything off, shortcuts not taken; a refusal with no field shows in cmd-result', async () => {
  await page.evaluate(() => window.cmds.setEnabled(false));
  const on = await page.$$eval('#commands button, #commands #c-pace', (b) => b.filter((x) => !x.disabled).map((x) => x.dataset.testid || x.id));
  check(on.length === 0, `every button and the pace off (${on.join(', ') || 'none on'})`);
  check(await page.evaluate(() => window.cmds.shortcut(' ') === false && window.cmds.shortcut('g') === false), 'shortcut() returns false');
  await page.evaluate(() => window.cmds.focus());
  check(await page.evaluate(() => document.activeElement.id) === 'c-gust-dir', 'focus() goes to the first enabled control');
  await api.post(`/api/runs/${runId}/cancel`);
  await api.waitFinished(runId);
  await page.evaluate(() => window.cmds.setEnabled(true));
  await tid('cmd-mass').click();
  const text = await until('the refusal', async () => { const t = await result(); return /refused/.test(t) ? t : null; }, 5000);
  const marked = await page.$$eval('#commands .invalid', (e) => e.length);
  check(/^mass: refused: /.test(text) && marked === 0, `cmd-result: "${text}", no field marked`);
});

await step('clean console, nothing outside the server', async () => {
  check(consoleErrors.filter((e) => !/Failed to load resource/.test(e)).length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request leaves the server (${outside.join(', ')})`);
});

await finish();
