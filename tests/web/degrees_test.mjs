// Issue 23's finding 9 across every view: the dashboard shows angles in degrees (the API keeps
// radians) with the unit beside each number. In Live, in Replay's run details, in Compare (its
// metric table, its config diff, its ψ error plot) and in Sweeps (an angle field varied, an angle
// metric charted) no "rad" is visible, and each angle shown equals the API's radians × 180/π.
//   node degrees_test.mjs <octosim> <repo-root>
import { check, finish, info, loadDashboard, openBrowser, rest, screenshot, shown, sleep, startServer, step, until } from './lib.mjs';

const kDeg = 180 / Math.PI;
const srv = await startServer();
const api = rest(srv);
const { page, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 }, webgl: false });

// Two finished runs that differ in an angle field (tilt max) and tilt in a gust; a sweep over that
// field; a paced run to watch live.
const gust = { gusts: [{ t: 1, duration: 0.5, accel: [4, 3, 0] }] };
const yaw = (to) => ({ type: 'steps', steps: [{ t: 0.5, axis: 'psi', to, duration: 1 }] });
const a = await api.launch({ scenario: 'paper', duration: 3, pace: 0, name: 'tilt 0.6', controller: { tilt_max: 0.6 }, disturbances: gust, reference: yaw(0.3) });
const b = await api.launch({ scenario: 'paper', duration: 3, pace: 0, name: 'tilt 0.7', controller: { type: 'pid', tilt_max: 0.7 }, disturbances: gust,
  reference: yaw(0.4) });
const sweep = await api.post('/api/sweeps', { name: 'tilt grid', base: { scenario: 'hover', duration: 2, disturbances: gust }, controllers: ['pid'],
  grid: { '/controller/tilt_max': [0.5, 0.7] } });
const runA = await api.waitFinished(a.id);
const runB = await api.waitFinished(b.id);
await until('the sweep to finish', async () => ['completed', 'failed', 'cancelled'].includes((await api.get(`/api/sweeps/${sweep.id}`)).status), 20000, 200);

/** The visible text of `sel` that names radians ("rad", "rad/s", "rad²·s"; not "radius"). */
const radText = (sel) => page.$$eval(sel, (roots) => roots.flatMap((r) => (r.innerText ?? '').split('\n'))
  .filter((l) => /(^|[^a-z])rad([^a-z]|$)/i.test(l)));
/** The first number of a text as people read it ("−1.22°" → −1.22). */
const num = (t) => Number(String(t).replace('\u2212', '-').replace(/×10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)/, (m, e) =>
  `e${[...e].map((c) => '⁻⁰¹²³⁴⁵⁶⁷⁸⁹'.indexOf(c)).map((i) => (i === 0 ? '-' : String(i - 1))).join('')}`).match(/-?\d+(\.\d+)?(e-?\d+)?/)?.[0]);
/** Shown with 3 significant digits: equal to want within half a unit of the last digit. */
const same3 = (shownText, want) => Math.abs(num(shownText) - want) <= 0.5 * 10 ** (Math.floor(Math.log10(Math.abs(want))) - 2) * 1.0001;

await step('Live: a run flying shows no angle in rad', async () => {
  await loadDashboard(page, srv);
  const live = await api.launch({ scenario: 'paper', duration: 30, pace: 1, name: 'live', disturbances: gust });
  await page.goto(`${srv.base}/#run=${live.id}`);
  await page.reload();
  await until('the live view', async () => { const s = await shown(page); return s.run === live.id && s.rows > 50; }, 10000, 100);
  const bad = await radText('main');
  check(bad.length === 0, `no "rad" in the Live view (${bad.slice(0, 4).join(' | ')})`);
  await api.post(`/api/runs/${live.id}/cancel`).catch(() => {});
});

