// The dashboard as a class and a student use it (issue 11): presentation mode fits a 1280 × 720
// projector; a replay draws the whole run and one playhead moves every plot and the 3D view; no
// y tick label is clipped (measured with the canvas's own text metrics); nothing is wider than a
// 390 px phone and a launch brings the run into view; the panel arrangement survives a reload.
// Screenshots at the three sizes are written to docs/img/ (shown in the README).
//   node classroom_test.mjs <octosim> <repo-root>
import { copyFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import {
  check, finish, info, loadDashboard, openBrowser, rest, root, screenshot, shots, shown, sleep, startServer, step, until,
} from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const docs = join(root, 'docs', 'img');
mkdirSync(docs, { recursive: true });

// A finished paper run with a rotor fault, and a hover run whose yaw stays within a few mrad of
// zero on both sides (the small negative tick labels that used to lose their minus sign).
const paper = await api.launch({ scenario: 'paper', name: 'paper, rotor 3 lost', duration: 40, pace: 0,
  faults: [{ t: 20, rotor: 3, effectiveness: 0 }] });
const hover = await api.launch({ scenario: 'hover', name: 'hover, gusty', duration: 20, pace: 0,
  faults: [{ t: 5, rotor: 2, effectiveness: 0.5, known_to_allocator: false }] });
await api.waitFinished(paper.id);
await api.waitFinished(hover.id);
const paperTel = await api.telemetry(paper.id, '&every=1');

const { page, consoleErrors, outside, context } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });

/** What the charts hold: per chart its id, x range, series lengths and finite counts. */
const chartsHeld = () => page.evaluate(() => window.octosim.plots.charts.map((c) => ({
  id: c.spec.id,
  n: c.u.data[0].length,
  t0: c.u.data[0][0],
  t1: c.u.data[0][c.u.data[0].length - 1],
  lengths: c.u.data.slice(1).map((s) => s.length),
  finite: c.u.data.slice(1).map((s) => { let k = 0; for (const v of s) if (Number.isFinite(v)) k++; return k; }),
})));

const times = () => page.evaluate(() => ({
  plots: Number(document.querySelector('[data-testid="plots"]').dataset.t),
  view: Number(document.querySelector('[data-testid="view3d"]').dataset.t),
  playhead: Number(document.querySelector('[data-testid="playhead"]').dataset.t),
}));

async function openReplay(id) {
  await page.goto(`${srv.base}/#run=${id}`);
  await page.reload();
  await until('the replay loaded', async () => {
    const s = await shown(page);
    return s.run === id && s.rows > 0 && /REPLAY/.test(await page.textContent('[data-testid="run-state"]'));
  }, 15000);
  await sleep(500);
}

