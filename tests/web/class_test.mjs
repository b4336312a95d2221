// A lab class on one server (`--students --token`): two students, each in their own browser,
// type a name once, launch a paced run and find it under "my runs" (and not the other's); the
// teacher (the token) opens the Class view, sees both tiles with their owners, sends a gust to
// everyone, and both runs record it. Then 30 runs at once, for the projector's screenshot.
import { copyFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { check, finish, info, loadDashboard, openBrowser, root, shots, sleep, startServer, step, until } from './lib.mjs';

const secret = 'class-teacher-7';
const srv = await startServer({ extra: ['--students', '--token', secret, '--queue', '100'] });
const bearer = { Authorization: `Bearer ${secret}` };
const get = async (path, headers = {}) => (await fetch(srv.base + path, { headers })).json();
const run = (id) => get(`/api/runs/${id}`);
const projector = { width: 1280, height: 720 };

const students = {};
async function student(name) {
  const b = await openBrowser(srv, { viewport: projector, webgl: false });
  await loadDashboard(b.page, srv);
  // Launch before the name: a plain instruction beside Launch, the cursor in the name box.
  await b.page.click('[data-testid="launch"]');
  const said = await until('the launch form\'s answer', async () => b.page.textContent('[data-testid="error"][data-for=""]'), 5000);
  check(/your name.*top right/i.test(said) && !/POST|api\/session|\{/.test(said), `${name}: Launch unnamed says what to do (${said})`);
  check(await b.page.evaluate(() => document.activeElement?.dataset.testid) === 'student-name', `${name}: the name box has the focus`);
  await b.page.getByTestId('student-name').fill(name);
  await b.page.getByTestId('student-join').click();
  await until(`${name}'s identity`, async () => (await b.page.getByTestId('student-identity').textContent()).includes(name));
  await b.page.selectOption('[data-testid="scenario"]', 'paper');
  await b.page.fill('#f-duration', '90');
  await b.page.click('[data-testid="launch"]');
  const id = await until(`${name}'s run`, async () => (await b.page.getByTestId('view3d').getAttribute('data-run')) || null);
  students[name] = { ...b, id };
  return students[name];
}

await step('two students type their names and launch a paced run each', async () => {
  const ada = await student('Ada');
  const bob = await student('Bob');
  for (const [name, s] of Object.entries(students)) {
    const r = await until(`${name}'s run to fly`, async () => { const x = await run(s.id); return x.status === 'running' ? x : null; });
    check(r.owner?.name === name && r.config.pace === 1, `${name}'s run ${s.id} is theirs and paced (${JSON.stringify(r.owner)}, pace ${r.config.pace})`);
  }
  check(ada.id !== bob.id, 'two runs');
});

await step('each student sees their own run under "my runs", not the other\'s', async () => {
  for (const [name, s] of Object.entries(students)) {
    const other = Object.entries(students).find(([n]) => n !== name)[1].id;
    const { page } = s;
    await until(`${name}'s list to show both runs first`, async () => (await page.locator(`[data-testid="run-row"][data-run-id="${other}"]`).count()) === 1);
    const owner = await page.locator(`[data-testid="run-row"][data-run-id="${other}"]`).getAttribute('data-owner');
    check(owner && owner !== name, `${name} sees the other's run with its owner (${owner})`);
    await page.getByTestId('runs-mine').check();
    await until(`${name}'s "my runs"`, async () => {
      const ids = await page.locator('[data-testid="run-row"]').evaluateAll((rows) => rows.map((r) => r.dataset.runId));
      return ids.length === 1 && ids[0] === s.id;
    });
    check(true, `${name}'s "my runs" lists only ${s.id}`);
    await page.getByTestId('runs-mine').uncheck();
    // The other's run: watchable, but its buttons say why they are off.
    await page.locator(`[data-testid="run-row"][data-run-id="${other}"] [data-testid="run-open"]`).click();
    await until(`${name}'s view of the other's run`, async () => (await page.getByTestId('run-details').getAttribute('data-run')) === other);
    const cancel = page.getByTestId('run-cancel');
    await until('the details', async () => (await cancel.count()) === 1);
    check(await cancel.isDisabled() && /not yours|'s:/.test(await cancel.getAttribute('title') ?? ''),
      `${name} cannot cancel the other's run, and is told why (${await cancel.getAttribute('title')})`);
    // The panel is off while the stream connects; once the run is known, it says why it stays off.
    const why = await until(`${name}'s live commands to be off for the other's run, saying why`, async () =>
      (await page.getByTestId('view3d').getAttribute('data-run')) === other && await page.locator('[data-testid="cmd-gust"]').isDisabled()
        && /not yours|'s:/.test(await page.locator('#commands').getAttribute('title') ?? '') && await page.locator('#commands').getAttribute('title'));
    check(await page.locator('[data-testid="cmd-gust"]').isDisabled(), `${name}'s live commands are off for the other's run (${why})`);
    const said = await page.evaluate(() => ({
      panel: document.querySelector('[data-testid="cmd-offline"]').textContent,
      titles: ['cmd-gust', 'cmd-fault', 'cmd-mass', 'cmd-setpoint', 'cmd-pause'].map((t) => document.querySelector(`[data-testid="${t}"]`).title),
    }));
    const otherName = Object.keys(students).find((n) => n !== name);
    check(said.panel.includes(`this run is ${otherName}'s`) && /only they \(or the teacher\)/.test(said.panel),
      `${name}'s commands panel says whose run it is (${said.panel})`);
    check(said.titles.every((t) => t === said.panel), `the disabled buttons' titles say why (${said.titles[0]})`);
    await page.evaluate(() => window.scrollTo(0, 0));
    await page.screenshot({ path: join(shots, `class_student_${name}.png`) });
  }
});

let teacher;
await step('the teacher opens the Class view: both tiles with their owners', async () => {
  teacher = await openBrowser(srv, { viewport: projector, webgl: false });
  const { page } = teacher;
  await page.goto(`${srv.base}/?token=${secret}#class`, { waitUntil: 'load' });
  await page.getByTestId('class-view').waitFor({ state: 'visible' });
  for (const [name, s] of Object.entries(students)) {
    const tile = page.locator(`[data-testid="class-tile"][data-run="${s.id}"]`);
    await tile.waitFor({ state: 'visible' });
    check(await tile.getAttribute('data-owner') === name, `the tile of ${s.id} is ${name}'s`);
    check((await tile.textContent()).includes(name), `the tile shows ${name}`);
  }
  // The tile's error is the server's, with its unit.
  await until('a tracking error on each tile', async () =>
    (await page.getByTestId('class-tile-error').allTextContents()).every((t) => /m$/.test(t)));
  await page.screenshot({ path: join(shots, 'class_view_two.png') });
});

await step('a student may not broadcast; the teacher\'s gust reaches both runs', async () => {
  const refused = await students.Ada.page.evaluate(async () => (await fetch('/api/class/commands', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ command: 'gust', accel: [1, 0, 0], duration: 1 }) })).status);
  check(refused === 401 || refused === 403, `a student's broadcast is refused (${refused})`);
  await students.Ada.page.click('[data-testid="tab-class"]');
  await students.Ada.page.locator('[data-testid="class-tile"]').first().waitFor({ state: 'visible' });
  check(await students.Ada.page.getByTestId('class-broadcast-gust').isDisabled(), 'a student\'s class view offers no broadcast');
  await students.Ada.page.click('[data-testid="tab-live"]');
  const { page } = teacher;
  await page.getByTestId('class-broadcast-gust').click();
  const result = await until('the broadcast result', async () => {
    const t = await page.getByTestId('class-broadcast-result').textContent();
    return /sent to/.test(t) ? t : null;
  });
  check(/sent to 2 runs/.test(result), `the bar says how many runs got it (${result})`);
  for (const [name, s] of Object.entries(students)) {
    const gusts = (await run(s.id)).events.filter((e) => e.kind === 'gust');
    check(gusts.length === 1, `${name}'s run recorded the teacher's gust (${JSON.stringify(gusts)})`);
    // And the student's own dashboard shows it among the run's events.
    await s.page.locator(`[data-testid="run-row"][data-run-id="${s.id}"] [data-testid="run-open"]`).click();
    await until(`${name}'s events panel to list the gust`, async () => /gust/.test(await s.page.getByTestId('events').textContent()), 10000);
    check(true, `${name}'s dashboard lists the gust`);
  }
});

