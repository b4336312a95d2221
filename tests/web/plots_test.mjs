// The run's plots as a student reads them (issue 23's findings 1, 4, 7, 9, 12): the tracking-error
// plot and references that stand out from their signals; the estimation error in mm with one
// mark per event; an event clicked shows its effect; degrees on every angle; a cold start that
// says what the boxes are for and a ĝ plot that says what ĝ is. The tracking errors plotted are
// the API's telemetry, reference and actual, row for row.
//   node plots_test.mjs <octosim> <repo-root>
import { check, finish, info, loadDashboard, openBrowser, rest, screenshot, shown, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 }, webgl: false });

// A gust pushes y off y_d at 9 s; rotor 3 fails at 12.345 s, between two recorded rows (every 10 ms).
const kFaultT = 12.345;
const gusty = await api.launch({ scenario: 'paper', duration: 14, pace: 0,
  disturbances: { gusts: [{ t: 9, duration: 1, accel: [0, 5, 0] }] },
  faults: [{ rotor: 3, t: kFaultT, effectiveness: 0, known_to_allocator: true }] });
const fusion = await api.launch({ scenario: 'sensor_fusion', duration: 31, pace: 0 });
// Flown at 10× meanwhile, for the frame cost with a long live history on every chart.
const longRun = await api.launch({ scenario: 'paper', duration: 600, pace: 10 });

const chart = (id) => page.evaluate((pid) => {
  const c = window.octosim.plots.charts.find((x) => x.spec.id === pid);
  if (!c) return null;
  const ax = (i) => c.u.axes[i]?.label ?? null;
  return { labels: c.u.series.slice(1).map((s) => s.label), widths: c.u.series.slice(1).map((s) => s.width),
    strokes: c.u.series.slice(1).map((s) => (typeof s.stroke === 'function' ? s.stroke(c.u, 1) : s.stroke)),
    axisLabels: [ax(1), ax(2)], t: Array.from(c.u.data[0]), data: c.u.data.slice(1).map((d) => Array.from(d)),
    y: { min: c.u.scales.y.min, max: c.u.scales.y.max }, marks: c.marks?.map((m) => ({ t: m.ev.t, kind: m.ev.kind, x: m.x, y: m.y })),
    // Where the chart would put the marks if it did not lay them out (one row, each at its time).
    xs: window.octosim.plots.events.map((e) => ({ t: e.t, kind: e.kind, x: c.u.valToPos(e.t, 'x'), y: 0 })),
    title: document.querySelector(`.panel[data-panel="${pid}"] h2`)?.textContent ?? '' };
}, id);

async function open(id) {
  await page.goto(`${srv.base}/#run=${id}`);
  await page.reload();
  await until(`the replay of ${id}`, async () => { const s = await shown(page); return s.run === id && /REPLAY/.test(s.state) && s.rows > 0; }, 15000, 100);
  await sleep(300);
}

await step('12: a cold start says what each plot box is for; the ĝ plot says what ĝ is', async () => {
  await loadDashboard(page, srv);
  const boxes = await page.$$eval('.panel[data-panel^="plot-"]:not([hidden])', (ps) => ps.map((p) => {
    const h = p.querySelector('.plot-hint');
    return { id: p.dataset.panel, hint: h && !h.hidden && h.offsetHeight > 0 ? h.textContent : '' };
  }));
  check(boxes.length >= 4, `plot boxes shown on a cold start (${boxes.map((b) => b.id).join(', ')})`);
  check(boxes.every((b) => /launch/i.test(b.hint)), `each says how to fill it (${JSON.stringify(boxes)})`);
  await screenshot(page, 'plots-cold-1280.png');
});

await api.waitFinished(gusty.id);
const fused = await api.waitFinished(fusion.id, 90000);
const tel = await api.telemetry(gusty.id);
const col = Object.fromEntries(tel.columns.map((c, i) => [c, i]));
const wrap = (a) => { let w = a % (2 * Math.PI); if (w > Math.PI) w -= 2 * Math.PI; else if (w <= -Math.PI) w += 2 * Math.PI; return w; };

