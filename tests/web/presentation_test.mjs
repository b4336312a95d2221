// The dashboard as a teacher drives it at a 1280 × 720 projector (issue 23): launching keeps the
// header on screen and its status uncut; the launch form has no empty box and its FOU choice is
// not cut; space pauses and resumes whatever has focus (a focused command button is not pressed
// again); presentation mode has a command strip whose every control acts on the live run, the
// whole page fitting the window, shows the panels its one list names, and can show Compare; a
// class's student is not shown the Foxglove address.
//   node presentation_test.mjs <octosim> <repo-root>
import { check, finish, info, loadDashboard, openBrowser, rest, screenshot, shown, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const done = [];
for (const name of ['paper A', 'paper B']) done.push(await api.launch({ scenario: 'paper', name, duration: 3, pace: 0 }));
for (const r of done) await api.waitFinished(r.id);

const { page, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 }, webgl: false });
let runId = '';
const events = async (kind) => (await api.run(runId)).events.filter((e) => e.kind === kind);
const paused = async () => (await api.run(runId)).paused === true;
// The page knows (its PAUSED badge) as well as the server.
const pageKnows = async (p) => check(await until(`the page to show ${p ? 'PAUSED' : 'running'}`,
  async () => (await page.getByTestId('paused').isVisible()) === p, 20000).then(() => true, () => false), `the page shows ${p ? 'PAUSED' : 'it running'}`);

await step('launch form: no empty box, the FOU choice not cut; launching keeps the header on screen, its status whole', async () => {
  await loadDashboard(page, srv);
  const form = await page.evaluate(() => {
    const empty = [...document.querySelectorAll('#launch-form fieldset')].filter((f) =>
      ![...f.children].some((c) => c.tagName !== 'LEGEND' && c.getBoundingClientRect().height > 0)).map((f) => f.textContent.trim().slice(0, 30));
    const s = document.getElementById('f-fou');
    const cs = getComputedStyle(s);
    const ctx = document.createElement('canvas').getContext('2d');
    ctx.font = `${cs.fontWeight} ${cs.fontSize} ${cs.fontFamily}`;
    const widest = Math.max(...[...s.options].map((o) => ctx.measureText(o.text).width));
    return { empty, widest, room: s.clientWidth - parseFloat(cs.paddingLeft) - parseFloat(cs.paddingRight) - 20 };
  });
  check(form.empty.length === 0, `no fieldset of the form is an empty box (${form.empty.join(' | ') || 'none'})`);
  check(form.widest <= form.room, `the FOU select shows its longest option (${form.widest.toFixed(0)} px of text in ${form.room.toFixed(0)} px)`);
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.fill('#f-duration', '600');
  await page.click('[data-testid="launch"]');
  await until('the launched run live', async () => { const s = await shown(page); return /LIVE/.test(s.state) && s.t > 0.2 && s.run; });
  runId = (await shown(page)).run;
  await until('running', async () => (await api.run(runId)).status === 'running');
  const h = await page.evaluate(() => {
    const top = document.querySelector('header.top').getBoundingClientRect();
    const st = document.querySelector('[data-testid="status"]');
    return { top: top.top, bottom: top.bottom, scrollY, text: st.textContent, sw: st.scrollWidth, cw: st.clientWidth, sh: st.scrollHeight, ch: st.clientHeight };
  });
  check(h.top >= 0 && h.bottom <= 720 && h.scrollY === 0, `after Launch the header is on screen (top ${h.top}, scrollY ${h.scrollY})`);
  check(h.sw <= h.cw + 1 && h.sh <= h.ch + 1, `the header status is whole: "${h.text}" (${h.sw}×${h.sh} px in ${h.cw}×${h.ch})`);
});

