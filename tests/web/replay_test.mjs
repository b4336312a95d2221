// The dashboard on finished runs and failures: replay from stored telemetry (the scrubber moves
// the view, the plots and the bars, and play advances it), comparing two runs shows both, the run
// details (metrics, CSV link, delete), a bad value in the form shows the server's error next to
// the field, a server restart does not leave a dead page, and without WebGL the page still works.
//   node replay_test.mjs <octosim> <repo-root>
import {
  check, finish, info, loadDashboard, openBrowser, rest, screenshot, shown, sleep, startServer, step, until,
} from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv);
const near = (a, b, tol = 1e-9) => Math.abs(a - b) <= tol * Math.max(1, Math.abs(b));
// The only console errors a test provokes on purpose: the browser's own log line for a 400.
const unexpected = () => consoleErrors.filter((e) => !/status of 400 \(Bad Request\)/.test(e));

// Two short finished runs to replay and compare (as fast as possible).
const a = await api.launch({ scenario: 'paper', duration: 20, pace: 0 });
const b = await api.launch({ scenario: 'paper', duration: 20, pace: 0, controller: { type: 'smc' } });
await api.waitFinished(a.id);
await api.waitFinished(b.id);

async function scrubTo(t) {
  await page.getByTestId('scrubber').fill(String(t));
  await until(`data-t at ${t}`, async () => { const s = await shown(page); return Math.abs(s.t - t) < 0.1 ? s : null; }, 5000);
  await sleep(150);  // one more frame: the plots are paced
  return shown(page);
}

await step('replay a finished run: the scrubber moves the view, plots and bars', async () => {
  await loadDashboard(page, srv);
  await until('both runs listed', async () => (await page.$$('[data-testid="runs"] tr[data-run-id]')).length >= 2);
  await page.click(`[data-testid="runs"] tr[data-run-id="${a.id}"] [data-testid="run-open"]`);
  await until('the replay bar', () => page.isVisible('[data-testid="scrubber"]'), 10000);
  await until('the replay loaded', async () => (await shown(page)).run === a.id && /REPLAY/.test((await shown(page)).state), 10000);
  const s1 = await scrubTo(4);
  const shot1 = await screenshot(page, 'replay-4s.png', page.getByTestId('view3d'));
  const s2 = await scrubTo(14);
  const shot2 = await screenshot(page, 'replay-14s.png', page.getByTestId('view3d'));
  info(`t ${s1.t} -> ${s2.t}; rows ${s1.rows} -> ${s2.rows}; x ${s1.x} -> ${s2.x}`);
  const stored = (await api.run(a.id)).telemetry_rows;
  check(s2.t > s1.t && s1.rows === stored && s2.rows === stored, `scrubbing forward moves data-t; the plots hold the whole run throughout (${s1.rows}, ${s2.rows} of ${stored} rows)`);
  check(!shot1.equals(shot2), 'the 3D view changes with the scrubber');
  const tel = await api.telemetry(a.id, `&from=${s2.t - 1e-3}&to=${s2.t + 1e-3}`);
  const row = tel.rows.find((r) => Math.abs(r[0] - s2.t) < 1e-9);
  const col = (n) => row[tel.columns.indexOf(n)];
  check(!!row && near(s2.x, col('x')) && near(s2.z, col('z')) && s2.F.every((f, j) => near(f, col(`F${j + 1}`))),
    `the view and the bars show the stored row at t = ${s2.t}`);
  const s3 = await scrubTo(2);
  check(s3.t < s2.t && s3.rows === s2.rows, 'scrubbing back moves data-t back and keeps the whole flight plotted');
  await page.selectOption('[data-testid="replay-speed"]', '4');
  await page.click('[data-testid="replay-play"]');
  await sleep(1000);
  const s4 = await shown(page);
  check(s4.t > s3.t + 1.5, `play advances the replay (${s3.t} -> ${s4.t})`);
  await page.click('[data-testid="replay-play"]');
});

