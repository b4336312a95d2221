// The consequents θ as they adapt: two 7 × 7 images (θ_L and θ_R, in the rule grid's layout) of
// θ_F or θ_g (a toggle). θ_F is drawn on a diverging scale around 0, θ_g on a sequential one over
// its current range. Outlined cells are the rules whose upper firing enters the type reduction at
// this step (y_l: those below the switch point k_l in the ascending order of θ_L; y_r: those from
// k_r on in the order of θ_R): the Karnik–Mendel switch points made visible.
import { diverging, heat, inkOn, short } from './math.js';

const str = (v) => (v === null || v === undefined ? '' : String(v));

function ranks(theta) {
  const order = [...theta.keys()].sort((a, b) => theta[a] - theta[b] || a - b);
  const r = new Array(theta.length);
  order.forEach((rule, k) => { r[rule] = k; });
  return r;
}

export class ThetaImages {
  constructor(parent) {
    this.which = 'F';
    this.snap = null;
    this.root = document.createElement('div');
    this.root.className = 'in-theta';
    this.root.setAttribute('data-testid', 'theta-image');
    const tools = document.createElement('div');
    tools.className = 'in-toggle';
    tools.setAttribute('role', 'group');
    tools.setAttribute('aria-label', 'consequents shown');
    this.btns = [['F', 'θ_F (of F̂)'], ['g', 'θ_g (of ĝ)']].map(([w, label]) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.which = w;
      b.setAttribute('data-testid', `theta-${w}`);
      b.textContent = label;
      b.setAttribute('aria-pressed', String(w === this.which));
      b.addEventListener('click', () => this.setWhich(w));
      tools.append(b);
      return b;
    });
    this.scale = document.createElement('span');
    this.scale.className = 'in-scale mono';
    tools.append(this.scale);
    const pair = document.createElement('div');
    pair.className = 'in-theta-pair';
    this.sides = ['left', 'right'].map((side) => {
      const fig = document.createElement('figure');
      fig.className = 'in-theta-img';
      const cap = document.createElement('figcaption');
      const img = document.createElement('div');
      img.className = 'th-grid';
      img.setAttribute('role', 'img');
      img.dataset.side = side;
      const cells = [];
      // A cell's title is written when it is hovered (not 98 titles ten times a second).
      img.addEventListener('pointerover', (ev) => {
        const c = ev.target.closest?.('.th-cell');
        if (c) c.title = this.#title(side, Number(c.dataset.rule));
      });
      for (let k = 0; k < 49; k++) {
        const c = document.createElement('div');
        c.className = 'th-cell';
        c.dataset.rule = String(k);
        img.append(c);
        cells.push(c);
      }
      fig.append(cap, img);
      pair.append(fig);
      return { side, cap, img, cells, last: { bg: [], ink: [], sw: [], value: [] } };
    });
    this.root.append(tools, pair);
    parent.append(this.root);
  }

  #title(side, i) {
    const s = this.sides.find((x) => x.side === side);
    const th = this.which === 'F' ? this.snap?.theta_F : this.snap?.theta_g;
    if (!th || !s) return '';
    const sym = `${this.which === 'F' ? 'θ_F' : 'θ_g'}${side === 'left' ? 'L' : 'R'}`;
    return `rule (${Math.floor(i / 7)}, ${i % 7}): ${sym} = ${short(th[side][i], 6)}` +
      (s.uses?.(i) ? ` (its upper firing enters y_${side === 'left' ? 'l' : 'r'})` : '');
  }

  setWhich(w) {
    this.which = w;
    for (const b of this.btns) b.setAttribute('aria-pressed', String(b.dataset.which === w));
    this.root.dataset.which = w;
    if (this.snap) this.set(this.snap);
  }

  set(snap) {
    this.snap = snap;
    const th = this.which === 'F' ? snap.theta_F : snap.theta_g;
    const tr = this.which === 'F' ? snap.type_reduced?.F : snap.type_reduced?.g;
    const L = th?.left ?? [], R = th?.right ?? [];
    this.root.dataset.t = str(snap.t);
    if (L.length !== 49 || R.length !== 49) return;
    const all = [...L, ...R].filter(Number.isFinite);
    const lo = Math.min(...all), hi = Math.max(...all);
    const absMax = Math.max(Math.abs(lo), Math.abs(hi)) || 1;
    const colour = this.which === 'F'
      ? (v) => { const f = v / absMax; return [diverging(f), Math.abs(f) > 0.6 ? '#fff' : '#1a202c']; }
      : (v) => { const f = hi > lo ? (v - lo) / (hi - lo) : 0.5; return [heat(f), inkOn(f)]; };
    this.scale.textContent = this.which === 'F' ? `±${short(absMax, 3)} (blue < 0 < red)` : `${short(lo, 3)} … ${short(hi, 3)}`;
    const sym = this.which === 'F' ? 'θ_F' : 'θ_g';
    for (const s of this.sides) {
      const theta = s.side === 'left' ? L : R;
      const k = s.side === 'left' ? tr?.kl : tr?.kr;
      const r = ranks(theta);
      s.cap.textContent = `${sym}${s.side === 'left' ? 'L' : 'R'} · k${s.side === 'left' ? 'l' : 'r'} = ${k ?? '–'}`;
      const last = s.last;
      for (let i = 0; i < 49; i++) {
        const c = s.cells[i];
        const [bg, ink] = colour(theta[i]);
        if (last.bg[i] !== bg) { c.style.backgroundColor = bg; last.bg[i] = bg; }
        if (last.ink[i] !== ink) { c.style.color = ink; last.ink[i] = ink; }
        const usesUpper = Number.isInteger(k) && (s.side === 'left' ? r[i] < k : r[i] >= k);
        if (last.sw[i] !== usesUpper) { c.classList.toggle('sw-upper', usesUpper); last.sw[i] = usesUpper; }
        const v = str(theta[i]);
        if (last.value[i] !== v) { c.setAttribute('data-value', v); last.value[i] = v; }
      }
      s.uses = (i) => Number.isInteger(k) && (s.side === 'left' ? r[i] < k : r[i] >= k);
      s.img.setAttribute('aria-label', `${sym}${s.side === 'left' ? 'L' : 'R'} of the 49 rules, from ${short(Math.min(...theta), 4)} ` +
        `to ${short(Math.max(...theta), 4)}; switch point ${k ?? 'unknown'}`);
    }
  }
}
