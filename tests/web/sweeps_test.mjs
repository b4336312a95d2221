// The Sweeps view (web/js/sweeps/) against a real server: the tab and its panels,
// a small sweep built with the form (hover, two controllers, a random mass) and launched, its
// progress followed over the live stream to the end (no reload), the box plots (one per
// controller, the drawn median at the aggregates' p50), the success rates, the scatter (a point
// per flight), the case table sorted by a metric as the API sorts it (mouse and keyboard), a
// pasted bad spec answered with the server's pointer, "fly" flying a case as a run shown in the
// Live view with the case's config, the view's own panel arrangement, and a phone-width page.
//   node sweeps_test.mjs <octosim> <repo-root>
import {
  check, finish, info, loadDashboard, openBrowser, rest, screenshot, startServer, step, until,
} from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
let sweepId = null;
let detail = null;

const boxes = () => page.$$eval('[data-testid="boxplot"] [data-testid="box"]', (bs) => bs.map((b) => {
  const svg = b.closest('svg');
  const [d0, d1] = svg.dataset.domain.split(',').map(Number);
  const [r0, r1] = svg.dataset.range.split(',').map(Number);
  const y = Number(b.querySelector('[data-testid="median"]').getAttribute('y1'));
  return { controller: b.dataset.controller, metric: svg.dataset.metric, p50: Number(b.dataset.p50), p25: Number(b.dataset.p25),
    p75: Number(b.dataset.p75), n: Number(b.dataset.n), drawn: d0 + ((y - r0) / (r1 - r0)) * (d1 - d0), perPx: Math.abs((d1 - d0) / (r1 - r0)) };
}));
const tableRows = () => page.$$eval('[data-testid="cases-table"] tbody tr[data-case]',
  (trs) => trs.map((t) => `${t.dataset.case}/${t.dataset.controllerIndex}`));

await step('the Sweeps tab shows its own panels', async () => {
  await loadDashboard(page, srv);
  await page.evaluate(() => { window.__sameDocument = true; });
  await page.getByTestId('tab-sweeps').click();
  check(await page.getAttribute('[data-testid="tab-sweeps"]', 'aria-selected') === 'true', 'the Sweeps tab is selected');
  const vis = await page.$$eval('#panels > .panel', (ps) => ps.filter((p) => !p.hidden).map((p) => p.dataset.panel));
  check(['sweep-builder', 'sweep-list', 'sweep-progress', 'sweep-boxplot', 'sweep-success', 'sweep-paired', 'sweep-scatter', 'sweep-cases']
    .every((p) => vis.includes(p)) && !vis.includes('view') && !vis.some((p) => p.startsWith('plot-')), `only the sweep panels show (${vis})`);
  check(await page.$eval('#playhead', (e) => e.hidden), 'no playhead in the Sweeps view');
  await until('the builder\'s scenarios', () => page.$$eval('[data-testid="sweep-scenario"] option', (o) => o.length > 0));
  const scen = await page.$$eval('[data-testid="sweep-scenario"] option', (o) => o.map((x) => x.value));
  const expected = (await api.get('/api/scenarios')).scenarios.map((s) => s.name);
  check(JSON.stringify(scen) === JSON.stringify(expected), `the scenario select is GET /api/scenarios (${scen})`);
  const ctls = await page.$$eval('[data-testid="sweep-controller"]', (b) => b.map((x) => x.value));
  const expCtl = (await api.get('/api/controllers')).controllers.map((c) => c.type);
  check(JSON.stringify(ctls) === JSON.stringify(expCtl), `a checkbox per controller of GET /api/controllers (${ctls})`);
});

