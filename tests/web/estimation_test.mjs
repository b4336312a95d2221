// The dashboard on runs flown on estimated states (issue 15): the estimation-error panel shows a
// run with an estimator (x̂ − x, ŷ − y, ẑ − z against the filter's ±3σ) and stays hidden for one
// without; on the sensor_fusion preset (a rotor lost at 30 s, the allocator not told, fault
// detection on), the rotor that detection isolated carries its λ̂ from the detection's time on,
// not before, and the detection is in the events list.
//   node estimation_test.mjs <octosim> <repo-root>
import { check, finish, loadDashboard, openBrowser, rest, shown, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { webgl: false });

const ekf = await api.launch({ scenario: 'paper', duration: 8, pace: 0, sensors: { model: 'imu_mocap' }, estimator: { type: 'ekf' } });
const plain = await api.launch({ scenario: 'paper', duration: 4, pace: 0 });
const fusion = await api.launch({ scenario: 'sensor_fusion', duration: 33, pace: 0 });
await api.waitFinished(ekf.id);
await api.waitFinished(plain.id);
const fused = await api.waitFinished(fusion.id);

async function open(id) {
  await page.goto(`${srv.base}/#run=${id}`);
  await page.reload();
  await until(`the replay of ${id}`, async () => { const s = await shown(page); return s.run === id && /REPLAY/.test(s.state); }, 15000, 100);
}
const panel = () => page.$eval('.panel[data-panel="plot-estimation"]', (p) => ({
  hidden: p.hidden || getComputedStyle(p).display === 'none',
  labels: [...p.querySelectorAll('.u-legend .u-series .u-label')].map((e) => e.textContent),
}));
async function scrubTo(t) {
  await page.getByTestId('scrubber').fill(String(t));
  await until(`data-t at ${t}`, async () => Math.abs((await shown(page)).t - t) < 0.05, 5000, 50);
  await sleep(150);  // the bars follow on the next frame
}

await step('a run with an estimator: the estimation-error panel with the three errors and their ±3σ', async () => {
  await loadDashboard(page, srv);
  await open(ekf.id);
  const p = await until('the estimation panel', async () => { const x = await panel(); return !x.hidden && x.labels.length ? x : null; }, 10000, 100);
  const want = ['x̂ − x', '3σ_x', '−3σ_x', 'ŷ − y', '3σ_y', '−3σ_y', 'ẑ − z', '3σ_z', '−3σ_z'];
  const got = p.labels.map((l) => l.normalize('NFC'));
  check(want.every((l) => got.includes(l.normalize('NFC'))), `its series (${p.labels.join(', ')})`);
});

await step('a run without an estimator: no estimation panel', async () => {
  await open(plain.id);
  await sleep(300);
  check((await panel()).hidden, 'the panel is hidden');
});

await step('sensor_fusion: the isolated rotor carries λ̂ from its detection on', async () => {
  const det = (fused.events ?? []).filter((e) => e.kind === 'fault_detected');
  check(det.length === 1 && /rotor 3, λ̂ = /.test(det[0].detail), `one detection, of rotor 3 (${JSON.stringify(det)})`);
  await open(fusion.id);
  const badge = () => page.evaluate(() => [...Array(8).keys()].map((j) => document.querySelector(`[data-testid="thrust-${j + 1}"]`).dataset.detected ?? null));
  await scrubTo(29.9);
  check((await badge()).every((b) => b === null), 'before the loss no rotor is marked');
  await scrubTo(32);
  const after = await badge();
  // The λ̂ shown is the latest the detector gave by then (the detection's, or its refinement's).
  const latest = (fused.events ?? []).filter((e) => /^fault_(detected|estimate)$/.test(e.kind) && e.t <= 32).at(-1);
  const lambda = Number(/λ̂ = ([-+0-9.eE]+)/.exec(latest.detail)[1]);
  check(after[2] !== null && Number(after[2]) === lambda && after.filter((b) => b !== null).length === 1,
    `after it, rotor 3 alone is marked with the detector's λ̂ (${after.join(', ')}; event "${latest.detail}")`);
  const badgeText = await page.$eval('[data-testid="thrust-3"] .fdi', (e) => (e.hidden ? '' : e.textContent));
  check(/λ̂/.test(badgeText), `the bar's badge says so ("${badgeText}")`);
  const listed = await page.$$eval('[data-testid="events"] tr, [data-testid="events"] li', (rows) => rows.map((r) => r.textContent));
  check(listed.some((t) => /fault detected/.test(t)), 'the events list has the detection');
});

await step('no console errors, nothing outside the server', async () => {
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await finish();
