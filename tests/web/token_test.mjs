// The classroom set-up: a server started with --token. The projector (no token) can watch but
// not launch; the teacher opens /?token=SECRET once, the page keeps it (and drops it from the
// address bar) and launches, commands and streams work.
import { check, finish, loadDashboard, openBrowser, rest, startServer, step, until } from './lib.mjs';

const secret = 'teacher-secret-42';
const srv = await startServer({ extra: ['--token', secret] });
const api = rest(srv);

await step('without the token the page watches but cannot launch', async () => {
  const { page } = await openBrowser(srv);
  await loadDashboard(page, srv);
  await page.click('[data-testid="launch"]');
  await until('the refusal to show', async () => (await page.locator('[data-testid="status"]').textContent()).length > 0);
  await page.waitForTimeout(500);
  const runs = await api.get('/api/runs');
  check(runs.runs.length === 0, `no run was created (${runs.runs.length})`);
});

await step('with ?token= once, the teacher launches and commands', async () => {
  const { page, consoleErrors } = await openBrowser(srv);
  await page.goto(`${srv.base}/?token=${secret}`, { waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0);
  check(!page.url().includes(secret), `the token left the address bar (${page.url()})`);
  await page.reload({ waitUntil: 'load' });  // kept across reloads
  await page.waitForFunction(() => document.querySelectorAll('[data-testid="scenario"] option').length > 0);
  await page.selectOption('[data-testid="scenario"]', 'hover');
  await page.click('[data-testid="launch"]');
  const id = await until('the run to appear', async () => (await api.get('/api/runs')).runs[0]?.id, 15000);
  const listed = (await api.get('/api/runs')).runs;
  check(listed.length === 1 && listed[0].id === id && listed[0].scenario === 'hover',
    `the teacher launched the form's run (${listed.map((r) => `${r.id} ${r.scenario}`).join(', ')})`);
  await until('the stream to show the run', async () =>
    (await page.getByTestId('view3d').getAttribute('data-run')) === id && Number(await page.getByTestId('view3d').getAttribute('data-t')) > 0.5, 15000);
  await page.click('[data-testid="cmd-gust"]');
  const ev = await until('the gust event', async () => (await api.run(id)).events.find((e) => e.kind === 'gust'), 15000);
  // The panel's defaults: +x, 2 m/s², 1 s; the page shows the server's ack.
  const ack = await until('the ack on the page', async () => {
    const t = await page.getByTestId('cmd-result').textContent();
    return /gust: (applied|refused)/.test(t) ? t : null;
  }, 5000).catch((e) => e.message);
  check(ev.detail === '[2, 0, 0] m/s^2 for 1 s' && /gust: applied/.test(ack),
    `a command from the page reached the run (event: ${ev.detail}; page: ${ack})`);
  check(consoleErrors.filter((e) => !/Failed to load resource/.test(e)).length === 0, `no console errors (${consoleErrors})`);
});

await finish();