await step('1: a tracking-error plot (e_x, e_y, e_z in mm, e_ψ in °, 2–3 px) equal to the API telemetry', async () => {
  await open(gusty.id);
  const e = await chart('plot-error');
  if (!check(e !== null, 'the Replay view has a tracking-error plot')) return;
  check(['e_x', 'e_y', 'e_z', 'e_ψ'].every((l) => e.labels.includes(l)), `its series (${e.labels.join(', ')})`);
  check(e.widths.every((w) => w >= 2 && w <= 3), `its lines 2–3 px (${e.widths.join(', ')})`);
  check(e.axisLabels[0] === '[mm]' && e.axisLabels[1] === '[°]', `its axes' units (${e.axisLabels.join(', ')})`);
  // Reference − actual from the API at rows before, in and after the gust, against the plot's own data.
  let worst = 0, compared = 0;
  for (const t of [3, 9.5, 11, 13.5]) {
    const row = tel.rows.find((r) => Math.abs(r[col.t] - t) < 1e-6);
    const i = e.t.findIndex((v) => Math.abs(v - t) < 1e-6);
    if (!row || i < 0) continue;
    const want = { e_x: 1000 * (row[col.x] - row[col.x_d]), e_y: 1000 * (row[col.y] - row[col.y_d]), e_z: 1000 * (row[col.z] - row[col.z_d]),
      e_ψ: (wrap(row[col.psi] - row[col.psi_d]) * 180) / Math.PI };
    for (const [l, v] of Object.entries(want)) {
      worst = Math.max(worst, Math.abs(e.data[e.labels.indexOf(l)][i] - v) / Math.max(1e-9, Math.abs(v)));
      compared++;
    }
  }
  check(compared === 16 && worst < 1e-9, `16 values (reference and actual from GET …/telemetry) equal the plot's, worst relative difference ${worst}`);
  const gustRow = tel.rows.find((r) => Math.abs(r[col.t] - 9.5) < 1e-6);
  info(`at 9.5 s, in the gust: y − y_d = ${(1000 * (gustRow[col.y] - gustRow[col.y_d])).toFixed(2)} mm`);
  await page.locator('.panel[data-panel="plot-error"]').scrollIntoViewIfNeeded();
  await screenshot(page, 'plots-error-1280.png');
});

await step('1: references told from signals by weight and contrast; in the gust y leaves y_d visibly', async () => {
  const p = await chart('plot-position');
  const iy = p.labels.indexOf('y'), iyd = p.labels.indexOf('y_d');
  check(p.widths[iyd] >= 2 * p.widths[iy], `y_d is drawn at least twice as wide as y (${p.widths[iyd]} px vs ${p.widths[iy]} px)`);
  check(p.strokes[iyd] !== p.strokes[iy], `in another tone (${p.strokes[iyd]} vs ${p.strokes[iy]})`);
  // In the gust the two lines part by more than half their widths: both show.
  const px = await page.evaluate(([a, b]) => {
    const c = window.octosim.plots.charts.find((x) => x.spec.id === 'plot-position');
    const i = c.u.data[0].findIndex((v) => Math.abs(v - 9.8) < 1e-6);
    return Math.abs(c.u.valToPos(c.u.data[a + 1][i], 'y') - c.u.valToPos(c.u.data[b + 1][i], 'y'));
  }, [iy, iyd]);
  check(px > (p.widths[iy] + p.widths[iyd]) / 2, `at 9.8 s y is ${px.toFixed(1)} px from y_d on the chart`);
});

