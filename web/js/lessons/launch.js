// A lesson's run launched through the normal POST /api/runs (so that in a lab class the run is
// the student's own: the student's cookie goes with it, and the server checks their limits).
import { ApiError, token } from '../core/api.js';

/** Sets the number at a JSON Pointer (RFC 6901) of a complete config, in place. */
export function setPointer(doc, pointer, value) {
  const keys = pointer.split('/').slice(1).map((k) => k.replace(/~1/g, '/').replace(/~0/g, '~'));
  let node = doc;
  for (const k of keys.slice(0, -1)) {
    if (node === null || typeof node !== 'object' || !(k in node)) throw new Error(`${pointer}: not in the run's config`);
    node = node[k];
  }
  node[keys[keys.length - 1]] = value;
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/**
 * POST /api/runs; a 429 (a student's live-run or per-minute limit, a lesson having more runs
 * than a student may fly at once) is waited out as its Retry-After says, for up to two minutes.
 * @param {(seconds: number) => void} waiting  told each wait
 */
export async function launchRun(config, waiting) {
  const deadline = Date.now() + 120000;
  for (;;) {
    const headers = { 'Content-Type': 'application/json', Accept: 'application/json' };
    const t = token();
    if (t) headers.Authorization = `Bearer ${t}`;
    let res;
    try {
      res = await fetch('/api/runs', { method: 'POST', headers, body: JSON.stringify(config) });
    } catch {
      throw new ApiError(0, null, 'the server cannot be reached');
    }
    const text = await res.text();
    let body = null;
    try { body = text ? JSON.parse(text) : null; } catch { body = null; }
    if (res.ok) return body;
    const wait = Number(res.headers.get('Retry-After'));
    if (res.status === 429 && Number.isFinite(wait) && Date.now() + wait * 1000 < deadline) {
      waiting(Math.max(1, wait));
      await sleep(Math.max(1, wait) * 1000);
      continue;
    }
    throw new ApiError(res.status, body, body?.detail ?? `${res.status} ${res.statusText}`);
  }
}