await step('replay: the whole run is drawn at once, and one playhead moves every plot and the 3D view', async () => {
  await loadDashboard(page, srv);
  await openReplay(paper.id);
  const lastT = paperTel.rows.at(-1)[0];
  const held = await chartsHeld();
  info(held.map((c) => `${c.id}: ${c.n} points, t ${c.t0}..${c.t1}`).join('; '));
  check(held.length >= 4, `the run's charts are built (${held.map((c) => c.id).join(', ')})`);
  check(held.every((c) => c.t0 === paperTel.rows[0][0] && c.t1 === lastT),
    `at t = 0 every chart already spans the whole run, ${paperTel.rows[0][0]}..${lastT} s`);
  check(held.every((c) => c.lengths.every((l) => l === c.n) && c.finite.every((f) => f === c.n)),
    'every series has a finite value at every point');
  const before = await times();
  check(before.plots === before.view && before.view === before.playhead, `plots, 3D and playhead agree at the start (t = ${before.view})`);

  // Click at 25 % of the position chart's width: the playhead goes to that time.
  const over = page.locator('[data-plot="plot-position"] .u-over');
  const box = await over.boundingBox();
  const want = await page.evaluate((fx) => {
    const c = window.octosim.plots.charts.find((x) => x.spec.id === 'plot-position');
    return c.u.posToVal(fx * c.u.over.clientWidth, 'x');
  }, 0.25);
  await page.mouse.click(box.x + 0.25 * box.width, box.y + box.height / 2);
  const a = await until('the playhead at the click', async () => { const t = await times(); return Math.abs(t.playhead - want) < 0.05 ? t : null; }, 5000);
  await sleep(200);
  const a2 = await times();
  const s = await shown(page);
  check(Math.abs(a.playhead - want) < 0.05, `a click on a plot moves the playhead there (${a.playhead.toFixed(3)} s, clicked at ${want.toFixed(3)} s)`);
  check(a2.plots === a2.playhead && Math.abs(a2.view - a2.playhead) < 0.011,
    `plots' data-t ${a2.plots} and the 3D view's ${a2.view} moved together`);
  const row = paperTel.rows.find((r) => r[0] === s.t);
  const col = (n) => paperTel.columns.indexOf(n);
  check(!!row && row[col('x')] === s.x && row[col('z')] === s.z, `the 3D view shows the stored row at ${s.t} s`);
  const afterClick = await chartsHeld();
  check(JSON.stringify(afterClick) === JSON.stringify(held), 'every series is still whole after the playhead moved');

  // Drag along the yaw chart: the playhead follows the pointer.
  await page.locator('[data-plot="plot-yaw"]').scrollIntoViewIfNeeded();
  const yaw = await page.locator('[data-plot="plot-yaw"] .u-over').boundingBox();
  await page.mouse.move(yaw.x + 0.3 * yaw.width, yaw.y + yaw.height / 2);
  await page.mouse.down();
  await page.mouse.move(yaw.x + 0.6 * yaw.width, yaw.y + yaw.height / 2, { steps: 5 });
  await page.mouse.move(yaw.x + 0.8 * yaw.width, yaw.y + yaw.height / 2, { steps: 5 });
  await page.mouse.up();
  await sleep(200);
  const d = await times();
  check(d.playhead > a.playhead + 0.3 * lastT, `dragging on a plot drags the playhead (${a.playhead.toFixed(2)} -> ${d.playhead.toFixed(2)} s)`);

  // The scrubber and the keyboard move the same playhead.
  await page.getByTestId('scrubber').fill('10');
  await until('data-t at 10 s', async () => Math.abs((await times()).view - 10) < 0.02, 5000);
  await page.locator('#main').focus();
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('Shift+ArrowRight');
  await sleep(150);
  const k = await times();
  check(k.playhead > 10.9 && k.playhead < 11.2 && k.plots === k.playhead, `→ and Shift+→ step the playhead (10 -> ${k.playhead.toFixed(3)} s)`);
  const afterAll = await chartsHeld();
  check(JSON.stringify(afterAll) === JSON.stringify(held), 'every series is still whole after scrubbing and stepping');

  // Play at 4×.
  await page.selectOption('[data-testid="replay-speed"]', '4');
  await page.click('[data-testid="replay-play"]');
  await sleep(1000);
  const p = await times();
  await page.click('[data-testid="replay-play"]');
  check(p.playhead > k.playhead + 2 && p.plots === p.playhead && Math.abs(p.view - p.plots) < 0.011, `play advances the one playhead (${k.playhead.toFixed(2)} -> ${p.playhead.toFixed(2)} s)`);
});

await step('events: a mark on every plot, a list, click to jump', async () => {
  const evs = await page.$$eval('[data-testid="events"] .ev', (b) => b.map((x) => ({ kind: x.dataset.kind, t: Number(x.dataset.t) })));
  const stored = (await api.run(paper.id)).events.filter((e) => e.kind !== 'pace');
  check(evs.length === stored.length && evs.every((e, i) => e.kind === stored[i].kind && Math.abs(e.t - stored[i].t) < 1e-9),
    `the events list is the run's events (${evs.map((e) => `${e.kind}@${e.t}`).join(', ')})`);
  const fault = page.locator('[data-testid="events"] .ev[data-kind="fault"]').first();
  await fault.click();
  await sleep(200);
  const t = await times();
  const faultT = stored.find((e) => e.kind === 'fault').t;
  const after = paperTel.rows.find((r) => r[0] > faultT + 1e-9)[0];
  check(t.playhead === after, `clicking the fault puts the playhead on the first row after it (${t.playhead} s; the fault at ${faultT} s)`);
  await sleep(200);
  const F3 = Number(await page.getAttribute('[data-testid="thrust-3"]', 'data-effectiveness'));
  check(F3 === 0 && await page.$eval('[data-testid="thrust-3"]', (e) => e.classList.contains('degraded')),
    'at the fault, rotor 3\'s bar is marked failed');
  await page.getByTestId('scrubber').fill('5');
  await sleep(200);
  check(!(await page.$eval('[data-testid="thrust-3"]', (e) => e.classList.contains('degraded'))), 'before the fault it is not');
});

