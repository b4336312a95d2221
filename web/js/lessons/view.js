// The Lessons view: the server's guided experiments (GET /api/lessons, lessons/README.md). A
// lesson shows its goal, launches exactly its runs with one button (POST /api/runs, so that in a
// lab class they are the student's own), lets the student change its knobs first, outlines the
// panels to watch when one of its runs is opened in Live or Replay, and fills its three answers
// from the student's newest runs of it once they have finished.
import { ApiError, askName, request } from '../core/api.js';
import { session } from '../core/session.js';
import { el } from '../core/format.js';
import { launchRun, setPointer } from './launch.js';
import { render } from './template.js';
import { fieldShown, labelsReady } from '../runs/labels.js';

// The panels whose titles read alike (the thrust bars and the thrusts' plot), told apart.
const kPanelNames = { thrusts: 'Rotor thrusts now (the bars)', 'plot-thrusts': 'Rotor thrusts over time (the plot)' };

/** A knob's API value in the unit it is shown in (k: the factor): an angle's 0.5236 rad reads "30". */
const knobText = (v, k) => (k === 1 ? String(v) : String(Number((v * k).toPrecision(12))));

const kFinished = new Set(['completed', 'diverged', 'grounded', 'cancelled', 'failed', 'interrupted']);

export class LessonsView {
  /**
   * @param {HTMLElement} root  the view's section (filled here)
   * @param {{open: (run: object) => void, report: (text: string, level?: string) => void}} hooks
   */
  constructor(root, hooks) {
    this.root = root;
    this.hooks = hooks;
    this.list = [];
    this.lesson = null;      // the lesson shown
    this.runs = {};          // its runs: key → the run's GET /api/runs/{id} body
    this.poll = null;
    this.cache = {};         // lessons read, by id
    this.nav = el('nav', { class: 'ls-list', 'aria-label': 'lessons' });
    this.detail = el('article', { class: 'ls-detail', dataset: { testid: 'lesson' } });
    this.root.append(el('h2', { class: 'ls-title', id: 'ls-heading' }, 'Lessons'), this.nav, this.detail);
    this.bar = el('div', { class: 'lesson-bar', hidden: true, dataset: { testid: 'lesson-bar' } });
  }

  /** The bar over the panels that says which lesson a run belongs to and what to watch. */
  mountBar(before) { before.before(this.bar); }

  async setVisible(on) {
    this.root.hidden = !on;
    if (on && !this.list.length) await this.load();
  }

  async load() {
    let body;
    try {
      body = await request('GET', '/api/lessons');
    } catch (e) {
      this.nav.replaceChildren(el('p', { class: 'hint' }, `cannot load the lessons: ${e.message}`));
      return;
    }
    this.list = body.lessons ?? [];
    const items = this.list.map((l, i) => el('li', {}, el('button', {
      type: 'button', class: 'ls-pick', dataset: { lesson: l.id, testid: 'lesson-pick' },
      onclick: async () => {
        await this.select(l.id);
        // One column (a phone): the lesson is below the list, bring it into view.
        if (matchMedia('(max-width: 760px)').matches) this.detail.scrollIntoView({ block: 'start' });
      },
    }, el('span', { class: 'ls-num' }, `${i + 1}`), ` ${l.title}`)));
    this.nav.replaceChildren(el('ol', {}, ...items));
    if (!this.list.length) this.nav.append(el('p', { class: 'hint' }, 'This server has no lessons (octosim serve --lessons DIR).'));
    for (const p of body.problems ?? []) {
      this.nav.append(el('p', { class: 'ls-problem', dataset: { testid: 'lesson-problem' } },
        `left out: ${p.file}${p.pointer ? ` ${p.pointer}` : ''}: ${p.detail}`));
    }
    if (!this.lesson && this.list.length) await this.select(this.list[0].id);
  }