await step('Replay: the run details show angle metrics in ° equal to the API × 180/π', async () => {
  await page.goto(`${srv.base}/#run=${a.id}`);
  await page.reload();
  await until('the replay', async () => { const s = await shown(page); return s.run === a.id && /REPLAY/.test(s.state) && s.rows > 0; }, 10000, 100);
  await until('the run details', () => page.$('#run-details [data-testid="card-max_tilt"]'), 10000);
  const m = runA.metrics;
  const tilt = await page.textContent('#run-details [data-testid="card-max_tilt"] .card-value');
  check(/°$/.test(tilt.trim()) && same3(tilt, m.max_tilt * kDeg) && !tilt.includes('('),
    `the max-tilt card reads ${tilt.trim()} once (API ${m.max_tilt} rad = ${(m.max_tilt * kDeg).toFixed(4)}°)`);
  const card = await page.textContent('#run-details [data-testid="card-max_tilt"]');
  check((card.match(/\d°/g) ?? []).length === 1, `the card says it once: "${card}"`);
  const scalar = await page.textContent('#run-details table.metrics.scalars tr[data-metric="max_tilt"] td');
  check(scalar.trim() === tilt.trim(), `the scalar table's max tilt reads the same, once: "${scalar}"`);
  const rows = await page.$$eval('#run-details table.metrics.axes tbody tr', (rs) => rs.map((r) => ({
    k: r.dataset.metric, unit: r.querySelector('td.unit')?.textContent, cells: [...r.querySelectorAll('td.num')].map((c) => [c.dataset.value, c.textContent]) })));
  const ang = rows.filter((r) => ['rmse', 'max_abs_error', 'iae'].includes(r.k) && r.cells.length === 3 && r.unit !== 'm' && !/m/.test(r.unit));
  const units = Object.fromEntries(ang.map((r) => [r.k, r.unit]));
  check(units.rmse === '°' && units.max_abs_error === '°' && units.iae === '°·s', `the attitude table's units (${JSON.stringify(units)})`);
  let worst = 0, n = 0;
  for (const r of ang) for (const [raw, text] of r.cells) {
    if (raw === '' || Number(raw) === 0) continue;
    n++;
    if (!same3(text, Number(raw) * kDeg)) worst++;
  }
  check(n >= 6 && worst === 0, `${n} attitude cells read the API's radians × 180/π (${worst} off)`);
  const bad = await radText('#run-details');
  check(bad.length === 0, `no "rad" in the run details (${bad.slice(0, 4).join(' | ')})`);
  await screenshot(page, 'degrees-details-1280.png', page.locator('#run-details'));
});

await step('Replay: the controller panel shows an angle subsystem\'s inputs and their sets in °', async () => {
  await page.locator('[data-testid="internals"]').scrollIntoViewIfNeeded();
  await page.selectOption('[data-testid="internals-axis"]', 'phi');
  await page.evaluate(() => window.octosim.playhead.seek(1.3));  // in the gust: φ away from 0
  const sets = await until('the φ sets', () => page.$$eval('[data-testid="internals"] figure.in-set', (fs) => fs.map((f) => ({
    cap: f.querySelector('.in-set-cap').textContent, ends: f.dataset.ends ?? '',
    value: f.querySelector('[data-testid^="mf-marker-"]')?.dataset.value, name: f.querySelector('[data-testid^="mf-marker-"]')?.dataset.testid })))
    .then((f) => (f.length === 2 && f.every((x) => x.name?.startsWith('mf-marker-phi') && x.value !== '' && Number(x.value) !== 0) ? f : null)), 10000);
  const units = ['°', '°/s'];
  sets.forEach((f, i) => {
    const v = Number(f.value) * kDeg;
    check(f.cap.endsWith(units[i]) && Math.abs(num(f.cap.split('=')[1]) - v) <= 1e-4 * Math.max(1, Math.abs(v)) && f.ends.split(' … ').every((e) => e.endsWith(units[i])),
      `${f.name.slice(10)}: "${f.cap}" for the API's ${f.value} (the sets drawn over ${f.ends})`);
  });
  const caption = await page.textContent('[data-testid="internals-laws"] caption');
  check(/rad/.test(caption) && /radians/.test(caption), `the laws keep the controller's radians and say so: "${caption}"`);
});

