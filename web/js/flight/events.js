// The events of the run shown (faults, variations, gusts, mass changes, setpoints, pause/resume,
// pace): a list in time order with a chip per kind that filters both the list and the marks on
// the plots (pace changes are off by default: they would mark every plot), and a click on an
// event puts the playhead just after it, where its effect shows (a fault's rotor already without
// thrust and crossed out). Angles in the server's text read in degrees.
import { degreesInText } from '../core/format.js';
import { kEventColors } from '../core/palette.js';

/**
 * Where the playhead goes to show an event: the first recorded row after its time (the row at
 * or before it is the state the event changed, e.g. a failed rotor's thrust still 1.9 N), or the
 * event's own time when no row follows yet.
 */
export function justAfter(trace, t) {
  if (!trace || !trace.length) return t;
  const ts = trace.data[0];
  let i = trace.indexAtTime(t);
  while (i < trace.length && !(ts[i] > t + 1e-9)) i++;
  return i < trace.length ? ts[i] : t;
}

const kOffByDefault = ['pace'];

export class EventList {
  /**
   * @param {HTMLElement} root  the panel body (gets data-testid="events")
   * @param {{jump: (t: number) => void, filter: (hiddenKinds: string[]) => void,
   *          trace?: () => import('../core/telemetry.js').Trace|null}} on  jump gets the time to show
   */
  constructor(root, on) {
    this.root = root;
    this.on = on;
    this.events = [];
    this.hidden = new Set(kOffByDefault);
    this.chips = document.createElement('div');
    this.chips.className = 'ev-chips';
    this.chips.setAttribute('role', 'group');
    this.chips.setAttribute('aria-label', 'event kinds shown');
    this.list = document.createElement('ol');
    this.list.className = 'ev-list';
    this.empty = document.createElement('p');
    this.empty.className = 'hint';
    this.empty.textContent = 'no events yet';
    root.replaceChildren(this.chips, this.list, this.empty);
    root.dataset.count = '0';
  }

  set(events) {
    this.events = (events ?? []).filter((e) => Number.isFinite(e.t)).sort((a, b) => a.t - b.t);
    this.#render();
  }

  add(ev) {
    if (!Number.isFinite(ev.t)) return;
    this.events.push(ev);
    this.#render();
  }

  clear() { this.set([]); }

  /** Whether the run is over: a finished run has "no events", a live one "no events yet". */
  setOver(over) { this.empty.textContent = over ? 'no events' : 'no events yet'; }

  #render() {
    const kinds = [...new Set(this.events.map((e) => e.kind))];
    this.chips.replaceChildren(...kinds.map((k) => {
      const n = this.events.filter((e) => e.kind === k).length;
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'ev-chip';
      b.dataset.kind = k;
      b.setAttribute('aria-pressed', String(!this.hidden.has(k)));
      b.style.setProperty('--c', kEventColors[k] ?? '#4a5568');
      b.textContent = `${k} ${n}`;
      b.title = `${this.hidden.has(k) ? 'show' : 'hide'} ${k} events in the list and on the plots`;
      b.addEventListener('click', () => {
        if (this.hidden.has(k)) this.hidden.delete(k); else this.hidden.add(k);
        this.on.filter?.([...this.hidden]);
        this.#render();
        this.chips.querySelector(`[data-kind="${k}"]`)?.focus();
      });
      return b;
    }));
    const shown = this.events.filter((e) => !this.hidden.has(e.kind));
    this.list.replaceChildren(...shown.map((e) => {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'ev';
      b.dataset.kind = e.kind;
      b.dataset.t = String(e.t);
      b.style.setProperty('--c', kEventColors[e.kind] ?? '#4a5568');
      const t = document.createElement('span');
      t.className = 'ev-t mono';
      t.textContent = `${e.t.toFixed(2)} s`;
      const k = document.createElement('b');
      k.textContent = e.kind;
      const d = document.createElement('span');
      d.className = 'ev-d';
      d.textContent = degreesInText(e.detail);
      b.append(t, ' ', k, ' ', d);
      // The accessible name is the visible text (WCAG 2.5.3: a voice user says what they see);
      // what a click does is the title.
      b.title = 'show the moment just after it';
      b.addEventListener('click', () => this.on.jump?.(justAfter(this.on.trace?.(), e.t)));
      li.appendChild(b);
      return li;
    }));
    this.empty.hidden = this.events.length > 0;
    this.root.dataset.count = String(shown.length);
  }
}
