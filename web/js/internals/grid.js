// The 7 × 7 rule grid of the controller panel (data-testid rule-grid): rule (i, j) fires with the
// interval [f̲, f̄] (i: the set of the first input, rows; j: that of the second, columns), drawn as
// a heat map of the lower firing, the upper one or the interval's width (a toggle), scaled to the
// largest value shown. Its 49 cells carry the server's data-lower / data-upper; hovering or
// focusing one (arrow keys move within the grid) shows its consequents θ_F, θ_g.
import { heat, inkOn, short } from './math.js';
import { kSetNames } from './sets.js';

const kModes = [['upper', 'upper f̄'], ['lower', 'lower f̲'], ['width', 'width f̄ − f̲']];
const str = (v) => (v === null || v === undefined ? '' : String(v));

export class RuleGrid {
  constructor(parent) {
    this.mode = 'upper';
    this.snap = null;
    this.root = document.createElement('div');
    this.root.className = 'in-grid-wrap';
    const tools = document.createElement('div');
    tools.className = 'in-toggle';
    tools.setAttribute('role', 'group');
    tools.setAttribute('aria-label', 'heat map of');
    this.modeBtns = kModes.map(([m, label]) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.mode = m;
      b.textContent = label;
      b.setAttribute('data-testid', `rule-grid-${m}`);
      b.setAttribute('aria-pressed', String(m === this.mode));
      b.addEventListener('click', () => this.setMode(m));
      tools.append(b);
      return b;
    });
    this.scale = document.createElement('span');
    this.scale.className = 'in-scale mono';
    tools.append(this.scale);
    this.grid = document.createElement('div');
    this.grid.className = 'rule-grid';
    this.grid.setAttribute('data-testid', 'rule-grid');
    this.grid.setAttribute('role', 'grid');
    this.grid.setAttribute('aria-label', 'firing strength of the 49 rules; arrow keys move between rules');
    const corner = document.createElement('div');
    corner.className = 'rg-corner';
    corner.setAttribute('aria-hidden', 'true');
    this.colHead = [];
    const headRow = document.createElement('div');
    headRow.setAttribute('role', 'row');
    headRow.className = 'rg-row';
    headRow.append(corner);
    for (let j = 0; j < 7; j++) {
      const h = document.createElement('div');
      h.className = 'rg-head';
      h.setAttribute('role', 'columnheader');
      h.textContent = kSetNames[j];
      headRow.append(h);
      this.colHead.push(h);
    }
    this.grid.append(headRow);
    this.cells = [];
    this.rowHead = [];
    for (let i = 0; i < 7; i++) {
      const row = document.createElement('div');
      row.setAttribute('role', 'row');
      row.className = 'rg-row';
      const h = document.createElement('div');
      h.className = 'rg-head';
      h.setAttribute('role', 'rowheader');
      h.textContent = kSetNames[i];
      row.append(h);
      this.rowHead.push(h);
      for (let j = 0; j < 7; j++) {
        const c = document.createElement('div');
        c.className = 'rg-cell';
        c.setAttribute('role', 'gridcell');
        c.tabIndex = i === 0 && j === 0 ? 0 : -1;
        c.dataset.rule = String(7 * i + j);
        c.dataset.lower = '';
        c.dataset.upper = '';
        c.addEventListener('pointerenter', () => this.#describe(7 * i + j));
        c.addEventListener('focus', () => this.#describe(7 * i + j));
        row.append(c);
        this.cells.push(c);
      }
      this.grid.append(row);
    }
    this.grid.addEventListener('keydown', (ev) => this.#key(ev));
    this.last = { lower: [], upper: [], bg: [], text: [] };
    this.detail = document.createElement('p');
    this.detail.className = 'in-detail mono';
    this.detail.setAttribute('data-testid', 'rule-detail');
    this.detail.textContent = 'hover or focus a rule for its firing and consequents';
    this.root.append(tools, this.grid, this.detail);
    parent.append(this.root);
    this.focused = -1;
  }

  setMode(m) {
    this.mode = m;
    for (const b of this.modeBtns) b.setAttribute('aria-pressed', String(b.dataset.mode === m));
    this.grid.dataset.mode = m;
    if (this.snap) this.set(this.snap, this.names);
  }

  /** Shows a snapshot's firing intervals; names: the two inputs' names (row, column). */
  set(snap, names) {
    this.snap = snap;
    this.names = names;
    const lo = snap.firing?.lower ?? [], up = snap.firing?.upper ?? [];
    const v = (k) => (this.mode === 'lower' ? lo[k] : this.mode === 'upper' ? up[k] : up[k] - lo[k]);
    let max = 0;
    for (let k = 0; k < 49; k++) { const x = v(k); if (Number.isFinite(x) && x > max) max = x; }
    this.grid.dataset.t = str(snap.t);
    this.grid.dataset.max = str(max);
    this.scale.textContent = `max ${short(max, 3)}`;
    // Only what changed is written (the DOM is never read back: 10 updates a second).
    const last = this.last;
    for (let k = 0; k < 49; k++) {
      const c = this.cells[k];
      const l = str(lo[k]), u = str(up[k]);
      if (last.lower[k] !== l) { c.setAttribute('data-lower', l); last.lower[k] = l; }
      if (last.upper[k] !== u) { c.setAttribute('data-upper', u); last.upper[k] = u; }
      const x = v(k);
      const f = max > 0 ? x / max : 0;
      const bg = heat(f);
      if (last.bg[k] !== bg) { c.style.backgroundColor = bg; c.style.color = inkOn(f); last.bg[k] = bg; }
      const text = f >= 0.05 ? (x >= 0.995 ? x.toFixed(1) : x.toFixed(2).replace(/^0/, '')) : '';
      if (last.text[k] !== text) { c.textContent = text; last.text[k] = text; }
    }
    this.grid.setAttribute('aria-label', `firing strength (${this.mode}) of the 49 rules: rows ${names?.[0] ?? 'input 1'}, ` +
      `columns ${names?.[1] ?? 'input 2'}; arrow keys move between rules`);
    if (this.focused >= 0) this.#describe(this.focused, false);
  }

  #describe(k, announce = true) {
    this.focused = k;
    const s = this.snap;
    const c = this.cells[k];
    const i = Math.floor(k / 7), j = k % 7;
    if (!s) return;
    const n0 = this.names?.[0] ?? 'input 1', n1 = this.names?.[1] ?? 'input 2';
    const text = `rule (${i}, ${j}): if ${n0} is ${kSetNames[i]} and ${n1} is ${kSetNames[j]} · ` +
      `f ∈ [${short(s.firing?.lower?.[k])}, ${short(s.firing?.upper?.[k])}] · ` +
      `θ_F = [${short(s.theta_F?.left?.[k])}, ${short(s.theta_F?.right?.[k])}] · ` +
      `θ_g = [${short(s.theta_g?.left?.[k])}, ${short(s.theta_g?.right?.[k])}]`;
    c.title = text;
    if (announce) c.setAttribute('aria-label', text);
    this.detail.textContent = text;
    this.detail.dataset.rule = String(k);
  }

  #key(ev) {
    const k = this.cells.indexOf(document.activeElement);
    if (k < 0) return;
    let i = Math.floor(k / 7), j = k % 7;
    switch (ev.key) {
      case 'ArrowUp': i = Math.max(0, i - 1); break;
      case 'ArrowDown': i = Math.min(6, i + 1); break;
      case 'ArrowLeft': j = Math.max(0, j - 1); break;
      case 'ArrowRight': j = Math.min(6, j + 1); break;
      case 'Home': j = 0; break;
      case 'End': j = 6; break;
      default: return;
    }
    ev.preventDefault();
    ev.stopPropagation();
    const next = this.cells[7 * i + j];
    for (const c of this.cells) c.tabIndex = -1;
    next.tabIndex = 0;
    next.focus();
  }
}
