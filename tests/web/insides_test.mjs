// The controller panel explains itself (issue 23, finding 10) against a real server: one-line
// explanations of NB … PB, type reduction and the switch points k_l, k_r of the 49 rules; the laws
// column without the debug note "[ξ check: …]"; numbers in readable type (≥ 12.5 px) and never in
// e-notation; "compare footprints & T1" ends with a numeric summary (each footprint's RMSE and
// how far apart they are, equal to GET /api/compare), and the compare view says the same in
// numbers, with a compact band legend (one entry per run) and the intervals' mean widths.
//   node insides_test.mjs <octosim> <repo-root>
import { check, finish, info, openBrowser, rest, screenshot, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
// hover: its side wind from 5 s moves x, so the footprints' estimates and intervals differ by 7 s.
const run = await api.launch({ scenario: 'hover', duration: 7, pace: 0, name: 'insides' });
await api.waitFinished(run.id);

await step('finding 10: the panel explains NB … PB, type reduction and the switch points; the laws leak no debug note', async () => {
  await page.goto(`${srv.base}/#run=${run.id}`);   // the page opens the run of its address
  await until('the replay', async () => /REPLAY/.test(await page.textContent('[data-testid="run-state"]')), 15000);
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  // A step with the type-reduced intervals shown.
  await page.$eval('[data-testid="scrubber"]', (e) => { e.value = '6'; e.dispatchEvent(new Event('input', { bubbles: true })); });
  await until('the panel at t ≈ 6 s', async () => Math.abs(Number(await page.getAttribute('[data-testid="internals"]', 'data-t')) - 6) < 0.1, 15000, 150);
  await page.waitForTimeout(400);
  const ex = await page.$eval('[data-testid="internals"]', (p) => {
    const e = p.querySelector('[data-testid="internals-explain"]');
    return e && e.getClientRects().length ? [...e.querySelectorAll('dt')].map((d) => `${d.textContent}: ${d.nextElementSibling?.textContent ?? ''}`) : [];
  });
  info(ex.join(' | '));
  check(ex.some((l) => /^NB … PB: .*negative big.*zero.*positive/.test(l)), 'NB … PB explained');
  check(ex.some((l) => /^type reduction: .*\[y_l, y_r\]/.test(l)), 'type reduction explained');
  check(ex.some((l) => /^switch points k_l, k_r of 49: .+/.test(l)), 'the switch points k_l, k_r of 49 explained');
  const laws = await page.textContent('[data-testid="internals-laws"]');
  check(!/ξ check|\[ξ/.test(laws), `the laws column has no debug note (${laws.slice(0, 120).replace(/\s+/g, ' ')}…)`);
});

await step('finding 10: numbers readable: no e-notation, ≥ 12.5 px', async () => {
  // Just after the side wind starts (5 s, on y) the errors and rates are tiny: the numbers a 1e-5 would show.
  await page.selectOption('[data-testid="internals-axis"]', 'y');
  const enote = [];
  let sizes = [];
  for (const t of [5.01, 5.05, 6]) {
    await page.$eval('[data-testid="scrubber"]', (e, v) => { e.value = String(v); e.dispatchEvent(new Event('input', { bubbles: true })); }, t);
    await until(`the panel at t ≈ ${t} s`, async () => Math.abs(Number(await page.getAttribute('[data-testid="internals"]', 'data-t')) - t) < 0.006, 15000, 100);
    await page.waitForTimeout(300);
    const r = await page.$eval('[data-testid="internals"]', (p) => ({
      texts: [...p.querySelectorAll('.in-num, .in-tr, .in-grades td, .in-detail, .in-when, .in-terms p')].map((e) => e.textContent),
      sizes: [...p.querySelectorAll('.in-num, .in-tr, .in-grades td')].map((e) => parseFloat(getComputedStyle(e).fontSize)),
    }));
    enote.push(...r.texts.filter((x) => /\d(\.\d+)?e[+\u2212-]?\d/i.test(x)));
    sizes = r.sizes;
  }
  check(enote.length === 0, `no e-notation at t = 5.01, 5.05, 6 s (${enote.slice(0, 2)})`);
  check(sizes.length > 10 && Math.min(...sizes) >= 12.5, `the numbers are ≥ 12.5 px (smallest ${Math.min(...sizes)} px of ${sizes.length})`);
  await page.getByTestId('internals').screenshot({ path: `${process.argv[3] ?? '.'}/build/screenshots/insides-panel-1280.png` });
});

await step('on a phone (390 × 844): the sets, the rule grid and the laws keep a readable width', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  await page.waitForTimeout(600);
  const m = await page.$eval('[data-testid="internals"]', (p) => {
    const w = (sel) => Math.min(...[...p.querySelectorAll(sel)].filter((e) => e.getClientRects().length).map((e) => e.getBoundingClientRect().width));
    return { body: p.getBoundingClientRect().width, sets: w('.in-set-plot'), cell: w('.rg-cell'), num: w('.in-num'),
      height: p.closest('.panel').getBoundingClientRect().height };
  });
  info(JSON.stringify(m));
  check(m.sets > 0.8 * m.body, `a set's chart spans the panel (${Math.round(m.sets)} of ${Math.round(m.body)} px)`);
  check(m.cell >= 20, `the rule grid's cells are ≥ 20 px (${m.cell.toFixed(1)} px)`);
  check(m.num >= 200, `the laws' numbers have a line of their own (${Math.round(m.num)} px wide)`);
  check(m.height < 4000, `the panel is a few screens tall, not ten thousand pixels (${Math.round(m.height)} px)`);
  await page.getByTestId('internals').screenshot({ path: `${process.argv[3] ?? '.'}/build/screenshots/insides-panel-390.png` });
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.waitForTimeout(300);
});

await step('finding 10: "compare footprints & T1" says what differs, in numbers; a compact band legend', async () => {
  await page.getByTestId('internals-fou-compare').click();
  const ids = await until('the four launched', async () => {
    const r = await page.$eval('.in-fou', (e) => e.dataset.runs ?? '');
    return r && r.split(',').length === 4 ? r.split(',') : null;
  }, 15000);
  const items = await until('the footprint summary', async () => {
    const li = await page.$$eval('[data-testid="internals-fou-summary"] li', (l) => l.map((x) => ({ k: x.dataset.metric, apart: Number(x.dataset.apart), text: x.textContent })));
    return li.length ? li : null;
  }, 60000, 250);
  const cmp = await api.get(`/api/compare?ids=${ids.join(',')}`);
  for (const it of items) {
    const v = cmp.metrics[it.k].filter((x) => typeof x === 'number');
    const apart = Math.max(...v) === Math.min(...v) ? 0 : (Math.max(...v) - Math.min(...v)) / Math.abs(Math.min(...v));
    check(Math.abs(it.apart - apart) <= 1e-12 * Math.max(1, apart) && /IT2 scaled .*T1 /.test(it.text) && /%/.test(it.text),
      `${it.text} (API: ${(100 * apart).toFixed(3)} % apart)`);
  }
  check(items.length === 4, `RMSE of x, y, z, ψ summarised (${items.map((i) => i.k)})`);
  await until('the compare view on the four', async () => (await page.getAttribute('[data-testid="compare-result"]', 'data-runs')) === ids.join(','), 30000, 250);
  const sum = await page.$$eval('[data-testid="compare-summary"] li', (l) => l.map((x) => x.textContent));
  check(sum.length >= 4 && sum.every((t) => /apart|the same to/.test(t)), `the compare view says what differs in numbers (${sum[0]})`);
  await until('the band section', () => page.$('[data-testid="compare-band-legend"]'), 10000);
  const legend = await page.$$eval('[data-testid="compare-band-legend"] li', (l) => l.map((x) => x.textContent));
  const uLegend = await page.$$eval('[data-plot="band"] .u-legend .u-series', (s) => s.filter((x) => x.getClientRects().length).length);
  check(legend.length === 5 && uLegend === 0, `a compact band legend: ${legend.length} entries (4 runs and what the shading is), no 12-entry uPlot legend (${uLegend})`);
  await page.selectOption('[data-testid="compare-band-axis"]', 'y');   // hover's side wind acts on y
  const widths = await until('the widths of F̂_y', () => page.$eval('[data-testid="compare-band-widths"]', (p) => ({ text: p.textContent, means: JSON.parse(p.dataset.means ?? '[]') }))
    .then((w) => (/F̂_y/.test(w.text) ? w : null)), 15000);
  check(widths.means.length === 4 && widths.means[3] === 0 && widths.means.slice(0, 3).every((m) => m > 0) && /mean interval width/.test(widths.text),
    `the intervals' mean widths, T1's a line (${widths.text})`);
  await page.getByTestId('compare-bands').scrollIntoViewIfNeeded();
  await screenshot(page, 'insides-compare-bands-1280.png');
});

check(outside.length === 0, `no request left the server (${outside.slice(0, 3)})`);
check(consoleErrors.length === 0, `no console errors (${consoleErrors.slice(0, 3)})`);
await finish();
