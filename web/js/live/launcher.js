// The launch form: scenario and controller from GET /api/scenarios and GET /api/controllers, the
// main settings (duration, pace, plant mass and inertia, a mass/inertia variation, disturbances
// on/off, a rotor fault, the fuzzy FOU). Only what differs from the chosen preset is sent; the
// server validates, and each error [{pointer, detail}] is shown next to the field it names.
import { api, ApiError, askName, kNameFirst } from '../core/api.js';
import { session } from '../core/session.js';
import { fillPaceSelect } from '../core/pace.js';

const close = (a, b) => Math.abs(Number(a) - Number(b)) <= 1e-12 * Math.max(1, Math.abs(Number(b)));

export class Launcher {
  /**
   * @param {HTMLFormElement} form
   * @param {(run: object) => void} onLaunched  called with the 201 body {id, status, config, links}
   * @param {(text: string, level?: string) => void} report
   */
  constructor(form, onLaunched, report) {
    this.form = form;
    this.onLaunched = onLaunched;
    this.report = report;
    this.scenarios = [];
    this.controllers = [];
    this.$ = (id) => form.querySelector(`#${id}`);
    fillPaceSelect(this.$('f-pace'), 1);
    this.$('f-fault-rotor').replaceChildren(...Array.from({ length: 8 }, (_, j) => new Option(String(j + 1), String(j + 1))));
    this.$('f-scenario').addEventListener('change', () => this.#fillFromPreset());
    form.addEventListener('submit', (ev) => { ev.preventDefault(); this.launch(); });
    form.addEventListener('input', (ev) => this.#clearError(ev.target));
  }

  async load() {
    const [s, c] = await Promise.all([api.scenarios(), api.controllers()]);
    this.scenarios = s.scenarios ?? [];
    this.controllers = c.controllers ?? [];
    const sel = this.$('f-scenario');
    sel.replaceChildren(...this.scenarios.map((x) => new Option(x.name, x.name)));
    if (this.scenarios.some((x) => x.name === 'paper')) sel.value = 'paper';
    this.$('f-controller').replaceChildren(...this.controllers.map((x) => new Option(x.type, x.type)));
    this.#fillFromPreset();
  }

  get preset() {
    return this.scenarios.find((x) => x.name === this.$('f-scenario').value)?.config ?? {};
  }

  #fillFromPreset() {
    const p = this.preset;
    const d = this.scenarios.find((x) => x.name === this.$('f-scenario').value);
    this.$('scenario-desc').textContent = d?.description ?? '';
    this.$('f-controller').value = p.controller?.type ?? 'it2_adaptive';
    this.$('f-duration').value = p.duration ?? '';
    this.$('f-mass').value = p.plant?.mass ?? '';
    this.$('f-Ix').value = p.plant?.Ix ?? '';
    this.$('f-Iy').value = p.plant?.Iy ?? '';
    this.$('f-Iz').value = p.plant?.Iz ?? '';
    const v = p.variations?.[0];
    this.$('f-var-on').checked = !!v;
    this.$('f-var-t').value = v?.t ?? 60;
    this.$('f-var-mass').value = v?.mass_scale ?? 1.5;
    this.$('f-var-inertia').value = v?.inertia_scale ?? 1.75;
    const dist = p.disturbances ?? {};
    this.$('f-dist-on').checked = dist.wind !== 'none' || dist.torque !== 'none' || (dist.gusts?.length ?? 0) > 0;
    const f = p.faults?.[0];
    this.$('f-fault-on').checked = !!f;
    this.$('f-fault-rotor').value = String(f?.rotor ?? 3);
    this.$('f-fault-t').value = f?.t ?? 30;
    this.$('f-fault-eff').value = f?.effectiveness ?? 0;
    this.$('f-fou').value = p.controller?.fou ?? 'scaled';
    this.$('f-fou-delta').value = p.controller?.fou_delta ?? 0.2;
    this.clearErrors();
  }

  /** A field's value as a number, or the raw text when it is not one (the server says why). */
  #num(id) {
    const el = this.$(id);
    const raw = el.value;
    if (raw === '' && el.validity?.badInput) return 'not a number';
    if (raw === '') return '';
    const n = Number(raw);
    return Number.isFinite(n) ? n : raw;
  }

