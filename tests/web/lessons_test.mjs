// The Lessons view (lessons/, web/js/lessons/): every lesson the server lists is done end to end
// in the browser (chosen, its runs launched with one click, exactly those runs created, the
// answers filled in), and once more after changing a knob, the answers following the new runs.
// Every number an answer shows is checked against the API's own metrics of the runs the view
// names (GET /api/runs/{id}, read here, evaluated by this test's own reading of the template),
// not against the page's code. Opening a lesson's run outlines the panels to watch. In a lab
// class (--students) a student's lesson runs are theirs. axe on the view at 1280 × 720 and
// 390 × 844: no serious or critical violations. docs/img/lesson.png is the README's picture
// (refreshed with OCTOSIM_UPDATE_DOCS_IMG=1).
import { copyFileSync, mkdirSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { check, finish, info, openBrowser, root, shots, startServer, step, until } from './lib.mjs';

const require = createRequire(join(root, 'package.json'));
const { AxeBuilder } = require('@axe-core/playwright');

const srv = await startServer({ extra: ['--lessons', join(root, 'lessons')] });
const get = async (path, headers = {}) => {
  const r = await fetch(srv.base + path, { headers });
  if (!r.ok) throw new Error(`GET ${path}: ${r.status}`);
  return r.json();
};

// --- the test's own reading of an answer (lessons/README.md), from the API's run bodies -------
const kScale = { m: 1, cm: 100, mm: 1000, s: 1, ms: 1000, rad: 1, mrad: 1000, deg: 180 / Math.PI, '%': 100, N: 1, kg: 1 };
const kSuffix = { m: ' m', cm: ' cm', mm: ' mm', s: ' s', ms: ' ms', rad: ' rad', mrad: ' mrad', deg: '°', '%': ' %', N: ' N', kg: ' kg' };

function valueAt(run, path) {
  const [, root0, ...rest] = path.split('.');
  if (root0 === 'events') {
    const list = run.events.filter((e) => e.kind === rest[0]);
    return rest[1] === 'count' ? list.length : list[0]?.[rest[1]];
  }
  if (root0 === 'event_counts') return run.event_counts[rest[0]] ?? 0;
  return [root0, ...rest].reduce((v, k) => (v == null ? undefined : v[k]), run);
}

/** {number, suffix} or {words} this placeholder must show. */
function expected(placeholder, runs, labels) {
  let body = placeholder.slice(1, -1);
  let unit = '';
  let fn = '';
  if (body.includes('|')) [body, unit] = body.split('|');
  if (body.includes(':')) [fn, body] = body.split(':');
  const paths = body.split(',');
  const v = paths.map((p) => valueAt(runs[p.split('.')[0]], p));
  if (v.some((x) => x === undefined || x === null)) return { missing: paths.filter((_, i) => v[i] == null) };
  const [a, b] = v;
  switch (fn) {
    case '': return typeof a === 'number' ? { number: a * (kScale[unit] ?? 1), suffix: kSuffix[unit] ?? '' } : { words: String(a) };
    case 'ratio': return { number: a / b, suffix: '×' };
    case 'diff': return { number: (a - b) * (kScale[unit] ?? 1), suffix: kSuffix[unit] ?? '' };
    case 'pct': return { number: ((a - b) / Math.abs(b)) * 100, suffix: ' %' };
    case 'cmp': return { words: a < b ? 'lower than' : a > b ? 'higher than' : 'equal to' };
    default: {
      const i = v.indexOf(fn === 'lowest' ? Math.min(...v) : Math.max(...v));
      return { words: labels[paths[i].split('.')[0]] };
    }
  }
}

/** The number a shown text says: "−1.59 mm" → −1.59, "3.2×10⁻⁵" → 3.2e-5, "+4.1 %" → 4.1. */
function shownNumber(text, suffix) {
  if (!text.endsWith(suffix)) return NaN;
  const sup = { '⁻': '-', '⁰': 0, '¹': 1, '²': 2, '³': 3, '⁴': 4, '⁵': 5, '⁶': 6, '⁷': 7, '⁸': 8, '⁹': 9 };
  const s = text.slice(0, text.length - suffix.length).replace('\u2212', '-').replace(/^\+/, '');
  const m = /^(-?[\d.]+)(?:×10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+))?$/.exec(s);
  if (!m) return NaN;
  return Number(m[1]) * (m[2] ? 10 ** Number([...m[2]].map((c) => sup[c]).join('')) : 1);
}