await step('no y tick label is clipped (text metrics of the axis font), negative ones included', async () => {
  const measure = () => page.evaluate(() => {
    const cv = document.createElement('canvas').getContext('2d');
    return window.octosim.plots.charts.map((c) => {
      const ax = c.u.axes[1];
      cv.font = ax.font[0];
      const room = ax._size - (ax.ticks.show ? ax.ticks.size : 0) - ax.gap;
      const labels = (ax._values ?? []).filter((v) => v != null).map(String);
      const widest = Math.max(0, ...labels.map((v) => cv.measureText(v).width / devicePixelRatio));
      return { id: c.spec.id, labels, widest, room, h: c.u.height, bh: c.body.clientHeight + '/' + c.u.root.querySelector('.u-legend').offsetHeight + '/' + c.u.width };
    });
  });
  const all = [];
  for (const id of [paper.id, hover.id]) {
    await openReplay(id);
    all.push(...(await measure()).map((m) => ({ ...m, run: id })));
  }
  for (const m of all) check(m.widest <= m.room + 0.01, `${m.run.slice(-4)} ${m.id}: widest label ${m.widest.toFixed(1)} px fits ${m.room.toFixed(1)} px (${m.labels.join(' ')}; chart ${m.h} px high, ${m.bh})`);
  const negYaw = all.filter((m) => m.id === 'plot-yaw' && m.labels.some((l) => /^[−-]0\.\d/.test(l)));
  check(negYaw.length > 0, `a ψ plot with small negative labels was among them (${negYaw.map((m) => m.labels.join(' ')).join(' | ')})`);
  check(all.every((m) => m.labels.every((l) => !l.startsWith('-'))), 'negative labels carry a real minus sign (U+2212)');
});

await step('presentation at 1280 × 720: the 3D view, two plots and the thrust bars on one screen', async () => {
  await openReplay(paper.id);
  await page.click('[data-testid="presentation"]');
  await sleep(600);
  const boxes = await page.evaluate(() => {
    const r = (el) => { const b = el.getBoundingClientRect(); return { l: b.left, t: b.top, r: b.right, b: b.bottom, w: b.width, h: b.height }; };
    const plots = [...document.querySelectorAll('[data-testid="plots"] .panel[data-panel^="plot-"]')]
      .filter((p) => getComputedStyle(p).display !== 'none').map((p) => r(p.querySelector('.u-wrap') ?? p));
    return { view: r(document.querySelector('[data-testid="view3d"]')), thrusts: r(document.querySelector('[data-testid="thrusts"]')),
      plots, vw: innerWidth, vh: innerHeight, side: getComputedStyle(document.querySelector('#side')).display,
      pressed: document.querySelector('[data-testid="presentation"]').getAttribute('aria-pressed') };
  });
  const inside = (b) => b.w > 50 && b.h > 50 && b.l >= 0 && b.t >= 0 && b.r <= boxes.vw + 0.5 && b.b <= boxes.vh + 0.5;
  info(JSON.stringify(boxes));
  check(boxes.pressed === 'true' && boxes.side === 'none', 'presentation is on and the sidebar hidden');
  check(inside(boxes.view), `the 3D view is inside the viewport (${JSON.stringify(boxes.view)})`);
  check(inside(boxes.thrusts), `the thrust bars are inside the viewport (${JSON.stringify(boxes.thrusts)})`);
  check(boxes.plots.length === 3 && boxes.plots.every(inside), `three plots (position, tracking error, attitude), all inside the viewport (${JSON.stringify(boxes.plots)})`);
  await page.getByTestId('scrubber').fill('30');
  await page.evaluate(() => window.scrollTo(0, 0));
  await sleep(700);
  await screenshot(page, 'dashboard-1280x720.png');
  copyFileSync(join(shots, 'dashboard-1280x720.png'), join(docs, 'dashboard-1280x720.png'));
  await page.keyboard.press('p');
  await sleep(300);
  check(await page.getAttribute('[data-testid="presentation"]', 'aria-pressed') === 'false', 'p toggles presentation off');
});

