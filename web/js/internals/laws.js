// The controller's equations written out (docs/model.md §6–§7: the sliding surface, the
// estimates (29), (30), the control (31), the T1 fuzzy hitting control (8)–(13), the adaptive
// laws (32)–(35) and their projection), typeset once with KaTeX (vendored: web/vendor/katex),
// each with the step's numbers beside it. The numbers are the snapshot's; the factors of the laws
// (γ s, the largest component of ξ) are computed here from it (ξ from the firing intervals at the
// switch points, math.js basisAt); y_l, y_r recomputed from ξ are a check kept in the cell's
// data-check (and its title), not in the text a student reads.
import katex from 'katex';
import { basisAt, short } from './math.js';
import { kSetNames } from './sets.js';

const kLaws = [
  ['s', '', String.raw`s = \dot e + c\,e`],
  ['F', '(29)', String.raw`\hat F = \tfrac12\left(\theta_{FL}^{\top}\xi_{FL} + \theta_{FR}^{\top}\xi_{FR}\right) = \tfrac12 (y_l + y_r)`],
  ['g', '(30)', String.raw`\hat g = \tfrac12\left(\theta_{gL}^{\top}\xi_{gL} + \theta_{gR}^{\top}\xi_{gR}\right)`],
  ['u', '(31)', String.raw`u = \dfrac{-c\,\dot e - \hat F + \ddot y_d - \eta\,\mathrm{T1FLC}(s)}{\hat g}`],
  ['hit', '(8)–(13)', String.raw`\mathrm{T1FLC}(s) = \alpha_P - \alpha_N = \operatorname{sat}(s/\beta)`],
  ['FL', '(32)', String.raw`\dot\theta_{FL} = \gamma_1\, s\, \xi_{FL}`],
  ['FR', '(33)', String.raw`\dot\theta_{FR} = \gamma_2\, s\, \xi_{FR}`],
  ['gL', '(34)', String.raw`\dot\theta_{gL} = \gamma_3\, s\, \xi_{gL}\, u`],
  ['gR', '(35)', String.raw`\dot\theta_{gR} = \gamma_4\, s\, \xi_{gR}\, u`],
  ['proj', 'Ω', String.raw`|\theta_F| \le M_F,\quad g_{\min} \le \theta_g \le g_{\max}`],
];

const n = (v, d = 4) => short(v, d);
const ruleName = (k) => `(${kSetNames[Math.floor(k / 7)]}, ${kSetNames[k % 7]})`;

function largest(xi) {
  let k = 0;
  for (let i = 1; i < xi.length; i++) if (xi[i] > xi[k]) k = i;
  return k;
}

export class LawsView {
  constructor(parent) {
    this.root = document.createElement('div');
    this.root.className = 'in-laws';
    this.root.setAttribute('data-testid', 'internals-laws');
    this.table = document.createElement('table');
    this.table.className = 'in-laws-table';
    const cap = document.createElement('caption');
    cap.textContent = 'the laws, with this step\'s numbers';
    this.cap = cap;
    this.table.append(cap);
    const body = document.createElement('tbody');
    this.rows = new Map();
    for (const [id, no, tex] of kLaws) {
      const tr = document.createElement('tr');
      tr.dataset.law = id;
      const th = document.createElement('th');
      th.scope = 'row';
      th.textContent = no;
      const f = document.createElement('td');
      f.className = 'in-tex';
      f.dataset.tex = tex;
      const v = document.createElement('td');
      v.className = 'in-num mono';
      tr.append(th, f, v);
      body.append(tr);
      this.rows.set(id, v);
    }
    this.table.append(body);
    this.other = document.createElement('div');
    this.other.className = 'in-terms';
    this.other.hidden = true;
    this.root.append(this.table, this.other);
    parent.append(this.root);
  }

