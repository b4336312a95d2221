// The launch form and the live commands when things go wrong: a form the server refuses puts the
// cursor (and the view) on the first field to fix and a summary beside Launch; while the server
// is down the header says the link is lost and the commands are off, saying why; once it is back
// the "cannot be reached" beside Launch is gone.
//   node launch_test.mjs <octosim> <repo-root>
import { check, finish, info, loadDashboard, openBrowser, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const { page, outside } = await openBrowser(srv, { viewport: { width: 390, height: 844 } });
const summary = () => page.textContent('[data-testid="error"][data-for=""]');

await step('a refused form: the first bad field gets the focus, a summary stays beside Launch', async () => {
  await loadDashboard(page, srv);
  await page.fill('#f-duration', '-5');
  await page.fill('#f-mass', '0');
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
  await page.click('[data-testid="launch"]');
  const f = await until('the focus on a refused field', async () => {
    const r = await page.evaluate(() => ({ id: document.activeElement?.id, top: document.activeElement?.getBoundingClientRect().top, h: innerHeight }));
    return r.id === 'f-duration' ? r : null;
  }, 10000);
  check(f.top >= 0 && f.top < f.h, `the first refused field, duration, is focused and in view (top ${Math.round(f.top)} px of ${f.h})`);
  check(/2 fields to fix above/.test(await summary()), `beside Launch: "${await summary()}"`);
  await page.fill('#f-duration', '60');
  await page.fill('#f-mass', '1.6');
});

await step('the server down: "connection lost" in the header, the commands off and saying why', async () => {
  await page.click('[data-testid="launch"]');
  await until('the run live', async () => (await page.getAttribute('[data-testid="run-state"]', 'data-mode')) === 'live' &&
    !(await page.locator('[data-testid="cmd-gust"]').isDisabled()), 15000);
  await srv.stop();
  const s = await until('the link lost', async () => {
    const v = await page.evaluate(() => ({ mode: document.querySelector('[data-testid="run-state"]').dataset.mode,
      state: document.querySelector('[data-testid="run-state"]').textContent,
      gust: document.querySelector('[data-testid="cmd-gust"]').disabled, pause: document.querySelector('[data-testid="cmd-pause"]').disabled,
      title: document.querySelector('[data-testid="cmd-gust"]').title, panel: document.querySelector('[data-testid="cmd-offline"]').textContent }));
    return v.mode === 'lost' ? v : null;
  }, 15000);
  info(JSON.stringify(s));
  check(/connection lost/.test(s.state) && !/running/.test(s.state), `the header: ${s.state}`);
  check(s.gust && s.pause, 'gust and pause are off');
  check(/connection lost/.test(s.title) && s.title === s.panel, `the buttons and the panel say why (${s.title})`);
  await page.click('[data-testid="launch"]');
  check(/cannot be reached/.test(await until('the launch refused', summary, 10000)), `beside Launch while down: "${await summary()}"`);
});

await step('the server back: the "cannot be reached" beside Launch is gone', async () => {
  await srv.restart();
  // The status bar says "server reachable again" for a moment only (the stream's news follows):
  // wait for what stays, the message beside Launch gone.
  await until('the message beside Launch gone', async () => !/cannot be reached/.test(await summary()), 30000);
  check(!/cannot be reached/.test(await summary()), `beside Launch: "${await summary()}"`);
  const mode = await page.getAttribute('[data-testid="run-state"]', 'data-mode');
  check(mode !== 'lost', `the header no longer says the link is lost (${mode})`);
  check(outside.length === 0, `no request left the server (${outside})`);
});

await finish();