await step('the panel arrangement is kept in the browser, and can be reset', async () => {
  await openReplay(paper.id);
  const order = () => page.$$eval('[data-testid="plots"] > .panel:not([hidden])', (p) => p.map((x) => x.dataset.panel));
  const before = await order();
  await page.click('#arrange');
  await page.click('.panel[data-panel="plot-yaw"] .ptools [data-act="earlier"]');
  await page.click('.panel[data-panel="plot-yaw"] .ptools [data-act="wider"]');
  const moved = await order();
  const span = await page.$eval('.panel[data-panel="plot-yaw"]', (e) => e.style.gridColumn);
  await page.reload();
  await until('reloaded', async () => (await shown(page)).rows > 0, 15000);
  const kept = await order();
  const spanKept = await page.$eval('.panel[data-panel="plot-yaw"]', (e) => e.style.gridColumn);
  check(moved.indexOf('plot-yaw') === before.indexOf('plot-yaw') - 1 && JSON.stringify(kept) === JSON.stringify(moved) && spanKept === span,
    `moved and widened yaw (${before.indexOf('plot-yaw')} -> ${moved.indexOf('plot-yaw')}, ${span}) survives a reload`);
  await page.click('#layout-reset');
  check(JSON.stringify(await order()) === JSON.stringify(before), 'reset layout puts it back');
  await page.click('#arrange');
});

