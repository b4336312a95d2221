// The dashboard's wiring: api.js (REST), stream.js (a run's WebSocket), launcher.js (the form),
// history.js (run list and details), view3d.js (three.js), plots.js (uPlot), thrusts.js (bars),
// commands.js (live commands), replay.js (scrubber), compare.js (overlay of runs). One animation
// loop draws; data arrive on their own and only mark the views dirty; plots are redrawn at most
// at the run's stream rate. Column positions always come from the server (hello `columns` or the
// telemetry JSON's `columns`).
import { api, kFinished } from './api.js';
import { Commands } from './commands.js';
import { Compare } from './compare.js';
import { RunList } from './history.js';
import { Launcher } from './launcher.js';
import { Plots } from './plots.js';
import { ReplayControls } from './replay.js';
import { RunStream } from './stream.js';
import { ThrustBars } from './thrusts.js';
import { Trace } from './telemetry.js';
import { View3D } from './view3d.js';

const kReplayRows = 8000;   // stored rows fetched for a replay (thinned with `every` beyond)
const $ = (sel) => document.querySelector(sel);

/** The status line: the run shown, the connection, the last message, WebGL availability. */
class StatusLine {
  constructor(node) {
    this.node = node;
    this.run = '';
    this.conn = '';
    this.msg = '';
    this.level = '';
    this.gl = '';
  }
  set(part, text, level) {
    this[part] = text;
    if (part === 'msg') this.level = level ?? '';
    this.render();
  }
  render() {
    const parts = [this.run, this.conn, this.msg, this.gl].filter(Boolean);
    this.node.textContent = parts.join(' · ') || 'ready';
    const bad = this.level === 'bad' || /lost|reconnecting|unreachable/.test(this.conn);
    this.node.className = `status${bad ? ' bad' : this.level === 'warn' ? ' warn' : ''}`;
    this.node.dataset.conn = this.conn;
  }
}

