// The dashboard, live: loads clean and offline, launches `paper` from the form, follows it at the
// chosen pace (data-t, data-rows, pose and thrusts against the stored telemetry), live commands
// from the buttons (pace, gust, rotor fault, mass, setpoint, pause/resume) reach the run, the 3D
// view renders (two screenshots differ), and the main thread's time per frame with 120 s of
// history on screen is measured and printed.
//   node dashboard_test.mjs <octosim> <repo-root>
import {
  check, finish, info, loadDashboard, openBrowser, rest, screenshot, shown, sleep, startServer, step, until,
} from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors, context } = await openBrowser(srv);
let runId = null;

/** The stored row at exactly time t (the writer lags the stream by a chunk: poll). */
async function storedRow(id, t) {
  const t0 = Date.now();
  for (;;) {
    const tel = await api.telemetry(id, `&from=${t - 1e-3}&to=${t + 1e-3}`);
    const k = tel.rows.findIndex((r) => Math.abs(r[0] - t) < 1e-9);
    if (k >= 0) return Object.fromEntries(tel.columns.map((c, i) => [c, tel.rows[k][i]]));
    if (Date.now() - t0 > 15000) {
      const near = await api.telemetry(id, `&from=${t - 0.05}&to=${t + 0.05}`);
      const run = await api.run(id);
      throw new Error(`no stored row at t = ${t}: near ${JSON.stringify(near.rows.map((r) => r[0]))}, ` +
        `${run.telemetry_rows} rows stored, sim_time ${run.sim_time}`);
    }
    await sleep(250);
  }
}
const near = (a, b, tol = 1e-9) => Math.abs(a - b) <= tol * Math.max(1, Math.abs(b));

/** Simulated seconds per wall second, from data-t over a window. */
async function rate(windowMs) {
  const a = await shown(page);
  const w0 = Date.now();
  await sleep(windowMs);
  const b = await shown(page);
  return (b.t - a.t) / ((Date.now() - w0) / 1000);
}

/**
 * The rate over successive windows until one is within (lo, hi), at most `tries` of them: a busy
 * machine can stall the page or the server for a moment (one slow window, then a fast one while
 * the run catches up), which is not a wrong pace; a wrong pace is out of range in every window.
 */
async function rates(lo, hi, windowMs, tries = 3) {
  const seen = [];
  do seen.push(await rate(windowMs)); while (!(seen.at(-1) > lo && seen.at(-1) < hi) && seen.length < tries);
  return { rt: seen.at(-1), all: seen.map((r) => `${r.toFixed(2)}×`).join(', ') };
}

await step('page loads with no console error and nothing requested outside the server', async () => {
  await loadDashboard(page, srv);
  await sleep(800);
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request leaves the server (${outside.join(', ')})`);
  const s = await shown(page);
  check(s.webgl === 'yes', `WebGL renders in headless Chromium (SwiftShader): data-webgl=${s.webgl}`);
  const scenarios = await page.$$eval('[data-testid="scenario"] option', (o) => o.map((x) => x.value));
  const expected = (await api.get('/api/scenarios')).scenarios.map((x) => x.name);
  check(JSON.stringify(scenarios) === JSON.stringify(expected), `the scenario list is GET /api/scenarios (${scenarios})`);
  const controllers = await page.$$eval('[data-testid="controller"] option', (o) => o.map((x) => x.value));
  check(controllers.includes('it2_adaptive') && controllers.includes('pid'), `controllers from the API (${controllers})`);
  check(await page.$eval('#f-pace', (e) => e.value) === '1', 'runs launched here default to pace 1');
});

await step('launch paper from the form; it flies at the chosen pace', async () => {
  await page.selectOption('[data-testid="scenario"]', 'paper');
  await page.click('[data-testid="launch"]');
  runId = await until('view3d data-run', () => page.$eval('[data-testid="view3d"]', (e) => e.dataset.run || null));
  info('run', runId);
  await until('the run in the list', () => page.$(`[data-testid="runs"] tr[data-run-id="${runId}"]`));
  const run = await api.run(runId);
  check(run.scenario === 'paper' && run.config.pace === 1, `the server has it: scenario ${run.scenario}, pace ${run.config.pace}`);
  await until('data-t past 1 s', async () => (await shown(page)).t > 1, 15000);
  const r0 = await shown(page);
  const shot1 = await screenshot(page, 'dashboard-launch-1.png', page.getByTestId('view3d'));
  const { rt, all } = await rates(0.6, 1.4, 3000);
  const r1 = await shown(page);
  info(`pace 1: ${rt.toFixed(3)} simulated s per wall s; rows plotted ${r0.rows} -> ${r1.rows}`);
  check(rt > 0.6 && rt < 1.4, `data-t advances at about real time (${all})`);
  check(r1.rows > r0.rows, `plots' data-rows grows (${r0.rows} -> ${r1.rows})`);
  const shot2 = await screenshot(page, 'dashboard-launch-2.png', page.getByTestId('view3d'));
  check(!shot1.equals(shot2), 'two screenshots of the 3D view differ');
});