await step('live commands from the keyboard: focus after Launch, a few Tabs, nothing blank sent, a visible PAUSED', async () => {
  await page.goto(`${srv.base}/`);
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0);
  const sent = [];
  page.on('websocket', (ws) => ws.on('framesent', (f) => { if (typeof f.payload === 'string' && f.payload.includes('"command"')) sent.push(JSON.parse(f.payload)); }));
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.fill('#f-duration', '120');
  await page.fill('#f-name', 'keyboard');
  await page.click('[data-testid="launch"]');
  await until('LIVE', async () => { const s = await shown(page); return /LIVE/.test(s.state) && s.t > 0.3; }, 10000);
  const launchedId = (await shown(page)).run;
  const launchedRun = await api.run(launchedId);
  check(launchedRun.name === 'keyboard' && /keyboard/.test((await shown(page)).state), `the name typed at launch is the run's (${launchedRun.name}) and the header shows it`);
  await until('the run listed by its name', async () => /keyboard/.test(await page.textContent(`[data-testid="runs"] tr[data-run-id="${launchedId}"]`)), 5000);
  const inPanel = await page.evaluate(() => !!document.activeElement.closest('[data-panel="commands"]'));
  check(inPanel, `after Launch the focus is in the live commands panel (${await page.evaluate(() => document.activeElement.outerHTML.slice(0, 80))})`);
  // From there, Tab by Tab: which controls come first.
  const reached = {};
  const first = await page.evaluate(() => document.activeElement.dataset.testid ?? document.activeElement.id);
  reached[first] = 0;
  for (let k = 1; k <= 40; k++) {
    await page.keyboard.press('Tab');
    const id = await page.evaluate(() => document.activeElement.dataset.testid || document.activeElement.id || document.activeElement.tagName);
    if (!(id in reached)) reached[id] = k;
  }
  info('Tabs from the live panel:', JSON.stringify(reached));
  for (const id of ['cmd-pause', 'cmd-pace', 'cmd-preset-gust', 'cmd-preset-fault']) {
    check(reached[id] !== undefined && reached[id] <= 5, `${id} within 5 Tabs (${reached[id]})`);
  }
  for (const id of ['cmd-gust', 'cmd-fault', 'cmd-mass', 'cmd-setpoint']) check(reached[id] !== undefined, `${id} reachable by Tab (${reached[id]})`);

  // A blank field is refused in the page: no command leaves it, the field is marked.
  const before = sent.length;
  await page.fill('#c-gust-accel', '');
  await page.click('[data-testid="cmd-gust"]');
  await page.fill('#c-mass-scale', 'abc');
  await page.click('[data-testid="cmd-mass"]');
  await sleep(500);
  check(sent.length === before, `blank strength and "abc" mass sent nothing (${sent.length - before} sent)`);
  check(await page.$eval('#c-gust-accel', (e) => e.classList.contains('invalid') && e.getAttribute('aria-invalid') === 'true'), 'the blank field is marked invalid');
  check(await page.$eval('#c-mass-scale', (e) => e.classList.contains('invalid')), 'the non-number is marked invalid');
  await page.fill('#c-gust-accel', '2');
  await page.fill('#c-mass-scale', '1.2');

  // Pause: PAUSED shows, pause disables itself, resume is the way back; space does the same.
  check(await page.getByTestId('paused').isHidden(), 'no PAUSED while flying');
  await page.click('[data-testid="cmd-pause"]');
  await until('PAUSED', () => page.getByTestId('paused').isVisible(), 5000);
  check(await page.getByTestId('cmd-pause').isDisabled() && !(await page.getByTestId('cmd-resume').isDisabled()), 'while paused, pause is disabled and resume enabled');
  check(/paused/.test(await page.textContent('[data-testid="run-state"]')), `the header says paused (${await page.textContent('[data-testid="run-state"]')})`);
  const a = await shown(page);
  await sleep(800);
  check((await shown(page)).t === a.t, 'and the run is paused');
  await page.locator('#main').focus();
  await page.keyboard.press('Space');
  await until('PAUSED gone', () => page.getByTestId('paused').isHidden(), 5000);
  check(!(await page.getByTestId('cmd-pause').isDisabled()), 'space resumes: pause enabled again');
  await page.keyboard.press('g');
  await until('the gust event', async () => (await page.$$('[data-testid="events"] .ev[data-kind="gust"]')).length === 1, 5000);
  check(sent.filter((m) => m.command === 'gust').length === 1, 'g sends one gust, with the fields as set');

  // Look back while it flies: the playhead stays put, the plots keep growing; End returns to live.
  await page.getByTestId('scrubber').fill('0.5');
  await sleep(300);
  const r0 = await shown(page);
  await sleep(1200);
  const r1 = await shown(page);
  check(r0.t === r1.t && Math.abs(r1.t - 0.5) < 0.05 && r1.rows > r0.rows && /reviewing/.test(r1.state),
    `scrubbed back while live: the view stays at ${r1.t} s while the plots grow (${r0.rows} -> ${r1.rows} rows), header "${r1.state}"`);
  check(await page.getAttribute('[data-testid="playhead"]', 'data-follow') === 'no', 'the playhead no longer follows');
  await page.locator('#main').focus();
  await page.keyboard.press('End');
  await sleep(600);
  const r2 = await shown(page);
  check(r2.t > r1.t + 0.5 && /^LIVE ·/.test(r2.state) && !/reviewing/.test(r2.state) &&
    await page.getAttribute('[data-testid="playhead"]', 'data-follow') === 'yes', `End: back to live (t = ${r2.t} s, "${r2.state}")`);

  // A pace change is an event, listed only when asked and not drawn on the plots by default.
  await page.selectOption('[data-testid="cmd-pace"]', '2');
  await until('the pace event', () => page.evaluate(() => window.octosim.eventsList.some((e) => e.kind === 'pace')), 5000);
  await sleep(200);
  const paceShown = () => page.evaluate(() => ({ list: document.querySelectorAll('[data-testid="events"] .ev[data-kind="pace"]').length,
    plots: window.octosim.plots.hiddenKinds.has('pace') }));
  const p0 = await paceShown();
  check(p0.list === 0 && p0.plots, 'the pace change is neither listed nor drawn by default');
  await page.click('[data-testid="events"] .ev-chip[data-kind="pace"]');
  const p1 = await paceShown();
  check(p1.list === 1 && !p1.plots, 'its chip shows it in the list and on the plots');
  const live = (await shown(page)).run;
  await api.post(`/api/runs/${live}/cancel`).catch(() => {});
});