  // The student's runs of each lesson, by lesson and run key, kept in this browser (one set per
  // identity: two students on one laptop do not read each other's answers).
  #storeKey() { return `octosim.lessons.${session.identity?.kind === 'student' ? session.identity.id : 'me'}`; }
  #stored() { try { return JSON.parse(localStorage.getItem(this.#storeKey()) ?? '{}') ?? {}; } catch { return {}; } }
  #save(lessonId, ids) {
    const all = this.#stored();
    all[lessonId] = ids;
    try { localStorage.setItem(this.#storeKey(), JSON.stringify(all)); } catch { /* storage off: this page only */ }
    this.memory = all;
  }
  #all() { return this.memory ?? this.#stored(); }

  async select(id) {
    clearTimeout(this.poll);
    let lesson;
    try {
      lesson = await request('GET', `/api/lessons/${encodeURIComponent(id)}`);
      await labelsReady;  // the knobs' units (an angle's in degrees) come from the label table
    } catch (e) {
      this.hooks.report(`cannot load lesson ${id}: ${e.message}`, 'bad');
      return;
    }
    this.lesson = lesson;
    this.cache[id] = lesson;
    this.runs = {};
    for (const b of this.nav.querySelectorAll('.ls-pick')) {
      if (b.dataset.lesson === id) b.setAttribute('aria-current', 'true');
      else b.removeAttribute('aria-current');
    }
    this.#renderDetail();
    this.detail.dataset.lesson = id;
    this.detail.dataset.loaded = 'false';
    const ids = this.#all()[id] ?? {};
    await Promise.all(Object.entries(ids).map(async ([key, runId]) => {
      try { this.runs[key] = await request('GET', `/api/runs/${encodeURIComponent(runId)}`); } catch { /* deleted */ }
    }));
    if (this.lesson !== lesson) return;
    // The knobs show what the student's runs flew, so that the answers and the fields agree.
    for (const input of this.knobInputs) {
      const config = this.runs[input.dataset.run]?.config;
      const v = config && input.dataset.pointer.split('/').slice(1).reduce((o, k) => o?.[k.replace(/~1/g, '/').replace(/~0/g, '~')], config);
      if (typeof v === 'number') input.value = knobText(v, Number(input.dataset.k));
    }
    this.detail.dataset.loaded = 'true';
    this.#update();
  }

  #renderDetail() {
    const l = this.lesson;
    const panelName = (p) => kPanelNames[p] ?? document.querySelector(`.panel[data-panel="${p}"] h2`)?.textContent ?? p;
    this.knobInputs = [];
    const knobs = l.knobs.map((k, i) => {
      // The factor to the unit shown, fixed with the field: what it shows and what it sends agree.
      const f = fieldShown(k.pointer).k;
      const input = el('input', { type: 'number', step: 'any', id: `ls-knob-${i}`, value: typeof k.value === 'number' ? knobText(k.value, f) : String(k.value),
        dataset: { run: k.run, pointer: k.pointer, testid: 'lesson-knob', k: String(f) } });
      this.knobInputs.push(input);
      return el('div', { class: 'field' }, el('label', { for: `ls-knob-${i}` }, k.label), input);
    });
    this.launchBtn = el('button', { type: 'button', class: 'primary', dataset: { testid: 'lesson-launch' },
      onclick: () => this.launch() }, `Launch this lesson's ${l.runs.length} runs`);
    this.launchMsg = el('span', { class: 'ls-msg', role: 'status' });
    this.runList = el('ul', { class: 'ls-runs', dataset: { testid: 'lesson-runs' } });
    this.answers = l.questions.map((q, i) => {
      const a = el('p', { class: 'ls-answer', dataset: { testid: 'lesson-answer' } });
      return { q, node: a, li: el('li', {}, el('p', { class: 'ls-q', id: `ls-q-${i}` }, q.question), a) };
    });
    this.detail.replaceChildren(
      el('h3', {}, l.title),
      el('p', { class: 'ls-goal', dataset: { testid: 'lesson-goal' } }, l.goal),
      el('section', { class: 'ls-box', 'aria-labelledby': 'ls-h-runs' },
        el('h4', { id: 'ls-h-runs' }, 'Runs'),
        this.runList,
        knobs.length ? el('fieldset', { class: 'ls-knobs' }, el('legend', {}, 'change before launching'), ...knobs) : '',
        el('div', { class: 'actions' }, this.launchBtn, this.launchMsg)),
      el('section', { class: 'ls-box', 'aria-labelledby': 'ls-h-watch' },
        el('h4', { id: 'ls-h-watch' }, 'Panels to watch'),
        el('p', { class: 'hint' }, 'Open a run of this lesson (Live or Replay): these panels are outlined.'),
        el('ul', { class: 'ls-watch', dataset: { testid: 'lesson-watch' } },
          ...l.watch.map((p) => el('li', { dataset: { panel: p } }, panelName(p))))),
      el('section', { class: 'ls-box', 'aria-labelledby': 'ls-h-q' },
        el('h4', { id: 'ls-h-q' }, 'Questions'),
        el('ol', { class: 'ls-questions', 'aria-live': 'polite' }, ...this.answers.map((a) => a.li))));
  }

