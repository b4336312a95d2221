// "What does the footprint do?": flies the run shown again, as fast as the server can, once with
// each footprint of uncertainty (scaled, uncertain_sigma, uncertain_mean: controller.fou, with
// it2_adaptive) and once with the type-1 controller (controller.type = t1_adaptive), everything
// else as the run's config says, then opens the compare view on the four (their tracking errors,
// thrusts and metrics overlaid).
import { api, kFinished } from '../core/api.js';
import { fmt, fmtMetric } from '../core/format.js';
import { spread } from '../compare/summary.js';
import { metricLabel } from '../runs/labels.js';

const kSummaryMetrics = ['rmse/x', 'rmse/y', 'rmse/z', 'rmse/psi'];

export const kFootprintVariants = [
  { label: 'IT2 scaled', patch: { type: 'it2_adaptive', fou: 'scaled' } },
  { label: 'IT2 uncertain σ', patch: { type: 'it2_adaptive', fou: 'uncertain_sigma' } },
  { label: 'IT2 uncertain mean', patch: { type: 'it2_adaptive', fou: 'uncertain_mean' } },
  { label: 'T1', patch: { type: 't1_adaptive' } },
];

/** The four configs: the run's config with the controller's type / fou changed, flown at pace 0. */
export function footprintConfigs(config) {
  const base = JSON.parse(JSON.stringify(config ?? {}));
  const name = base.name || base.scenario || 'run';
  return kFootprintVariants.map((v) => ({
    ...base,
    name: `${name} · ${v.label}`.slice(0, 80),
    pace: 0,
    controller: { ...(base.controller ?? {}), ...v.patch },
  }));
}

export class FootprintCompare {
  /**
   * @param {HTMLElement} parent
   * @param {{config: () => object|null, compare: (ids: string[]) => void, launched: () => void,
   *          report: (text: string, level?: string) => void}} on
   */
  constructor(parent, on) {
    this.on = on;
    this.root = document.createElement('div');
    this.root.className = 'in-fou';
    this.btn = document.createElement('button');
    this.btn.type = 'button';
    this.btn.setAttribute('data-testid', 'internals-fou-compare');
    this.btn.textContent = 'compare footprints & T1';
    this.btn.title = 'launches this scenario four times (scaled, uncertain σ, uncertain mean, type-1) as fast as the server can and opens the comparison';
    this.btn.addEventListener('click', () => this.run());
    this.state = document.createElement('span');
    this.state.className = 'in-fou-state';
    this.state.setAttribute('role', 'status');
    this.state.setAttribute('data-testid', 'internals-fou-state');
    // What the four runs' numbers say, once they have flown: each footprint's RMSE per axis and
    // how far apart they are (their curves in the comparison often lie on one another).
    this.summary = document.createElement('ul');
    this.summary.className = 'in-fou-summary';
    this.summary.setAttribute('data-testid', 'internals-fou-summary');
    this.summary.hidden = true;
    this.root.append(this.btn, this.state, this.summary);
    parent.append(this.root);
    this.busy = false;
  }

  async #summarise(ids) {
    const cmp = await api.compare(ids);
    const lines = [];
    for (const k of kSummaryMetrics) {
      const v = (cmp.ids ?? ids).map((id) => cmp.metrics?.[k]?.[(cmp.ids ?? ids).indexOf(id)]);
      const s = spread(v);
      if (!s) continue;
      const li = document.createElement('li');
      li.dataset.metric = k;
      li.dataset.apart = String(s.apart);
      li.textContent = `${metricLabel(k)}: ${kFootprintVariants.map((fv, i) => `${fv.label} ${fmtMetric(k, v[i])}`).join(' · ')} ` +
        `(${s.apart < 0.005 ? 'the same to 0.5 %' : `${fmt(100 * s.apart, 2)} % apart`})`;
      lines.push(li);
    }
    this.summary.replaceChildren(...lines);
    this.summary.hidden = !lines.length;
  }

  setEnabled(on) { this.btn.disabled = !on || this.busy; }

  async run() {
    const config = this.on.config();
    if (!config || this.busy) return;
    this.busy = true;
    this.btn.disabled = true;
    const ids = [];
    try {
      for (const cfg of footprintConfigs(config)) {
        const r = await api.createRun(cfg);
        ids.push(r.id);
        this.state.textContent = `launched ${ids.length} of 4…`;
      }
      this.root.dataset.runs = ids.join(',');
      this.on.launched?.();
      for (;;) {
        const runs = await Promise.all(ids.map((id) => api.run(id)));
        const done = runs.filter((r) => kFinished.has(r.status)).length;
        const p = runs.map((r) => r.progress ?? 0).reduce((a, b) => a + b, 0) / runs.length;
        this.state.textContent = `flying: ${done} of 4 done (${Math.round(100 * p)} %)`;
        if (done === ids.length) break;
        await new Promise((r) => setTimeout(r, 500));
      }
      this.state.textContent = 'done: comparing the four';
      await this.#summarise(ids);
      this.on.compare(ids);
    } catch (e) {
      this.state.textContent = `cannot: ${e.message}`;
      this.on.report?.(`footprint comparison: ${e.message}`, 'bad');
    } finally {
      this.busy = false;
      this.btn.disabled = false;
    }
  }
}