await step('9: angles in degrees on every plot (the API keeps radians), units on every axis', async () => {
  const yaw = await chart('plot-yaw');
  const att = await chart('plot-attitude');
  check(yaw.axisLabels[0] === '[°]' && att.axisLabels[0] === '[°]', `yaw and attitude axes in ° (${yaw.axisLabels[0]}, ${att.axisLabels[0]})`);
  const row = tel.rows.find((r) => Math.abs(r[col.t] - 13.5) < 1e-6);
  const i = att.t.findIndex((v) => Math.abs(v - 13.5) < 1e-6);
  const want = (row[col.phi] * 180) / Math.PI;
  check(i >= 0 && Math.abs(att.data[att.labels.indexOf('φ')][i] - want) <= 1e-9 * Math.abs(want) && Math.abs(want) > 1e-3,
    `φ plotted in degrees (${att.data[att.labels.indexOf('φ')][i]} for ${row[col.phi]} rad)`);
  const texts = await page.$$eval('.panel[data-panel^="plot-"]:not([hidden])', (ps) => ps.map((p) => p.querySelector('h2').textContent));
  check(texts.every((t) => !/\brad\b/.test(t) && /\[[^\]]+\]/.test(t)), `every plot's title has a unit, none in rad (${texts.join(' | ')})`);
  const rmsePsi = await page.$$eval('#run-details .card, #run-details td, #run-details [data-metric]', (els) =>
    els.map((e) => e.textContent).filter((t) => /ψ|psi/.test(t)).join(' | '));
  check(rmsePsi === '' || !/\brad\b/.test(rmsePsi), `the run details' ψ metrics not in rad (${rmsePsi.slice(0, 200)})`);
});

await step('7: clicking a fault event shows the moment just after it (thrust gone, ✕)', async () => {
  await page.locator(`[data-testid="events"] button.ev[data-kind="fault"]`).first().click();
  await until('the playhead to move', async () => (await shown(page)).t > 12, 15000, 50);
  await sleep(200);
  const s = await shown(page);
  const label = await page.$eval('[data-testid="thrust-3"]', (e) => e.textContent);
  check(s.t > kFaultT && s.t < kFaultT + 0.05, `the playhead at ${s.t} s, just after the fault at ${kFaultT} s`);
  check(s.F[2] < 0.05, `rotor 3's thrust already dropped (${s.F[2]} N)`);
  check(/✕/.test(label), `rotor 3 crossed out ("${label.trim()}")`);
  // The fault's mark on a plot lands there too.
  await page.getByTestId('scrubber').fill('5');
  await until('the playhead at 5 s', async () => Math.abs((await shown(page)).t - 5) < 0.02, 15000, 50);
  const over = page.locator('[data-plot="plot-thrusts"] .u-over');
  await over.scrollIntoViewIfNeeded();
  const m = await page.evaluate(() => window.octosim.plots.charts.find((c) => c.spec.id === 'plot-thrusts').marks
    .find((x) => x.ev.kind === 'fault'));
  await over.click({ position: { x: m.x, y: m.y + 3 } });
  await until('the playhead to move', async () => (await shown(page)).t > 12, 15000, 50);
  const s2 = await shown(page);
  check(s2.t === s.t, `clicking the fault's mark lands at the same row (${s2.t} s)`);
});

