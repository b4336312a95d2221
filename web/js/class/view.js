// The Class view: every live run of the server as a tile (GET /api/class, polled once a second
// while the view is shown), in a grid that fits the screen (30 tiles on a 1280 × 720
// projector), and the broadcast bar. A tile opens its run full size in the Live view.
import { request } from '../core/api.js';
import { el } from '../core/format.js';
import { BroadcastBar } from './broadcast.js';
import { ClassTile } from './tile.js';

const kPollMs = 1000;
const kAspect = 1.35;   // a tile's width over its height, ideally
const kMinWidth = 170;  // px: below this the type would be unreadable from the back of a room
const kMaxWidth = 420;  // px: a few runs do not each fill half a screen

/** The columns that give n tiles of aspect kAspect the largest size in a w × h box. */
export function gridColumns(n, w, h) {
  let best = 1, bestSize = -1;
  for (let cols = 1; cols <= Math.max(1, n); cols++) {
    const rows = Math.ceil(n / cols);
    const tw = Math.min(w / cols, (h / rows) * kAspect);
    if (w / cols < kMinWidth && cols > 1) break;
    if (tw > bestSize + 0.5) { best = cols; bestSize = tw; }
  }
  return Math.max(best, Math.ceil(w / kMaxWidth));
}

export class ClassView {
  constructor(root, { open, report }) {
    this.root = root;
    this.open = open;
    this.report = report;
    this.tiles = new Map();  // run id -> ClassTile
    this.timer = 0;
    this.visible = false;
    this.failing = false;
    const bar = el('div', { class: 'class-bar', 'data-testid': 'class-broadcast' });
    this.broadcast = new BroadcastBar(bar, report);
    this.count = el('span', { class: 'class-count', 'data-testid': 'class-count' });
    this.grid = el('div', { class: 'class-grid', 'data-testid': 'class-grid' });
    this.empty = el('p', { class: 'empty-view' }, 'No run is flying. Runs that are queued or running show here, one tile each.');
    root.replaceChildren(el('div', { class: 'class-top' }, el('h2', {}, 'Class: every live run'), this.count, bar),
      this.grid, this.empty);
    window.addEventListener('resize', () => { if (this.visible) this.#fit(); });
  }

  setVisible(on) {
    this.visible = on;
    this.root.hidden = !on;
    clearTimeout(this.timer);
    if (on) { this.broadcast.allow(); this.poll(); }
  }

  async poll() {
    clearTimeout(this.timer);
    try {
      const body = await request('GET', '/api/class?points=80');
      if (this.failing) { this.failing = false; this.report('server reachable again'); }
      if (this.visible) this.#render(body.runs ?? []);
    } catch (e) {
      if (!this.failing) this.report(`class view: ${e.message}; retrying`, 'bad');
      this.failing = true;
    }
    if (this.visible) this.timer = setTimeout(() => this.poll(), kPollMs);
  }

  #render(runs) {
    const seen = new Set();
    let prev = null;
    for (const run of runs) {
      seen.add(run.id);
      let t = this.tiles.get(run.id);
      if (!t) {
        t = new ClassTile(run, (r) => this.open(r));
        this.tiles.set(run.id, t);
      }
      // Oldest first, as the server lists them: a tile keeps its place while its run flies.
      const want = prev ? prev.nextSibling : this.grid.firstChild;
      if (want !== t.root) this.grid.insertBefore(t.root, want);
      prev = t.root;
    }
    for (const [id, t] of this.tiles) {
      if (!seen.has(id)) { t.root.remove(); this.tiles.delete(id); }
    }
    this.empty.hidden = runs.length > 0;
    const flying = runs.filter((r) => r.status === 'running').length;
    this.count.textContent = `${runs.length} live · ${flying} flying`;
    this.root.dataset.count = String(runs.length);
    this.#fit();
    for (const run of runs) this.tiles.get(run.id).update(run);
  }

  /** Sizes the grid so every tile fits the space left below the bar, as large as it can be. */
  #fit() {
    const n = this.tiles.size;
    if (!n) return;
    const top = this.grid.getBoundingClientRect().top;
    const w = this.grid.clientWidth;
    const h = Math.max(240, window.innerHeight - top - 8);
    const cols = gridColumns(n, w, h);
    const rows = Math.ceil(n / cols);
    const gap = 6;
    const th = Math.max(110, Math.min((h - gap * (rows - 1)) / rows, (w / cols) / kAspect));
    this.grid.style.gridTemplateColumns = `repeat(${cols}, minmax(0, 1fr))`;
    this.grid.style.gridAutoRows = `${Math.floor(th)}px`;
    this.grid.dataset.cols = String(cols);
    // Larger tiles, larger type: what a projector shows of 4 runs is read from further away.
    this.grid.style.setProperty('--ts', String(Math.min(1.6, Math.max(1, th / 125)).toFixed(2)));
  }
}
