// The main area's panels: a 12-column grid whose panels (3D, plots, thrusts, commands, events,
// details, the controller's insides, and later ones) can be reordered (drag a panel's title bar, or its ◀ ▶ buttons in
// arrange mode) and resized (drag the corner grip, or − + in arrange mode). The arrangement is
// kept in this browser (localStorage) and can be reset. Each panel says in which views it shows
// (data-views="live replay"); the page switches views with show(view). Panels are DOM-moved, not
// CSS-ordered, so the keyboard order is the visual order. Every panel body is watched with a
// ResizeObserver and its owner told (plots and the 3D view size themselves to their panel).

const kKey = 'octosim.layout.v2';  // {live: arrangement, replay: arrangement, sweeps: arrangement}
const kCols = 12;
const kGap = 8;    // px (CSS gap)
// px per grid row: CSS --row, which grows with the screen's height (a 1080 p screen gets the
// arrangement of a 720 p one, taller), so it is read from the page.
const rowPx = (grid) => parseFloat(getComputedStyle(grid).gridAutoRows) || 40;

/**
 * Presentation mode's panels, by data-panel name, from this one list: `main` large on the left
 * with `foot` under it, and the panels of `side` stacked on the right, sharing its height. A
 * name with no panel in the page (or one with nothing to show) is skipped, so a new plot is
 * added to presentation by adding its data-panel name to `side`.
 */
export const kPresentation = { main: 'view', foot: 'thrusts', side: ['plot-position', 'plot-error', 'plot-attitude'] };
const kPresentRows = 12;   // the presentation grid's rows (12 divides among 1, 2, 3, 4 or 6 panels)
const kFootRows = 3;

/**
 * The arrangements a first visit gets, one per view, for a 1280 × 720 screen with the sidebar
 * open: the 3D view with the thrusts and the commands (live) or the events (replay) beside it,
 * then the plots two by two.
 */
export const kDefaultLayouts = {
  live: {
    order: ['view', 'thrusts', 'commands', 'plot-position', 'plot-error', 'plot-attitude', 'plot-yaw', 'plot-thrusts',
      'internals', 'events', 'details', 'plot-ghat', 'plot-Fhat', 'plot-estimation'],
    size: {
      view: [7, 7], thrusts: [5, 3], commands: [5, 9], 'plot-position': [7, 6], 'plot-error': [5, 6], 'plot-attitude': [6, 6],
      'plot-yaw': [6, 6], 'plot-thrusts': [6, 6], internals: [12, 14], events: [4, 6], details: [8, 8], 'plot-ghat': [6, 6],
      'plot-Fhat': [6, 6], 'plot-estimation': [12, 6],
    },
    collapsed: [],
  },
  replay: {
    order: ['view', 'thrusts', 'events', 'plot-position', 'plot-error', 'plot-attitude', 'plot-yaw', 'plot-thrusts',
      'internals', 'details', 'plot-ghat', 'plot-Fhat', 'plot-estimation', 'commands'],
    size: {
      view: [7, 7], thrusts: [5, 3], events: [5, 4], 'plot-position': [6, 6], 'plot-error': [6, 6], 'plot-attitude': [6, 6],
      'plot-yaw': [6, 6], 'plot-thrusts': [6, 6], internals: [12, 14], details: [12, 8], 'plot-ghat': [6, 6],
      'plot-Fhat': [6, 6], 'plot-estimation': [12, 6], commands: [5, 9],
    },
    collapsed: [],
  },
  // The Sweeps view: the builder beside the list, the progress and the box plots; then the
  // success rates and the scatter, the case table and the paired differences.
  sweeps: {
    order: ['sweep-builder', 'sweep-list', 'sweep-progress', 'sweep-boxplot', 'sweep-success', 'sweep-scatter',
      'sweep-cases', 'sweep-paired'],
    size: {
      'sweep-builder': [5, 17], 'sweep-list': [7, 5], 'sweep-progress': [7, 4], 'sweep-boxplot': [7, 8],
      'sweep-success': [5, 8], 'sweep-scatter': [7, 8], 'sweep-cases': [12, 10], 'sweep-paired': [12, 6],
    },
    collapsed: [],
  },
};

function clamp(v, lo, hi) { return Math.max(lo, Math.min(hi, v)); }

function loadSaved() {
  try {
    const s = JSON.parse(localStorage.getItem(kKey) ?? 'null');
    if (s && typeof s === 'object') return s;
  } catch { /* storage disabled or corrupt: defaults */ }
  return {};
}