/** Checks every filled placeholder of the lesson shown against the runs' API bodies. */
async function checkAnswers(page, lesson, what) {
  const rows = await page.locator('[data-testid="lesson-runs"] li').evaluateAll((ls) => ls.map((l) => ({ key: l.dataset.key, run: l.dataset.run })));
  const runs = {};
  for (const r of rows) runs[r.key] = await get(`/api/runs/${r.run}`);
  const labels = Object.fromEntries(lesson.runs.map((r) => [r.key, r.label]));
  const vals = await page.locator('[data-testid="lesson-answer"] .ls-val').evaluateAll((ns) => ns.map((n) => ({
    placeholder: n.dataset.placeholder, text: n.textContent, missing: n.classList.contains('missing') })));
  const placeholders = lesson.questions.flatMap((q) => q.answer.match(/\{[^{}]+\}/g) ?? []);
  check(vals.length === placeholders.length, `${what}: each of the ${placeholders.length} placeholders is filled (${vals.length})`);
  let bad = 0;
  for (const v of vals) {
    const want = expected(v.placeholder, runs, labels);
    let ok;
    if (want.missing) ok = false;
    else if (want.words !== undefined) ok = v.text === want.words;
    else {
      const got = shownNumber(v.text, want.suffix);
      ok = !v.missing && Number.isFinite(got) && Math.abs(got - want.number) <= 0.0051 * Math.abs(want.number) + 1e-12;
    }
    if (!ok) { bad++; info(`${v.placeholder} shows "${v.text}", the API says ${JSON.stringify(want)}`); }
  }
  check(bad === 0, `${what}: every value shown equals the API's metrics of the runs ${rows.map((r) => r.run).join(', ')}`);
  return { runs, texts: vals.map((v) => v.text) };
}

async function launchAndWait(page, lesson) {
  const before = (await get('/api/runs?limit=200')).runs.map((r) => r.id);
  await page.getByTestId('lesson-launch').click();
  await until(`lesson ${lesson.id}'s answers`, async () => (await page.getByTestId('lesson').getAttribute('data-state')) === 'answered', 60000, 100);
  const after = (await get('/api/runs?limit=200')).runs.map((r) => r.id).filter((id) => !before.includes(id));
  const shownIds = await page.locator('[data-testid="lesson-runs"] li').evaluateAll((ls) => ls.map((l) => l.dataset.run));
  check(after.length === lesson.runs.length && shownIds.every((id) => after.includes(id)),
    `${lesson.id}: one click launched exactly its ${lesson.runs.length} runs (${after.length} new, the ones shown)`);
  return shownIds;
}

async function choose(page, id) {
  await page.click(`[data-testid="lesson-pick"][data-lesson="${id}"]`);
  await until(`lesson ${id} shown with the student's runs of it`, async () => page.locator(`[data-testid="lesson"][data-lesson="${id}"][data-loaded="true"]`).count());
}

const { lessons: list } = await get('/api/lessons');
const lessons = [];
for (const l of list) lessons.push(await get(`/api/lessons/${l.id}`));
const fieldUnits = new Map((await get('/api/labels')).fields.map((f) => [f.pointer, f.unit]));
const b = await openBrowser(srv, { viewport: { width: 1280, height: 720 }, webgl: false });
const { page } = b;
const first = {};

await step('the Lessons tab lists every lesson the server has', async () => {
  await page.goto(`${srv.base}/#lessons`, { waitUntil: 'load' });
  await page.getByTestId('lesson-pick').first().waitFor();
  const shown = await page.getByTestId('lesson-pick').evaluateAll((bs) => bs.map((x) => x.dataset.lesson));
  check(lessons.length >= 6 && JSON.stringify(shown) === JSON.stringify(list.map((l) => l.id)), `${shown.length} lessons listed in order: ${shown.join(', ')}`);
  check(await page.getByTestId('tab-lessons').getAttribute('aria-selected') === 'true', 'the Lessons tab is selected');
});