await step('compare opens its own view, says what differs between the runs', async () => {
  const clean = await api.launch({ scenario: 'paper', name: 'paper, clean', duration: 40, pace: 0 });
  await api.waitFinished(clean.id);
  await page.goto(`${srv.base}/`);
  await page.reload();
  await until('both runs listed', async () => (await page.$$(`[data-testid="runs"] tr[data-run-id="${clean.id}"], [data-testid="runs"] tr[data-run-id="${paper.id}"]`)).length === 2, 10000);
  for (const id of [paper.id, clean.id]) await page.check(`[data-testid="runs"] tr[data-run-id="${id}"] [data-testid="compare-pick"]`);
  await page.click('[data-testid="compare"]');
  await until('the comparison', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === `${paper.id},${clean.id}`, 15000);
  check(await page.getAttribute('[data-testid="tab-compare"]', 'aria-selected') === 'true', 'the Compare view is selected');
  const top = await page.$eval('[data-testid="compare-result"]', (e) => e.getBoundingClientRect().top);
  check(top >= 0 && top < 200, `the comparison starts at the top of the page (${top.toFixed(0)} px), not 1550 px down`);
  const warn = await page.textContent('[data-testid="compare-warning"]');
  check(/fault/.test(warn) && /rotor 3/.test(warn), `a warning says that one run lost a rotor and the other did not ("${warn.trim().slice(0, 140)}")`);
  const diff = await page.textContent('[data-testid="config-diff"]');
  check(/\/faults/.test(diff), `the config difference lists /faults (${diff.trim().slice(0, 120)})`);
});

await step('1920 × 1080: screenshot', async () => {
  await page.setViewportSize({ width: 1920, height: 1080 });
  await openReplay(paper.id);
  await page.getByTestId('scrubber').fill('30');
  await page.evaluate(() => window.scrollTo(0, 0));
  await sleep(700);
  await screenshot(page, 'dashboard-1920x1080.png');
  copyFileSync(join(shots, 'dashboard-1920x1080.png'), join(docs, 'dashboard-1920x1080.png'));
});

await step('390 × 844 phone: one column, nothing wider than the screen; a launch brings the run into view', async () => {
  const phone = await context.newPage();
  await phone.setViewportSize({ width: 390, height: 844 });
  phone.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));
  await phone.goto(`${srv.base}/#run=${paper.id}`);
  await phone.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0);
  await until('the replay on the phone', () => phone.evaluate(() => Number(document.querySelector('[data-testid="plots"]').dataset.rows) > 0), 15000);
  await sleep(500);
  const wide = await phone.evaluate(() => {
    const out = [];
    for (const el of document.querySelectorAll('body *')) {
      const b = el.getBoundingClientRect();
      if (b.width === 0 || b.height === 0) continue;
      if (b.left < -0.5 || b.right > innerWidth + 0.5) out.push(`${el.tagName.toLowerCase()}${el.id ? '#' + el.id : ''}.${el.className} ${b.left.toFixed(0)}..${b.right.toFixed(0)}`);
    }
    return { out, scrollWidth: document.documentElement.scrollWidth, vw: innerWidth };
  });
  check(wide.scrollWidth <= wide.vw, `the page is ${wide.scrollWidth} px wide on a ${wide.vw} px screen`);
  check(wide.out.length === 0, `no element sticks out of the screen (${wide.out.slice(0, 8).join('; ')})`);
  await phone.screenshot({ path: join(docs, 'dashboard-390x844.png') });
  await phone.selectOption('[data-testid="scenario"]', 'hover');
  await phone.fill('#f-duration', '30');
  await phone.click('[data-testid="launch"]');
  await until('the live run on the phone', () => phone.evaluate(() => /LIVE/.test(document.querySelector('[data-testid="run-state"]').textContent)), 10000);
  await sleep(800);
  const v = await phone.evaluate(() => { const b = document.querySelector('[data-testid="view3d"]').getBoundingClientRect(); return { top: b.top, bottom: b.bottom, vh: innerHeight }; });
  check(v.top < v.vh && v.bottom > 0, `after Launch the 3D view is on screen (top ${v.top.toFixed(0)} px of ${v.vh})`);
  const live = await phone.evaluate(() => document.querySelector('[data-testid="view3d"]').dataset.run);
  await api.post(`/api/runs/${live}/cancel`).catch(() => {});
  await phone.close();
});

await step('no console errors, nothing outside the server', async () => {
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await finish();