await step('a tile opens its run full size, in presentation mode too', async () => {
  const { page } = teacher;
  await page.locator(`[data-testid="class-tile"][data-run="${students.Bob.id}"]`).click();
  await until('the live view of Bob\'s run', async () => (await page.getByTestId('view3d').getAttribute('data-run')) === students.Bob.id
    && Number(await page.getByTestId('view3d').getAttribute('data-t')) > 0);
  check(!(await page.getByTestId('class-view').isVisible()), 'the class view gave way to the run');
  await page.getByTestId('presentation').click();
  check(await page.evaluate(() => document.body.classList.contains('presentation')), 'presentation mode on the run');
  await page.getByTestId('presentation').click();
});

await step('30 live runs fit one 1280 × 720 projector', async () => {
  for (let i = students.Ada ? 2 : 0; i < 30; i++) {
    const r = await fetch(`${srv.base}/api/runs`, { method: 'POST', headers: { 'Content-Type': 'application/json', ...bearer },
      body: JSON.stringify({ scenario: i % 3 ? 'paper' : 'hover', pace: 1, duration: 90, name: `student ${i + 1}` }) });
    if (r.status !== 201) info(`run ${i}: ${r.status} ${await r.text()}`);
  }
  const { page } = teacher;
  await page.click('[data-testid="tab-class"]');
  await until('30 tiles', async () => (await page.getByTestId('class-tile').count()) === 30, 15000);
  await sleep(12000);  // the traces grow
  const boxes = await page.getByTestId('class-tile').evaluateAll((tiles) => tiles.map((t) => t.getBoundingClientRect().toJSON()));
  const inside = boxes.every((b) => b.bottom <= 720 + 0.5 && b.right <= 1280 + 0.5);
  check(inside, `every tile is on the screen (lowest bottom ${Math.max(...boxes.map((b) => b.bottom))} px)`);
  const fonts = await page.locator('.ct-owner').first().evaluate((e) => parseFloat(getComputedStyle(e).fontSize));
  check(fonts >= 16, `owners in type of at least 16 px (${fonts})`);
  await page.screenshot({ path: join(shots, 'class_view_30.png') });
  mkdirSync(join(root, 'docs', 'img'), { recursive: true });
  // OCTOSIM_UPDATE_DOCS_IMG=1 refreshes the README's picture of the class view from this run.
  if (process.env.OCTOSIM_UPDATE_DOCS_IMG) copyFileSync(join(shots, 'class_view_30.png'), join(root, 'docs', 'img', 'class_view.png'));
  await page.setViewportSize({ width: 390, height: 844 });
  await sleep(1500);
  await page.screenshot({ path: join(shots, 'class_view_phone.png') });
  check(teacher.consoleErrors.length === 0, `no console errors (${teacher.consoleErrors.join(' | ')})`);
});

await finish();
