// The controller panel (issue 14) on a real server: opened during a live paper run, its numbers
// (the input markers' grades, the rule grid's firing, F̂'s type-reduced interval) equal the
// internals of the step it shows, both as streamed live and as GET /api/runs/{id}/internals gives
// them after the run, to 1e-9; the heat map and θ change while flying; the panel stops asking
// when collapsed; with the playhead moved back it shows that row (from the API) and then follows
// the stream again; the rule grid works from the keyboard; in the replay the scrubber moves it
// (data-t changes, values equal the API's); the page's work per frame with the panel open is
// measured; the footprint comparison launches the four runs and opens the compare view; a
// screenshot of the panel goes to docs/img/internals-panel.png.
//   node internals_test.mjs <octosim> <repo-root>
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import {
  check, finish, info, loadDashboard, openBrowser, rest, root, screenshot, sleep, startServer, step, until,
} from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
const near = (a, b, tol = 1e-9) => (a === null || b === null ? a === b : Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)));
const num = (s) => (s === undefined || s === null || s === '' ? null : Number(s));

// Every internals message the page receives, and what it sends about them.
const live = new Map();   // "axis t" -> message
const sent = [];
page.on('websocket', (ws) => {
  ws.on('framereceived', (f) => {
    if (typeof f.payload !== 'string' || !f.payload.includes('"internals"')) return;
    try { const m = JSON.parse(f.payload); if (m.type === 'internals') live.set(`${m.axis} ${m.t}`, m); } catch { /* not JSON */ }
  });
  ws.on('framesent', (f) => {
    if (typeof f.payload === 'string' && f.payload.includes('"internals"')) sent.push({ at: Date.now(), m: JSON.parse(f.payload) });
  });
});

/** What the panel shows, read in one go: data-t everywhere, the markers, the 49 cells, F̂'s interval. */
async function panelState() {
  return page.evaluate(() => {
    const q = (s) => document.querySelector(s);
    const panel = q('[data-testid="internals"]');
    const markers = [...panel.querySelectorAll('[data-testid^="mf-marker-"]')].map((m) => ({
      name: m.dataset.testid.slice('mf-marker-'.length), t: m.dataset.t, value: m.dataset.value,
      upper: Array.from({ length: 7 }, (_, k) => m.getAttribute(`data-upper-${k}`)),
      lower: Array.from({ length: 7 }, (_, k) => m.getAttribute(`data-lower-${k}`)),
    }));
    const grid = q('[data-testid="rule-grid"]');
    const cells = [...grid.querySelectorAll('[role="gridcell"]')].map((c) => ({ lower: c.dataset.lower, upper: c.dataset.upper }));
    const tr = q('[data-testid="tr-interval"]');
    return {
      t: panel.dataset.t, axis: panel.dataset.axis, active: panel.dataset.active, markers, gridT: grid.dataset.t, cells,
      tr: { t: tr.dataset.t, yl: tr.dataset.yl, yr: tr.dataset.yr },
      thetaT: q('[data-testid="theta-image"]').dataset.t,
      theta: [...q('[data-testid="theta-image"]').querySelectorAll('.th-cell')].map((c) => c.dataset.value),
    };
  });
}

/** Compares a panel state with a snapshot; returns the list of differences (empty: equal to 1e-9). */
function diff(st, s) {
  const bad = [];
  const same = (what, shown, want) => { if (!near(num(shown), want ?? null)) bad.push(`${what}: shown ${shown}, snapshot ${want}`); };
  for (const [what, tt] of [['panel', st.t], ['grid', st.gridT], ['tr-interval', st.tr.t], ['theta', st.thetaT]]) {
    if (num(tt) !== s.t) bad.push(`${what} data-t ${tt} != ${s.t}`);
  }
  if (st.markers.length !== s.inputs.length) bad.push(`${st.markers.length} markers for ${s.inputs.length} inputs`);
  for (const inp of s.inputs) {
    const m = st.markers.find((x) => x.name === inp.name);
    if (!m) { bad.push(`no marker mf-marker-${inp.name}`); continue; }
    if (num(m.t) !== s.t) bad.push(`marker ${inp.name} data-t ${m.t}`);
    same(`${inp.name} value`, m.value, inp.value);
    for (let k = 0; k < 7; k++) {
      same(`${inp.name} upper ${k}`, m.upper[k], inp.grades.upper[k]);
      same(`${inp.name} lower ${k}`, m.lower[k], inp.grades.lower[k]);
    }
  }
  if (st.cells.length !== 49) bad.push(`${st.cells.length} cells`);
  st.cells.forEach((c, k) => { same(`cell ${k} lower`, c.lower, s.firing.lower[k]); same(`cell ${k} upper`, c.upper, s.firing.upper[k]); });
  same('F yl', st.tr.yl, s.type_reduced.F.yl);
  same('F yr', st.tr.yr, s.type_reduced.F.yr);
  return bad;
}