await step('build a sweep with the form; the spec JSON is what the form says; launch', async () => {
  await page.getByTestId('sweep-name').fill('ui mass sweep');
  await page.selectOption('[data-testid="sweep-scenario"]', 'hover');
  await page.getByTestId('sweep-duration').fill('3');
  for (const c of await page.$$eval('[data-testid="sweep-controller"]', (b) => b.map((x) => x.value))) {
    const box = page.locator(`[data-testid="sweep-controller"][value="${c}"]`);
    if (['it2_adaptive', 'pid'].includes(c)) await box.check(); else await box.uncheck();
  }
  const row = page.getByTestId('vary-row').first();
  await row.getByTestId('vary-pointer').fill('/plant/mass');
  await row.getByTestId('vary-kind').selectOption('uniform');
  await row.getByTestId('vary-min').fill('1.5');
  await row.getByTestId('vary-max').fill('2.5');
  await page.getByTestId('sweep-n').fill('10');
  await page.getByTestId('sweep-seed').fill('3');
  const spec = JSON.parse(await page.getByTestId('sweep-spec').inputValue());
  const want = { name: 'ui mass sweep', base: { scenario: 'hover', duration: 3 }, controllers: ['it2_adaptive', 'pid'],
    random: { n: 10, seed: 3, draws: { '/plant/mass': { dist: 'uniform', min: 1.5, max: 2.5 } } } };
  check(JSON.stringify(spec) === JSON.stringify(want), `the spec JSON: ${JSON.stringify(spec)}`);
  check(/10 cases × 2 controllers = 20 flights/.test(await page.getByTestId('sweep-size').textContent()), 'the size is shown: 20 flights');
  await page.getByTestId('sweep-launch').click();
  sweepId = await until('the new sweep selected in the list', () => page.$eval('[data-testid="sweep-row"].selected', (r) => r.dataset.sweepId).catch(() => null));
  info('sweep', sweepId);
  const s = await api.get(`/api/sweeps/${sweepId}`);
  check(s.name === 'ui mass sweep' && s.n_flights === 20 && JSON.stringify(s.controllers) === '["it2_adaptive","pid"]',
    `the server has it: ${s.name}, ${s.n_flights} flights, ${s.controllers}`);
});

await step('the progress follows the live stream to the end', async () => {
  const p = await until('the progress at 20 of 20, completed', () => page.$eval('[data-testid="sweep-progress"]', (e) =>
    (e.dataset.status === 'completed' && e.dataset.done === '20' && e.dataset.total === '20' ? { ...e.dataset } : null)), 30000);
  check(Number(p.events) >= 1 && p.ended === 'completed', `progress events arrived over the stream (${p.events}) and it ended: ${p.ended}`);
  check(await page.evaluate(() => window.__sameDocument === true), 'the page was not reloaded');
  const text = await page.getByTestId('progress-flights').textContent();
  check(/20\s*\/\s*20 \(100 %\)/.test(text), `flights done / total shown (${text})`);
  check(/completed 20/.test(await page.getByTestId('progress-outcomes').textContent()), 'completed, diverged and crashed counts shown');
  await until('the list row completed', () => page.$eval(`[data-testid="sweep-row"][data-sweep-id="${sweepId}"]`, (r) => r.dataset.status === 'completed'));
});

await step('box plots: one per controller, the median drawn at the aggregates\' p50', async () => {
  // The results are read again when the stream ends: wait for the final ones.
  await until('the final results', () => page.$(`[data-testid="sweep-boxplot"][data-sweep="${sweepId}"][data-final="true"]`));
  detail = await api.get(`/api/sweeps/${sweepId}`);
  const agg = detail.aggregates.controllers;
  const b = await until('two boxes', async () => { const x = await boxes(); return x.length === 2 ? x : null; }, 15000);
  const check1 = (list, what) => {
    for (const box of list) {
      const a = agg.find((c) => c.label === box.controller)?.metrics?.[box.metric];
      check(a && box.p50 === a.p50 && box.p25 === a.p25 && box.p75 === a.p75 && box.n === a.n,
        `${what}: ${box.controller} ${box.metric}: box p25/p50/p75/n = aggregates (${box.p50} vs ${a?.p50})`);
      check(Math.abs(box.drawn - a.p50) <= box.perPx * 1.01, `${what}: ${box.controller}: the median line is drawn at p50 (${box.drawn} vs ${a.p50}, 1 px = ${box.perPx})`);
    }
  };
  check(JSON.stringify(b.map((x) => x.controller)) === JSON.stringify(agg.map((c) => c.label)), `a box per controller (${b.map((x) => x.controller)})`);
  check1(b, 'default metric');
  await page.selectOption('[data-testid="box-metric"]', 'rmse/z');
  const z = await until('the rmse/z boxes', async () => { const x = await boxes(); return x.length === 2 && x[0].metric === 'rmse/z' ? x : null; });
  check1(z, 'rmse/z');
  const title = await page.$eval('[data-testid="box-metric"]', (s) => s.selectedOptions[0].textContent);
  check(title === 'RMSE z [m]', `the metric has its label and unit (${title})`);
});