await step('the shown position and thrusts are the run\'s telemetry at the shown time', async () => {
  for (let k = 0; k < 2; k++) {
    const s = await shown(page);
    const row = await storedRow(runId, s.t);
    const pos = near(s.x, row.x) && near(s.y, row.y) && near(s.z, row.z) && near(s.psi, row.psi);
    check(pos, `t = ${s.t}: view3d x, y, z, ψ = (${s.x}, ${s.y}, ${s.z}, ${s.psi}) match the stored row`);
    const F = s.F.every((f, j) => near(f, row[`F${j + 1}`]));
    check(F, `t = ${s.t}: the eight thrust bars match F1..F8 (${s.F.map((f) => f.toFixed(3)).join(' ')})`);
    await sleep(700);
  }
  const [plotted, attr, len] = await page.evaluate(() => [window.octosim.plots.rows,
    Number(document.querySelector('[data-testid="plots"]').dataset.rows),
    window.octosim.plots.charts[0].u.data[0].length]);
  check(plotted === attr && len === attr, `data-rows is what the plots hold (${attr}, uPlot has ${len})`);
});

await step('pace from the selector (cmd-pace): 4×', async () => {
  await page.selectOption('[data-testid="cmd-pace"]', '4');
  await until('the pace ack', async () => /pace: applied/.test(await page.textContent('[data-testid="cmd-result"]')), 5000);
  await sleep(500);
  const { rt, all } = await rates(2.5, 5.5, 2500);
  info(`pace 4: ${rt.toFixed(3)} simulated s per wall s`);
  check(rt > 2.5 && rt < 5.5, `data-t advances at about 4× (${all})`);
});

await step('a gust from the button reaches the run', async () => {
  await page.selectOption('#c-gust-dir', '0,1,0');
  await page.fill('#c-gust-accel', '3');
  await page.fill('#c-gust-dur', '1');
  await page.click('[data-testid="cmd-gust"]');
  const ev = await until('a gust event in GET /api/runs/{id}', async () =>
    (await api.run(runId)).events.find((e) => e.kind === 'gust'), 10000, 200);
  // The form sent direction +y, 3 m/s², 1 s: the run's event says what it applied.
  check(ev.detail === '[0, 3, 0] m/s^2 for 1 s', `the run has the gust sent: t = ${ev.t} s, ${ev.detail}`);
  // The stream's event message may land just after the REST answer that had it.
  const marks = await until('the gust on the plots', () => page.evaluate(() =>
    window.octosim.plots.events.filter((e) => e.kind === 'gust').length), 5000).catch(() => 0);
  check(marks >= 1, 'the gust is marked on the plots\' time axis');
});

await step('a rotor fault from the button shows on the thrust bars', async () => {
  await page.selectOption('#c-fault-rotor', '3');
  await page.fill('#c-fault-eff', '0');
  await page.click('[data-testid="cmd-fault"]');
  const ev = await until('a fault event', async () => (await api.run(runId)).events.find((e) => e.kind === 'fault'), 10000, 200);
  info('fault event', JSON.stringify(ev));
  await until('thrust-3 data-value = 0', async () => (await shown(page)).F[2] === 0, 5000);
  const s = await shown(page);
  check(s.F[2] === 0, `thrust-3 shows 0 N after the fault (t = ${s.t}, ${s.F.map((f) => f.toFixed(2)).join(' ')})`);
  check(s.F.filter((f, j) => j !== 2).every((f) => f > 0), 'the other seven rotors still carry the craft');
  const row = await storedRow(runId, s.t);
  check(row.F3 === 0 && s.t >= ev.t, 'the stored telemetry agrees: F3 = 0 after the event');
  const W = Math.hypot(row.W1, row.W2, row.W3);
  check(near(s.wind, W), `the wind shown is |W| of the row (${s.wind.toFixed(3)} m/s², arrow ${W > 0 ? 'on' : 'off'})`);
  await screenshot(page, 'dashboard-flying.png');
});