/** Main-thread time per frame, from the Performance API (read by the tests). */
class FrameStats {
  constructor() { this.reset(); }
  reset() {
    this.work = [];       // per animation frame: tick work including uPlot's deferred draw [ms]
    this.intervals = [];  // between animation frames [ms]
    this.messages = 0;    // time in WebSocket message handlers since reset [ms]
    this.last = 0;
    this.t0 = performance.now();
  }
  frame(start) {
    if (this.last) this.intervals.push(start - this.last);
    this.last = start;
    // uPlot draws in a microtask queued by setData; one queued after it sees the draw done.
    queueMicrotask(() => this.work.push(performance.now() - start));
    if (this.work.length > 20000) this.reset();
  }
  summary() {
    const q = (a, p) => { if (!a.length) return 0; const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
    const mean = (a) => (a.length ? a.reduce((x, y) => x + y, 0) / a.length : 0);
    const span = performance.now() - this.t0;
    return { frames: this.work.length, spanMs: span, workMeanMs: mean(this.work), workP95Ms: q(this.work, 0.95),
      workMaxMs: Math.max(0, ...this.work), intervalMeanMs: mean(this.intervals), intervalP95Ms: q(this.intervals, 0.95),
      messageMsPerFrame: this.work.length ? this.messages / this.work.length : 0 };
  }
}

class App {
  constructor() {
    this.status = new StatusLine($('[data-testid="status"]'));
    this.view = new View3D($('#view3d'));
    this.status.set('gl', this.view.webgl ? '' : '3D view off: WebGL unavailable (plots and thrust bars work)');
    this.plots = new Plots($('#plots'));
    this.thrusts = new ThrustBars($('#thrusts'));
    this.report = (text, level) => this.status.set('msg', text, level);
    this.commands = new Commands($('#commands'), (body) => this.#command(body), this.report);
    this.launcher = new Launcher($('#launch-form'), (run) => this.#launched(run), this.report);
    this.replay = new ReplayControls($('#replay'), (t) => this.#seek(t));
    this.compare = new Compare($('#compare-result'), this.report);
    this.runs = new RunList($('[data-testid="runs"]'), $('#run-details'), {
      open: (s) => this.open(s),
      checked: (ids) => { $('#compare-btn').disabled = ids.length < 2; },
      deleted: (id) => { if (id === this.runId) this.#clear(); },
      report: this.report,
    });
    $('#compare-btn').addEventListener('click', () => this.compare.show([...this.runs.ticked]));
    for (const mode of ['orbit', 'follow']) {
      $(`#cam-${mode}`).addEventListener('click', () => {
        this.view.setCamera(mode);
        $('#cam-orbit').classList.toggle('on', mode === 'orbit');
        $('#cam-follow').classList.toggle('on', mode === 'follow');
      });
    }
    window.addEventListener('resize', () => { this.view.resize(); this.plots.resize(); this.compare.resize(); });

    this.mode = 'idle';         // idle | live | replay
    this.runId = null;
    this.config = null;
    this.trace = null;
    this.stream = null;
    this.index = -1;            // row shown in replay
    this.viewDirty = false;
    this.plotDirty = false;
    this.lastPlot = 0;
    this.lastFrame = 0;
    this.seq = 0;               // guards against a slow load finishing after the user moved on
    this.perf = new FrameStats();
    window.octosimPerf = this.perf;

    const tick = (now) => this.#tick(now);
    if (this.view.webgl) this.view.renderer.setAnimationLoop(tick);
    else { const loop = (now) => { tick(now); requestAnimationFrame(loop); }; requestAnimationFrame(loop); }
  }

  async start() {
    this.runs.start();
    for (;;) {
      try {
        await this.launcher.load();
        break;
      } catch (e) {
        this.report(`cannot load scenarios: ${e.message}; retrying`, 'bad');
        await new Promise((r) => setTimeout(r, 2000));
      }
    }
    this.report('ready');
    const m = /run=([\w-]+)/.exec(location.hash);
    if (m) {
      try { this.open(await api.run(m[1])); } catch { /* an old link */ }
    }
  }

  /** Shows a run: live over its stream while it runs, else replayed from stored telemetry. */
  open(summary) {
    if (!summary?.id) return;
    history.replaceState(null, '', `#run=${summary.id}`);
    if (kFinished.has(summary.status)) this.replayRun(summary.id, 'start');
    else this.watch(summary.id);
  }

  #launched(run) {
    this.runs.refresh();
    this.runs.select(run.id, false);
    history.replaceState(null, '', `#run=${run.id}`);
    this.watch(run.id);
  }

  #stop() {
    this.seq++;
    this.stream?.close();
    this.stream = null;
    this.replay.close();
    this.commands.setEnabled(false);
  }

  #clear() {
    this.#stop();
    this.mode = 'idle';
    this.runId = null;
    this.trace = null;
    this.view.setTrace(null);
    this.view.setRun('', null);
    this.plots.destroy();
    this.thrusts.clear();
    this.status.set('run', '');
    this.status.set('conn', '');
  }

  #useTrace(id, trace, config, events) {
    this.runId = id;
    this.trace = trace;
    this.config = config;
    this.view.setRun(id, config);
    this.view.setTrace(trace);
    this.plots.setup(trace, config);
    this.plots.setEvents(events ?? []);
    this.thrusts.setLimit(config?.plant?.thrust_max ?? 6);
    this.viewDirty = this.plotDirty = true;
  }

  /** Live: the run's WebSocket, reconnecting; hello rebuilds everything. */
  watch(id) {
    this.#stop();
    this.mode = 'live';
    this.runId = id;
    $('#view3d').dataset.run = id;
    this.status.set('run', `run ${id}: connecting`);
    const seq = this.seq;
    let status = 'queued';
    this.stream = new RunStream(id, {
      hello: (m) => {
        const t0 = performance.now();
        const trace = new Trace(m.columns, Math.max(4096, 2 * m.history.length));
        trace.append(m.history);
        status = m.run?.status ?? status;
        this.#useTrace(id, trace, m.run, m.events);
        this.commands.setEnabled(!kFinished.has(status));
        if (Number.isFinite(m.run?.pace)) this.commands.setPace(m.run.pace);
        this.status.set('run', `run ${id}: ${status}, live`);
        this.perf.messages += performance.now() - t0;
      },
      frame: (m) => {
        const t0 = performance.now();
        if (!this.trace) return;
        this.trace.append(m.rows);
        this.viewDirty = this.plotDirty = true;
        if (status === 'queued') { status = 'running'; this.status.set('run', `run ${id}: running, live`); }
        this.perf.messages += performance.now() - t0;
      },
      event: (m) => {
        this.plots.addEvent(m);
        this.report(`event at t = ${m.t.toFixed(3)} s: ${m.kind}${m.detail ? ` (${m.detail})` : ''}`);
      },
      end: (m) => {
        status = m.status;
        this.commands.setEnabled(false);
        this.status.set('run', `run ${id}: ${m.status}`);
        this.runs.refresh();
        // The stored telemetry takes over, with a scrubber, at the last row.
        setTimeout(() => { if (this.seq === seq) this.replayRun(id, 'end'); }, 300);
      },
      state: (s, detail) => {
        if (this.seq !== seq) return;
        const text = { connecting: 'stream connecting', open: 'stream open', reconnecting: `stream lost, reconnecting (${detail})`,
          ended: 'stream ended', closed: detail ? `stream closed: ${detail}` : '' }[s];
        this.status.set('conn', text ?? s);
      },
    }).open();
  }