await step('success rates and their intervals are the API\'s', async () => {
  const shownRates = await page.$$eval('[data-testid="success-rate"]', (ls) => ls.map((l) => ({ c: l.dataset.controller, rate: Number(l.dataset.rate),
    lo: Number(l.dataset.lo), hi: Number(l.dataset.hi), text: l.textContent })));
  const agg = detail.aggregates.controllers;
  check(shownRates.length === agg.length, `one rate per controller (${shownRates.length})`);
  for (const a of agg) {
    const s = shownRates.find((x) => x.c === a.label);
    const pct = `${(100 * a.success_rate).toPrecision(3)} %`;
    check(s && s.rate === a.success_rate && s.lo === a.success_ci95[0] && s.hi === a.success_ci95[1] && s.text.includes(pct),
      `${a.label}: ${pct}, CI [${a.success_ci95.map((v) => v.toFixed(3))}] (shown: ${s?.text})`);
  }
  const paired = await page.$$eval('[data-testid="paired-table"] tbody tr', (t) => t.length);
  check(paired === detail.metrics.length, `the paired differences table has a row per metric (${paired})`);
});

await step('the scatter has a point per flight', async () => {
  const n = await until('the scatter of every flight', () => page.$eval('[data-testid="scatter"]', (s) => ({ points: Number(s.dataset.points), dots: s.querySelectorAll('circle.pt').length,
    param: s.dataset.param })).then((x) => (x.points === detail.n_flights ? x : null)).catch(() => null));
  check(n.points === 20 && n.dots === 20, `20 points for 20 flights (${JSON.stringify(n)})`);
  check(n.param === '/plant/mass', `against the sweep's parameter (${n.param})`);
});

await step('sorting the case table by a metric orders rows as the API does', async () => {
  await page.click('[data-testid="sort-rmse/z"]');
  await until('sorted ascending', () => page.$eval('[data-testid="sort-rmse/z"]', (b) => b.closest('th').getAttribute('aria-sort') === 'ascending'));
  const asc = (await api.get(`/api/sweeps/${sweepId}/cases?sort=rmse/z&order=asc&limit=25`)).cases.map((c) => `${c.case}/${c.controller_index}`);
  let rows = await tableRows();
  check(JSON.stringify(rows) === JSON.stringify(asc), `ascending by rmse/z: ${rows.slice(0, 6)}… = API ${asc.slice(0, 6)}…`);
  const values = await page.$$eval('[data-testid="cases-table"] tbody td[data-metric="rmse/z"]', (t) => t.map((x) => Number(x.dataset.value)));
  check(values.every((v, i) => i === 0 || values[i - 1] <= v), 'the rmse/z column ascends');
  // The keyboard: the header is a button; Enter on it reverses the order.
  await page.focus('[data-testid="sort-rmse/z"]');
  await page.keyboard.press('Enter');
  await until('sorted descending', () => page.$eval('[data-testid="sort-rmse/z"]', (b) => b.closest('th').getAttribute('aria-sort') === 'descending'));
  const desc = (await api.get(`/api/sweeps/${sweepId}/cases?sort=rmse/z&order=desc&limit=25`)).cases.map((c) => `${c.case}/${c.controller_index}`);
  rows = await tableRows();
  check(JSON.stringify(rows) === JSON.stringify(desc), `descending by rmse/z (keyboard): ${rows.slice(0, 6)}… = API ${desc.slice(0, 6)}…`);
  check(await page.evaluate(() => document.activeElement?.dataset?.sort) === 'rmse/z', 'the focus stays on the header');
});

await step('a pasted bad spec shows the server\'s error pointer', async () => {
  const bad = { base: { scenario: 'hover', duration: 2 }, controllers: ['it2_adaptive'],
    random: { n: 2, draws: { '/plant/mass': { dist: 'uniform', min: 3, max: 1 } } } };
  const r = await fetch(`${srv.base}/api/sweeps`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(bad) });
  const problem = await r.json();
  const pointers = problem.errors.map((e) => e.pointer);
  info('the server says', JSON.stringify(problem.errors));
  await page.getByTestId('sweep-spec').fill(JSON.stringify(bad, null, 2));
  await page.getByTestId('sweep-launch').click();
  const shownPtrs = await until('the errors', async () => {
    const p = await page.$$eval('[data-testid="sweep-errors"] li[data-pointer]', (l) => l.map((x) => x.dataset.pointer));
    return p.length ? p : null;
  });
  check(r.status === 400 && JSON.stringify(shownPtrs) === JSON.stringify(pointers), `the pointers shown are the server's (${shownPtrs})`);
  const text = await page.getByTestId('sweep-errors').textContent();
  check(text.includes('/random/draws/~1plant~1mass/min'), `the error names /random/draws/~1plant~1mass/min (${text})`);
  await page.getByTestId('sweep-spec').fill('{"base": {"scenario": "hover"}, "controllers": [');
  await page.getByTestId('sweep-launch').click();
  await until('the JSON error', async () => /invalid JSON/.test(await page.getByTestId('sweep-errors').textContent()));
  check(true, 'broken JSON is sent as it is, and the server\'s answer shown');
  const all = (await api.get('/api/sweeps')).sweeps.length;
  check(all === 1, `nothing was created by the bad specs (${all} sweep)`);
});

