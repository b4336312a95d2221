// Replay controls of a finished run: a time scrubber, play/pause and a play speed. The page loads
// the stored telemetry (GET /api/runs/{id}/telemetry?format=json) and shows the row at the
// scrubber's time in the 3D view, the plots and the thrust bars.
import { fmt } from './format.js';

const kSpeeds = [[0.25, '0.25×'], [0.5, '0.5×'], [1, '1×'], [2, '2×'], [4, '4×'], [10, '10×'], [30, '30×']];

export class ReplayControls {
  /** @param {HTMLElement} root  @param {(t: number) => void} onSeek */
  constructor(root, onSeek) {
    this.root = root;
    this.onSeek = onSeek;
    this.scrubber = root.querySelector('#scrubber');
    this.label = root.querySelector('#replay-time');
    this.playBtn = root.querySelector('#replay-play');
    this.speedSel = root.querySelector('#replay-speed');
    this.speedSel.replaceChildren(...kSpeeds.map(([v, l]) => new Option(l, String(v))));
    this.speedSel.value = '4';
    this.t0 = 0;
    this.t1 = 1;
    this.t = 0;
    this.playing = false;
    this.scrubber.addEventListener('input', () => {
      this.#pause();
      this.#seek(Number(this.scrubber.value));
    });
    this.playBtn.addEventListener('click', () => (this.playing ? this.#pause() : this.#play()));
  }

  /** Shows the bar for a time range [t0, t1], positioned at t. */
  open(t0, t1, t) {
    this.t0 = t0;
    this.t1 = Math.max(t1, t0 + 1e-6);
    this.scrubber.min = String(t0);
    this.scrubber.max = String(this.t1);
    this.scrubber.step = 'any';
    this.root.hidden = false;
    this.#pause();
    this.#seek(t);
  }

  close() {
    this.#pause();
    this.root.hidden = true;
  }

  get isOpen() { return !this.root.hidden; }

  /** Advances playback by dt wall seconds. */
  tick(dt) {
    if (!this.playing) return;
    let t = this.t + dt * Number(this.speedSel.value);
    if (t >= this.t1) { t = this.t1; this.#pause(); }
    this.#seek(t);
  }

  #seek(t) {
    this.t = Math.max(this.t0, Math.min(this.t1, t));
    this.scrubber.value = String(this.t);
    this.label.textContent = `${fmt(this.t, 4)} / ${fmt(this.t1, 4)} s`;
    this.onSeek(this.t);
  }

  #play() {
    if (this.t >= this.t1) this.#seek(this.t0);
    this.playing = true;
    this.playBtn.textContent = 'pause';
  }

  #pause() {
    this.playing = false;
    this.playBtn.textContent = 'play';
  }
}