  /** The run config: the preset's name, then only the fields changed from it. */
  config() {
    const p = this.preset;
    const cfg = { scenario: this.$('f-scenario').value, pace: Number(this.$('f-pace').value) };
    const name = this.$('f-name').value.trim();
    if (name) cfg.name = name;
    const num = (id) => this.#num(id);
    const differs = (v, def) => typeof v !== 'number' || !close(v, def);
    const dur = num('f-duration');
    if (differs(dur, p.duration)) cfg.duration = dur;

    const ctl = {};
    const type = this.$('f-controller').value;
    if (type !== p.controller?.type) ctl.type = type;
    const fou = this.$('f-fou').value;
    if (fou !== p.controller?.fou) ctl.fou = fou;
    const fd = num('f-fou-delta');
    if (differs(fd, p.controller?.fou_delta)) ctl.fou_delta = fd;
    if (Object.keys(ctl).length) cfg.controller = ctl;

    const plant = {};
    for (const [id, key] of [['f-mass', 'mass'], ['f-Ix', 'Ix'], ['f-Iy', 'Iy'], ['f-Iz', 'Iz']]) {
      const v = num(id);
      if (differs(v, p.plant?.[key])) plant[key] = v;
    }
    if (Object.keys(plant).length) cfg.plant = plant;

    const pv = p.variations ?? [];
    if (this.$('f-var-on').checked) {
      const v = { t: num('f-var-t'), mass_scale: num('f-var-mass'), inertia_scale: num('f-var-inertia') };
      const same = pv.length === 1 && !differs(v.t, pv[0].t) && !differs(v.mass_scale, pv[0].mass_scale) &&
        !differs(v.inertia_scale, pv[0].inertia_scale);
      if (!same) cfg.variations = [v];
    } else if (pv.length) {
      cfg.variations = [];
    }

    const dist = p.disturbances ?? {};
    const presetOn = dist.wind !== 'none' || dist.torque !== 'none' || (dist.gusts?.length ?? 0) > 0;
    if (!this.$('f-dist-on').checked && presetOn) cfg.disturbances = { wind: 'none', torque: 'none', gusts: [] };

    const pf = p.faults ?? [];
    if (this.$('f-fault-on').checked) {
      const f = { t: num('f-fault-t'), rotor: Number(this.$('f-fault-rotor').value), effectiveness: num('f-fault-eff') };
      const same = pf.length === 1 && pf[0].rotor === f.rotor && !differs(f.t, pf[0].t) && !differs(f.effectiveness, pf[0].effectiveness);
      if (!same) cfg.faults = [{ ...f, known_to_allocator: pf[0]?.known_to_allocator ?? true }];
    } else if (pf.length) {
      cfg.faults = [];
    }
    return cfg;
  }

  async launch() {
    this.clearErrors();
    if (session.mode === 'students' && !session.identity) {
      // A lab class flies a student's runs under their name: ask for it, not the server.
      const e = new ApiError(401, null, kNameFirst);
      e.needsName = true;
      this.showErrors(e);
      return;
    }
    const cfg = this.config();
    const btn = this.form.querySelector('[data-testid="launch"]');
    btn.disabled = true;
    try {
      const run = await api.createRun(cfg);
      this.report(`launched ${run.id} (${cfg.scenario}, pace ${cfg.pace === 0 ? 'as fast as possible' : cfg.pace + '×'})`);
      this.onLaunched(run);
    } catch (e) {
      this.showErrors(e);
    } finally {
      btn.disabled = false;
    }
  }

  /** Puts each error next to the field its JSON Pointer names (or its nearest parent). */
  showErrors(e) {
    const errs = e instanceof ApiError && e.errors.length ? e.errors : [{ pointer: '', detail: e.message }];
    const slots = [...this.form.querySelectorAll('[data-testid="error"]')];
    for (const { pointer, detail } of errs) {
      let p = pointer ?? '';
      let slot;
      for (;;) {
        slot = slots.find((s) => s.dataset.for === p);
        if (slot || p === '') break;
        p = p.slice(0, p.lastIndexOf('/'));
      }
      slot = slot ?? slots.find((s) => s.dataset.for === '');
      const text = slot.dataset.for === (pointer ?? '') ? detail : `${pointer}: ${detail}`;
      slot.textContent = slot.textContent ? `${slot.textContent}; ${text}` : text;
      this.form.querySelector(`[data-pointer="${slot.dataset.for}"]`)?.classList.add('invalid');
    }
    if (e.needsName) askName();
    this.unreachable = e.status === 0;
    const n = errs.length;
    // The fields refused may be far above Launch: the first gets the focus (and the view), and a
    // summary stays beside the button.
    const first = [...this.form.querySelectorAll('[data-pointer].invalid')].find((f) => f.dataset.pointer !== '' && f.offsetParent !== null);
    if (first) {
      const beside = slots.find((s) => s.dataset.for === '');
      const marked = this.form.querySelectorAll('[data-pointer].invalid').length;
      const summary = `${marked} field${marked > 1 ? 's' : ''} to fix above (marked in red)`;
      if (beside && !beside.textContent.includes(summary)) beside.textContent = beside.textContent ? `${summary}; ${beside.textContent}` : summary;
      first.scrollIntoView({ block: 'center' });
      first.focus({ preventScroll: true });
    }
    this.report(e.needsName ? e.message : e.status === 400 ? `the server refused the config (${n} field${n > 1 ? 's' : ''})` : `launch failed: ${e.message}`, 'bad');
  }

  /** The server answers again: a "cannot be reached" left beside Launch no longer holds. */
  serverBack() {
    if (this.unreachable) this.clearErrors();
  }

  clearErrors() {
    this.unreachable = false;
    for (const s of this.form.querySelectorAll('[data-testid="error"]')) s.textContent = '';
    for (const el of this.form.querySelectorAll('.invalid')) el.classList.remove('invalid');
  }

  #clearError(el) {
    const p = el?.dataset?.pointer;
    if (p === undefined) return;
    el.classList.remove('invalid');
    const slot = this.form.querySelector(`[data-testid="error"][data-for="${p}"]`);
    if (slot) slot.textContent = '';
  }
}