await step('arrange the Sweeps view: kept per view', async () => {
  const order = () => page.$$eval('#panels > .panel:not([hidden])', (p) => p.map((x) => x.dataset.panel));
  const before = await order();
  await page.click('#arrange');
  await page.click('.panel[data-panel="sweep-progress"] .ptools [data-act="earlier"]');
  const moved = await order();
  check(moved.indexOf('sweep-progress') === before.indexOf('sweep-progress') - 1, `the progress panel moved earlier (${moved})`);
  await page.click('#arrange');
  const saved = await page.evaluate(() => JSON.parse(localStorage.getItem('octosim.layout.v2')));
  check(saved?.sweeps?.order?.indexOf('sweep-progress') < saved?.sweeps?.order?.indexOf('sweep-list') &&
    saved.live.order.indexOf('view') === 0, 'the sweeps arrangement is kept on its own; the live one is as it was');
  await page.click('#layout-reset');
  check(JSON.stringify(await order()) === JSON.stringify(before), 'reset layout puts it back');
});

await step('a phone-width page: one column, nothing wider than the screen', async () => {
  await screenshot(page, 'sweeps-1280x720.png');
  await page.setViewportSize({ width: 390, height: 844 });
  const l = await until('one column', () => page.evaluate(() => {
    const ps = [...document.querySelectorAll('#panels > .panel:not([hidden])')].map((p) => p.getBoundingClientRect());
    const lefts = new Set(ps.map((r) => Math.round(r.left)));
    return lefts.size === 1 ? { lefts: [...lefts], sw: document.documentElement.scrollWidth, w: innerWidth, widest: Math.max(...ps.map((r) => r.right)) } : null;
  }));
  check(l.sw <= l.w && l.widest <= l.w + 0.5, `no horizontal overflow at 390 px (${JSON.stringify(l)})`);
  await screenshot(page, 'sweeps-390x844.png');
  await page.setViewportSize({ width: 1280, height: 720 });
});

await step('"fly" on a case flies its config as a run, shown in the Live view', async () => {
  const first = await page.$eval('[data-testid="cases-table"] tbody tr[data-case]', (t) => ({ c: Number(t.dataset.case), k: Number(t.dataset.controllerIndex) }));
  const runsBefore = (await api.get('/api/runs?limit=50')).runs.length;
  await page.click('[data-testid="cases-table"] tbody tr[data-case] [data-testid="fly"]');
  const runId = await until('the Live view on a new run', () => page.evaluate(() => {
    const id = document.querySelector('[data-testid="view3d"]').dataset.run;
    return id && document.body.dataset.view === 'live' ? id : null;
  }));
  check(await page.getAttribute('[data-testid="tab-live"]', 'aria-selected') === 'true', 'the Live tab is selected');
  const flight = await api.get(`/api/sweeps/${sweepId}/cases/${first.c}/${first.k}`);
  const run = await api.run(runId);
  const runs = (await api.get('/api/runs?limit=50')).runs.length;
  check(runs === runsBefore + 1, `one run created (${runsBefore} -> ${runs})`);
  info('case config', JSON.stringify(flight.config));
  const c = flight.config, r = run.config;
  check(r.scenario === c.scenario && r.plant.mass === c.plant.mass && r.controller.type === c.controller.type &&
    r.seed === c.seed && r.duration === c.duration,
  `the run's config is the case's: scenario ${r.scenario}, mass ${r.plant.mass}, controller ${r.controller.type}, seed ${r.seed}, duration ${r.duration}`);
  await until('the run flies with telemetry', async () => Number(await page.$eval('[data-testid="plots"]', (e) => e.dataset.rows)) > 0, 20000);
  check(true, 'the plots fill from the run\'s stream');
  await page.getByTestId('tab-sweeps').click();
  check(await page.$eval(`[data-testid="sweep-row"][data-sweep-id="${sweepId}"]`, (r) => r.classList.contains('selected')), 'back in Sweeps, the sweep is still selected');
});

await step('no console error and nothing requested outside the server', async () => {
  // Chromium logs the two refused POSTs of the bad specs as failed loads; nothing else may be there.
  const refused = consoleErrors.filter((e) => /status of 400 \(Bad Request\)/.test(e));
  const other = consoleErrors.filter((e) => !refused.includes(e));
  check(refused.length === 2 && other.length === 0, `no console errors but the two 400s asked for (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request leaves the server (${outside.join(', ')})`);
});

await finish();