await step('Compare: the metric table, the config diff and the ψ error plot in degrees', async () => {
  for (const id of [a.id, b.id]) await page.check(`[data-testid="runs"] tr[data-run-id="${id}"] [data-testid="compare-pick"]`);
  await page.click('[data-testid="compare"]');
  await until('the comparison', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === `${a.id},${b.id}`, 15000);
  const row = (k) => page.$eval(`[data-testid="compare-table"] tr[data-metric="${k}"]`, (r) => ({
    unit: r.querySelector('td.unit').textContent, cells: [...r.querySelectorAll('td.num')].map((c) => [c.dataset.value, c.textContent]) }));
  for (const k of ['max_tilt', 'rmse/phi', 'ise/theta']) {
    const r = await row(k);
    const want = k.startsWith('ise') ? kDeg * kDeg : kDeg;
    check(r.unit === (k.startsWith('ise') ? '°²·s' : '°') && r.cells.every(([raw, t]) => Number(raw) === 0 || same3(t, Number(raw) * want)),
      `${k}: [${r.unit}] ${r.cells.map((c) => c[1]).join(', ')} (API ${r.cells.map((c) => c[0]).join(', ')})`);
  }
  const diff = await page.$eval('[data-testid="config-diff"] tr[data-path="/controller/tilt_max"]', (r) => r.innerText);
  check(/\[°\]/.test(diff) && /34\.3775/.test(diff) && /40\.107/.test(diff), `the config diff's tilt max in ° (${diff.replace(/\s+/g, ' ')})`);
  // A step's "to" is in m or rad by the axis it steps: ψ's in °.
  const to = await page.$eval('[data-testid="config-diff"] tr[data-path="/reference/steps/0/to"]', (r) => r.innerText).catch(() => '');
  check(/\[°\]/.test(to) && /17\.1887/.test(to) && /22\.9183/.test(to), `the ψ step's target in ° (${to.replace(/\s+/g, ' ')})`);
  const psi = await page.evaluate(() => {
    const c = window.octosim.compare.charts.find((x) => x.div?.dataset.plot === 'error-psi');
    return c && { label: c.u.axes[1].label, t: Array.from(c.u.data[0]), runs: c.u.data.slice(1).map((d) => Array.from(d)) };
  });
  const xLabel = await page.evaluate(() => window.octosim.compare.charts.find((x) => x.div?.dataset.plot === 'error-x')?.u.axes[1].label);
  check(xLabel === 'x − x_d [mm]', `Compare's x error is in mm, as Live's and Replay's (${xLabel})`);
  if (check(psi !== null, 'Compare has a ψ error plot')) {
    check(psi.label === 'ψ − ψ_d [°]', `its axis is in ° (${psi.label})`);
    const tel = await api.telemetry(a.id);
    const col = Object.fromEntries(tel.columns.map((c, i) => [c, i]));
    const wrap = (v) => { let w = v % (2 * Math.PI); if (w > Math.PI) w -= 2 * Math.PI; else if (w <= -Math.PI) w += 2 * Math.PI; return w; };
    let worst = 0, cmp = 0;
    // The plot is on a grid of its own: the API's rows either side, interpolated.
    const e = (r) => wrap(r[col.psi] - r[col.psi_d]);
    for (let i = 1; i < psi.t.length; i += Math.floor(psi.t.length / 9)) {
      const j = tel.rows.findIndex((x) => x[col.t] > psi.t[i]);
      if (j < 1) continue;
      const r0 = tel.rows[j - 1], r1 = tel.rows[j];
      const w = (psi.t[i] - r0[col.t]) / (r1[col.t] - r0[col.t]);
      const want = kDeg * (e(r0) + w * (e(r1) - e(r0)));
      if (Math.abs(want) < 1e-9) continue;
      worst = Math.max(worst, Math.abs(psi.runs[0][i] - want) / Math.abs(want));
      cmp++;
    }
    check(cmp >= 3 && worst < 1e-9, `${cmp} of its points equal the API's (ψ − ψ_d) × 180/π, worst relative difference ${worst}`);
  }
  // F̂ of an angle, in °/s²: the band plot's crisp line is the API's Fhat_phi × 180/π (run a, IT2).
  if (await page.$('[data-testid="compare-band-axis"]')) {
    await page.selectOption('[data-testid="compare-band-axis"]', 'phi');
    await page.selectOption('[data-testid="compare-band-which"]', 'F');
    const band = await page.evaluate(() => {
      const c = window.octosim.compare.charts.find((x) => x.div?.dataset.plot === 'band');
      return { label: c.u.axes[1].label, t: Array.from(c.u.data[0]), v: Array.from(c.u.data[1]), widths: document.querySelector('[data-testid="compare-band-widths"]').textContent };
    });
    const tel = await api.telemetry(a.id);
    const col = Object.fromEntries(tel.columns.map((c, i) => [c, i]));
    const i = band.t.findIndex((t) => t > 2);
    const j = tel.rows.findIndex((x) => x[col.t] > band.t[i]);
    const r0 = tel.rows[j - 1], r1 = tel.rows[j];
    const want = kDeg * (r0[col.Fhat_phi] + ((band.t[i] - r0[col.t]) / (r1[col.t] - r0[col.t])) * (r1[col.Fhat_phi] - r0[col.Fhat_phi]));
    check(band.label === 'F̂ [°/s²]' && Math.abs(band.v[i] - want) <= 1e-9 * Math.max(1e-9, Math.abs(want)) && /°\/s²/.test(band.widths),
      `F̂_φ's band in °/s² (${band.label}; ${band.v[i]} for the API's ${want / kDeg} rad/s²)`);
  }
  const bad = await radText('#compare-result');
  check(bad.length === 0, `no "rad" in Compare (${bad.slice(0, 4).join(' | ')})`);
  await screenshot(page, 'degrees-compare-1280.png');
});

