// The dashboard's own cost, measured where it is spent (window.octosimPerf, read by the tests).
/** Main-thread time per frame, from the Performance API (read by the tests). */
export class FrameStats {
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