  async #command(body) {
    if (this.mode !== 'live' || !this.stream) throw new Error('no live run');
    return this.stream.command(body);
  }

  /** Replay from stored telemetry, with the scrubber at the start or the end. */
  async replayRun(id, at = 'start') {
    this.#stop();
    const seq = this.seq;
    this.mode = 'replay';
    this.runId = id;
    $('#view3d').dataset.run = id;
    this.status.set('run', `run ${id}: loading telemetry`);
    this.status.set('conn', '');
    let run, tel;
    try {
      run = await api.run(id);
      for (let k = 0; k < 10 && !kFinished.has(run.status); k++) {
        await new Promise((r) => setTimeout(r, 200));
        run = await api.run(id);
      }
      const every = Math.max(1, Math.ceil((run.telemetry_rows ?? 0) / kReplayRows));
      tel = await api.telemetry(id, { every });
    } catch (e) {
      if (seq === this.seq) this.status.set('run', `run ${id}: cannot load (${e.message})`);
      return;
    }
    if (seq !== this.seq) return;
    const trace = new Trace(tel.columns, tel.rows.length);
    trace.append(tel.rows);
    this.#useTrace(id, trace, run.config, run.events);
    this.status.set('run', `run ${id}: ${run.status}, replay (${trace.length} rows)`);
    const t1 = trace.lastTime;
    const t0 = trace.length ? trace.data[0][0] : 0;
    this.index = at === 'end' ? trace.length - 1 : 0;
    this.replay.open(t0, t1, at === 'end' ? t1 : t0);
  }

  #seek(t) {
    if (this.mode !== 'replay' || !this.trace) return;
    const i = this.trace.indexAtTime(t);
    if (i !== this.index) {
      this.index = i;
      this.viewDirty = this.plotDirty = true;
    }
  }

  #tick(now) {
    const start = performance.now();
    const dt = this.lastFrame ? Math.min(0.1, (now - this.lastFrame) / 1000) : 0;
    this.lastFrame = now;
    this.replay.tick(dt);
    const tr = this.trace;
    if (tr && tr.length) {
      const i = this.mode === 'live' ? tr.length - 1 : Math.max(0, Math.min(this.index, tr.length - 1));
      if (this.viewDirty) {
        this.view.show(i);
        const F = [];
        for (let j = 1; j <= 8; j++) F.push(tr.value(i, `F${j}`));
        this.thrusts.set(F);
        const wind = Number($('#view3d').dataset.wind);
        $('#view-caption').textContent = `${this.mode === 'live' ? 'live' : 'replay'} · t = ${tr.data[0][i].toFixed(2)} s` +
          (wind > 1e-6 ? ` · wind ${wind.toFixed(2)} m/s²` : '');
        this.viewDirty = false;
      }
      const interval = 1000 / Math.max(1, this.config?.stream_hz ?? 30);
      if (this.plotDirty && now - this.lastPlot >= interval * 0.9) {
        this.plots.update(i + 1);
        this.lastPlot = now;
        this.plotDirty = false;
      }
    }
    this.view.frame(dt);
    this.perf.frame(start);
  }
}

const app = new App();
window.octosim = app;
app.start();