for (const lesson of lessons) {
  await step(`lesson ${lesson.id}: goal, one launch, the answers from its runs`, async () => {
    await choose(page, lesson.id);
    check((await page.getByTestId('lesson-goal').textContent()) === lesson.goal, `${lesson.id}: its goal is shown`);
    const watch = await page.locator('[data-testid="lesson-watch"] li').evaluateAll((ls) => ls.map((l) => l.dataset.panel));
    check(JSON.stringify(watch) === JSON.stringify(lesson.watch), `${lesson.id}: the panels to watch are named (${watch.join(', ')})`);
    check(await page.locator('.ls-q').count() === 3, `${lesson.id}: three questions`);
    const ids = await launchAndWait(page, lesson);
    for (const [i, r] of lesson.runs.entries()) {
      const run = await get(`/api/runs/${ids[i]}`);
      check(run.status === 'completed' && run.scenario === r.config.scenario && run.controller === r.complete.controller.type,
        `${lesson.id}/${r.key}: run ${ids[i]} flew ${run.scenario} with ${run.controller} (${run.status})`);
    }
    first[lesson.id] = await checkAnswers(page, lesson, lesson.id);
    const answers = await page.locator('[data-testid="lesson-answer"]').allTextContents();
    const lower = answers.filter((a) => /^[a-z]|[.!?] [a-z]/.test(a.replace(/\d\.\d/g, '')));
    check(lower.length === 0, `${lesson.id}: every sentence of the answers starts with a capital (${lower[0] ?? ''})`);
    const names = await page.locator('[data-testid="lesson-watch"] li').allTextContents();
    check(new Set(names.map((n) => n.toLowerCase())).size === names.length && !names.some((n, i) => names.some((m, j) => i !== j && m.toLowerCase().includes(n.toLowerCase()))),
      `${lesson.id}: the panels to watch read as different panels (${names.join(' | ')})`);
    const knobRuns = lesson.knobs.map((k) => lesson.runs.findIndex((r) => r.key === k.run));
    check(knobRuns.every((v, i) => i === 0 || v >= knobRuns[i - 1]), `${lesson.id}: the knobs in the order of the runs (${lesson.knobs.map((k) => k.run)})`);
  });
}

await step('a lesson\'s run opened in Replay: its panels to watch are outlined', async () => {
  const lesson = lessons.find((l) => l.id === 'rotor-lost') ?? lessons[0];
  await choose(page, lesson.id);
  await page.getByTestId('lesson-open').first().click();
  await until('the replay', async () => (await page.getByTestId('tab-replay').getAttribute('aria-selected')) === 'true');
  await until('the outline', async () => (await page.locator('.panel.lesson-watch').count()) > 0);
  const outlined = await page.locator('.panel.lesson-watch').evaluateAll((ps) => ps.map((p) => p.dataset.panel));
  check(JSON.stringify(outlined.sort()) === JSON.stringify([...lesson.watch].sort()), `exactly the lesson's panels are outlined (${outlined.join(', ')})`);
  check(await page.getByTestId('lesson-bar').isVisible(), 'the bar over the panels names the lesson');
  await page.screenshot({ path: join(shots, 'lesson-replay-watch.png') });
  await page.locator('[data-testid="lesson-bar"] button').click();
  await until('back in the lesson', async () => (await page.getByTestId('tab-lessons').getAttribute('aria-selected')) === 'true');
  check(await page.locator(`[data-testid="lesson-pick"][data-lesson="${lesson.id}"]`).getAttribute('aria-current') === 'true', 'back to the same lesson');
});

for (const lesson of lessons) {
  await step(`lesson ${lesson.id} again, after changing a knob`, async () => {
    await choose(page, lesson.id);
    const knob = page.getByTestId('lesson-knob').first();
    const k = lesson.knobs[0];
    // An angle's knob (rad in the label table) is shown and entered in degrees; the run gets radians.
    const f = /^rad/.test(fieldUnits.get(k.pointer) ?? '') ? 180 / Math.PI : 1;
    const near = (a, b) => Math.abs(a - b) <= 1e-9 * Math.max(1, Math.abs(b));
    check(near(Number(await knob.inputValue()), k.value * f), `${lesson.id}: the knob shows what the last runs flew (${await knob.inputValue()}, ${k.value} × ${f})`);
    const shown = k.value === 0 ? 0.5 : Number((k.value * f * 1.5).toPrecision(6));
    const value = shown / f;
    await knob.fill(String(shown));
    const ids = await launchAndWait(page, lesson);
    const changed = await get(`/api/runs/${ids[lesson.runs.findIndex((r) => r.key === k.run)]}`);
    const at = k.pointer.split('/').slice(1).reduce((v, s) => v[s], changed.config);
    check(near(at, value), `${lesson.id}: the ${k.run} run flew ${k.pointer} = ${at} (was ${k.value}; ${shown} entered)`);
    check(ids.every((id) => !Object.values(first[lesson.id].runs).some((r) => r.id === id)), `${lesson.id}: the answers read the new runs`);
    const again = await checkAnswers(page, lesson, `${lesson.id} after ${k.pointer} = ${value}`);
    const moved = again.texts.filter((t, i) => t !== first[lesson.id].texts[i]).length;
    check(moved > 0, `${lesson.id}: ${moved} of the values shown changed with the knob`);
    await choose(page, lessons.find((l) => l.id !== lesson.id).id);
    await choose(page, lesson.id);
    check(near(Number(await knob.inputValue()), shown), `${lesson.id}: chosen again, the knob shows what its runs flew (${await knob.inputValue()})`);
  });
}