await step('space pauses and resumes whatever has focus; a focused command button is not pressed again', async () => {
  const gusts = (await events('gust')).length;
  await page.getByTestId('cmd-preset-gust').click();
  await until('the gust', async () => (await events('gust')).length === gusts + 1);
  check(await page.evaluate(() => document.activeElement?.dataset.testid) === 'cmd-preset-gust', 'the gust preset button has focus');
  await page.keyboard.press('Space');
  await until('paused by space', paused, 20000).catch(() => {});
  check(await paused(), 'space with the gust button focused paused the run');
  await pageKnows(true);
  await page.keyboard.press('Space');
  await until('resumed by space', async () => !(await paused()), 20000).catch(() => {});
  check(!(await paused()), 'space again resumed it');
  await pageKnows(false);
  await sleep(400);
  check((await events('gust')).length === gusts + 1, `no gust sent by space (${(await events('gust')).length - gusts} in all)`);
  await page.getByTestId('cmd-fault').focus();
  await page.keyboard.press('Space');
  await until('paused', paused, 20000).catch(() => {});
  check(await paused(), 'space with "fail rotor" focused paused the run');
  await pageKnows(true);
  await page.keyboard.press('Space');
  await until('resumed', async () => !(await paused()), 20000).catch(() => {});
  check(!(await paused()), 'space again resumed it');
  await pageKnows(false);
  check((await events('fault')).length === 0, 'space on "fail rotor" failed no rotor');
  await page.press('#c-gust-dur', 'Enter');
  await until('the form\'s gust', async () => (await events('gust')).length === gusts + 2, 20000).catch(() => {});
  check((await events('gust')).length === gusts + 2, 'Enter in the gust form sends it');
  await page.locator('#main').focus();
});

await step('presentation at 1280 × 720: a command strip, every control acting; the page fits the window', async () => {
  await page.keyboard.press('p');
  await until('presentation', () => page.evaluate(() => document.body.classList.contains('presentation')));
  await sleep(400);
  const fit = await page.evaluate(async () => {
    const { kPresentation } = await import('/js/core/layout.js');
    const want = [kPresentation.main, kPresentation.foot, ...kPresentation.side].filter((id) => document.querySelector(`.panel[data-panel="${id}"]`));
    const shownPanels = [...document.querySelectorAll('#panels > .panel')].filter((p) => getComputedStyle(p).display !== 'none').map((p) => p.dataset.panel);
    const out = [];
    for (const e of [document.getElementById('cmd-strip'), ...document.querySelectorAll('#cmd-strip button, #cmd-strip select'),
      ...shownPanels.map((id) => document.querySelector(`.panel[data-panel="${id}"]`))]) {
      const b = e.getBoundingClientRect();
      if (!(b.width > 10 && b.height > 10 && b.left >= 0 && b.top >= 0 && b.right <= innerWidth + 0.5 && b.bottom <= innerHeight + 0.5)) {
        out.push(`${e.dataset.testid ?? e.dataset.panel ?? e.id} [${b.left.toFixed(0)},${b.top.toFixed(0)},${b.right.toFixed(0)},${b.bottom.toFixed(0)}]`);
      }
    }
    return { want, shownPanels, out, strip: getComputedStyle(document.getElementById('cmd-strip')).display, scroll: document.documentElement.scrollHeight };
  });
  info(JSON.stringify(fit));
  check(fit.strip !== 'none', 'the command strip shows');
  check(JSON.stringify([...fit.shownPanels].sort()) === JSON.stringify([...fit.want].sort()), `the panels shown are those kPresentation names (${fit.shownPanels.join(', ')})`);
  check(fit.out.length === 0, `the strip, its controls and every panel inside the window (${fit.out.join(', ') || 'all'})`);
  check(fit.scroll <= 720, `the page does not scroll (${fit.scroll} px high)`);
  await screenshot(page, 'presentation-strip-1280x720.png');
  // The short plots still tick their y axes: more than a lone "0".
  const ticks = await page.evaluate(() => window.octosim.plots.charts.filter((c) => ['plot-position', 'plot-error', 'plot-attitude'].includes(c.spec.id))
    .map((c) => ({ id: c.spec.id, ticks: (c.u.axes[1]._values ?? []).filter(Boolean) })));
  check(ticks.length === 3 && ticks.every((c) => c.ticks.length >= 2), `the y axes have ticks (${ticks.map((c) => `${c.id}: ${c.ticks.join(' ')}`).join('; ')})`);

  const n = { gust: (await events('gust')).length };
  await page.getByTestId('strip-pause').click();
  await until('paused from the strip', paused, 20000);
  await pageKnows(true);
  check(await page.getByTestId('strip-pause').textContent() === 'resume', 'the strip\'s button now says resume');
  await page.getByTestId('strip-pause').click();
  await until('resumed from the strip', async () => !(await paused()), 20000);
  await pageKnows(false);
  await page.getByTestId('strip-gust').click();
  await until('a gust from the strip', async () => (await events('gust')).length === n.gust + 1, 20000);
  await page.selectOption('[data-testid="strip-rotor"]', '5');
  await page.getByTestId('strip-fault').click();
  const fault = await until('rotor 5 failed', async () => (await events('fault'))[0], 20000);
  check(fault.detail === 'rotor 5 effectiveness 0', `fail rotor 5: ${fault.detail}`);
  await page.selectOption('[data-testid="strip-mass-scale"]', '1.2');
  await page.getByTestId('strip-mass').click();
  const mass = await until('the mass change', async () => (await events('mass'))[0], 20000);
  check(/1\.2/.test(mass.detail), `mass × 1.2: ${mass.detail}`);
  await page.getByTestId('strip-step').click();
  const sp = await until('the setpoint step', async () => (await events('setpoint'))[0], 20000);
  check(/x 1\b|x=1\b|1, 0, /.test(sp.detail) || sp.detail.includes('1'), `step x + 1 m: ${sp.detail}`);
  await page.selectOption('[data-testid="strip-pace"]', '2');
  await until('pace 2', async () => (await api.run(runId)).config.pace === 2 || (await events('pace')).length > 0, 20000);
  check((await events('pace')).length > 0, 'the pace from the strip');
  const said = await until('the strip\'s result', async () => { const t = await page.getByTestId('strip-result').textContent(); return /^pace: applied/.test(t) && t; }, 20000).catch((e) => e.message);
  check(/^pace: applied/.test(said), `the strip says what became of it: ${said}`);
});

