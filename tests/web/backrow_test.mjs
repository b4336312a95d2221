// The dashboard from the back row and on a phone (issue 23): the 3D view's default framing keeps
// the craft large and whole in the view (a case flown at z = 2 m at 1920 × 1080 too), its legend
// starts open, the time and the ticks are large, the "move to" label leaves the craft once it has
// arrived; on a 390 × 844 phone the commands and the controller panel are as high as what they
// hold (no inner scroll), opening a replay brings it into view, and presentation's thrust values
// do not run into one another. Screenshots in build/screenshots/backrow-*.png.
//   node backrow_test.mjs <octosim> <repo-root>
import { check, finish, info, openBrowser, rest, screenshot, shown, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const paper = await api.launch({ scenario: 'paper', name: 'paper to 2 m', duration: 10, pace: 0 });
const live = await api.launch({ scenario: 'hover', name: 'hovering', duration: 600, pace: 1 });
await api.waitFinished(paper.id);

const { page, consoleErrors } = await openBrowser(srv, { viewport: { width: 1920, height: 1080 } });

/** The craft's box on the canvas (its rotors and their labels: 0.22 m beyond the arm), and the canvas's size. */
const craft = () => page.evaluate(() => {
  const v = window.octosim.view;
  const w = v.el.clientWidth, h = v.el.clientHeight, r = v.armLength + 0.22;
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let k = 0; k < 16; k++) {
    const a = (k * Math.PI) / 8;
    const p = v.pos.clone().set(v.pos.x + r * Math.cos(a), v.pos.y + r * Math.sin(a), v.pos.z + (k % 2 ? 0.12 : -0.06)).project(v.camera);
    const sx = ((p.x + 1) / 2) * w, sy = ((1 - p.y) / 2) * h;
    x0 = Math.min(x0, sx); x1 = Math.max(x1, sx); y0 = Math.min(y0, sy); y1 = Math.max(y1, sy);
  }
  return { x0, y0, x1, y1, w, h, z: v.pos.z };
});
const r0 = (b) => `[${b.x0.toFixed(0)}, ${b.y0.toFixed(0)}]–[${b.x1.toFixed(0)}, ${b.y1.toFixed(0)}] in ${b.w}×${b.h}`;
// Whole in the view, and at least half as wide (or high) as the view's smaller side.
const framed = (b) => b.x0 >= 0 && b.y0 >= 0 && b.x1 <= b.w && b.y1 <= b.h && Math.max(b.x1 - b.x0, b.y1 - b.y0) >= 0.5 * Math.min(b.w, b.h);

await step('1920 × 1080, a replay climbing to z = 2 m: the craft large and whole in the view all the way', async () => {
  await page.goto(`${srv.base}/#run=${paper.id}`);
  await until('the replay', async () => { const s = await shown(page); return s.run === paper.id && s.rows > 0; });
  for (const t of [0.5, 4, 9.5]) {
    await page.getByTestId('scrubber').fill(String(t));
    await sleep(700);
    const b = await craft();
    check(framed(b), `t = ${t} s, z = ${b.z.toFixed(2)} m: the craft ${r0(b)} is whole in the view and spans ≥ half its smaller side`);
  }
  const b = await craft();
  check(b.h >= 400, `the 3D view is ${b.w} × ${b.h} px (≥ 400 px high)`);
  await screenshot(page, 'backrow-1920x1080.png');
});

await step('the legend starts open, the time and the ticks are large', async () => {
  const s = await page.evaluate(() => ({
    open: document.querySelector('[data-testid="view3d-legend"]').open,
    caption: parseFloat(getComputedStyle(document.getElementById('view-caption')).fontSize),
    ticks: Math.min(...window.octosim.view.labelSets.flatMap((l) => l.items.filter((i) => /^\d$/.test(i.text) && !i.font.startsWith('600')).map((i) => i.px))),
  }));
  check(s.open, 'the legend is open (the wind arrow explained)');
  check(s.caption >= 16, `"t = …" is ${s.caption} px (≥ 16)`);
  check(s.ticks >= 14, `the grid's tick labels are ${s.ticks} px (≥ 14)`);
});

