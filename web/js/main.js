// The dashboard's wiring: the views (Live: a run flying, with commands; Replay: a finished run
// from stored telemetry; Compare; Sweeps: build, follow and read sweeps, fly one of their cases;
// Class: every live run as a tile, and commands to all of them)
// over one shared core (web/js/README.md names the folders). The panels of the run shown
// (flight/: 3D view, plots, thrusts, events; internals/: the controller's insides) serve Live and
// Replay alike; the run list (runs/) opens runs in either. One animation loop draws; data arrive
// on their own and only mark the views dirty; plots are redrawn at most at the run's stream rate.
// Column positions always come from the server (hello `columns` or the telemetry JSON's `columns`).
import { addressed, addressRun, addressView } from './core/address.js';
import { api, kFinished } from './core/api.js';
import { FrameStats } from './core/frame_stats.js';
import { PanelLayout } from './core/layout.js';
import { Playhead } from './core/playhead.js';
import { loadPrefs, savePrefs } from './core/prefs.js';
import { StatusLine } from './core/status.js';
import { RunStream } from './core/stream.js';
import { Trace } from './core/telemetry.js';
import { ClassView } from './class/view.js';
import { Compare } from './compare/view.js';
import { IdentityBox } from './core/identity.js';
import { loadSession, mayChange, session, whyNot } from './core/session.js';
import { EventList } from './flight/events.js';
import { Plots } from './flight/plots.js';
import { stateFromEvents } from './flight/state.js';
import { ThrustBars } from './flight/thrusts.js';
import { View3D } from './flight/view3d/view.js';
import { InternalsPanel } from './internals/panel.js';
import { Commands } from './live/commands.js';
import { Launcher } from './live/launcher.js';
import { LessonsView } from './lessons/view.js';
import { CommandStrip } from './live/strip.js';
import { bindKeys } from './keys.js';
import { loadReplay, replayTrace } from './replay/load.js';
import { RunList } from './runs/list.js';
import { Sweeps } from './sweeps/view.js';

/** 1 → "1st", 2 → "2nd", 11 → "11th", 23 → "23rd": a queued run's place in line. */
function ordinal(n) {
  const tens = n % 100, ones = n % 10;
  const suffix = tens >= 11 && tens <= 13 ? 'th' : ({ 1: 'st', 2: 'nd', 3: 'rd' }[ones] ?? 'th');
  return `${n}${suffix}`;
}

const $ = (sel) => document.querySelector(sel);

