// The view follows the address: the address bar (#class, #lessons, #sweeps, #run=…) and the
// browser's Back and Forward switch the view, as the tabs do; a tab is a new history entry.
//   node address_test.mjs <octosim> <repo-root>
import { check, finish, loadDashboard, openBrowser, rest, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const { page, outside, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
const run = await api.launch({ scenario: 'hover', duration: 2, pace: 0, name: 'address' });
await api.waitFinished(run.id);

/** The view shown: the body's data-view, the selected tab and whether the class view shows. */
const shownView = () => page.evaluate(() => ({
  view: document.body.dataset.view,
  tab: document.querySelector('.tabs [aria-selected="true"]')?.dataset.view,
  klass: !document.querySelector('#class-view').hidden,
  lessons: !document.querySelector('#lessons-view').hidden,
  hash: location.hash,
}));
const showing = (view) => until(`the ${view} view`, async () => {
  const s = await shownView();
  return s.view === view && s.tab === view ? s : null;
}, 10000);

await step('setting the address on a loaded page switches the view', async () => {
  await loadDashboard(page, srv);
  await page.evaluate(() => { location.hash = '#class'; });
  const s = await showing('class');
  check(s.klass, 'location.hash = #class shows the class view');
  await page.evaluate(() => { location.hash = '#lessons'; });
  check((await showing('lessons')).lessons, 'location.hash = #lessons shows the lessons');
  await page.evaluate((id) => { location.hash = `#run=${id}`; }, run.id);
  await until('the run replayed', async () => /REPLAY/.test(await page.textContent('[data-testid="run-state"]')), 15000);
  check((await showing('replay')).hash === `#run=${run.id}`, '#run=… opens the run in Replay');
  const none = await page.textContent('[data-testid="events"] .hint');
  check(none === 'no events', `the events panel of the finished run without events says "${none}"`);
});

await step('Back and Forward follow the tabs', async () => {
  await page.getByTestId('tab-class').click();
  await showing('class');
  await page.getByTestId('tab-lessons').click();
  await showing('lessons');
  await page.goBack();
  check((await showing('class')).hash === '#class', 'Back from Lessons shows Class again');
  await page.goBack();
  check((await showing('replay')).hash === `#run=${run.id}`, 'Back again shows the run');
  await page.goForward();
  check((await showing('class')).klass, 'Forward shows Class');
  await page.getByTestId('tab-sweeps').click();
  check((await showing('sweeps')).hash === '#sweeps', 'the Sweeps tab has an address');
  await page.goBack();
  await showing('class');
  // Back to the page's first address: #run=…, #lessons, #class, then none.
  for (let i = 0; i < 4; i++) await page.goBack();
  const s = await until('the first address', async () => { const v = await shownView(); return v.hash === '' && v.view === 'live' ? v : null; }, 10000);
  check(s.view === 'live' && !s.klass && !s.lessons, `Back to the page's first address shows Live (${s.view})`);
});

await step('no console errors, nothing outside the server', async () => {
  check(outside.length === 0, `no request left the server (${outside})`);
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.slice(0, 3)})`);
});

await finish();