await step('screenshots and axe at 1280 × 720 and 390 × 844', async () => {
  await choose(page, lessons[0].id);
  await until('answered', async () => (await page.getByTestId('lesson').getAttribute('data-state')) === 'answered');
  for (const vp of [{ width: 1280, height: 720 }, { width: 390, height: 844 }]) {
    await page.setViewportSize(vp);
    await page.waitForTimeout(200);
    const name = `lesson-${vp.width}x${vp.height}.png`;
    await page.screenshot({ path: join(shots, name) });
    if (vp.width === 390) await page.screenshot({ path: join(shots, 'lesson-390-full.png'), fullPage: true });
    if (vp.width === 1280) {
      // The README's picture: the whole lesson, its answers included, at the projector's width;
      // OCTOSIM_UPDATE_DOCS_IMG=1 refreshes docs/img/lesson.png from it.
      await page.screenshot({ path: join(shots, 'lesson-full.png'), fullPage: true });
      if (process.env.OCTOSIM_UPDATE_DOCS_IMG) {
        mkdirSync(join(root, 'docs', 'img'), { recursive: true });
        copyFileSync(join(shots, 'lesson-full.png'), join(root, 'docs', 'img', 'lesson.png'));
      }
    }
    const res = await new AxeBuilder({ page }).include('#lessons-view').analyze();
    const worst = res.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
    for (const v of res.violations) info(`axe ${vp.width}x${vp.height}: ${v.impact} ${v.id} (${v.nodes.length})`);
    check(worst.length === 0, `axe on the Lessons view at ${vp.width} × ${vp.height}: no serious or critical violation (${worst.map((v) => v.id).join(', ') || 'none'}; ${res.violations.length} in all)`);
  }
  await page.setViewportSize({ width: 1280, height: 720 });
  check(b.consoleErrors.length === 0, `no console errors (${b.consoleErrors.slice(0, 3).join(' | ')})`);
  check(b.outside.length === 0, 'nothing fetched from outside');
});

await step('a lab class: a student\'s lesson runs are the student\'s own', async () => {
  const secret = 'lesson-teacher-3';
  const cls = await startServer({ extra: ['--lessons', join(root, 'lessons'), '--students', '--token', secret] });
  const s = await openBrowser(cls, { viewport: { width: 1280, height: 720 }, webgl: false });
  await s.page.goto(cls.base + '/', { waitUntil: 'load' });
  await s.page.getByTestId('student-name').fill('Grace');
  await s.page.getByTestId('student-join').click();
  await until('Grace\'s identity', async () => (await s.page.getByTestId('student-identity').textContent()).includes('Grace'));
  await s.page.click('[data-testid="tab-lessons"]');
  const lesson = lessons.find((l) => l.id === 'gust') ?? lessons[0];
  await s.page.locator(`[data-testid="lesson-pick"][data-lesson="${lesson.id}"]`).click();
  await until('the lesson', async () => (await s.page.locator(`[data-testid="lesson-pick"][data-lesson="${lesson.id}"]`).getAttribute('aria-current')) === 'true');
  await s.page.getByTestId('lesson-launch').click();
  await until('Grace\'s answers', async () => (await s.page.getByTestId('lesson').getAttribute('data-state')) === 'answered', 60000);
  const ids = await s.page.locator('[data-testid="lesson-runs"] li').evaluateAll((ls) => ls.map((l) => l.dataset.run));
  for (const id of ids) {
    const r = await (await fetch(`${cls.base}/api/runs/${id}`, { headers: { Authorization: `Bearer ${secret}` } })).json();
    check(r.owner?.name === 'Grace', `run ${id} is Grace's (${JSON.stringify(r.owner)})`);
  }
  check(ids.length === lesson.runs.length, `Grace launched the lesson's ${lesson.runs.length} runs`);
  const missing = await s.page.locator('[data-testid="lesson-answer"] .ls-val.missing').count();
  check(missing === 0, 'her answers are filled from her runs');
  check(s.consoleErrors.length === 0, `no console errors (${s.consoleErrors.slice(0, 3).join(' | ')})`);
});

await finish();