  /** The runs' list and, once every run has finished, the answers from them. */
  #update() {
    const l = this.lesson;
    this.runList.replaceChildren(...l.runs.map((r) => {
      const run = this.runs[r.key];
      const status = run ? run.status : 'not launched';
      const verb = run && kFinished.has(run.status) ? 'replay' : 'watch live';
      const open = run ? el('button', { type: 'button', dataset: { testid: 'lesson-open' }, 'aria-label': `${verb}: ${r.label}`,
        onclick: () => this.hooks.open(run) }, verb) : '';
      return el('li', { dataset: { key: r.key, run: run?.id ?? '', status } },
        el('span', { class: 'ls-label' }, r.label), ' ', el('span', { class: 'ls-status' }, status), ' ', open);
    }));
    const labelled = Object.fromEntries(l.runs.map((r) => [r.key, { run: this.runs[r.key], label: r.label }]));
    const done = l.runs.every((r) => kFinished.has(this.runs[r.key]?.status));
    this.detail.dataset.state = done ? 'answered' : Object.keys(this.runs).length ? 'flying' : 'new';
    for (const a of this.answers) {
      if (done) render(a.node, a.q.answer, labelled);
      else a.node.textContent = Object.keys(this.runs).length ? 'The answer appears when your runs have finished…'
        : 'Launch the runs: the answer is read from them.';
    }
    if (Object.values(this.runs).some((r) => !kFinished.has(r.status))) this.poll = setTimeout(() => this.#refresh(), 300);
  }

  async #refresh() {
    const lesson = this.lesson;
    await Promise.all(Object.entries(this.runs).map(async ([key, run]) => {
      if (kFinished.has(run.status)) return;
      try { this.runs[key] = await request('GET', `/api/runs/${encodeURIComponent(run.id)}`); } catch { /* next time */ }
    }));
    if (this.lesson === lesson) this.#update();
  }

  /** Launches every run of the lesson, with the knobs' values, one after the other. */
  async launch() {
    const l = this.lesson;
    clearTimeout(this.poll);
    this.launchBtn.disabled = true;
    const ids = {};
    this.runs = {};
    this.detail.dataset.state = 'launching';
    for (const a of this.answers) a.node.textContent = 'The answer appears when your runs have finished…';
    try {
      for (const r of l.runs) {
        const config = structuredClone(r.complete);
        for (const input of this.knobInputs.filter((k) => k.dataset.run === r.key)) {
          const v = Number(input.value);
          if (input.value.trim() === '' || !Number.isFinite(v)) throw new Error(`${input.labels[0]?.textContent}: must be a number`);
          // Entered in the unit shown (an angle's in degrees), flown in the API's (radians).
          setPointer(config, input.dataset.pointer, v / Number(input.dataset.k));
        }
        config.name = `${l.title.slice(0, 100)} · ${r.label}`;
        this.launchMsg.textContent = `launching ${r.label}…`;
        const run = await launchRun(config, (s) => { this.launchMsg.textContent = `the server asks to wait ${s} s (per-student limit)…`; });
        ids[r.key] = run.id;
        this.runs[r.key] = run;
        this.#save(l.id, ids);
      }
      this.launchMsg.textContent = `${l.runs.length} runs launched`;
      this.hooks.launched?.();
    } catch (e) {
      const detail = e instanceof ApiError && e.errors.length ? `${e.message}: ${e.errors.map((x) => `${x.pointer} ${x.detail}`).join('; ')}` : e.message;
      this.launchMsg.textContent = `not launched: ${detail}`;
      if (e.needsName) askName();
      this.hooks.report(`lesson: ${detail}`, 'bad');
    } finally {
      this.launchBtn.disabled = false;
    }
    if (this.lesson === l) this.#update();
  }

  /** Outlines the panels to watch when `runId` is one of a lesson's runs (null: none). */
  async highlight(runId) {
    this.shown = runId;
    for (const p of document.querySelectorAll('.panel.lesson-watch')) p.classList.remove('lesson-watch');
    this.bar.hidden = true;
    if (!runId) return;
    for (const [lessonId, ids] of Object.entries(this.#all())) {
      const key = Object.keys(ids).find((k) => ids[k] === runId);
      if (!key) continue;
      if (!this.cache[lessonId]) {
        try { this.cache[lessonId] = await request('GET', `/api/lessons/${encodeURIComponent(lessonId)}`); } catch { return; }
        if (this.shown !== runId) return;
      }
      const lesson = this.cache[lessonId];
      for (const p of lesson.watch) document.querySelector(`.panel[data-panel="${p}"]`)?.classList.add('lesson-watch');
      const title = lesson.title;
      const label = lesson.runs.find((r) => r.key === key)?.label ?? key;
      this.bar.replaceChildren(el('span', {}, `Lesson “${title}”, run “${label}”: watch the outlined panels.`), ' ',
        el('button', { type: 'button', onclick: () => this.hooks.back?.(lessonId) }, 'back to the lesson'));
      this.bar.hidden = false;
      return;
    }
  }
}