export class PanelLayout {
  /**
   * @param {HTMLElement} grid  the element holding the panels (children .panel[data-panel])
   * @param {{resized: (id: string, body: HTMLElement) => void}} on
   */
  constructor(grid, on) {
    this.grid = grid;
    this.on = on;
    this.view = 'live';
    this.panels = new Map([...grid.querySelectorAll(':scope > .panel[data-panel]')].map((p) => [p.dataset.panel, p]));
    const saved = loadSaved();
    this.states = Object.fromEntries(Object.keys(kDefaultLayouts).map((v) => [v, this.#merge(saved[v], kDefaultLayouts[v])]));
    for (const [id, p] of this.panels) this.#decorate(id, p);
    this.observer = new ResizeObserver((entries) => {
      for (const e of entries) {
        const p = e.target.closest('.panel[data-panel]');
        if (p && !p.hidden) this.on.resized?.(p.dataset.panel, e.target);
      }
    });
    for (const p of this.panels.values()) this.observer.observe(p.querySelector('.pbody'));
    this.apply();
  }

  /** Shows the panels of a view (live, replay, …); a panel marked data-empty stays hidden. */
  show(view) {
    const changed = view !== this.view;
    this.view = view;
    if (changed && this.states[view]) this.apply();
    else this.#visibility();
  }

  /** The arrangement of the view shown (the live one for views without their own). */
  get state() { return this.states[this.view] ?? this.states.live; }

  /**
   * Presentation on or off: the panels of kPresentation get their places (data-present and the
   * CSS variables --pc, --pr that web/css/app.css reads); the others are hidden by the CSS.
   */
  present(on) {
    this.presenting = !!on;
    this.#placePresentation();
  }

  #placePresentation() {
    for (const p of this.panels.values()) {
      delete p.dataset.present;
      p.style.removeProperty('--pc');
      p.style.removeProperty('--pr');
    }
    if (!this.presenting) return;
    const use = (id) => { const p = this.panels.get(id); return p && !p.hidden ? p : null; };
    const put = (p, slot, col, rows) => { p.dataset.present = slot; p.style.setProperty('--pc', col); p.style.setProperty('--pr', rows); };
    const side = kPresentation.side.map(use).filter(Boolean);
    const foot = use(kPresentation.foot);
    const main = use(kPresentation.main);
    const mainRows = foot ? kPresentRows - kFootRows : kPresentRows;
    if (main) put(main, 'main', side.length ? '1' : '1 / -1', `1 / span ${mainRows}`);
    if (foot) put(foot, 'foot', side.length ? '1' : '1 / -1', `${mainRows + 1} / span ${kFootRows}`);
    const each = Math.floor(kPresentRows / Math.max(1, side.length));
    side.forEach((p, k) => put(p, 'side', main || foot ? '2' : '1 / -1',
      `${1 + k * each} / span ${k === side.length - 1 ? kPresentRows - k * each : each}`));
  }

  /** Marks a panel as having nothing to show (e.g. estimates of a controller without them). */
  setEmpty(id, empty) {
    const p = this.panels.get(id);
    if (!p) return;
    p.toggleAttribute('data-empty', !!empty);
    this.#visibility();
  }

  reset() {
    try { localStorage.removeItem(kKey); } catch { /* nothing kept */ }
    this.states = Object.fromEntries(Object.keys(kDefaultLayouts).map((v) => [v, this.#merge(null, kDefaultLayouts[v])]));
    this.apply();
  }

  apply() {
    for (const id of this.state.order) {
      const p = this.panels.get(id);
      if (p) this.grid.appendChild(p);
    }
    for (const [id, p] of this.panels) this.#size(id, p);
    this.#visibility();
  }

  save() {
    try { localStorage.setItem(kKey, JSON.stringify(this.states)); } catch { /* not kept */ }
  }

  /** Moves a panel by delta places among the panels of the current view. */
  move(id, delta) {
    const visible = this.state.order.filter((k) => !this.panels.get(k)?.hidden);
    const i = visible.indexOf(id);
    const j = clamp(i + delta, 0, visible.length - 1);
    if (i < 0 || i === j) return;
    this.#placeBefore(id, delta > 0 ? visible[j + 1] ?? null : visible[j]);
  }

  resize(id, dw, dh) {
    const [w, h] = this.state.size[id];
    this.state.size[id] = [clamp(w + dw, 2, kCols), clamp(h + dh, 2, 24)];
    this.#size(id, this.panels.get(id));
    this.save();
  }

  toggleCollapsed(id) {
    const c = new Set(this.state.collapsed);
    if (c.has(id)) c.delete(id); else c.add(id);
    this.state.collapsed = [...c];
    this.#size(id, this.panels.get(id));
    this.save();
  }

  // A saved arrangement from an older page may lack panels added since, or name ones gone.
  #merge(saved, d) {
    const ids = [...this.panels.keys()];
    const order = (saved?.order ?? d.order).filter((k) => this.panels.has(k));
    for (const k of [...d.order, ...ids]) if (!order.includes(k) && this.panels.has(k)) order.push(k);
    const size = {};
    for (const k of ids) {
      const s = saved?.size?.[k] ?? d.size[k] ?? [6, 6];
      size[k] = [clamp(Math.round(s[0]) || 6, 2, kCols), clamp(Math.round(s[1]) || 6, 2, 24)];
    }
    const collapsed = (saved?.collapsed ?? d.collapsed).filter((k) => this.panels.has(k));
    return { order, size, collapsed };
  }

  #visibility() {
    for (const p of this.panels.values()) {
      const views = (p.dataset.views ?? 'live replay').split(/\s+/);
      p.hidden = !views.includes(this.view) || p.hasAttribute('data-empty');
    }
    if (this.presenting) this.#placePresentation();
  }

  #size(id, p) {
    const [w, h] = this.state.size[id];
    const collapsed = this.state.collapsed.includes(id);
    p.style.gridColumn = `span ${w}`;
    p.style.gridRow = `span ${collapsed ? 1 : h}`;
    p.style.setProperty('--rows', String(collapsed ? 1 : h));  // the height of a phone's one column
    p.classList.toggle('collapsed', collapsed);
    p.querySelector('.ptools [data-act="collapse"]')?.setAttribute('aria-expanded', String(!collapsed));
  }

  #placeBefore(id, beforeId) {
    const order = this.state.order.filter((k) => k !== id);
    const k = beforeId ? order.indexOf(beforeId) : -1;
    order.splice(k < 0 ? order.length : k, 0, id);
    this.state.order = order;
    this.apply();
    this.save();
  }

  // Title-bar drag to reorder, corner grip to resize, and (arrange mode) buttons for the keyboard.
  #decorate(id, p) {
    const head = p.querySelector('.phead');
    const title = head.querySelector('h2')?.textContent ?? id;
    const tools = document.createElement('span');
    tools.className = 'ptools';
    const btn = (act, text, label, fn) => {
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.act = act;
      b.textContent = text;
      b.title = label;
      b.setAttribute('aria-label', `${label}: ${title}`);
      b.addEventListener('click', (ev) => { ev.stopPropagation(); fn(); b.focus(); });
      return b;
    };
    tools.append(
      btn('earlier', '◀', 'move earlier', () => this.move(id, -1)),
      btn('later', '▶', 'move later', () => this.move(id, +1)),
      btn('narrower', '−', 'narrower', () => this.resize(id, -1, 0)),
      btn('wider', '+', 'wider', () => this.resize(id, +1, 0)),
      btn('shorter', '⌃', 'shorter', () => this.resize(id, 0, -1)),
      btn('taller', '⌄', 'taller', () => this.resize(id, 0, +1)),
      btn('collapse', '▁', 'collapse or expand', () => this.toggleCollapsed(id)));
    head.appendChild(tools);

    head.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0 || ev.target.closest('button, select, input, a, label')) return;
      ev.preventDefault();
      head.setPointerCapture(ev.pointerId);
      p.classList.add('dragging');
      const moveTo = (e) => {
        const under = document.elementFromPoint(e.clientX, e.clientY)?.closest('.panel[data-panel]');
        if (!under || under === p || under.parentElement !== this.grid) return;
        const r = under.getBoundingClientRect();
        const after = e.clientX > r.left + r.width / 2;
        const target = after ? under.nextElementSibling : under;
        if (target !== p && target !== p.nextElementSibling) this.grid.insertBefore(p, target);
        else if (!after && under.previousElementSibling !== p) this.grid.insertBefore(p, under);
      };
      const up = () => {
        head.removeEventListener('pointermove', moveTo);
        p.classList.remove('dragging');
        this.state.order = [...this.grid.querySelectorAll(':scope > .panel[data-panel]')].map((x) => x.dataset.panel);
        this.save();
      };
      head.addEventListener('pointermove', moveTo);
      head.addEventListener('pointerup', up, { once: true });
      head.addEventListener('pointercancel', up, { once: true });
    });

    const grip = document.createElement('span');
    grip.className = 'pgrip';
    grip.title = 'drag to resize';
    grip.setAttribute('aria-hidden', 'true');
    p.appendChild(grip);
    grip.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0) return;
      ev.preventDefault();
      grip.setPointerCapture(ev.pointerId);
      const r0 = p.getBoundingClientRect();
      const colW = (this.grid.clientWidth - (kCols - 1) * kGap) / kCols;
      const x0 = ev.clientX, y0 = ev.clientY;
      const move = (e) => {
        const w = clamp(Math.round((r0.width + e.clientX - x0 + kGap) / (colW + kGap)), 2, kCols);
        const h = clamp(Math.round((r0.height + e.clientY - y0 + kGap) / (rowPx(this.grid) + kGap)), 2, 24);
        const [ow, oh] = this.state.size[id];
        if (w !== ow || h !== oh) {
          this.state.size[id] = [w, h];
          this.#size(id, p);
        }
      };
      grip.addEventListener('pointermove', move);
      grip.addEventListener('pointerup', () => { grip.removeEventListener('pointermove', move); this.save(); }, { once: true });
    });
  }
}
