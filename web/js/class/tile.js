// One live run as a tile of the class view: its owner, scenario and controller, status, the
// x-y trace of its last seconds on a 2D canvas (the reference dashed, the drone's path solid,
// where it is now as a dot) and its tracking error now. No WebGL: a browser keeps only about
// 16 WebGL contexts, and a class has more runs than that.
import { el, fmtUnit, shortId } from '../core/format.js';
import { session } from '../core/session.js';

/**
 * The tile's words for a run: who flies it (its owner, else its name, else its id). On a class
 * server a run without an owner is the teacher's (the token's runs have none).
 */
export function tileOwner(run) {
  return run.owner?.name ?? (!run.owner && session.mode !== 'open' ? 'teacher' : '');
}

/** A distance read from the back of a room: millimetres below a metre, no powers of ten. */
export function errorText(m) {
  if (!Number.isFinite(m)) return '–';
  if (m < 5e-6) return '< 0.01 mm';
  if (m < 1) return `${(m * 1000).toFixed(m < 0.01 ? 2 : 1)} mm`;
  return `${m.toFixed(m < 10 ? 2 : 1)} m`;
}

function statusText(run) {
  if (run.status === 'running' && run.paused) return 'paused';
  if (run.status === 'running') return `running ${Math.round(100 * (run.progress ?? 0))}%`;
  return run.status;
}

export class ClassTile {
  constructor(run, open) {
    this.id = run.id;
    this.owner = el('span', { class: 'ct-owner' });
    this.status = el('span', { class: 'ct-status st' });
    this.what = el('span', { class: 'ct-what' });
    this.error = el('span', { class: 'ct-error mono', 'data-testid': 'class-tile-error' });
    this.time = el('span', { class: 'ct-time mono' });
    this.canvas = el('canvas', { class: 'ct-trace', 'aria-hidden': 'true' });
    this.root = el('button', { type: 'button', class: 'class-tile', 'data-testid': 'class-tile', 'data-run': run.id },
      el('span', { class: 'ct-head' }, this.owner, this.status),
      el('span', { class: 'ct-body' },
        el('span', { class: 'ct-plot' }, this.canvas),
        el('span', { class: 'ct-side' }, el('span', { class: 'ct-elabel' }, 'tracking error'), this.error, this.what, this.time)));
    this.root.addEventListener('click', () => open(this.run));
    this.update(run);
  }

  update(run) {
    this.run = run;
    const owner = tileOwner(run);
    this.root.dataset.owner = owner;
    this.root.dataset.status = run.status;
    this.owner.textContent = owner || run.name || shortId(run.id);
    this.owner.classList.toggle('anon', !owner);
    this.status.textContent = statusText(run);
    this.status.className = `ct-status st st-${run.paused ? 'paused' : run.status}`;
    this.what.textContent = `${run.scenario || 'custom'} · t ${Number(run.t ?? 0).toFixed(0)} s`;
    this.what.title = `${run.scenario || 'custom'} · ${run.controller}`;
    const e = run.tracking_error_m;
    this.error.textContent = typeof e === 'number' ? errorText(e) : '–';
    this.error.dataset.value = typeof e === 'number' ? String(e) : '';
    const ax = run.tracking_error_axes_m;
    this.error.title = ax ? `position − reference: x ${fmtUnit(ax.x, 'm')}, y ${fmtUnit(ax.y, 'm')}, z ${fmtUnit(ax.z, 'm')}` : 'no row yet';
    this.time.textContent = run.controller;
    this.time.title = run.controller;
    // The tile's name is its visible text (a label that differs from it confuses speech input);
    // the rest is its title.
    this.root.title = `${owner || 'run'} ${shortId(run.id)}: ${this.what.title}, ${statusText(run)}, ` +
      `tracking error ${typeof e === 'number' ? fmtUnit(e, 'm') : 'not yet known'}; open it full size`;
    this.draw();
  }

  /** Draws the trace to fit the canvas's box, square metres (x right, y up). */
  draw() {
    const c = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr)), h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    const g = c.getContext('2d');
    g.clearRect(0, 0, w, h);
    const tr = this.run?.trace;
    const n = tr?.x?.length ?? 0;
    if (!n) return;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const [xs, ys] of [[tr.x, tr.y], [tr.x_ref, tr.y_ref]]) {
      for (let i = 0; i < n; i++) {
        x0 = Math.min(x0, xs[i]); x1 = Math.max(x1, xs[i]);
        y0 = Math.min(y0, ys[i]); y1 = Math.max(y1, ys[i]);
      }
    }
    // At least half a metre across, so a hover's millimetres do not fill the tile.
    const span = Math.max(x1 - x0, y1 - y0, 0.2) * 1.15;
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const pad = 6 * dpr;
    const s = Math.min(w - 2 * pad, h - 2 * pad) / span;
    const px = (v) => w / 2 + (v - cx) * s;
    const py = (v) => h / 2 - (v - cy) * s;
    const line = (xs, ys, color, width, dash) => {
      g.beginPath();
      g.setLineDash(dash.map((d) => d * dpr));
      g.strokeStyle = color;
      g.lineWidth = width * dpr;
      for (let i = 0; i < n; i++) (i ? g.lineTo : g.moveTo).call(g, px(xs[i]), py(ys[i]));
      g.stroke();
    };
    line(tr.x_ref, tr.y_ref, '#a0aec0', 1.5, [4, 3]);
    line(tr.x, tr.y, '#2b6cb0', 2, []);
    g.setLineDash([]);
    g.fillStyle = '#c53030';
    g.beginPath();
    g.arc(px(tr.x[n - 1]), py(tr.y[n - 1]), 3.5 * dpr, 0, 2 * Math.PI);
    g.fill();
  }
}
