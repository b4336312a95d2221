// Where the controller panel's snapshots come from (README: Controller internals):
// - live: the run's own WebSocket (the dashboard's RunStream): {"type":"internals","axis":…} asks,
//   "axis": null stops; the server then sends internals messages (≤ 10 Hz). Asked only while the
//   panel is on screen, so a dashboard nobody looks at costs the run nothing.
// - replay, and a live run whose playhead was moved back (reviewing): GET /api/runs/{id}/internals
//   ?axis=&t= at the stored row's t under the playhead, debounced while the scrubber moves, one
//   request in flight, the newest wish wins.
import { request } from '../core/api.js';

const kDebounceMs = 120;

/**
 * The first live command that changed the flight (a setpoint, gust, mass change or commanded
 * fault; pace and pause change nothing the controller sees), or null. A re-flight replays the
 * stored config only, so from that command on the server answers 409: the panel says so without
 * asking. Scheduled faults are the config's ("(allocator informed)" or "not informed"), and so
 * are gusts "(in the config)".
 */
export function firstLiveChange(events) {
  let first = null;
  for (const e of events ?? []) {
    const live = e.kind === 'setpoint' || e.kind === 'mass' ||
      (e.kind === 'gust' && !/\(in the config\)/.test(e.detail ?? '')) ||
      (e.kind === 'fault' && !/allocator/.test(e.detail ?? ''));
    if (live && Number.isFinite(e.t) && (!first || e.t < first.t)) first = e;
  }
  return first;
}

export class InternalsSource {
  /**
   * @param {{snapshot: (s: object) => void, error: (text: string) => void,
   *          stream: () => ({setInternals: (axis: string|null) => void} | null)}} on
   */
  constructor(on) {
    this.on = on;
    this.mode = 'idle';   // idle | live | replay
    this.runId = null;
    this.axis = 'x';
    this.active = false;  // the panel is on screen
    this.asked = null;    // the axis the live stream was asked for
    this.wantT = NaN;     // replay: the row time wanted
    this.reviewT = NaN;   // live: the row time of a playhead moved back (NaN: following)
    this.gotKey = '';     // replay: the (axis, t) shown or being fetched
    this.timer = 0;
    this.inflight = false;
    this.seq = 0;
  }

  /** A run is shown (live over its stream, or replayed from stored telemetry), or none. */
  setRun(runId, mode) {
    if (runId !== this.runId || mode !== this.mode) {
      this.#stopLive();
      this.seq++;
      this.gotKey = '';
      this.wantT = NaN;
      this.reviewT = NaN;
    }
    this.runId = runId;
    this.mode = runId ? mode : 'idle';
    this.#sync();
  }

  setAxis(axis) {
    if (axis === this.axis) return;
    this.axis = axis;
    this.gotKey = '';
    this.#sync();
  }

  setActive(on) {
    if (on === this.active) return;
    this.active = on;
    this.#sync();
  }

  /** Replay: the playhead's row is at t (a stored row's t). */
  seek(t) {
    if (!Number.isFinite(t)) return;
    this.wantT = t;
    if (this.#fetching && this.active) this.#schedule();
  }

  /** Live: the playhead moved back to the row at t (NaN: it follows the newest row again). */
  review(t) {
    const was = Number.isFinite(this.reviewT);
    if (!was && !Number.isFinite(t)) return;
    this.reviewT = t;
    if (Number.isFinite(t)) this.wantT = t;
    if (was !== Number.isFinite(t)) this.#sync();
    else if (this.active) this.#schedule();
  }

  // Snapshots come from the REST endpoint (a replay, or a live run under review).
  get #fetching() { return this.mode === 'replay' || (this.mode === 'live' && Number.isFinite(this.reviewT)); }

  /** A live internals message (the stream's handler passes them all here). */
  message(m) {
    if (this.mode !== 'live' || this.#fetching || m?.axis !== this.axis) return;
    this.on.snapshot(m);
  }

  close() {
    this.#stopLive();
    clearTimeout(this.timer);
    this.mode = 'idle';
    this.runId = null;
  }

  #sync() {
    if (this.mode === 'live' && !this.#fetching) {
      const want = this.active ? this.axis : null;
      if (want !== this.asked) {
        const s = this.on.stream();
        if (s) {
          s.setInternals(want);
          this.asked = want;
        }
      }
    } else {
      this.#stopLive();
      if (this.#fetching && this.active) this.#schedule();
    }
  }

  #stopLive() {
    if (this.asked !== null) {
      this.on.stream()?.setInternals(null);
      this.asked = null;
    }
  }

  #schedule() {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.#fetch(), kDebounceMs);
  }

  async #fetch() {
    if (!this.#fetching || !this.active || !Number.isFinite(this.wantT) || !this.runId) return;
    const key = `${this.runId} ${this.axis} ${this.wantT}`;
    if (key === this.gotKey) return;
    if (this.inflight) { this.#schedule(); return; }
    this.inflight = true;
    this.gotKey = key;
    const seq = this.seq;
    const { runId, axis, wantT } = this;
    const change = firstLiveChange(this.on.events ? this.on.events() : []);
    if (change && wantT >= change.t - 1e-9) {
      this.inflight = false;
      this.on.error(`not reproducible from t = ${change.t.toFixed(3)} s: a live ${change.kind} changed this run, ` +
        'and a re-flight replays its stored config only');
      return;
    }
    try {
      const s = await request('GET', `/api/runs/${encodeURIComponent(runId)}/internals?axis=${encodeURIComponent(axis)}&t=${encodeURIComponent(String(wantT))}`);
      if (seq === this.seq && axis === this.axis && runId === this.runId) this.on.snapshot(s);
    } catch (e) {
      if (seq === this.seq) {
        this.gotKey = '';
        this.on.error(e.status === 404 && !e.problem ? 'this server has no internals endpoint' : e.message);
      }
    } finally {
      this.inflight = false;
    }
  }
}
