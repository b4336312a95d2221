// A run's WebSocket stream (/api/runs/{id}/stream) that reconnects: a server restart or a dropped
// connection never leaves a dead page. Messages: hello (config, columns, history, events), frame
// (rows), event, ack, error, end, internals (the controller's insides, sent only after the page
// asks with setInternals). On every (re)connect the hello carries the whole flight so far, so the
// page rebuilds its trace from it, and what was asked for is asked again.
import { api } from './api.js';

const kBackoffMs = [500, 1000, 2000, 3000, 5000];

export class RunStream {
  /**
   * @param {string} runId
   * @param {object} on  handlers: hello(msg), frame(msg), event(msg), ack(msg), error(msg),
   *                     end(msg), internals(msg), state(state, detail) with state one of connecting, open,
   *                     reconnecting, ended, closed
   */
  constructor(runId, on) {
    this.runId = runId;
    this.on = on;
    this.ws = null;
    this.attempt = 0;
    this.timer = 0;
    this.stopped = false;
    this.ended = false;
    this.nextId = 1;
    this.pending = new Map();  // command id -> {resolve, reject, timer}
    this.internalsAxis = null; // the axis whose internals the page wants (null: none)
  }

  open() {
    this.stopped = false;
    this.#connect();
    return this;
  }

  close() {
    this.stopped = true;
    clearTimeout(this.timer);
    for (const p of this.pending.values()) { clearTimeout(p.timer); p.reject(new Error('stream closed')); }
    this.pending.clear();
    if (this.ws) {
      const ws = this.ws;
      this.ws = null;
      ws.onopen = ws.onmessage = ws.onclose = ws.onerror = null;
      if (ws.readyState === WebSocket.OPEN || ws.readyState === WebSocket.CONNECTING) ws.close(1000);
    }
    this.#state('closed');
  }

  get isOpen() { return !!this.ws && this.ws.readyState === WebSocket.OPEN; }

  /**
   * Sends a live command; resolves with the ack ({id, t, ...}) or rejects with the server's
   * refusal. Falls back to POST /api/runs/{id}/commands when the socket is not open.
   */
  command(body) {
    const id = `c${this.nextId++}`;
    const msg = { type: 'command', id, ...body };
    if (!this.isOpen) return api.command(this.runId, { id, ...body });
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        reject(new Error('no answer from the server within 10 s'));
      }, 10000);
      this.pending.set(id, { resolve, reject, timer });
      this.ws.send(JSON.stringify(msg));
    });
  }

  /**
   * Asks the server for one axis's controller internals on this connection ({"type":"internals",
   * "axis":…}; null stops them). Kept, and asked again after a reconnect.
   */
  setInternals(axis) {
    this.internalsAxis = axis ?? null;
    this.#sendInternals();
  }

  #sendInternals() {
    if (!this.isOpen) return;
    this.ws.send(JSON.stringify({ type: 'internals', id: `i${this.nextId++}`, axis: this.internalsAxis }));
  }

  #state(s, detail = '') { this.on.state?.(s, detail); }

  #connect() {
    if (this.stopped) return;
    this.#state(this.attempt === 0 ? 'connecting' : 'reconnecting', `attempt ${this.attempt + 1}`);
    let ws;
    try {
      ws = new WebSocket(api.streamUrl(this.runId));
    } catch (e) {
      this.#retry();
      return;
    }
    this.ws = ws;
    ws.onopen = () => {
      this.attempt = 0;
      this.#state('open');
      if (this.internalsAxis !== null) this.#sendInternals();
    };
    ws.onmessage = (ev) => this.#message(ev.data);
    ws.onerror = () => {};  // onclose follows and decides
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      for (const p of this.pending.values()) { clearTimeout(p.timer); p.reject(new Error('connection lost')); }
      this.pending.clear();
      if (this.ended || this.stopped) { this.#state(this.ended ? 'ended' : 'closed'); return; }
      this.#retry();
    };
  }

  async #retry() {
    if (this.stopped) return;
    const delay = kBackoffMs[Math.min(this.attempt, kBackoffMs.length - 1)];
    this.attempt++;
    this.#state('reconnecting', `retrying in ${(delay / 1000).toFixed(1)} s`);
    // A run that no longer exists (deleted, or an old id) is not worth reconnecting to.
    if (this.attempt > 2) {
      try {
        await api.run(this.runId);
      } catch (e) {
        if (e.status === 404) { this.stopped = true; this.#state('closed', 'the run no longer exists'); return; }
      }
    }
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.#connect(), delay);
  }

  #message(data) {
    let m;
    try { m = JSON.parse(data); } catch { return; }
    switch (m.type) {
      case 'hello': this.on.hello?.(m); break;
      case 'frame': this.on.frame?.(m); break;
      case 'event': this.on.event?.(m); break;
      case 'ack': {
        const p = this.pending.get(m.id);
        if (p) { clearTimeout(p.timer); this.pending.delete(m.id); p.resolve(m); }
        this.on.ack?.(m);
        break;
      }
      case 'error': {
        const p = m.id != null ? this.pending.get(m.id) : null;
        if (p) { clearTimeout(p.timer); this.pending.delete(m.id); p.reject(new Error(m.detail)); }
        this.on.error?.(m);
        break;
      }
      case 'internals': this.on.internals?.(m); break;
      case 'end':
        this.ended = true;
        this.on.end?.(m);
        break;
      default: break;
    }
  }
}