await step('run details: metrics table, config, CSV and MCAP links', async () => {
  await until('details of the run', () => page.$(`#run-details[data-run="${a.id}"] [data-testid="metrics"]`), 5000);
  const rmse = await page.$$eval(`#run-details [data-testid="metrics"] tbody tr`, (trs) => trs[0].textContent);
  check(/RMSE/.test(rmse), `the metrics table has the RMSE, by its label (${rmse.slice(0, 60)}…)`);
  const href = await page.getAttribute('#run-details [data-testid="run-csv"]', 'href');
  const r = await fetch(srv.base + href);
  const csv = await r.text();
  check(r.ok && csv.startsWith('t,x,y,z'), `the CSV link downloads the telemetry (${href})`);
  const mcapHref = await page.getAttribute('#run-details [data-testid="run-mcap"]', 'href');
  const m = await fetch(srv.base + mcapHref);
  const bytes = Buffer.from(await m.arrayBuffer());
  check(m.ok && m.headers.get('content-type') === 'application/vnd.mcap' && bytes.subarray(0, 8).equals(Buffer.from('\x89MCAP0\r\n', 'latin1')) &&
    bytes.subarray(-8).equals(Buffer.from('\x89MCAP0\r\n', 'latin1')), `the MCAP link downloads a whole MCAP file (${mcapHref}, ${bytes.length} bytes)`);
  check(await page.isHidden('#run-details [data-testid="run-foxglove"]'), 'a finished run offers no live Foxglove URL');
  const cfg = JSON.parse(await page.textContent('#run-details [data-testid="run-config"]'));
  check(cfg.duration === 20 && cfg.scenario === 'paper', 'the config is shown');
});

await step('compare two runs shows both', async () => {
  for (const id of [a.id, b.id]) await page.check(`[data-testid="runs"] tr[data-run-id="${id}"] [data-testid="compare-pick"]`);
  await page.click('[data-testid="compare"]');
  await until('the comparison', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === `${a.id},${b.id}`, 10000);
  const heads = await page.$$eval('[data-testid="compare-table"] th[data-run]', (t) => t.map((x) => x.dataset.run));
  check(heads.includes(a.id) && heads.includes(b.id), 'the metrics table has both runs side by side');
  const cmp = await api.get(`/api/compare?ids=${a.id},${b.id}`);
  const shownRmse = await page.$$eval('[data-testid="compare-table"] tbody tr', (trs) =>
    trs.find((tr) => tr.dataset.metric === 'rmse/x')?.textContent ?? '');
  check(shownRmse.startsWith('RMSE x') && cmp.metrics['rmse/x'].length === 2, `rmse/x side by side, labelled RMSE x (${shownRmse})`);
  const series = await page.$$eval('[data-testid="compare-result"] .plot', (p) => p.length);
  const legends = await page.$$eval('[data-testid="compare-result"] .plot:first-of-type .u-legend .u-series', (s) => s.length);
  check(series >= 5 && legends === 3, `tracking errors and thrusts overlaid (${series} plots, ${legends - 1} runs each)`);
  await page.getByTestId('compare-result').scrollIntoViewIfNeeded();
  await screenshot(page, 'compare.png');
});

await step('a bad value in the form shows the server\'s error next to the field', async () => {
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.fill('#f-mass', '-1');
  await page.fill('#f-duration', '-5');
  await page.click('[data-testid="launch"]');
  const err = page.locator('.field:has(#f-mass) [data-testid="error"]');
  await err.waitFor({ state: 'visible', timeout: 5000 });
  const text = await err.textContent();
  const server = await fetch(`${srv.base}/api/runs`, { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ scenario: 'hover', pace: 1, duration: -5, plant: { mass: -1 } }) }).then((r) => r.json());
  const want = server.errors.find((e) => e.pointer === '/plant/mass').detail;
  check(text === want, `next to mass: "${text}" (the server says "${want}")`);
  const dur = await page.textContent('.field:has(#f-duration) [data-testid="error"]');
  check(dur === server.errors.find((e) => e.pointer === '/duration').detail, `next to duration: "${dur}"`);
  check(await page.$eval('#f-mass', (e) => e.classList.contains('invalid')), 'the field is marked');
  await screenshot(page, 'form-error.png', page.locator('#launcher'));
  await page.fill('#f-mass', '1.6');
  check(await err.textContent() === '', 'editing the field clears its error');
  await page.selectOption('[data-testid="scenario"]', 'paper');
});

await step('delete a run from its details', async () => {
  await page.click(`[data-testid="runs"] tr[data-run-id="${b.id}"]`);
  const del = page.locator(`#run-details[data-run="${b.id}"] [data-testid="run-delete"]`);
  await del.click();
  await del.click();
  await until('the run gone from the list', async () => !(await page.$(`[data-testid="runs"] tr[data-run-id="${b.id}"]`)), 5000);
  const r = await fetch(`${srv.base}/api/runs/${b.id}`);
  check(r.status === 404, 'the server no longer has it');
});