const internalsAt = (id, axis, t) => api.get(`/api/runs/${id}/internals?axis=${axis}&t=${t}`);

const duration = 50;
const run = await api.launch({ scenario: 'paper', duration, pace: 1, name: 'internals test' });
const seen = [];   // panel states read while flying

await step('open the panel during a live paper run: it asks for x and shows the streamed step', async () => {
  await loadDashboard(page, srv);
  await page.goto(`${srv.base}/#run=${run.id}`);
  await page.reload();
  await until('the run live', async () => /LIVE/.test(await page.textContent('[data-testid="run-state"]')), 10000);
  const panel = page.getByTestId('internals');
  await panel.scrollIntoViewIfNeeded();
  check(await page.$eval('[data-testid="internals-axis"]', (s) => s.value) === 'x', 'the axis select starts at x');
  await until('an internals request on the stream', () => sent.some((x) => x.m.axis === 'x'), 5000);
  const st = await until('the panel showing a step', async () => { const s = await panelState(); return s.t ? s : null; }, 10000);
  const m = live.get(`x ${num(st.t)}`);
  check(!!m, `the step shown (t = ${st.t}) is one the stream sent (${live.size} messages so far)`);
  if (m) {
    const d = diff(st, m);
    check(d.length === 0, `marker, 49 cells and F̂'s interval equal the streamed message to 1e-9 (${d.slice(0, 4).join('; ')})`);
  }
  seen.push(st);
});

await step('the heat map and θ change while flying (x steps at t = 10 s)', async () => {
  await until('t past 12 s', async () => num((await panelState()).t) > 12, 20000, 250);
  const a = await panelState();
  await sleep(1500);
  const b = await panelState();
  seen.push(a, b);
  check(num(b.t) > num(a.t), `data-t moves (${a.t} -> ${b.t})`);
  const cellsChanged = a.cells.some((c, k) => c.upper !== b.cells[k].upper);
  check(cellsChanged, 'the grid cells\' firing changed');
  check(a.theta.some((v, k) => v !== b.theta[k]), 'θ changed (adapting)');
  const ma = live.get(`x ${num(b.t)}`);
  check(!!ma && diff(b, ma).length === 0, `still equal to the streamed message at t = ${b.t}`);
  // Messages per simulated second between the two steps shown (at pace 1, per wall second).
  const rate = ([...live.values()].filter((x) => x.axis === 'x' && x.t >= num(a.t) && x.t <= num(b.t)).length - 1) / Math.max(1e-9, num(b.t) - num(a.t));
  info(`${live.size} internals messages so far; ${rate.toFixed(1)} per simulated second at pace 1 (≤ 10 Hz asked)`);
  check(rate <= 11, `thinned to ≤ 10 Hz (${rate.toFixed(1)} /s)`);
});

