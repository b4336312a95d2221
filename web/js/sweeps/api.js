// REST client of the sweeps (POST/GET /api/sweeps, cases, cancel, delete, the progress stream).
// It is core/api.js's request(): problem+json errors become an ApiError with the server's errors
// [{pointer, detail}], and a server started with --token gets the dashboard's bearer token on
// every request that changes something. The progress stream is an EventSource (a GET: no token).
import { request } from '../core/api.js';

const enc = encodeURIComponent;

export const sweepApi = {
  list: () => request('GET', '/api/sweeps'),
  get: (id, { aggregates = true } = {}) => request('GET', `/api/sweeps/${enc(id)}${aggregates ? '' : '?aggregates=false'}`),
  create: (spec) => request('POST', '/api/sweeps', spec),
  cancel: (id) => request('POST', `/api/sweeps/${enc(id)}/cancel`),
  remove: (id) => request('DELETE', `/api/sweeps/${enc(id)}`),
  /** {total, offset, cases}; q: sort (case | a metric), order, controller (index), status, limit, offset. */
  cases: (id, q = {}) => {
    const p = new URLSearchParams();
    for (const [k, v] of Object.entries(q)) if (v !== undefined && v !== null && v !== '') p.set(k, String(v));
    return request('GET', `/api/sweeps/${enc(id)}/cases${p.size ? `?${p}` : ''}`);
  },
  flight: (id, c, ctl) => request('GET', `/api/sweeps/${enc(id)}/cases/${enc(c)}/${enc(ctl)}`),
  csvUrl: (id) => `/api/sweeps/${enc(id)}/results.csv`,
  progressUrl: (id) => `/api/sweeps/${enc(id)}/progress`,
};

/** The statuses after which a sweep never changes again. */
export const kSweepFinished = new Set(['completed', 'cancelled', 'failed', 'interrupted']);

/**
 * Every case of a sweep, in pages of 1000 (at most `cap` flights), in case order.
 * Returns {total, cases}.
 */
export async function allCases(id, cap = 20000, isStale = () => false) {
  const out = [];
  let total = Infinity;
  while (out.length < Math.min(total, cap)) {
    const page = await sweepApi.cases(id, { limit: 1000, offset: out.length });
    if (isStale()) return null;
    total = page.total;
    if (!page.cases.length) break;
    out.push(...page.cases);
  }
  return { total: Number.isFinite(total) ? total : out.length, cases: out.slice(0, cap) };
}
