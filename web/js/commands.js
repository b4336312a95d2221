// Live commands to the run being watched (gust, rotor fault, mass, setpoint, pause/resume, pace),
// sent over its WebSocket (or POST /api/runs/{id}/commands); the ack or refusal is shown.
export const kPaces = [[0.25, '0.25×'], [0.5, '0.5×'], [1, '1× (real time)'], [2, '2×'], [4, '4×'], [10, '10×'], [0, 'as fast as possible']];

export function fillPaceSelect(select, value) {
  select.replaceChildren(...kPaces.map(([v, label]) => new Option(label, String(v))));
  select.value = String(value);
}

export class Commands {
  /**
   * @param {HTMLElement} root  the commands panel
   * @param {(body: object) => Promise<object>} send  resolves with the ack
   * @param {(text: string, level?: string) => void} report
   */
  constructor(root, send, report) {
    this.root = root;
    this.send = send;
    this.report = report;
    this.result = root.querySelector('#cmd-result');
    const $ = (id) => root.querySelector(`#${id}`);
    const num = (id) => Number($(id).value);
    const rotor = $('c-fault-rotor');
    rotor.replaceChildren(...Array.from({ length: 8 }, (_, j) => new Option(`rotor ${j + 1}`, String(j + 1))));
    rotor.value = '3';
    fillPaceSelect($('c-pace'), 1);

    const on = (testid, make) => {
      root.querySelector(`[data-testid="${testid}"]`).addEventListener(testid === 'cmd-pace' ? 'change' : 'click', () => {
        const body = make();
        if (body) this.#dispatch(body);
      });
    };
    on('cmd-gust', () => {
      const dir = $('c-gust-dir').value.split(',').map(Number);
      const a = num('c-gust-accel');
      return { command: 'gust', accel: dir.map((d) => d * a), duration: num('c-gust-dur') };
    });
    on('cmd-fault', () => ({ command: 'fault', rotor: Number(rotor.value), effectiveness: num('c-fault-eff') }));
    on('cmd-mass', () => ({ command: 'mass', scale: num('c-mass-scale') }));
    on('cmd-setpoint', () => ({ command: 'setpoint', x: num('c-sp-x'), y: num('c-sp-y'), z: num('c-sp-z'), psi: num('c-sp-psi') }));
    on('cmd-pause', () => ({ command: 'pause' }));
    on('cmd-resume', () => ({ command: 'resume' }));
    on('cmd-pace', () => ({ command: 'pace', value: Number($('c-pace').value) }));
    this.setEnabled(false);
  }

  /** Commands only make sense for a run that is live (queued or running). */
  setEnabled(on) {
    for (const el of this.root.querySelectorAll('.act')) el.disabled = !on;
    this.root.dataset.enabled = on ? 'yes' : 'no';
  }

  setPace(p) {
    const sel = this.root.querySelector('#c-pace');
    if ([...sel.options].some((o) => Number(o.value) === p)) sel.value = String(p);
  }

  async #dispatch(body) {
    this.result.textContent = `${body.command}: sent…`;
    try {
      const ack = await this.send(body);
      const t = Number.isFinite(ack?.t) ? ` at t = ${ack.t.toFixed(3)} s` : '';
      this.result.textContent = `${body.command}: applied${t}`;
      this.report(`${body.command} applied${t}`);
    } catch (e) {
      this.result.textContent = `${body.command}: refused: ${e.message}`;
      this.report(`${body.command} refused: ${e.message}`, 'bad');
    }
  }
}
