// Presentation mode's command strip: one row of the frequent live commands (pause/resume, pace,
// gust, fail rotor N, mass ×, step the setpoint) in projector type, over the live commands panel
// (live/commands.js), which sends them, checks them and says what became of them; the strip
// mirrors its state (enabled, paused, pace, the last result) after every change.
import { el } from '../core/format.js';
import { fillPaceSelect } from '../core/pace.js';

const kMassScales = [0.5, 0.8, 1.2, 1.5, 2];

export class CommandStrip {
  /** root: an empty element; commands: the page's Commands panel. */
  constructor(root, commands) {
    this.root = root;
    this.commands = commands;
    const button = (testid, text, title, fn) =>
      el('button', { type: 'button', class: 'cs-act', 'data-testid': testid, title, onclick: fn }, text);
    this.pause = button('strip-pause', 'pause', 'pause or resume the run (space)', () => commands.togglePause());
    this.pace = el('select', { id: 'cs-pace', class: 'cs-act', 'data-testid': 'strip-pace' });
    fillPaceSelect(this.pace, 1);
    this.pace.addEventListener('change', () => commands.choosePace(this.pace.value));
    this.gust = button('strip-gust', 'gust', '', () => commands.submitForm('gust'));
    this.rotor = el('select', { id: 'cs-rotor', class: 'cs-act', 'data-testid': 'strip-rotor' },
      ...Array.from({ length: 8 }, (_, j) => new Option(String(j + 1), String(j + 1))));
    this.rotor.value = '3';
    this.fault = button('strip-fault', 'fail rotor', 'the chosen rotor stops (effectiveness 0)',
      () => commands.command({ command: 'fault', rotor: Number(this.rotor.value), effectiveness: 0 }));
    this.mass = el('select', { id: 'cs-mass', class: 'cs-act', 'data-testid': 'strip-mass-scale' },
      ...kMassScales.map((m) => new Option(`× ${m}`, String(m))));
    this.mass.value = '1.5';
    this.massBtn = button('strip-mass', 'set mass', 'the mass becomes the chosen multiple of the nominal mass',
      () => commands.command({ command: 'mass', scale: Number(this.mass.value) }));
    this.step = button('strip-step', 'step x + 1 m', 'move to the current reference + 1 m in x', () => {
      const body = commands.stepCommand();
      if (body) commands.command(body);
    });
    this.result = el('span', { class: 'cs-result', 'data-testid': 'strip-result', role: 'status' });
    const group = (label, ...items) => el('span', { class: 'cs-group', role: 'group', 'aria-label': label }, ...items);
    root.replaceChildren(
      group('run', this.pause, el('label', { for: 'cs-pace' }, 'pace'), this.pace),
      group('gust', this.gust),
      group('rotor fault', el('label', { for: 'cs-rotor' }, 'rotor'), this.rotor, this.fault),
      group('mass', el('label', { for: 'cs-mass' }, 'mass'), this.mass, this.massBtn),
      group('setpoint', this.step),
      this.result);
    commands.watch(() => this.#render());
    this.#render();
  }

  #render() {
    const c = this.commands;
    const on = c.enabled;
    for (const e of this.root.querySelectorAll('.cs-act')) e.disabled = !on;
    this.pause.textContent = c.paused ? 'resume' : 'pause';
    this.pause.classList.toggle('cs-paused', on && c.paused);
    this.step.disabled = !on || !c.reference;
    if (this.pace.value !== c.pace.value) this.pace.value = c.pace.value;
    const g = c.forms.get('gust')?.fields ?? [];
    const v = (id) => g.find((x) => x.spec.id === id)?.input;
    const dir = v('c-gust-dir');
    this.gust.title = `send the gust form: ${dir?.selectedOptions[0]?.text ?? ''} ${v('c-gust-accel')?.value ?? ''} m/s² for ${v('c-gust-dur')?.value ?? ''} s (g)`;
    const text = on ? c.result.textContent : 'commands act on a live run';
    if (this.result.textContent !== text) this.result.textContent = text;
    this.result.dataset.level = c.result.dataset.level ?? '';
  }
}