  #put(id, text) {
    const td = this.rows.get(id);
    if (td && td.textContent !== text) td.textContent = text;
  }

  #check(id, b) {
    const td = this.rows.get(id);
    if (!td) return;
    const text = `${b.yl},${b.yr}`;
    if (td.dataset.check === text) return;
    td.dataset.check = text;
    td.title = `recomputed from ξ at the switch points: y_l ${n(b.yl)}, y_r ${n(b.yr)}`;
  }

  // Typeset on first use (a page that never opens the panel spends nothing on it).
  #typeset() {
    if (this.typeset) return;
    this.typeset = true;
    for (const f of this.table.querySelectorAll('td.in-tex')) {
      try {
        katex.render(f.dataset.tex, f, { throwOnError: false, output: 'htmlAndMathml', displayMode: false });
      } catch {
        f.textContent = f.dataset.tex;
      }
    }
  }

  /** gains: the axis's config block (c, eta, beta, gamma[4], theta_f_bound, theta_g_bounds). */
  set(snap, gains) {
    this.#typeset();
    this.root.dataset.t = String(snap.t);
    const fuzzy = Array.isArray(snap.inputs) && snap.firing;
    this.table.hidden = !fuzzy;
    this.other.hidden = !!fuzzy;
    if (!fuzzy) {
      const terms = Object.entries(snap.terms ?? {});
      this.other.replaceChildren(...[`${snap.controller ?? 'this controller'} has no fuzzy system: its terms at t = ${n(snap.t, 6)} s`,
        `s = ${n(snap.s)}, u = ${n(snap.u)}`, ...terms.map(([k, v]) => `${k} = ${n(v, 6)}`)].map((t) => {
        const p = document.createElement('p');
        p.className = 'mono';
        p.textContent = t;
        return p;
      }));
      return;
    }
    // The laws' arithmetic is the controller's, in its SI units: an angle's e, ė and s stay in
    // rad and rad/s here (in degrees, s = ė + c e and θ̇ = γ s ξ would not add up as printed).
    const ang = ['phi', 'theta', 'psi'].includes(snap.axis);
    const capText = `the laws, with this step's numbers (${ang ? 'e in rad, ė in rad/s: the controller computes in radians' : 'e in m, ė in m/s'})`;
    if (this.cap.textContent !== capText) this.cap.textContent = capText;
    const { e, e_dot: ed, s, c, u } = snap;
    const F = snap.type_reduced?.F ?? {}, g = snap.type_reduced?.g ?? {};
    const h = snap.hitting ?? {};
    const gm = gains?.gamma ?? [];
    this.#put('s', `= ${n(ed)} + ${n(c)} × ${n(e)} = ${n(s)}`);
    const bF = basisAt(snap.firing, snap.theta_F.left, snap.theta_F.right, F.kl, F.kr);
    const bg = basisAt(snap.firing, snap.theta_g.left, snap.theta_g.right, g.kl, g.kr);
    this.#put('F', `= ½(${n(F.yl)} + ${n(F.yr)}) = ${n(F.value, 6)}`);
    this.#put('g', `= ½(${n(g.yl)} + ${n(g.yr)}) = ${n(g.value, 6)}`);
    this.#check('F', bF);
    this.#check('g', bg);
    this.#put('u', `c ė = ${n(c * ed)}, F̂ = ${n(F.value)}, η T1FLC = ${n(h.term)}, ĝ = ${n(g.value)} → u = ${n(u, 6)}`);
    this.#put('hit', `s/β = ${n(s)}/${n(h.beta)} → T1FLC = ${n(h.t1flc)}; × η = ${n(h.eta)} → ${n(h.term)}`);
    const law = (id, gamma, xi, extra = 1, what = '') => {
      const k = largest(xi);
      const rate = gamma * s * extra;
      this.#put(id, `γ = ${n(gamma)}: γ s${what} = ${n(rate)}; largest ξ ${n(xi[k], 3)} at rule ${ruleName(k)} → θ̇ = ${n(rate * xi[k])}/s`);
    };
    law('FL', gm[0], bF.xiL);
    law('FR', gm[1], bF.xiR);
    const frozen = snap.projection?.g_frozen;
    law('gL', gm[2], bg.xiL, u, ' u');
    law('gR', gm[3], bg.xiR, u, ' u');
    if (frozen) {
      this.#put('gL', `frozen this step (a clamp or a saturation limited u): θ̇_gL = 0`);
      this.#put('gR', `frozen this step: θ̇_gR = 0`);
    }
    const p = snap.projection ?? {};
    const gb = gains?.theta_g_bounds ?? [];
    this.#put('proj', `M_F = ${n(gains?.theta_f_bound)}, [g_min, g_max] = [${n(gb[0])}, ${n(gb[1])}]; at a bound: θ_F ${p.theta_F_at_bound ?? '–'}, θ_g ${p.theta_g_at_bound ?? "–"} components`);
  }
}
