// The label table in the dashboard (issue 23, findings 4, 6, 8 and of 12 the RMSE ψ card) against
// a real server: a sensor_fusion run's details have cards for fault detection (rotor, delay, λ̂,
// false alarms) and estimation (RMSE, NEES and its bounds) equal to the API's metrics, and no
// "estimation – – –" rows; no card clips its unit at 1280 × 720 or 390 × 844; Compare labels every
// metric and config field from GET /api/labels, says what bold green means, and shows every
// controller's column without a horizontal scroll at 1280; the Sweeps view labels its metrics and
// parameters from the table, keeps every case's "fly ▶" on screen at 1280 and 1920 and the sweep
// list's actions unclipped at 1280; it hides the single-run Launch panel, and the random draws'
// n and seed while only grid values are set.
//   node labels_test.mjs <octosim> <repo-root>
import { check, finish, info, openBrowser, rest, screenshot, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
const labels = await api.get('/api/labels');
const metricLabel = new Map(labels.metrics.map((m) => [m.path, m]));
const fieldLabel = new Map(labels.fields.map((f) => [f.pointer, f]));

const sf = await api.launch({ scenario: 'sensor_fusion', duration: 5, pace: 0, name: 'fdi',
  faults: [{ t: 2, rotor: 3, effectiveness: 0, known_to_allocator: false }] });
const ctls = ['it2_adaptive', 't1_adaptive', 'smc', 'pid'];
const cmpIds = [];
for (const type of ctls) cmpIds.push((await api.launch({ scenario: 'paper', duration: 3, pace: 0, name: `paper ${type}`, controller: { type } })).id);
const sweep = await api.post('/api/sweeps', { name: 'wind grid', base: { scenario: 'hover', duration: 2 }, controllers: ['it2_adaptive', 'pid'],
  grid: { '/disturbances/wind_scale': [0.5, 1.5] } });
const sfRun = await api.waitFinished(sf.id);
for (const id of cmpIds) await api.waitFinished(id);
await until('the sweep to finish', async () => ['completed', 'failed', 'cancelled'].includes((await api.get(`/api/sweeps/${sweep.id}`)).status), 30000, 250);

/** The rectangles of the elements of `sel` against those of their nearest clipping ancestor. */
const clipped = (sel) => page.$$eval(sel, (es) => es.map((e) => {
  const r = e.getBoundingClientRect();
  let p = e.parentElement;
  while (p && !['auto', 'hidden', 'scroll', 'clip'].includes(getComputedStyle(p).overflowX)) p = p.parentElement;
  const c = p ? p.getBoundingClientRect() : { left: 0, right: innerWidth };
  return { text: e.textContent.trim().slice(0, 30), out: r.width === 0 || r.right > Math.min(c.right, innerWidth) + 0.5 || r.left < Math.max(c.left, 0) - 0.5 };
}).filter((x) => x.out));

await step('finding 4: the run details have fault-detection and estimation cards, as the API has them', async () => {
  await page.goto(`${srv.base}/#run=${sf.id}`);   // the page opens the run of its address
  await until('the fdi cards', () => page.$('#run-details [data-testid="fdi-cards"]'), 10000);
  const f = sfRun.metrics.fdi, e = sfRun.metrics.estimation;
  info('fdi', JSON.stringify(f), 'nees', e.nees_mean, JSON.stringify(e.nees_mean_bounds));
  const txt = (id) => page.textContent(`#run-details [data-testid="${id}"] .card-value`).then((s) => s.replace(/\s+/g, ' ').trim());
  check(await txt('card-fdi-rotor') === `rotor ${f.detected_rotor}`, `the detected rotor: ${await txt('card-fdi-rotor')} (API ${f.detected_rotor})`);
  const delay = await txt('card-fdi-delay');
  check(Math.abs(parseFloat(delay) - f.detection_delay) <= 5e-4 * Math.max(1, f.detection_delay) && / s$/.test(delay), `the detection delay: ${delay} (API ${f.detection_delay} s)`);
  check(Math.abs(parseFloat(await txt('card-fdi-lambda')) - f.lambda_hat) < 5e-3, `λ̂: ${await txt('card-fdi-lambda')} (API ${f.lambda_hat})`);
  check(await txt('card-fdi-false') === String(f.false_alarms), `false alarms: ${await txt('card-fdi-false')} (API ${f.false_alarms})`);
  const nees = await page.textContent('#run-details [data-testid="card-est-nees"]');
  const [lo, hi] = e.nees_mean_bounds;
  check(Math.abs(parseFloat(await txt('card-est-nees')) - e.nees_mean) <= 5e-3 * e.nees_mean && nees.includes('bounds') &&
    [lo, hi].every((b) => nees.includes(b.toPrecision(3).replace('-', '\u2212'))), `NEES with its bounds: ${nees}`);
  const rm = await txt('card-est-rmse');
  check(Math.abs(parseFloat(rm) - e.position_rmse_3d) <= 5e-3 * e.position_rmse_3d, `the estimate's RMSE: ${rm} (API ${e.position_rmse_3d} m)`);
  const dashRows = await page.$$eval('#run-details [data-testid="metrics"] tr[data-metric]', (t) => t.map((x) => x.dataset.metric)
    .filter((k) => k === 'estimation' || k === 'fdi'));
  check(dashRows.length === 0, `no "estimation – – –" or "fdi – – –" rows (${dashRows})`);
  await page.locator('#run-details .metric-blocks').screenshot({ path: `${process.argv[3] ?? '.'}/build/screenshots/labels-details-1280.png` });
});

await step('finding 12: no metric card clips its unit (RMSE ψ) at 1280 × 720 and 390 × 844', async () => {
  // Two runs: the sensor_fusion one and a short paper one, whose tiny RMSEs read "5.71×10⁻¹⁹ m".
  for (const id of [sf.id, cmpIds[0]]) {
    await page.setViewportSize({ width: 1280, height: 720 });
    await page.click(`[data-testid="runs"] tr[data-run-id="${id}"]`);
    await until('its details', () => page.$(`#run-details[data-run="${id}"] .card`), 10000);
    for (const vp of [{ width: 1280, height: 720 }, { width: 390, height: 844 }]) {
      await page.setViewportSize(vp);
      await page.waitForTimeout(300);
      // A card's value text measured as drawn (a Range over it), against the card's own box.
      const cards = await page.$$eval('#run-details .card', (cs) => cs.map((c) => {
        const r = c.getBoundingClientRect();
        const range = document.createRange();
        range.selectNodeContents(c.querySelector('.card-value'));
        const t = range.getBoundingClientRect();
        return { label: c.querySelector('.card-label').textContent, value: c.querySelector('.card-value').textContent.trim(),
          out: t.right > r.right - 1 || t.left < r.left || t.width === 0 };
      }));
      const bad = cards.filter((x) => x.out).map((x) => `${x.label} ${x.value}`);
      const psi = cards.find((x) => x.label === 'RMSE ψ');
      // Its unit beside the number: "0.129°" (degrees sit on the number) or "5.71×10⁻¹⁹ m".
      check(bad.length === 0 && !!psi && /^\S+(\s+\S+|°)$/.test(psi.value),
        `${id === sf.id ? 'sensor_fusion' : 'paper'} at ${vp.width} × ${vp.height}: every card's value and unit inside its card (RMSE ψ ${psi?.value}; spilling: ${bad})`);
      await page.locator('#run-details .cards').first().screenshot({ path: `${process.argv[3] ?? '.'}/build/screenshots/labels-cards-${vp.width}.png` });
    }
  }
  await page.setViewportSize({ width: 1280, height: 720 });
});

await step('finding 6: Compare labels metrics and fields from the table, says what bold green is, shows every controller', async () => {
  await page.goto(`${srv.base}/#run=${cmpIds[0]}`);
  await page.reload();
  await until('the run list', () => page.$(`[data-testid="runs"] tr[data-run-id="${cmpIds[3]}"]`), 10000);
  for (const id of cmpIds) await page.check(`[data-testid="runs"] tr[data-run-id="${id}"] [data-testid="compare-pick"]`);
  await page.click('[data-testid="compare"]');
  await until('the comparison', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === cmpIds.join(','), 15000);
  const rows = await page.$$eval('[data-testid="compare-table"] tbody tr', (t) => t.map((r) => ({ k: r.dataset.metric, label: r.cells[0].textContent, unit: r.cells[1].textContent })));
  // The table's unit as the dashboard shows it: fractions as %, angles in degrees (rad → °, rad²·s → °²·s).
  const shownUnit = (u) => (u === '1' ? '%' : u.replace(/^rad/, '°'));
  const wrong = rows.filter((r) => !metricLabel.has(r.k) || r.label !== metricLabel.get(r.k).label ||
    r.unit !== shownUnit(metricLabel.get(r.k).unit));
  check(rows.length > 40 && wrong.length === 0, `every metric row reads the table's label and unit (${rows.length} rows; wrong: ${wrong.slice(0, 3).map((r) => `${r.k}=${r.label} ${r.unit}`)})`);
  const byK = new Map(rows.map((r) => [r.k, r]));
  check(byK.get('itae/psi')?.label === 'ITAE ψ' && byK.get('ghat/x')?.unit === 'm/s²', `itae/psi → ${byK.get('itae/psi')?.label}, ghat/x in ${byK.get('ghat/x')?.unit}`);
  const legend = await page.textContent('[data-testid="compare-best-legend"]').catch(() => '');
  check(/bold green/.test(legend) && /best/.test(legend), `bold green is explained: "${legend}"`);
  const fit = await page.$eval('[data-testid="compare-table"]', (t) => {
    const box = t.closest('.scroll-x') ?? t.parentElement;
    const heads = [...t.querySelectorAll('th[data-run]')].map((h) => h.getBoundingClientRect().right);
    return { sw: box.scrollWidth, cw: box.clientWidth, right: box.getBoundingClientRect().right, heads };
  });
  check(fit.heads.length === 4 && fit.sw <= fit.cw + 1 && fit.heads.every((r) => r <= fit.right + 0.5 && r <= 1280),
    `all four controller columns without a horizontal scroll at 1280 (scroll ${fit.sw} ≤ ${fit.cw}; column ends ${fit.heads.map(Math.round)})`);
  const diff = await page.$$eval('[data-testid="config-diff"] tbody tr', (t) => t.map((r) => ({ p: r.dataset.path, label: r.cells[0].textContent })));
  const raw = diff.filter((d) => d.label.startsWith('/') && fieldLabel.has(d.p));
  check(diff.length > 0 && raw.length === 0, `config fields by their labels (${diff.slice(0, 3).map((d) => `${d.p} → ${d.label}`)})`);
  await page.getByTestId('compare-table').scrollIntoViewIfNeeded();
  await screenshot(page, 'labels-compare-1280.png');
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(300);
  await page.getByTestId('compare-summary').scrollIntoViewIfNeeded();
  await screenshot(page, 'labels-compare-390.png');
  await page.setViewportSize({ width: 1280, height: 720 });
});

await step('finding 6: the Sweeps view labels metrics and parameters; "fly ▶" and the list\'s actions on screen', async () => {
  await page.getByTestId('tab-sweeps').click();
  await until('the sweep in the list', () => page.$(`[data-testid="sweep-row"][data-sweep-id="${sweep.id}"]`), 10000);
  await page.click(`[data-testid="sweep-row"][data-sweep-id="${sweep.id}"] button[data-act="select"]`);
  await until('its cases', () => page.$('[data-testid="cases-table"] tbody tr[data-case]'), 10000);
  const opts = await page.$$eval('[data-testid="box-metric"] option', (o) => o.map((x) => [x.value, x.textContent]));
  const badOpt = opts.filter(([v, t]) => !t.startsWith(metricLabel.get(v)?.label ?? '\u0000'));
  check(opts.length > 0 && badOpt.length === 0, `the metric choices are labels (${opts.slice(0, 3).map((o) => o[1])}; wrong ${badOpt.map((o) => o[0])})`);
  const heads = await page.$$eval('[data-testid="cases-table"] thead th', (t) => t.map((x) => x.textContent.trim()));
  check(heads.includes('wind scale [×]') && !heads.some((h) => h.startsWith('/')), `the parameter column is "wind scale [×]" (${heads.slice(0, 6)})`);
  const param = await page.$$eval('[data-testid="scatter-param"] option', (o) => o.map((x) => x.textContent));
  check(param.includes('wind scale [×]'), `the scatter's axis choice is labelled (${param})`);
  const axis = await page.$$eval('[data-testid="scatter"] .axis-title', (t) => t.map((x) => x.textContent));
  check(axis.includes('wind scale [×]') && !axis.some((a) => a.startsWith('/') || /^[a-z_]+\/[a-z]+/.test(a)), `the scatter's axis titles (${axis})`);
  for (const width of [1280, 1920]) {
    await page.setViewportSize({ width, height: width === 1280 ? 720 : 1080 });
    await page.waitForTimeout(300);
    await page.getByTestId('cases-table').scrollIntoViewIfNeeded();
    const fly = await clipped('[data-testid="cases-table"] [data-testid="fly"]');
    const n = await page.$$eval('[data-testid="cases-table"] [data-testid="fly"]', (b) => b.length);
    check(n === 4 && fly.length === 0, `${width}: every case's "fly ▶" is on screen (${n} buttons; clipped ${fly.length})`);
    await page.getByTestId('sweeps').scrollIntoViewIfNeeded();
    const acts = await clipped('[data-testid="sweeps"] td.acts > *');
    check(acts.length === 0, `${width}: the sweep list's actions are not clipped (${acts.map((a) => a.text)})`);
    await screenshot(page, `labels-sweeps-${width}.png`);
  }
  await page.setViewportSize({ width: 1280, height: 720 });
});

await step('finding 8: the Sweeps view hides the single-run Launch panel, and n and seed while only grid values are set', async () => {
  await page.getByTestId('tab-sweeps').click();
  const vis = await page.evaluate(() => {
    const shown = (e) => !!e && e.getClientRects().length > 0 && getComputedStyle(e).visibility !== 'hidden';
    return {
      launcher: shown(document.querySelector('#launcher')),
      scenarios: [...document.querySelectorAll('select')].filter((s) => /scenario/.test(s.dataset.testid ?? '') && shown(s)).length,
      launches: [...document.querySelectorAll('button[type="submit"]')].filter((b) => shown(b) && /launch/i.test(b.textContent)).length,
    };
  });
  check(!vis.launcher && vis.scenarios === 1 && vis.launches === 1, `one scenario select and one Launch button (${JSON.stringify(vis)})`);
  const row = page.getByTestId('vary-row').first();
  await row.getByTestId('vary-pointer').fill('/disturbances/wind_scale');
  await row.getByTestId('vary-kind').selectOption('grid');
  await row.getByTestId('vary-values').fill('0.5, 1, 2');
  const gridOnly = { n: await page.isVisible('[data-testid="sweep-n"]'), seed: await page.isVisible('[data-testid="sweep-seed"]') };
  check(!gridOnly.n && !gridOnly.seed, `grid values only: "random draws n" and "seed" hidden (${JSON.stringify(gridOnly)})`);
  await row.getByTestId('vary-kind').selectOption('uniform');
  check(await page.isVisible('[data-testid="sweep-n"]') && await page.isVisible('[data-testid="sweep-seed"]'), 'a random draw: n and seed shown again');
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(300);
  await screenshot(page, 'labels-sweeps-390.png');
  await page.setViewportSize({ width: 1280, height: 720 });
});

check(outside.length === 0, `no request left the server (${outside.slice(0, 3)})`);
check(consoleErrors.length === 0, `no console errors (${consoleErrors.slice(0, 3)})`);
await finish();