await step('Sweeps: an angle field varied and an angle metric charted read in degrees', async () => {
  await page.goto(`${srv.base}/#sweep=${sweep.id}`);
  await page.reload();
  await until('its cases', () => page.$('[data-testid="cases-table"] tbody tr[data-case]'), 10000);
  const heads = await page.$$eval('[data-testid="cases-table"] thead th', (t) => t.map((x) => x.textContent.trim()));
  check(heads.includes('tilt max [°]'), `the parameter column is "tilt max [°]" (${heads.slice(0, 4)})`);
  const cells = await page.$$eval('[data-testid="cases-table"] tbody tr[data-case] td[data-value]', (t) => t.map((x) => [x.dataset.value, x.textContent])
    .filter(([v]) => v === '0.5' || v === '0.7'));
  check(cells.length === 2 && cells.every(([v, t]) => Math.abs(num(t) - Number(v) * kDeg) < 0.01 && /°$/.test(t)), `its values in ° (${cells.map((c) => c[1])})`);
  await page.selectOption('[data-testid="box-metric"]', 'max_tilt');
  await page.selectOption('[data-testid="scatter-metric"]', 'max_tilt');
  await sleep(200);
  // Tick labels against where they are drawn: the chart's scale (data-domain → data-range) in the API's radians.
  const ticks = await page.$$eval('[data-testid="boxplot"], [data-testid="scatter"]', (svgs) => svgs.map((s) => ({
    id: s.dataset.testid, dom: s.dataset.domain.split(',').map(Number), rng: s.dataset.range.split(',').map(Number),
    xdom: s.dataset.xDomain?.split(',').map(Number), xrng: s.dataset.xRange?.split(',').map(Number),
    y: [...s.querySelectorAll('.axis.y text')].map((t) => [Number(t.getAttribute('y')), t.textContent]),
    x: [...s.querySelectorAll('.axis.x text')].map((t) => [Number(t.getAttribute('x')), t.textContent]),
    titles: [...s.querySelectorAll('.axis-title')].map((t) => t.textContent) })));
  const inv = ([d0, d1], [r0, r1], p) => d0 + ((p - r0) / (r1 - r0)) * (d1 - d0);
  for (const c of ticks) {
    const off = c.y.filter(([py, t]) => Math.abs(inv(c.dom, c.rng, py) * kDeg - num(t)) > 1e-6 * Math.max(1, Math.abs(num(t))) + 0.01 * Math.abs(c.dom[1] - c.dom[0]) * kDeg);
    check(c.y.length >= 2 && off.length === 0 && c.titles.includes('max tilt [°]'),
      `${c.id}: y ticks in ° where they are drawn (${c.y.map((t) => t[1]).join(', ')}; off ${off.length}; titles ${c.titles.join(' / ')})`);
    if (c.id === 'scatter') {
      const xoff = c.x.filter(([px, t]) => Math.abs(inv(c.xdom, c.xrng, px) * kDeg - num(t)) > 0.01 * Math.abs(c.xdom[1] - c.xdom[0]) * kDeg);
      check(c.x.length >= 2 && xoff.length === 0 && c.titles.includes('tilt max [°]'), `scatter: x ticks in ° (${c.x.map((t) => t[1]).join(', ')})`);
    }
  }
  const stats = await page.$$eval('[data-testid="box-table"] td.num', (t) => t.map((x) => x.textContent));
  info(`max tilt statistics shown: ${stats.slice(0, 4).join(', ')}`);
  const bad = await radText('.sw-panel');
  check(bad.length === 0, `no "rad" in Sweeps (${bad.slice(0, 4).join(' | ')})`);
  await screenshot(page, 'degrees-sweeps-1280.png');
});

await step('Sweeps: an angle field entered in degrees goes to the API in radians', async () => {
  await page.getByTestId('tab-sweeps').click();
  const row = page.getByTestId('vary-row').last();
  if (!(await row.count())) await page.click('[data-testid="vary-add"]');
  const r = page.getByTestId('vary-row').last();
  await r.getByTestId('vary-pointer').fill('/controller/tilt_max');
  await r.getByTestId('vary-pointer').dispatchEvent('change');
  await r.getByTestId('vary-kind').selectOption('grid');
  await r.getByTestId('vary-values').fill('30, 40');
  await r.getByTestId('vary-values').dispatchEvent('input');
  const label = await r.locator('.sw-p-values label').textContent();
  const spec = JSON.parse(await page.getByTestId('sweep-spec').inputValue());
  const sent = spec.grid?.['/controller/tilt_max'];
  check(/\[°\]/.test(label) && Array.isArray(sent) && Math.abs(sent[0] - 30 / kDeg) < 1e-12 && Math.abs(sent[1] - 40 / kDeg) < 1e-12,
    `entered as "${label.trim()}" 30, 40; the spec has ${JSON.stringify(sent)} rad`);
});

check(consoleErrors.length === 0, `no console errors (${consoleErrors.slice(0, 3).join(' | ')})`);
await finish();