await step('page work per frame with the panel open (and collapsed, for comparison)', async () => {
  // The machine is shared, so open and collapsed alternate (3 × 2 s each) under the same load.
  // The panel's own share is timed too (internals.cost: each redraw's DOM and canvas work and the
  // chart draws uPlot defers).
  const measure = async () => {
    await page.evaluate(() => { window.octosimPerf.reset(); window.octosim.internals.cost = []; });
    await sleep(2000);
    return page.evaluate(() => ({ work: window.octosimPerf.work.slice(), panel: window.octosim.internals.cost.slice(), messages: window.octosimPerf.messages }));
  };
  const open = { work: [], panel: [], messages: 0 }, closed = { work: [], panel: [], messages: 0 };
  const add = (to, m) => { to.work.push(...m.work); to.panel.push(...m.panel); to.messages += m.messages; };
  let stopped = true, count = 0;
  for (let k = 0; k < 3; k++) {
    add(open, await measure());
    const n0 = sent.length;
    await page.evaluate(() => window.octosim.layout.toggleCollapsed('internals'));
    await until('axis null sent', () => sent.slice(n0).some((x) => x.m.axis === null), 5000);
    await sleep(300);
    count = live.size;
    add(closed, await measure());
    stopped &&= live.size <= count + 1;
    await page.evaluate(() => window.octosim.layout.toggleCollapsed('internals'));
    await until('asked again', () => sent.slice(n0).some((x) => x.m.axis === 'x'), 5000);
    await sleep(300);
  }
  const q = (a, p) => { const x = [...a].sort((u, v) => u - v); return x.length ? x[Math.min(x.length - 1, Math.floor(p * x.length))] : NaN; };
  const f = (v) => v.toFixed(2);
  const updates = open.panel;
  console.log(`PERF page work per frame (rAF tick incl. uPlot draws; live paper run at 1×, 1280 × 720, SwiftShader WebGL, shared 2-core machine):`);
  console.log(`PERF   panel open:      ${open.work.length} frames, p50 ${f(q(open.work, 0.5))} ms, p95 ${f(q(open.work, 0.95))} ms; WebSocket handling ${f(open.messages / open.work.length)} ms/frame`);
  console.log(`PERF   panel collapsed: ${closed.work.length} frames, p50 ${f(q(closed.work, 0.5))} ms, p95 ${f(q(closed.work, 0.95))} ms; WebSocket handling ${f(closed.messages / closed.work.length)} ms/frame`);
  const share = updates.reduce((a, b) => a + b, 0) / open.work.length;
  console.log(`PERF   the panel's own work: ${updates.length} redraws (one per snapshot), each p50 ${f(q(updates, 0.5))} ms, p95 ${f(q(updates, 0.95))} ms; ${f(share)} ms per frame on average`);
  check(closed.panel.length === 0, `collapsed, the panel draws nothing (${closed.panel.length} redraws)`);
  check(stopped, 'collapsed, no more internals arrive');
  check(open.work.length > 30 && updates.length > 10, `measured over ${open.work.length} frames and ${updates.length} panel redraws`);
});

