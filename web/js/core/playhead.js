// The one playhead of the run shown: a bar with play/pause, a scrubber over the whole trace, the
// time, a play speed and (for a live run) "live". While a run flies the playhead follows its
// newest row; scrubbing, clicking a plot or a key step leaves it where it was put (the run keeps
// flying and the plots keep growing) until "live" (or End) brings it back. A finished run's
// playhead plays at the chosen speed. The bar carries data-t (the time shown) and data-follow.
import { fmt } from './format.js';

const kSpeeds = [[0.25, '0.25×'], [0.5, '0.5×'], [1, '1×'], [2, '2×'], [4, '4×'], [10, '10×'], [30, '30×']];

export class Playhead {
  /** @param {HTMLElement} root  @param {(t: number) => void} onMove */
  constructor(root, onMove) {
    this.root = root;
    this.onMove = onMove;
    this.scrubber = root.querySelector('[data-testid="scrubber"]');
    this.label = root.querySelector('.ph-time');
    this.playBtn = root.querySelector('[data-testid="replay-play"]');
    this.liveBtn = root.querySelector('[data-testid="playhead-live"]');
    this.speedSel = root.querySelector('[data-testid="replay-speed"]');
    this.speedSel.replaceChildren(...kSpeeds.map(([v, l]) => new Option(l, String(v))));
    this.speedSel.value = '1';
    this.t0 = 0;
    this.t1 = 0;
    this.t = NaN;
    this.live = false;     // the run is flying
    this.follow = false;   // the playhead sits on the newest row
    this.playing = false;
    this.scrubber.addEventListener('input', () => {
      this.#stopPlaying();
      this.seek(Number(this.scrubber.value));
    });
    this.playBtn.addEventListener('click', () => this.togglePlay());
    this.liveBtn.addEventListener('click', () => this.goLive());
    this.close();
  }

  /** A run is shown: its time range so far, live or not, and where the playhead starts. */
  open(t0, t1, { live = false, at = 'start' } = {}) {
    this.t0 = t0;
    this.t1 = Math.max(t1, t0);
    this.live = live;
    this.follow = live;
    this.#stopPlaying();
    this.root.hidden = false;
    this.#range();
    this.#set(live || at === 'end' ? this.t1 : this.t0);
  }

  close() {
    this.#stopPlaying();
    this.live = this.follow = false;
    this.t = NaN;
    this.root.hidden = true;
    this.root.dataset.t = '';
    this.#buttons();
  }

  get isOpen() { return !this.root.hidden; }

  /** The trace grew to t1 (live). A following playhead moves with it. */
  extend(t1) {
    if (t1 <= this.t1) return;
    this.t1 = t1;
    this.#range();
    if (this.follow) this.#set(t1);
    else this.#label();
  }

  /** The run stopped flying: the playhead stays where it is and can play. */
  ended() {
    this.live = false;
    this.follow = false;
    this.#buttons();
    this.#label();
  }

  /** Puts the playhead at t (clamped to the trace); while live it stops following. */
  seek(t) {
    if (!this.isOpen || !Number.isFinite(t)) return;
    this.follow = this.live && t >= this.t1;
    this.#set(t);
  }

  step(dt) {
    this.#stopPlaying();
    this.seek((Number.isFinite(this.t) ? this.t : this.t0) + dt);
  }

  goLive() {
    if (!this.live) { this.seek(this.t1); return; }
    this.follow = true;
    this.#stopPlaying();
    this.#set(this.t1);
  }

  togglePlay() {
    if (this.playing) { this.#stopPlaying(); return; }
    if (this.live && this.follow) return;  // already at the newest row
    if (this.t >= this.t1 && !this.live) this.#set(this.t0);
    this.playing = true;
    this.follow = false;
    this.#buttons();
  }

  /** Advances playback by dt wall seconds. */
  tick(dt) {
    if (!this.playing) return;
    let t = this.t + dt * Number(this.speedSel.value);
    if (t >= this.t1) {
      t = this.t1;
      this.#stopPlaying();
      if (this.live) this.follow = true;
    }
    this.#set(t);
  }

  #range() {
    this.scrubber.min = String(this.t0);
    this.scrubber.max = String(Math.max(this.t1, this.t0 + 1e-6));
    this.scrubber.step = 'any';
  }

  #set(t) {
    this.t = Math.max(this.t0, Math.min(this.t1, t));
    this.scrubber.value = String(this.t);
    this.root.dataset.t = String(this.t);
    this.root.dataset.follow = this.follow ? 'yes' : 'no';
    this.#label();
    this.#buttons();
    this.onMove(this.t);
  }

  #label() {
    const mode = this.live ? (this.follow ? 'LIVE' : 'reviewing') : 'replay';
    this.label.textContent = `${fmt(this.t, 4)} / ${fmt(this.t1, 4)} s · ${mode}`;
    this.scrubber.setAttribute('aria-valuetext', `${fmt(this.t, 4)} seconds of ${fmt(this.t1, 4)}`);
  }

  #buttons() {
    this.playBtn.textContent = this.playing ? '❚❚ pause' : '▶ play';
    this.playBtn.setAttribute('aria-label', this.playing ? 'pause playback' : 'play back from the playhead');
    this.playBtn.disabled = this.live && this.follow;
    this.liveBtn.hidden = !this.live;
    this.liveBtn.disabled = this.follow;
    this.liveBtn.classList.toggle('on', this.live && this.follow);
    this.root.dataset.follow = this.follow ? 'yes' : 'no';
  }

  #stopPlaying() {
    this.playing = false;
    this.#buttons();
  }
}
