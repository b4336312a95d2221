// Accessibility (axe-core through @axe-core/playwright, pinned in package.json) on every view of
// the dashboard — Live (a run flying), Replay, Compare, Sweeps, Class, and presentation mode —
// at a 1280 × 720 projector and a 390 × 844 phone: no violation of impact serious or critical.
// Every view's counts (all, serious + critical) are printed, the rules that fail named.
//   node a11y_test.mjs <octosim> <repo-root>
import { AxeBuilder } from '@axe-core/playwright';
import { check, finish, info, openBrowser, rest, shown, sleep, startServer, step, until } from './lib.mjs';

const srv = await startServer();
const api = rest(srv);
const done = [];
for (const name of ['paper A', 'paper B']) done.push(await api.launch({ scenario: 'paper', name, duration: 4, pace: 0 }));
const live = await api.launch({ scenario: 'hover', name: 'flying', duration: 600, pace: 1 });
for (const r of done) await api.waitFinished(r.id);

const { page } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });

async function scan(label) {
  const r = await new AxeBuilder({ page }).analyze();
  const bad = r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  const rules = bad.map((v) => `${v.id} (${v.impact}, ${v.nodes.length}: ${v.nodes.slice(0, 2).map((n) => n.target.join(' ')).join(' | ')})`);
  const all = r.violations.map((v) => `${v.id}/${v.impact}`).join(' ');
  info(`${label}: ${r.violations.length} violation(s) [${all}], ${bad.length} serious or critical${rules.length ? `: ${rules.join('; ')}` : ''}`);
  check(bad.length === 0, `${label}: no serious or critical violations`);
}

const views = {
  live: async () => {
    await page.goto(`${srv.base}/#run=${live.id}`);
    await page.reload();
    await until('the live run shown', async () => { const s = await shown(page); return s.run === live.id && s.rows > 0 && /LIVE/.test(s.state); });
  },
  replay: async () => {
    await page.goto(`${srv.base}/#run=${done[0].id}`);
    await page.reload();
    await until('the replay shown', async () => { const s = await shown(page); return s.run === done[0].id && s.rows > 0 && /REPLAY/.test(s.state); });
  },
  compare: async () => {
    await page.evaluate((ids) => window.octosim.showCompare(ids), done.map((r) => r.id));
    await until('the comparison', async () => (await page.locator('[data-testid="compare-result"] table').count()) > 0);
  },
  sweeps: async () => {
    await page.getByTestId('tab-sweeps').click();
    await page.locator('[data-testid="sweep-builder"] form, [data-testid="sweep-builder"] input').first().waitFor();
  },
  class: async () => {
    await page.getByTestId('tab-class').click();
    await page.locator('[data-testid="class-tile"]').first().waitFor();
  },
  presentation: async () => {
    await views.live();
    await page.keyboard.press('p');
    await until('presentation on', () => page.evaluate(() => document.body.classList.contains('presentation')));
  },
};

for (const vp of [{ width: 1280, height: 720 }, { width: 390, height: 844 }]) {
  await page.setViewportSize(vp);
  for (const [name, open] of Object.entries(views)) {
    await step(`${name} at ${vp.width} × ${vp.height}`, async () => {
      await open();
      await sleep(300);
      await scan(`${name} ${vp.width}x${vp.height}`);
      if (name === 'presentation') await page.keyboard.press('p');
    });
  }
}

await finish();