await step('4: sensor_fusion: the estimation error in mm, scaled to the data; the three fault events as three marks', async () => {
  await open(fusion.id);
  const e = await chart('plot-estimation');
  if (!check(e !== null, 'the estimation panel')) return;
  let maxAbs = 0;
  for (const d of e.data) for (const v of d) if (Number.isFinite(v)) maxAbs = Math.max(maxAbs, Math.abs(v));
  const span = e.y.max - e.y.min;
  check(e.axisLabels[0] === '[mm]', `its axis in mm (${e.axisLabels[0]})`);
  check(span <= 3 * maxAbs && span >= maxAbs, `its y span ${span.toFixed(4)} fits the data's largest |value| ${maxAbs.toFixed(4)}`);
  // The legend at the playhead reads each value to within 5 % (in m at three decimals, a 0.6 mm 3σ read "0.001").
  const legend = await page.evaluate(() => {
    const c = window.octosim.plots.charts.find((x) => x.spec.id === 'plot-estimation');
    const idx = c.u.legend.idx;
    const texts = [...c.u.root.querySelectorAll('.u-legend .u-series .u-value')].slice(1).map((x) => x.textContent);
    return c.u.series.slice(1).map((s, j) => ({ label: s.label, text: texts[j], v: c.u.data[j + 1][idx] }));
  });
  const sigmas = legend.filter((l) => /3σ/.test(l.label));
  check(sigmas.length === 6 && sigmas.every((l) => Math.abs(Number(l.text.replace('−', '-')) - l.v) <= 0.05 * Math.abs(l.v)),
    `its legend reads the ±3σ to 5 % (${legend.map((l) => `${l.label} ${l.text}`).join(', ')})`);
  // ψ_d starts its 0.3 rad step at 30 s: plotted in degrees.
  const yaw = await chart('plot-yaw');
  const ftel = await api.telemetry(fusion.id, '&from=30.5&to=30.5');
  const fc = Object.fromEntries(ftel.columns.map((c, i) => [c, i]));
  const frow = ftel.rows.find((r) => Math.abs(r[fc.t] - 30.5) < 1e-6);
  const yi = yaw.t.findIndex((v) => Math.abs(v - 30.5) < 1e-6);
  for (const [l, c] of [['ψ', 'psi'], ['ψ_d', 'psi_d']]) {
    const want = (frow[fc[c]] * 180) / Math.PI;
    const got = yaw.data[yaw.labels.indexOf(l)][yi];
    check(Math.abs(want) > 0.01 && Math.abs(got - want) < 1e-9 * Math.abs(want), `${l} at 30.5 s plotted in degrees (${got} for ${frow[fc[c]]} rad)`);
  }
  const kinds = ['fault', 'fault_detected', 'fault_estimate'];
  check(kinds.every((k) => (fused.events ?? []).some((ev) => ev.kind === k)), `the run has a fault, its detection and an estimate`);
  const marks = (e.marks ?? e.xs).filter((m) => kinds.includes(m.kind));
  let apart = marks.length === 3;
  for (let a = 0; a < marks.length; a++) {
    for (let b = a + 1; b < marks.length; b++) {
      if (Math.abs(marks[a].x - marks[b].x) < 10 && Math.abs(marks[a].y - marks[b].y) < 8) apart = false;
    }
  }
  check(apart, `three marks that do not overlap (${JSON.stringify(marks.map((m) => [m.kind, +m.x.toFixed(1), m.y]))})`);
  await page.locator('.panel[data-panel="plot-estimation"]').scrollIntoViewIfNeeded();
  await screenshot(page, 'plots-estimation-1280.png');
  const g = await page.$eval('.panel[data-panel="plot-ghat"]', (p) => ({ hidden: p.hidden, note: p.querySelector('.plot-note')?.textContent ?? '' }));
  check(g.hidden || /input gain|acceleration one unit/.test(g.note), `the ĝ plot explains ĝ ("${g.note.slice(0, 80)}…")`);
});

await step('phone 390 × 844: the tracking-error plot fits', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await open(gusty.id);
  await page.locator('.panel[data-panel="plot-error"]').scrollIntoViewIfNeeded();
  await sleep(300);
  const w = await page.$eval('.panel[data-panel="plot-error"] .u-wrap', (e) => e.getBoundingClientRect().right);
  check(w <= 390, `inside the screen (right edge ${w.toFixed(0)} px)`);
  await screenshot(page, 'plots-error-390.png');
});

await step('the page\'s work per frame, live, with 60 s and more of history on every plot', async () => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(`${srv.base}/#run=${longRun.id}`);
  await page.reload();
  await until('the live run shown', async () => { const s = await shown(page); return s.run === longRun.id && s.t > 60 ? s : null; }, 30000, 200);
  await sleep(500);
  await page.evaluate(() => window.octosimPerf.reset());
  await sleep(4000);
  const r = await page.evaluate(() => {
    const w = [...window.octosimPerf.work].sort((a, b) => a - b);
    const q = (p) => w[Math.min(w.length - 1, Math.floor(p * w.length))];
    return { frames: w.length, p50: q(0.5), p95: q(0.95), charts: window.octosim.plots.charts.length, rows: window.octosim.plots.rows };
  });
  console.log(`PERF ${r.frames} frames, ${r.charts} charts, ${r.rows} rows: page work per frame p50 ${r.p50.toFixed(2)} ms, p95 ${r.p95.toFixed(2)} ms (no WebGL)`);
  check(r.frames > 20 && r.rows > 1000, `measured over ${r.frames} frames with ${r.rows} rows on ${r.charts} charts`);
  await api.post(`/api/runs/${longRun.id}/cancel`).catch(() => {});
});

await step('no console errors, nothing outside the server', async () => {
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
  check(outside.length === 0, `no request left the server (${outside.join(', ')})`);
});

await finish();