await step('the rule grid from the keyboard: focus, arrows, each rule\'s consequents', async () => {
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  await page.focus('[data-testid="rule-grid"] [role="gridcell"][tabindex="0"]');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowRight');
  const f = await page.evaluate(() => ({ rule: document.activeElement.dataset.rule, detail: document.querySelector('[data-testid="rule-detail"]').textContent,
    label: document.activeElement.getAttribute('aria-label') }));
  check(f.rule === '8', `ArrowDown, ArrowRight focus rule (1, 1) (rule ${f.rule})`);
  // The label is what was announced when the rule got focus; the detail line follows the live
  // numbers, so while flying the two name the same rule but may differ in their numbers.
  check(/θ_F = \[/.test(f.detail) && /θ_g = \[/.test(f.detail) && /θ_F = \[/.test(f.label ?? '') &&
    f.label.split(' · ')[0] === f.detail.split(' · ')[0], `its consequents shown and labelled (${f.detail} | ${f.label})`);
  const labelled = await page.evaluate(() => [...document.querySelectorAll('[data-testid="internals"] button, [data-testid="internals"] select')]
    .filter((e) => !e.closest('.ptools') && !(e.textContent.trim() || e.getAttribute('aria-label') || document.querySelector(`label[for="${e.id}"]`))).length);
  check(labelled === 0, `every button and select of the panel is named (${labelled} unnamed)`);
  await page.locator('[data-testid="internals"] [data-testid="rule-grid-width"]').click();
  check(await page.$eval('[data-testid="rule-grid"]', (g) => g.dataset.mode) === 'width', 'the width toggle switches the heat map');
  await page.locator('[data-testid="internals"] [data-testid="rule-grid-upper"]').click();
});

await step('live, the playhead moved back: the panel shows that row (from the API), then follows again', async () => {
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  const n0 = sent.length;
  await page.$eval('[data-testid="scrubber"]', (e) => { e.value = '6'; e.dispatchEvent(new Event('input', { bubbles: true })); });
  const st = await until('the panel near t = 6', async () => { const s = await panelState(); return Math.abs(num(s.t) - 6) < 0.1 && s.tr.t === s.t ? s : null; }, 15000, 150);
  check(sent.slice(n0).some((x) => x.m.axis === null), 'reviewing, the page stops the stream\'s internals');
  const s = await internalsAt(run.id, 'x', st.t);
  const d = diff(st, s);
  check(d.length === 0, `reviewing at t = ${st.t}: equal to the API's internals (${d.slice(0, 4).join('; ')})`);
  seen.push(st);
  await page.$eval('[data-testid="playhead-live"]', (b) => b.click());  // (page.click would scroll to the bar's place)
  const back = await until('following again', async () => { const x = await panelState(); return num(x.t) > 15 && live.get(`x ${num(x.t)}`) ? x : null; }, 10000, 150);
  check(diff(back, live.get(`x ${num(back.t)}`)).length === 0, `back to live: the streamed step at t = ${back.t}`);
});

await step('another axis: z', async () => {
  await page.selectOption('[data-testid="internals-axis"]', 'z');
  const st = await until('the panel on z', async () => { const s = await panelState(); return s.axis === 'z' && s.t ? s : null; }, 10000);
  const m = live.get(`z ${num(st.t)}`);
  check(!!m && diff(st, m).length === 0, `z: the panel equals the streamed z message at t = ${st.t} (${m ? diff(st, m).slice(0, 3).join('; ') : 'no message'})`);
  seen.push(st);
  await page.selectOption('[data-testid="internals-axis"]', 'x');
  await until('back on x', async () => (await panelState()).axis === 'x', 10000);
});

await step('after the run: the steps shown equal GET /api/runs/{id}/internals at their data-t', async () => {
  await api.waitFinished(run.id, (duration + 30) * 1000);
  for (const st of seen) {
    const s = await internalsAt(run.id, st.axis, st.t);
    const d = diff(st, s);
    check(d.length === 0, `${st.axis} at t = ${st.t}: equal to the API's internals (${d.slice(0, 4).join('; ')})`);
  }
});

await step('replay: moving the scrubber updates the panel, equal to the API at its data-t', async () => {
  await until('the replay', async () => /REPLAY/.test(await page.textContent('[data-testid="run-state"]')), 15000);
  let prev = null;
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  // Dragging the scrubber (an input event; Playwright's fill() would first scroll the page to the
  // bar's place at the top, taking the panel off screen).
  const scrub = (t) => page.$eval('[data-testid="scrubber"]', (e, v) => { e.value = String(v); e.dispatchEvent(new Event('input', { bubbles: true })); }, t);
  for (const t of [12.5, 21.3, 4.2]) {
    await scrub(t);
    const st = await until(`the panel near t = ${t}`, async () => { const s = await panelState(); return s.t && Math.abs(num(s.t) - t) < 0.1 && s.tr.t === s.t ? s : null; }, 15000, 150);
    const s = await internalsAt(run.id, 'x', st.t);
    const d = diff(st, s);
    check(d.length === 0 && st.t !== prev?.t, `scrubbed to ${t}: data-t ${st.t}, equal to the API's internals (${d.slice(0, 4).join('; ')})`);
    const row = Number(await page.getAttribute('[data-testid="playhead"]', 'data-t'));
    info(`playhead at ${row}, panel at ${st.t}`);
    prev = st;
  }
  // Scrubbing fast through many rows: the panel ends on the last one (debounced, the newest wins).
  for (let t = 5; t <= 12.5; t += 0.25) { await scrub(t); await sleep(10); }
  await until('back at 12.5', async () => Math.abs(num((await panelState()).t) - 12.5) < 0.1, 15000, 150);
  await sleep(600);
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  await page.getByTestId('internals').screenshot({ path: join(root, 'docs', 'img', 'internals-panel.png') });
  await screenshot(page, 'internals-page.png');
  info('screenshot: docs/img/internals-panel.png');
});

await step('the footprint comparison: four runs (scaled, uncertain σ, uncertain mean, T1), then the compare view', async () => {
  await page.getByTestId('internals-fou-compare').click();
  const ids = await until('the four launched', async () => {
    const r = await page.$eval('.in-fou', (e) => e.dataset.runs ?? '');
    return r && r.split(',').length === 4 ? r.split(',') : null;
  }, 15000);
  const cfgs = await Promise.all(ids.map((id) => api.run(id)));
  const kinds = cfgs.map((r) => `${r.config.controller.type}/${r.config.controller.fou}`);
  check(kinds[0] === 'it2_adaptive/scaled' && kinds[1] === 'it2_adaptive/uncertain_sigma' && kinds[2] === 'it2_adaptive/uncertain_mean' &&
    kinds[3].startsWith('t1_adaptive/'), `the four runs' controllers (${kinds.join(', ')})`);
  check(cfgs.every((r) => r.config.scenario === 'paper' && r.config.duration === duration), 'the same scenario and duration as the run shown');
  await until('the compare view on the four', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === ids.join(','), 60000, 250);
  check(await page.isVisible('[data-testid="compare-result"]'), 'the compare view is open with them');
  // Their type-reduced intervals overlaid: the four runs' bands of the axis and estimate chosen,
  // T1's a line (y_l = y_r), the IT2 ones as wide as their telemetry's at most.
  await until('the band section on the four', async () => (await page.getAttribute('[data-testid="compare-bands"]', 'data-runs')) === ids.join(','), 10000, 100);
  await page.selectOption('[data-testid="compare-band-axis"]', 'z');
  await page.selectOption('[data-testid="compare-band-which"]', 'g');
  const drawn = await until('the band of ĝ_z drawn', async () => {
    const d = await page.$eval('[data-plot="band"]', (e) => ({ axis: e.dataset.axis, which: e.dataset.which, widths: e.dataset.widths }));
    return d.axis === 'z' && d.which === 'g' && d.widths ? JSON.parse(d.widths) : null;
  }, 5000, 100);
  for (const [i, id] of ids.entries()) {
    const tel = await api.telemetry(id);
    const c = (n) => tel.columns.indexOf(n);
    let widest = 0, mid = 0;
    for (const r of tel.rows) {
      widest = Math.max(widest, Math.abs(r[c('ghat_yr_z')] - r[c('ghat_yl_z')]));
      mid = Math.max(mid, Math.abs(r[c('ghat_z')] - 0.5 * (r[c('ghat_yl_z')] + r[c('ghat_yr_z')])));
    }
    check(mid === 0, `${kinds[i]}: ĝ_z is the midpoint of its recorded interval in every row`);
    if (i === 3) check(drawn[i] === 0 && widest === 0, `${kinds[i]}: the band is a line (drawn ${drawn[i]}, recorded ${widest})`);
    else check(drawn[i] > 0 && drawn[i] <= widest * (1 + 1e-12), `${kinds[i]}: a band drawn, no wider than recorded (${drawn[i]} ≤ ${widest})`);
  }
  // The sets the panel draws are the server's: its membership() at each input's value gives the
  // server's grades, for every footprint (and T1's lower = upper).
  const { membership } = await import(pathToFileURL(join(root, 'web', 'js', 'internals', 'math.js')).href);
  for (const [i, id] of ids.entries()) {
    const s = await internalsAt(id, 'x', 12);
    let worst = 0;
    for (const inp of s.inputs) {
      inp.centers.forEach((c, k) => {
        const m = membership(inp.value, c, inp.sigma, s.fou);
        worst = Math.max(worst, Math.abs(m.upper - inp.grades.upper[k]), Math.abs(m.lower - inp.grades.lower[k]));
      });
    }
    check(worst <= 1e-12, `${kinds[i]} (fou ${s.fou.kind}): the drawn sets give the server's grades (worst difference ${worst.toExponential(2)})`);
  }
});

await step('a controller without fuzzy systems (smc): the panel lists its terms', async () => {
  const smc = await api.launch({ scenario: 'paper', duration: 3, pace: 0, controller: { type: 'smc' } });
  await api.waitFinished(smc.id);
  await page.goto(`${srv.base}/#run=${smc.id}`);
  await page.reload();
  await until('the replay', async () => /REPLAY/.test(await page.textContent('[data-testid="run-state"]')), 15000);
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  const st = await until('the panel on the smc run', async () => {
    const x = await page.evaluate(() => {
      const p = document.querySelector('[data-testid="internals"]');
      return { t: p.dataset.t, text: p.querySelector('.in-terms')?.textContent ?? '', grid: !!p.querySelector('.in-rules')?.hidden };
    });
    return x.t && x.text ? x : null;
  }, 15000, 150);
  const s = await internalsAt(smc.id, 'x', st.t);
  const names = Object.keys(s.terms ?? {});
  check(st.grid && names.length > 0 && names.every((k) => st.text.includes(k)), `smc at t = ${st.t}: the sets and grid hidden, its terms shown (${names.join(', ')})`);
});

await step('no console errors, nothing outside the server', async () => {
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await finish();