await step('a server restart does not leave a dead page', async () => {
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.fill('#f-duration', '60');
  await page.click('[data-testid="launch"]');
  await until('a live run', async () => { const s = await shown(page); return s.t > 0.5 && /LIVE/.test(s.state); }, 10000);
  const before = (await shown(page)).run;
  await srv.stop();
  const lost = await until('the status line saying so', async () => {
    const s = await page.textContent('[data-testid="status"]');
    return /reconnecting|cannot be reached|retrying/.test(s) ? s : null;
  }, 10000);
  info('while down:', lost);
  await srv.restart();
  const back = await until('the page back', async () => {
    const s = await shown(page);
    return /interrupted/.test(s.state) && !/reconnecting/.test(s.status) ? `${s.state} · ${s.status}` : null;
  }, 20000, 200);
  info('after restart:', back);
  const shownBack = await shown(page);
  const stored = await api.run(before);
  check(shownBack.run === before && stored.status === 'interrupted',
    `the stream reconnected to the same run and shows it as the server has it, interrupted (page: ${shownBack.run}, server: ${stored.status})`);
  await until('the run list back', async () => (await page.getAttribute(`[data-testid="runs"] tr[data-run-id="${before}"]`, 'data-status')) === 'interrupted', 10000);
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.fill('#f-duration', '3');
  await page.selectOption('#f-pace', '4');
  await page.click('[data-testid="launch"]');
  const fresh = await until('a new run live after the restart', async () => { const s = await shown(page); return s.run !== before && s.t > 0.2 ? s : null; }, 10000);
  const launched = await api.run(fresh.run);
  check(launched.scenario === 'hover' && launched.config.duration === 3 && launched.config.pace === 4,
    `launching works after the restart: the server has the form's run (${launched.scenario}, ${launched.config.duration} s at ${launched.config.pace}×)`);
  const done = await api.waitFinished(fresh.run);
  const tel = await api.telemetry(fresh.run);
  const lastT = tel.rows.at(-1)[0];
  const end = await until('the page at the new run\'s last row', async () => {
    const s = await shown(page);
    return s.run === fresh.run && near(s.t, lastT) ? s : null;
  }, 10000).catch(() => shown(page));
  check(done.status === 'completed' && end.run === fresh.run && near(end.t, lastT) && end.rows > 0,
    `watching works after the restart: the page followed the run to its last row (${done.status}, data-t ${end.t} of ${lastT}, ${end.rows} rows)`);
});

await step('past 50 runs the list offers the older ones', async () => {
  // Enough short runs that the list is longer than its first page.
  const launched = [];
  for (let i = 0; i < 52; i++) launched.push(await api.launch({ scenario: 'hover', duration: 0.2, pace: 0 }));
  for (const r of launched) await api.waitFinished(r.id);
  const total = (await api.get('/api/runs?limit=1000')).runs.length;
  await loadDashboard(page, srv);
  const listed = async () => (await page.$$('[data-testid="runs"] tr[data-run-id]')).length;
  await until('the first page listed', async () => (await listed()) === 50, 10000);
  check(await page.isVisible('[data-testid="runs-more"]'), `${total} runs: the first 50 listed, "show older" offered`);
  const oldest = (await api.get('/api/runs?limit=1000')).runs.at(-1).id;
  check(!(await page.$(`[data-testid="runs"] tr[data-run-id="${oldest}"]`)), 'the oldest run is not on the first page');
  await page.click('[data-testid="runs-more"]');
  await until('the older runs listed', async () => (await listed()) === Math.min(total, 100), 10000);
  check(!!(await page.$(`[data-testid="runs"] tr[data-run-id="${oldest}"]`)), 'after "show older" the oldest run is listed');
  check(total > 100 || !(await page.isVisible('[data-testid="runs-more"]')), 'nothing older left: the button goes');
});

await step('no unexpected console errors, nothing outside the server', async () => {
  // A server restart makes the browser log failed fetches and WebSocket attempts; nothing else.
  const rest = unexpected().filter((e) => !/ERR_CONNECTION_REFUSED|WebSocket connection to .* failed|net::ERR_/.test(e));
  check(rest.length === 0, `no console errors (${rest.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await step('without WebGL the page still works and says so', async () => {
  const nogl = await openBrowser(srv, { webgl: false });
  await loadDashboard(nogl.page, srv);
  const run = await api.launch({ scenario: 'hover', duration: 30, pace: 2 });
  await nogl.page.goto(`${srv.base}/#run=${run.id}`);
  await nogl.page.reload();
  await until('rows plotted', async () => (await shown(nogl.page)).rows > 10, 10000);
  const s = await shown(nogl.page);
  check(s.webgl === 'no', 'view3d says data-webgl=no');
  check(/WebGL unavailable/.test(s.status), `the status line says so (${s.status})`);
  check(s.F.every((f) => f > 0) && s.t > 0, `plots (${s.rows} rows) and thrust bars work without it`);
  await screenshot(nogl.page, 'dashboard-nowebgl.png');
  check(nogl.consoleErrors.length === 0, `no console errors (${nogl.consoleErrors.join(' | ')})`);
  await api.post(`/api/runs/${run.id}/cancel`).catch(() => {});
});

await finish();