await step('1280 × 720, a live run moved to a target: framed, and the label off the craft once it arrives', async () => {
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.goto(`${srv.base}/#run=${live.id}`);
  await page.reload();
  await until('the live run', async () => { const s = await shown(page); return s.run === live.id && s.t > 0.5; });
  await sleep(500);
  const b = await craft();
  check(framed(b), `the craft ${r0(b)} is whole in the view and spans ≥ half its smaller side`);
  await api.post(`/api/runs/${live.id}/commands`, { command: 'setpoint', x: 0.6, y: 0.4, z: 1.6, blend: 1 });
  await until('the craft at the target', async () => { const s = await shown(page); return Math.hypot(s.x - 0.6, s.y - 0.4, s.z - 1.6) < 0.1; }, 20000);
  await sleep(800);
  const o = await page.evaluate(() => {
    const v = window.octosim.view, it = v.targetLabels.items[0];
    if (!v.targetGroup.visible || !it.text) return null;
    const w = v.el.clientWidth, h = v.el.clientHeight;
    const p = v.targetGroup.localToWorld(v.pos.clone().set(...it.anchor)).project(v.camera);
    const sx = ((p.x + 1) / 2) * w, sy = ((1 - p.y) / 2) * h, [cx, cy] = it.center;
    return { x0: sx - cx * it.w, x1: sx + (1 - cx) * it.w, y0: sy - (1 - cy) * it.h, y1: sy + cy * it.h, text: it.text };
  });
  const c = await craft();
  const apart = !o || o.x1 <= c.x0 || o.x0 >= c.x1 || o.y1 <= c.y0 || o.y0 >= c.y1;
  check(apart, `the label ${o ? `"${o.text}" ${r0({ ...o, w: c.w, h: c.h })}` : '(not drawn)'} does not cover the craft ${r0(c)}`);
  await screenshot(page, 'backrow-target-1280x720.png');
});

await step('390 × 844: the commands and the controller panel hold all they show; Replay brings the replay into view', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.getByTestId('internals').scrollIntoViewIfNeeded();
  await until('the controller panel showing a step', async () => (await page.getByTestId('internals').getAttribute('data-t')) || null, 10000);
  await sleep(600);
  const m = await page.evaluate(() => {
    const box = (sel) => {
      const p = document.querySelector(`.panel[data-panel="${sel}"]`), b = p.querySelector('.pbody');
      return { scroll: b.scrollHeight, client: b.clientHeight, h: p.getBoundingClientRect().height };
    };
    const panel = document.querySelector('.panel[data-panel="commands"]').getBoundingClientRect();
    const inside = ['cmd-mass', 'cmd-setpoint'].map((id) => {
      const b = document.querySelector(`[data-testid="${id}"]`).getBoundingClientRect();
      return b.top >= panel.top && b.bottom <= panel.bottom;
    });
    return { commands: box('commands'), internals: box('internals'), inside };
  });
  info(JSON.stringify(m));
  check(m.commands.scroll <= m.commands.client + 1 && m.inside.every(Boolean),
    `the commands panel shows Mass and Move to without an inner scroll (${m.commands.scroll} px of content in ${m.commands.client})`);
  check(m.internals.scroll <= m.internals.client + 1, `the controller panel is as high as its content (${m.internals.scroll} px in ${m.internals.client})`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.locator(`[data-testid="runs"] tr[data-run-id="${paper.id}"] [data-testid="run-open"]`).click();
  await until('the replay', async () => { const s = await shown(page); return s.run === paper.id && s.rows > 0; });
  await sleep(600);
  const top = await page.evaluate(() => document.querySelector('[data-testid="view3d"]').getBoundingClientRect().top);
  check(top >= 0 && top < 844 / 2, `after Replay the 3D view is on screen (its top at ${top.toFixed(0)} px)`);
});

await step('390 × 844 presentation (of the replay): the thrust values do not run into one another', async () => {
  await page.locator('#main').focus();
  await page.keyboard.press('p');
  await sleep(600);
  const vals = await page.evaluate(() => [...document.querySelectorAll('[data-testid^="thrust-"] .val')].map((e) => {
    const b = e.getBoundingClientRect(), c = e.parentElement.getBoundingClientRect();
    return { l: b.left, r: b.right, cl: c.left, cr: c.right, text: e.textContent, sw: e.scrollWidth, cw: c.width };
  }));
  const bad = vals.filter((v, j) => v.l < v.cl - 0.5 || v.r > v.cr + 0.5 || (j > 0 && v.l < vals[j - 1].r));
  check(vals.length === 8 && bad.length === 0, `each value inside its bar's column (${bad.map((v) => `${v.text}: ${v.sw.toFixed(0)} px in ${v.cw.toFixed(0)}`).join(', ') || vals.map((v) => v.text).join(' ')})`);
  await screenshot(page, 'backrow-presentation-390x844.png', null);
  await page.keyboard.press('p');
});

check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
await finish();
