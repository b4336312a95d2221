// The class view's broadcast bar: one live command to every running run at once (POST
// /api/class/commands), each run recording it as its own event: a gust ("everyone, watch your
// drone"), a rotor fault, a mass change. It says how many runs got it.
import { request } from '../core/api.js';
import { el } from '../core/format.js';
import { isTeacher, session } from '../core/session.js';

const kGusts = { '+x': [2, 0, 0], '−x': [-2, 0, 0], '+y': [0, 2, 0], '−y': [0, -2, 0] };

export class BroadcastBar {
  constructor(root, report) {
    this.report = report;
    this.dir = el('select', { 'aria-label': 'gust direction (2 m/s² for 1 s)', title: 'gust direction (2 m/s² for 1 s)' },
      ...Object.keys(kGusts).map((k) => el('option', { value: k }, k)));
    const gust = el('button', { type: 'button', class: 'primary', 'data-testid': 'class-broadcast-gust' }, 'Gust to everyone');
    gust.addEventListener('click', () => this.send({ command: 'gust', accel: kGusts[this.dir.value], duration: 1 }, 'gust'));
    this.rotor = el('select', { 'aria-label': 'rotor to fail' }, ...[1, 2, 3, 4, 5, 6, 7, 8].map((r) => el('option', { value: r }, `rotor ${r}`)));
    const fault = el('button', { type: 'button', 'data-testid': 'class-broadcast-fault', title: 'the rotor keeps half its thrust' }, 'Fault to everyone');
    fault.addEventListener('click', () => this.send({ command: 'fault', rotor: Number(this.rotor.value), effectiveness: 0.5 }, 'fault'));
    const mass = el('button', { type: 'button', 'data-testid': 'class-broadcast-mass', title: 'the airframe becomes 1.5 × heavier' }, 'Mass ×1.5');
    mass.addEventListener('click', () => this.send({ command: 'mass', scale: 1.5 }, 'mass'));
    this.result = el('span', { class: 'cb-result', 'data-testid': 'class-broadcast-result', role: 'status', 'aria-live': 'polite' });
    this.buttons = [gust, fault, mass];
    for (const b of this.buttons) b.dataset.title = b.title;
    root.replaceChildren(el('span', { class: 'cb-label' }, 'To every running run:'),
      this.dir, gust, this.rotor, fault, mass, this.result);
  }

  /** With a token (and in a lab class) the whole class is the teacher's to command. */
  allow() {
    const ok = session.mode === 'open' || isTeacher();
    for (const b of this.buttons) {
      b.disabled = !ok;
      b.title = ok ? b.dataset.title : 'only the teacher may send to everyone: open the page once as /?token=SECRET';
    }
  }

  async send(body, what) {
    this.result.textContent = `sending the ${what}…`;
    try {
      const r = await request('POST', '/api/class/commands', body);
      const refused = r.acks.filter((a) => !a.ok).length;
      this.result.textContent = `${what} sent to ${r.sent} run${r.sent === 1 ? '' : 's'}${refused ? ` (${refused} refused it)` : ''}`;
      this.result.dataset.sent = String(r.sent);
    } catch (e) {
      const why = e.status === 401 || e.status === 403
        ? 'only the teacher may send to everyone: open the page once as /?token=SECRET' : e.message;
      this.result.textContent = `${what} not sent: ${why}`;
      this.report(`broadcast: ${why}`, 'bad');
    }
  }
}
