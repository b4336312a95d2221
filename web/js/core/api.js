// REST client for octosim's API (api/openapi.yaml). Errors are problem+json (RFC 9457):
// an ApiError carries the status, the problem's detail and its errors [{pointer, detail}].

/** What a lab class says to a student who has not named themself yet (for people, not the API's words). */
export const kNameFirst = 'Type your name in the "your name" box at the top right and press Join first: then you can launch runs of your own.';

export class ApiError extends Error {
  constructor(status, problem, message) {
    super(message ?? problem?.detail ?? `HTTP ${status}`);
    this.status = status;          // 0: the server could not be reached
    this.problem = problem ?? null;
    this.errors = Array.isArray(problem?.errors) ? problem.errors : [];
    // A lab class's 401 "POST /api/session with {"name": …} first": the name box asks for it.
    this.needsName = status === 401 && /\/api\/session/.test(problem?.detail ?? '');
    if (this.needsName) this.message = kNameFirst;
  }
}

/** Puts the cursor in the header's name box (a lab class's student not named yet). */
export function askName() {
  const box = document.querySelector('[data-testid="student-name"]');
  if (!box) return false;
  box.focus();
  box.classList.add('wanted');
  setTimeout(() => box.classList.remove('wanted'), 2500);
  return true;
}

// A server started with --token only lets a bearer of it create, change or delete. The teacher
// opens the page once as /?token=SECRET: the token is kept in this browser (localStorage) and
// taken out of the address bar, so a projected screen never shows it.
const kTokenKey = 'octosim.token';
let sessionToken = null;
(() => {
  const url = new URL(location.href);
  if (!url.searchParams.has('token')) return;
  const t = url.searchParams.get('token');
  try {
    if (t) localStorage.setItem(kTokenKey, t);
    else localStorage.removeItem(kTokenKey);
  } catch { /* storage disabled: the token lasts for this page only */ }
  url.searchParams.delete('token');
  history.replaceState(null, '', url);
  sessionToken = t || null;
})();
export function token() {
  try {
    return localStorage.getItem(kTokenKey) ?? sessionToken ?? null;
  } catch {
    return sessionToken ?? null;
  }
}

/** One JSON request. body: an object (sent as JSON) or a string (sent as it is: a pasted
 *  document, even a broken one, so the server's own error comes back). */
export async function request(method, path, body) {
  const init = { method, headers: { Accept: 'application/json' } };
  const t = method === 'GET' ? null : token();
  if (t) init.headers.Authorization = `Bearer ${t}`;
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = typeof body === 'string' ? body : JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, null, 'the server cannot be reached');
  }
  const text = await res.text();
  let json = null;
  if (text) {
    try { json = JSON.parse(text); } catch { json = null; }
  }
  if (!res.ok) throw new ApiError(res.status, json, json?.detail ?? `${res.status} ${res.statusText}`);
  return json;
}

const enc = encodeURIComponent;

export const api = {
  health: () => request('GET', '/api/health'),
  scenarios: () => request('GET', '/api/scenarios'),
  controllers: () => request('GET', '/api/controllers'),
  listRuns: (limit = 50, { owner } = {}) => request('GET', `/api/runs?limit=${limit}${owner ? `&owner=${enc(owner)}` : ''}`),
  run: (id) => request('GET', `/api/runs/${enc(id)}`),
  createRun: (config) => request('POST', '/api/runs', config),
  deleteRun: (id) => request('DELETE', `/api/runs/${enc(id)}`),
  cancelRun: (id) => request('POST', `/api/runs/${enc(id)}/cancel`),
  command: (id, cmd) => request('POST', `/api/runs/${enc(id)}/commands`, cmd),
  compare: (ids) => request('GET', `/api/compare?ids=${ids.map(enc).join(',')}`),
  /** {columns, rows}; every: keep one row in N; from/to in simulated seconds. */
  telemetry: (id, { every, from, to } = {}) => {
    const q = new URLSearchParams({ format: 'json' });
    if (every > 1) q.set('every', String(every));
    if (from !== undefined) q.set('from', String(from));
    if (to !== undefined) q.set('to', String(to));
    return request('GET', `/api/runs/${enc(id)}/telemetry?${q}`);
  },
  csvUrl: (id) => `/api/runs/${enc(id)}/telemetry?format=csv`,
  streamUrl: (id) => {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const t = token();
    return `${proto}//${location.host}/api/runs/${enc(id)}/stream${t ? `?token=${enc(t)}` : ''}`;
  },
};

/** The statuses after which a run never changes again. */
export const kFinished = new Set(['completed', 'diverged', 'grounded', 'cancelled', 'failed', 'interrupted']);