class App {
  constructor() {
    this.prefs = loadPrefs();
    this.status = new StatusLine($('[data-testid="status"]'));
    this.report = (text, level) => this.status.set('msg', text, level);
    this.view = new View3D($('#view3d'));
    this.status.set('gl', this.view.webgl ? '' : '3D view off: WebGL unavailable (plots and thrust bars work)');
    this.panelsEl = $('#panels');
    const bodyOf = (id) => this.panelsEl.querySelector(`.panel[data-panel="${id}"] .pbody`);
    this.layout = new PanelLayout(this.panelsEl, {
      resized: (id) => {
        if (id === 'view') this.view.resize();
        else if (id.startsWith('plot-')) this.plots.resize(id);
        else if (id.startsWith('sweep-')) this.sweeps?.resized(id);
        else if (id === 'internals') this.internals?.resize();
      },
    });
    this.plots = new Plots(this.panelsEl, bodyOf, {
      seek: (t) => this.playhead.seek(t),
      empty: (id, empty) => this.layout.setEmpty(id, empty),
      title: (id, text) => { const h = this.panelsEl.querySelector(`.panel[data-panel="${id}"] h2`); if (h) h.textContent = text; },
    });
    this.thrusts = new ThrustBars($('#thrusts'));
    this.events = new EventList($('[data-testid="events"]'), {
      jump: (t) => this.playhead.seek(t),
      trace: () => this.trace,
      filter: (hidden) => this.plots.setHiddenKinds(hidden),
    });
    this.commands = new Commands($('#commands'), {
      send: (body) => this.#command(body),
      report: this.report,
      onTarget: (p) => { this.liveTarget = p; this.viewDirty = true; },
      onPausedChange: (p) => this.#setPaused(p),
    });
    this.strip = new CommandStrip($('#cmd-strip'), this.commands);
    this.launcher = new Launcher($('#launch-form'), (run) => this.#launched(run), this.report);
    this.playhead = new Playhead($('#playhead'), (t) => this.#seek(t));
    this.compare = new Compare($('#compare-result'), this.report);
    this.classView = new ClassView($('#class-view'), { open: (run) => this.open(run), report: this.report });
    this.lessons = new LessonsView($('#lessons-view'), { open: (run) => this.open(run), report: this.report,
      launched: () => this.runs.refresh(), back: (id) => { this.#address('lessons'); this.#setView('lessons'); this.lessons.select(id); } });
    this.lessons.mountBar(this.panelsEl);
    this.identity = new IdentityBox($('#identity'), { changed: () => this.#identityChanged(), report: this.report });
    this.sweeps = new Sweeps(bodyOf, { launched: (run) => this.#launched(run), report: this.report });
    this.internals = new InternalsPanel(this.panelsEl.querySelector('.panel[data-panel="internals"]'), {
      stream: () => (this.mode === 'live' ? this.stream : null),
      events: () => this.eventsList,
      compare: (ids) => this.showCompare(ids),
      launched: () => this.runs.refresh(),
      report: this.report,
    });
    this.runs = new RunList($('#runs-root'), $('#run-details'), {
      open: (s) => this.open(s),
      checked: () => {},
      deleted: (id) => { if (id === this.runId) this.#clear(); },
      report: this.report,
      compare: (ids) => this.showCompare(ids),
      reachable: () => this.launcher.serverBack(),
    });
    $('#compare-result').addEventListener('compare-close', () => {
      const view = this.mode === 'replay' ? 'replay' : 'live';
      this.#address(view);
      this.#setView(view);
    });
    for (const mode of ['orbit', 'follow']) {
      $(`#cam-${mode}`).addEventListener('click', () => {
        this.view.setCamera(mode);
        for (const m of ['orbit', 'follow']) {
          $(`#cam-${m}`).classList.toggle('on', m === mode);
          $(`#cam-${m}`).setAttribute('aria-pressed', String(m === mode));
        }
      });
    }
    for (const tab of document.querySelectorAll('.tabs [role=tab]')) {
      tab.addEventListener('click', () => this.#tab(tab.dataset.view));
    }
    $('#toggle-side').addEventListener('click', () => this.#toggleSide());
    $('#presentation').addEventListener('click', () => this.setPresentation(!document.body.classList.contains('presentation')));
    $('#arrange').addEventListener('click', () => {
      const on = document.body.classList.toggle('arranging');
      $('#arrange').setAttribute('aria-pressed', String(on));
      for (const b of document.querySelectorAll('.ptools button')) b.tabIndex = on ? 0 : -1;
    });
    for (const b of document.querySelectorAll('.ptools button')) b.tabIndex = -1;
    $('#layout-reset').addEventListener('click', () => { this.layout.reset(); this.report('layout reset'); });
    window.addEventListener('resize', () => { this.view.resize(); this.plots.resize(); this.compare.resize?.(); });
    bindKeys(this, () => this.#toggleSide());

    this.mode = 'idle';         // idle | live | replay
    this.viewName = 'live';     // live | replay | compare | sweeps
    this.runId = null;
    this.config = null;
    this.summary = null;        // {name, scenario, controller, status, paused}
    this.trace = null;
    this.stream = null;
    this.eventsList = [];
    this.liveTarget = null;
    this.index = -1;            // row shown
    this.viewDirty = false;
    this.plotDirty = false;
    this.lastPlot = 0;
    this.lastFrame = 0;
    this.seq = 0;               // guards against a slow load finishing after the user moved on
    this.perf = new FrameStats();
    window.octosimPerf = this.perf;

    if (this.prefs.sideHidden) this.#toggleSide(true);
    if (this.prefs.presentation) this.setPresentation(true);
    this.#setView('live');
    this.#renderState();

    const tick = (now) => this.#tick(now);
    if (this.view.webgl) this.view.renderer.setAnimationLoop(tick);
    else { const loop = (now) => { tick(now); requestAnimationFrame(loop); }; requestAnimationFrame(loop); }
  }

  async start() {
    await loadSession();
    this.identity.render();
    this.#identityChanged(false);
    this.runs.start();
    for (;;) {
      try {
        await Promise.all([this.launcher.load(), this.sweeps.load()]);
        break;
      } catch (e) {
        this.report(`cannot load scenarios: ${e.message}; retrying`, 'bad');
        await new Promise((r) => setTimeout(r, 2000));
      }
    }
    this.report('ready · keys: space pause/play, g gust, ←/→ step the playhead, End live, p presentation, s sidebar');
    await this.#route(true);
    // The address bar and Back/Forward switch the view: it follows the address (#run=…, #class,
    // #lessons, #sweeps, #sweep=…, #compare; none is Live). Both events may come for one step.
    let pending = false;
    const follow = () => {
      if (pending) return;
      pending = true;
      setTimeout(() => { pending = false; this.#route(false); }, 0);
    };
    window.addEventListener('hashchange', follow);
    window.addEventListener('popstate', follow);
  }

  /** Shows what the address names; at start an address naming nothing leaves Live as it is. */
  async #route(first) {
    const a = addressed();
    if (a?.run) {
      if (a.run === this.runId && this.mode !== 'idle') { this.#setView(this.mode === 'replay' ? 'replay' : 'live'); return; }
      try { this.open(await api.run(a.run)); } catch { /* an old link */ }
    } else if (a?.sweep) {
      this.#setView('sweeps');
      this.sweeps.select(a.sweep);
    } else if (a?.view) {
      this.#setView(a.view);
    } else if (!first) {
      this.#show('live');
    }
  }

  /** A tab's address (core/address.js). */
  #address(view) { addressView(view, this.runId, this.mode); }

  /** Shows a run: live over its stream while it runs, else replayed from stored telemetry. */
  open(summary) {
    if (!summary?.id) return;
    addressRun(summary.id);
    if (this.runs.selected !== summary.id) this.runs.select(summary.id, false);
    if (kFinished.has(summary.status)) this.replayRun(summary.id, 'start').then(() => this.#reveal());
    else this.watch(summary.id);
    this.#reveal();
  }

  /** A student's name given (or the session read): "my runs" and what may be changed follow. */
  #identityChanged(refresh = true) {
    this.runs.setMine(session.mode === 'students' && session.identity?.kind === 'student');
    if (refresh && this.runId) this.#allowCommands();
  }

  /** The live commands are enabled for a live run this browser may change (else a tooltip why). */
  async #allowCommands() {
    const id = this.runId;
    if (this.mode !== 'live' || !id || kFinished.has(this.summary?.status)) return;
    if (session.mode === 'open') { this.commands.setEnabled(true); return; }
    let run = this.runs.summary(id);
    if (!run) { try { run = await api.run(id); } catch { return; } }
    if (this.runId !== id) return;
    const ok = mayChange(run);
    this.commands.setEnabled(ok, ok ? '' : whyNot(run));
    $('#commands').title = ok ? '' : whyNot(run);
  }

  setPresentation(on) {
    document.body.classList.toggle('presentation', on);
    $('#presentation').setAttribute('aria-pressed', String(on));
    this.prefs.presentation = on;
    savePrefs(this.prefs);
    this.plots.setFontScale(on ? 1.3 : 1);
    this.layout.present(on);
    $('#cmd-strip').hidden = !(on && this.viewName === 'live');
    if (this.viewName === 'sweeps') requestAnimationFrame(() => { this.sweeps.resized('sweep-boxplot'); this.sweeps.resized('sweep-scatter'); });
    requestAnimationFrame(() => { this.view.resize(); this.plots.resize(); });
  }

  async showCompare(ids) {
    this.#address('compare');
    this.#setView('compare');
    // The results open where one looks: the top of the main area, not below the run list.
    this.#reveal();
    await this.compare.show(ids);
    this.#reveal();
  }

  /** Brings the run shown into view: on a phone (one column) the main area below the sidebar;
   *  on a wide screen the top of the page, the header with it. */
  #reveal() {
    if (getComputedStyle($('.layout')).gridTemplateColumns.split(' ').length === 1) $('#main').scrollIntoView({ block: 'start' });
    else window.scrollTo({ top: 0 });
  }

  #toggleSide(forceHidden) {
    const hidden = forceHidden ?? !document.body.classList.contains('side-hidden');
    document.body.classList.toggle('side-hidden', hidden);
    $('#toggle-side').setAttribute('aria-expanded', String(!hidden));
    this.prefs.sideHidden = hidden;
    savePrefs(this.prefs);
    requestAnimationFrame(() => { this.view.resize(); this.plots.resize(); });
  }

  // The tabs: Live goes to the run flying (the one shown, else the newest running one), Replay to
  // the run shown if finished (else the newest finished one), Compare to the last comparison,
  // Sweeps to the sweeps (the run shown stays as it is, behind).
  #tab(view) {
    this.#address(view);
    return this.#show(view);
  }

  async #show(view) {
    if (view === 'compare' || view === 'class' || view === 'lessons') {
      this.#setView(view);
      return;
    }
    if (view === 'sweeps') {
      this.#setView(view);
      // On a phone (one column) the sweeps are below the sidebar: bring them into view.
      this.#reveal();
      return;
    }
    if (view === this.mode) { this.#setView(view); return; }
    let list = [];
    try { list = (await api.listRuns(50)).runs ?? []; } catch { /* offline: say so below */ }
    const pick = list.find((r) => (view === 'live' ? !kFinished.has(r.status) : kFinished.has(r.status)));
    if (pick) { this.runs.select(pick.id, true); this.#reveal(); return; }
    this.#setView(view);
    this.#clear();
    $('#empty-view').textContent = view === 'live'
      ? 'No run is flying. Launch one from the sidebar (or the 201 of POST /api/runs) and it shows here.'
      : 'No finished run yet. A run that completes can be replayed here from its stored telemetry.';
    $('#empty-view').hidden = false;
  }

  #setView(view) {
    this.viewName = view;
    for (const t of document.querySelectorAll('.tabs [role=tab]')) t.setAttribute('aria-selected', String(t.dataset.view === view));
    const compare = view === 'compare';
    const klass = view === 'class';
    const lessons = view === 'lessons';
    this.panelsEl.hidden = compare || klass || lessons;
    this.classView.setVisible(klass);
    this.lessons.setVisible(lessons);
    $('#compare-result').hidden = !compare;
    if (compare && !$('#compare-result').childElementCount) {
      $('#compare-result').textContent = 'Tick two or more finished runs in the run list and press "Compare selected".';
    }
    const sweeps = view === 'sweeps';
    $('#playhead').hidden = compare || sweeps || klass || lessons || !this.trace;
    $('#empty-view').hidden = true;
    if (!compare && !klass && !lessons) this.layout.show(view);
    this.sweeps.setVisible(sweeps);
    document.body.dataset.view = view;
    $('#cmd-strip').hidden = !(view === 'live' && document.body.classList.contains('presentation'));
    requestAnimationFrame(() => { this.view.resize(); this.plots.resize(); });
  }

  #launched(run) {
    this.runs.refresh();
    this.runs.select(run.id, false);
    addressRun(run.id);
    this.watch(run.id);
    // Keyboard users land on the live commands; phone users see the run, not the form.
    this.#reveal();
    $('#commands').focus({ preventScroll: true });
  }

  #stop() {
    this.seq++;
    this.stream?.close();
    this.stream = null;
    this.playhead.close();
    this.commands.setEnabled(false);
    this.#setPaused(false);
  }

  #clear() {
    this.#stop();
    this.mode = 'idle';
    this.runId = null;
    this.trace = null;
    this.summary = null;
    this.eventsList = [];
    this.liveTarget = null;
    this.view.setTrace(null);
    this.view.setRun('', null);
    this.internals.setRun(null, null, 'idle');
    this.lessons.highlight(null);
    this.view.setTarget?.(null);
    this.plots.destroy();
    this.thrusts.clear();
    this.events.clear();
    this.status.set('run', '');
    this.status.set('conn', '');
    this.#renderState();
  }

  #useTrace(id, trace, config, events) {
    this.runId = id;
    this.trace = trace;
    this.config = config;
    this.eventsList = (events ?? []).slice();
    this.view.setRun(id, config);
    this.view.setTrace(trace);
    this.plots.setup(trace, config);
    this.plots.setEvents(this.eventsList);
    this.events.set(this.eventsList);
    this.events.setOver(this.mode !== 'live');
    this.thrusts.setLimit(config?.plant?.thrust_max ?? 6);
    this.internals.setRun(id, config, this.mode, trace);
    this.lessons.highlight(id);
    this.viewDirty = this.plotDirty = true;
    $('#playhead').hidden = ['compare', 'sweeps', 'class', 'lessons'].includes(this.viewName);
  }

  #addEvent(ev) {
    this.eventsList.push(ev);
    this.plots.addEvent(ev);
    this.events.add(ev);
    if (ev.kind === 'pause') this.#setPaused(true);
    if (ev.kind === 'resume') this.#setPaused(false);
    this.viewDirty = true;
  }

  #setPaused(p) {
    if (this.summary) this.summary.paused = p;
    $('[data-testid="paused"]').hidden = !p;
    this.commands.setPaused(p);
    this.#renderState();
  }

  /** The header's account of what is shown: live / reviewing / replay, which run, its status. */
  #renderState() {
    const node = $('#run-state');
    const s = this.summary;
    if (!s || this.mode === 'idle') {
      node.dataset.mode = 'idle';
      node.textContent = 'no run shown';
      return;
    }
    const ended = this.mode === 'live' && kFinished.has(s.status);
    const mode = this.mode === 'live' && !ended ? (this.playhead.follow ? 'live' : 'review') : 'replay';
    node.dataset.mode = mode;
    const name = s.name || s.scenario || 'custom';
    const lost = this.mode === 'live' && !ended && this.linkLost;
    if (lost) node.dataset.mode = 'lost';
    const head = ended ? 'ENDED' : lost ? 'LIVE · connection lost' : { live: 'LIVE', review: 'LIVE · reviewing (End: back to live)', replay: 'REPLAY' }[mode];
    const status = lost ? 'reconnecting' : s.paused && s.status === 'running' ? 'paused'
      : s.status === 'queued' && s.queuePosition ? `queued — ${ordinal(s.queuePosition)} in line` : s.status;
    // Called on every playhead move: the DOM is touched only when the text changes.
    const text = `${head} · ${name} · ${s.controller ?? ''} · ${status}`;
    if (node.textContent !== text) node.textContent = text;
    node.title = `run ${this.runId}`;
  }

  /** Live: the run's WebSocket, reconnecting; hello rebuilds everything. */
  watch(id) {
    this.#stop();
    this.mode = 'live';
    this.runId = id;
    this.linkLost = false;
    this.summary = { name: '', scenario: '', controller: '', status: 'queued', paused: false };
    $('#view3d').dataset.run = id;
    this.#setView('live');
    this.status.set('run', `run ${id}: connecting`);
    this.#renderState();
    const seq = this.seq;
    this.stream = new RunStream(id, {
      hello: (m) => {
        const t0 = performance.now();
        this.linkLost = false;
        const trace = new Trace(m.columns, Math.max(4096, 2 * m.history.length));
        trace.append(m.history);
        const st = m.run?.status ?? 'queued';
        this.summary = { name: m.run?.name ?? '', scenario: m.run?.scenario ?? '', controller: m.run?.controller?.type ?? '',
          status: st === 'paused' ? 'running' : st, paused: st === 'paused', queuePosition: m.run?.queue_position ?? null };
        this.#useTrace(id, trace, m.run, m.events);
        this.playhead.open(trace.length ? trace.data[0][0] : 0, trace.lastTime, { live: true });
        this.commands.setEnabled(!kFinished.has(this.summary.status));
        this.#allowCommands();
        this.#setPaused(this.summary.paused);
        if (Number.isFinite(m.run?.pace)) this.commands.setPace(m.run.pace);
        this.status.set('run', '');
        this.#renderState();
        this.perf.messages += performance.now() - t0;
      },
      frame: (m) => {
        const t0 = performance.now();
        if (!this.trace) return;
        if (m.queue_position != null) { this.summary.queuePosition = m.queue_position; this.#renderState(); return; }
        this.trace.append(m.rows);
        this.playhead.extend(this.trace.lastTime);
        this.runs.streamedTo(id, this.trace.lastTime);
        this.viewDirty = this.plotDirty = true;
        if (this.summary.status === 'queued') { this.summary.status = 'running'; this.#renderState(); }
        this.perf.messages += performance.now() - t0;
      },
      internals: (m) => {
        const t0 = performance.now();
        this.internals.message(m);
        this.perf.messages += performance.now() - t0;
      },
      event: (m) => {
        this.#addEvent(m);
        this.report(`event at t = ${m.t.toFixed(3)} s: ${m.kind}${m.detail ? ` (${m.detail})` : ''}`);
      },
      end: (m) => {
        this.summary.status = m.status;
        this.events.setOver(true);
        this.commands.setEnabled(false);
        this.#setPaused(false);
        this.playhead.ended();
        this.#renderState();
        this.runs.refresh();
        // The stored telemetry takes over, with the playhead at the last row.
        setTimeout(() => { if (this.seq === seq) this.replayRun(id, 'end'); }, 300);
      },
      state: (s, detail) => {
        if (this.seq !== seq) return;
        const text = { connecting: 'stream connecting', open: 'stream open', reconnecting: `stream lost, reconnecting (${detail})`,
          ended: 'stream ended', closed: detail ? `stream closed: ${detail}` : '' }[s];
        this.status.set('conn', text ?? s);
        // The link lost: the header says so and the commands wait for it (hello enables them again).
        const lost = s === 'reconnecting';
        if (lost !== this.linkLost) {
          this.linkLost = lost;
          if (lost) this.commands.setEnabled(false, 'connection lost: the server cannot be reached; the commands come back with it');
          this.#renderState();
        }
      },
    }).open();
  }

  async #command(body) {
    if (this.mode !== 'live' || !this.stream) throw new Error('no live run');
    return this.stream.command(body);
  }

  /** Replay from stored telemetry, with the playhead at the start or the end. */
  async replayRun(id, at = 'start') {
    // A live run that ends while the Sweeps view is shown goes on to its replay behind it.
    const behind = at === 'end' && ['sweeps', 'class', 'lessons'].includes(this.viewName);
    this.#stop();
    const seq = this.seq;
    this.mode = 'replay';
    this.runId = id;
    $('#view3d').dataset.run = id;
    if (!behind) this.#setView('replay');
    this.status.set('run', `run ${id}: loading telemetry`);
    this.status.set('conn', '');
    let run, tel;
    try {
      ({ run, tel } = await loadReplay(id));
    } catch (e) {
      if (seq === this.seq) this.status.set('run', `run ${id}: cannot load (${e.message})`);
      return;
    }
    if (seq !== this.seq) return;
    const trace = replayTrace(tel);
    this.summary = { name: run.name ?? run.config?.name ?? '', scenario: run.scenario, controller: run.controller, status: run.status, paused: false };
    this.#useTrace(id, trace, run.config, run.events);
    this.status.set('run', `replay of ${trace.length} stored rows`);
    const t1 = trace.lastTime;
    const t0 = trace.length ? trace.data[0][0] : 0;
    this.playhead.open(t0, t1, { at });
    this.plotDirty = true;
    this.#renderState();
  }

  #seek(t) {
    if (!this.trace) return;
    const i = this.trace.indexAtTime(t);
    this.plots.setPlayhead(t);
    if (i !== this.index) {
      this.index = i;
      this.viewDirty = true;
    }
    // The controller panel shows the stored row under the playhead in a replay, and in a live run
    // whose playhead was moved back; following a live run, the stream's newest step.
    if (this.mode === 'replay' && i >= 0) this.internals.seek(this.trace.data[0][i]);
    else if (this.mode === 'live') this.internals.review(this.playhead.follow || i < 0 ? NaN : this.trace.data[0][i]);
    this.#renderState();
  }

  #tick(now) {
    const start = performance.now();
    const wall = this.lastFrame ? (now - this.lastFrame) / 1000 : 0;
    const dt = Math.min(0.1, wall);
    this.lastFrame = now;
    // Playback keeps to the wall clock even when frames are slow (software WebGL); a hidden tab's
    // long gap is not played at once.
    this.playhead.tick(Math.min(0.5, wall));
    const tr = this.trace;
    if (tr && tr.length) {
      const i = Math.max(0, Math.min(this.index, tr.length - 1));
      if (this.viewDirty) {
        const tNow = tr.data[0][i];
        const { eff, detected, target } = stateFromEvents(this.eventsList, tNow);
        this.view.setRotorHealth?.(eff);
        this.view.setTarget?.(this.mode === 'live' && this.playhead.follow ? (this.liveTarget ?? target) : target);
        this.thrusts.setHealth(eff);
        this.thrusts.setDetected(detected);
        this.view.show(i);
        const F = [];
        for (let j = 1; j <= 8; j++) F.push(tr.value(i, `F${j}`));
        this.thrusts.set(F);
        this.commands.setReference?.({ x: tr.value(i, 'x_d'), y: tr.value(i, 'y_d'), z: tr.value(i, 'z_d'), psi: tr.value(i, 'psi_d') });
        $('#view-caption').textContent = `t = ${tNow.toFixed(2)} s`;
        this.viewDirty = false;
      }
      const interval = 1000 / Math.max(1, this.config?.stream_hz ?? 30);
      if (this.plotDirty && now - this.lastPlot >= interval * 0.9) {
        this.plots.update();
        this.lastPlot = now;
        this.plotDirty = false;
      }
    }
    this.internals.frame();
    this.view.frame(dt);
    this.perf.frame(start);
  }
}

const app = new App();
window.octosim = app;
app.start();