await step('presentation shows Compare (p there keeps it)', async () => {
  await page.keyboard.press('p');
  await page.evaluate((ids) => window.octosim.showCompare(ids), done.map((r) => r.id));
  await until('the comparison', async () => (await page.locator('[data-testid="compare-result"] table').count()) > 0);
  await page.locator('#main').focus();
  await page.keyboard.press('p');
  await sleep(400);
  const s = await page.evaluate(() => ({ view: document.body.dataset.view, on: document.body.classList.contains('presentation'),
    visible: getComputedStyle(document.querySelector('[data-testid="compare-result"]')).display !== 'none',
    tables: document.querySelectorAll('[data-testid="compare-result"] table').length,
    strip: getComputedStyle(document.getElementById('cmd-strip')).display }));
  check(s.on && s.view === 'compare' && s.visible && s.tables > 0, `presentation of the comparison (${JSON.stringify(s)})`);
  check(s.strip === 'none', 'no command strip over Compare');
  await screenshot(page, 'presentation-compare-1280x720.png');
  await page.keyboard.press('p');
});

await step('a class\'s student is not shown the Foxglove address of a live run', async () => {
  const cls = await startServer({ extra: ['--students', '--token', 'teach-9'] });
  const b = await openBrowser(cls, { viewport: { width: 1280, height: 720 }, webgl: false });
  await loadDashboard(b.page, cls);
  await b.page.getByTestId('student-name').fill('Ada');
  await b.page.getByTestId('student-join').click();
  await until('Ada', async () => (await b.page.getByTestId('student-identity').textContent()).includes('Ada'));
  await b.page.selectOption('[data-testid="scenario"]', 'hover');
  await b.page.fill('#f-duration', '60');
  await b.page.click('[data-testid="launch"]');
  await until('the details of the live run', async () => (await b.page.locator('[data-testid="run-foxglove"]').count()) === 1);
  check(await b.page.locator('[data-testid="run-foxglove"]').isHidden(), 'the student sees no ws:// address');
  check(!(await b.page.textContent('body')).includes('ws://'), 'nor anywhere on the page');
});

check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
await finish();
