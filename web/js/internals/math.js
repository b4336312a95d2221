// The fuzzy arithmetic the controller panel redoes in the browser, from what a snapshot carries
// (docs/model.md §5): the interval type-2 Gaussian sets of each footprint (to draw them),
// the fuzzy basis vectors ξ at the snapshot's switch points (to show the adaptive laws (32)–(35)
// with numbers), and the colour scales of the heat maps. The server's numbers are what the panel
// shows and its data- attributes carry; these are only for drawing and for the laws' factors.

import { timesTenTo } from '../core/format.js';

/** The height of the lower set of the paper's `scaled` footprint, (21). */
export const kScaledLowerHeight = 0.8;

/**
 * Lower and upper membership of x in the set of centre c and width σ under a footprint
 * {kind: scaled | uncertain_sigma | uncertain_mean | type1, delta} (server/control/fuzzy/
 * gaussian_it2_mf.hpp): scaled μ̄ = exp(−½((x−c)/σ)²), μ̲ = 0.8 μ̄; uncertain_sigma the Gaussians
 * of widths σ(1+δ) (upper) and σ(1−δ) (lower); uncertain_mean the centre in [c − δσ, c + δσ],
 * μ̄ = 1 between the two centres and the nearer Gaussian outside, μ̲ the farther Gaussian.
 */
export function membership(x, c, sigma, fou) {
  const kind = fou?.kind ?? 'scaled';
  const delta = Number.isFinite(fou?.delta) ? fou.delta : 0.2;
  const d = x - c;
  const g = (dist, s) => Math.exp(-0.5 * (dist / s) * (dist / s));
  switch (kind) {
    case 'type1': { const u = g(d, sigma); return { lower: u, upper: u }; }
    case 'uncertain_sigma': return { lower: g(d, sigma * (1 - delta)), upper: g(d, sigma * (1 + delta)) };
    case 'uncertain_mean': {
      const h = delta * sigma;
      const ad = Math.abs(d);
      return { lower: g(ad + h, sigma), upper: g(ad > h ? ad - h : 0, sigma) };
    }
    case 'scaled':
    default: { const u = g(d, sigma); return { lower: kScaledLowerHeight * u, upper: u }; }
  }
}

/** The x range the sets of an input are drawn over: two widths beyond the outer centres. */
export function setsRange(centers, sigma) {
  const lo = Math.min(...centers), hi = Math.max(...centers);
  const pad = 2 * (sigma > 0 ? sigma : (hi - lo) / 6 || 1);
  return [lo - pad, hi + pad];
}

/** n + 1 samples of each set's lower and upper curve over [x0, x1]: {x, lower[7][], upper[7][]}. */
export function sampleSets(centers, sigma, fou, [x0, x1], n = 240) {
  const x = new Float64Array(n + 1);
  const lower = centers.map(() => new Float64Array(n + 1));
  const upper = centers.map(() => new Float64Array(n + 1));
  for (let i = 0; i <= n; i++) {
    x[i] = x0 + ((x1 - x0) * i) / n;
    centers.forEach((c, k) => {
      const m = membership(x[i], c, sigma, fou);
      lower[k][i] = m.lower;
      upper[k][i] = m.upper;
    });
  }
  return { x, lower, upper };
}

/**
 * The normalised firing vectors of one expansion at its switch points (§5: y_L = θ_Lᵀξ_L): the
 * rules sorted by θ ascending, the first kl take the upper firing in ξ_L and the rest the lower;
 * the first kr take the lower firing in ξ_R and the rest the upper. Returned in rule order, with
 * y_l, y_r recomputed from them (a check of the snapshot, shown beside the server's numbers).
 * Rules whose θ tie are interchangeable, so the order among them does not change y.
 */
export function basisAt(firing, thetaL, thetaR, kl, kr) {
  const n = firing.lower.length;
  const one = (theta, k, first, rest) => {
    const order = [...theta.keys()].sort((a, b) => theta[a] - theta[b] || a - b);
    const w = new Float64Array(n);
    order.forEach((rule, rank) => { w[rule] = (rank < k ? first : rest)[rule] ?? 0; });
    let sum = 0;
    for (let i = 0; i < n; i++) sum += w[i];
    let y = 0;
    for (let i = 0; i < n; i++) { w[i] = sum > 0 ? w[i] / sum : 0; y += w[i] * theta[i]; }
    return { xi: w, y, sum };
  };
  const L = one(thetaL, kl, firing.upper, firing.lower);
  const R = one(thetaR, kr, firing.lower, firing.upper);
  return { xiL: L.xi, xiR: R.xi, yl: L.y, yr: R.y };
}

/** A heat colour for v in [0, 1] (light to dark blue-violet), readable on a projector. */
export function heat(v) {
  const t = Math.max(0, Math.min(1, Number.isFinite(v) ? v : 0));
  // From #f7fbff through #6baed6 to #08306b (ColorBrewer Blues), as an interpolated ramp.
  const stops = [[247, 251, 255], [198, 219, 239], [107, 174, 214], [33, 113, 181], [8, 48, 107]];
  const f = t * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(f));
  const w = f - i;
  const c = stops[i].map((a, j) => Math.round(a + w * (stops[i + 1][j] - a)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** A diverging colour for v in [−1, 1] (blue below zero, white at zero, red above). */
export function diverging(v) {
  const t = Math.max(-1, Math.min(1, Number.isFinite(v) ? v : 0));
  const a = Math.abs(t);
  const to = t < 0 ? [33, 102, 172] : [178, 24, 43];
  const c = [255, 255, 255].map((w, j) => Math.round(w + a * (to[j] - w)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

/** Text that reads on a background of luminance-ish brightness of the heat ramp at t. */
export function inkOn(t) { return t > 0.55 ? '#fff' : '#1a202c'; }

/** Short display of a number (4 significant digits, real minus sign); data attributes keep String(v). */
export function short(v, digits = 4) {
  if (v === null || v === undefined || Number.isNaN(v)) return '–';
  if (!Number.isFinite(v)) return v > 0 ? '∞' : '−∞';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e-3 && a < 1e5) return Number(v.toPrecision(digits)).toString().replace('-', '\u2212');
  // Outside that range as people write it, 1.5×10⁻⁵, not 1.5e-5.
  const [m, e] = v.toExponential(digits - 1).split('e');
  return `${Number(m)}${timesTenTo(e)}`.replace('-', '\u2212');
}