await step('mass, setpoint, pause and resume from the buttons', async () => {
  await page.fill('#c-mass-scale', '1.3');
  await page.click('[data-testid="cmd-mass"]');
  await page.fill('#c-sp-x', '1');
  await page.fill('#c-sp-y', '-1');
  await page.fill('#c-sp-z', '2.5');
  await page.click('[data-testid="cmd-setpoint"]');
  const evs = await until('mass and setpoint events', async () => {
    const e = (await api.run(runId)).events;
    return e.some((x) => x.kind === 'mass') && e.some((x) => x.kind === 'setpoint') ? e : null;
  }, 10000, 200);
  info(`events: ${evs.map((e) => `${e.kind}@${e.t.toFixed(2)}`).join(', ')}`);
  const mass = evs.find((x) => x.kind === 'mass');
  const sp = evs.find((x) => x.kind === 'setpoint');
  check(mass.detail === 'mass x1.3', `the mass event is the scale sent, 1.3 (${mass.detail})`);
  check(/^x 1 m, y -1 m, z 2\.5 m, psi 0 rad/.test(sp.detail), `the setpoint event is the target sent, (1, -1, 2.5, 0) (${sp.detail})`);
  const marked = await until('mass and setpoint marked on the plots', () => page.evaluate(() => {
    const kinds = window.octosim.plots.events.map((e) => e.kind);
    return kinds.includes('mass') && kinds.includes('setpoint');
  }), 5000).catch(() => false);
  check(marked, 'the mass change and the setpoint are marked on the plots\' time axis');
  await page.click('[data-testid="cmd-pause"]');
  await until('the pause ack', async () => /pause: applied/.test(await page.textContent('[data-testid="cmd-result"]')), 5000);
  await sleep(400);
  const a = await shown(page);
  await sleep(1200);
  const b = await shown(page);
  check(b.t === a.t, `paused: data-t stays at ${a.t}`);
  await page.click('[data-testid="cmd-resume"]');
  await until('the resume ack', async () => /resume: applied/.test(await page.textContent('[data-testid="cmd-result"]')), 5000);
  const resumed = await rates(1.5, Infinity, 1500);
  check(resumed.rt > 1.5, `resumed: data-t advances again (${resumed.all}, the run's pace is 4×)`);
  await page.click('[data-testid="cam-follow"]');
  await sleep(700);
  await screenshot(page, 'dashboard-follow.png', page.getByTestId('view3d'));
  await page.click('[data-testid="cam-orbit"]');
  check(consoleErrors.length === 0, `still no console errors (${consoleErrors.join(' | ')})`);
});

await step('main-thread time per frame, a run streaming at 30 Hz with 120 s of history', async () => {
  // A long paper run at 10× fills 120 s of history in ~12 s; then it streams at 30 Hz at 1×.
  await api.post(`/api/runs/${runId}/cancel`).catch(() => {});
  await page.selectOption('[data-testid="scenario"]', 'paper');
  await page.fill('#f-duration', '400');
  await page.selectOption('#f-pace', '10');
  const before = runId;
  await page.click('[data-testid="launch"]');
  const id = await until('the new run shown', async () => {
    const r = await page.$eval('[data-testid="view3d"]', (e) => e.dataset.run);
    return r && r !== before ? r : null;
  });
  await until('120 s of history', async () => (await shown(page)).t >= 121, 40000, 250);
  await page.selectOption('[data-testid="cmd-pace"]', '1');
  await until('the pace ack', async () => /pace: applied/.test(await page.textContent('[data-testid="cmd-result"]')), 5000);
  // A viewer arriving now gets the whole flight in hello (thinned to 4000 rows), then 30 Hz frames.
  await page.goto(`${srv.base}/#run=${id}`);
  await page.reload();
  await until('the history on screen', async () => { const s = await shown(page); return s.run === id && s.rows > 3000; }, 15000);
  await sleep(1000);
  const cdp = await context.newCDPSession(page);
  await cdp.send('Performance.enable');
  const m0 = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  await page.evaluate(() => window.octosimPerf.reset());
  await sleep(5000);
  const perf = await page.evaluate(() => window.octosimPerf.summary());
  const m1 = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  const s = await shown(page);
  const busy = (m1.TaskDuration - m0.TaskDuration) * 1000;
  const script = (m1.ScriptDuration - m0.ScriptDuration) * 1000;
  const layout = (m1.LayoutDuration + m1.RecalcStyleDuration - m0.LayoutDuration - m0.RecalcStyleDuration) * 1000;
  const fps = (1000 * perf.frames) / perf.spanMs;
  console.log(`PERF run ${id}: ${s.rows} rows plotted, t = ${s.t.toFixed(1)} s, 6 uPlot charts + WebGL (SwiftShader)`);
  console.log(`PERF frames ${perf.frames} in ${(perf.spanMs / 1000).toFixed(1)} s (${fps.toFixed(1)} fps, interval mean ${perf.intervalMeanMs.toFixed(1)} ms, p95 ${perf.intervalP95Ms.toFixed(1)} ms)`);
  console.log(`PERF page work per frame (Performance API: rAF tick incl. uPlot draw): mean ${perf.workMeanMs.toFixed(2)} ms, p95 ${perf.workP95Ms.toFixed(2)} ms, max ${perf.workMaxMs.toFixed(2)} ms; WebSocket handling ${perf.messageMsPerFrame.toFixed(3)} ms/frame`);
  console.log(`PERF main thread busy per frame (CDP TaskDuration): ${(busy / perf.frames).toFixed(2)} ms (script ${(script / perf.frames).toFixed(2)}, style+layout ${(layout / perf.frames).toFixed(2)})`);
  check(perf.frames > 0 && s.rows > 3000, 'measured with 120 s of history on screen');
  await api.post(`/api/runs/${id}/cancel`).catch(() => {});
});

await step('no console errors over the whole session', async () => {
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await finish();
