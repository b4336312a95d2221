// What the Node test scripts share: counted checks that print each failure, the summary line and
// exit code, a timeout around a promise, and sleep.
let failures = 0;
let checks = 0;

/** Counts a check; a failing one is printed with `extra`. */
export function check(what, ok, extra = '') {
  checks++;
  if (!ok) {
    failures++;
    console.error(`FAIL: ${what} ${extra}`);
  }
}

/** An exception that ended the script early counts as a failure. */
export function failed(e) {
  failures++;
  console.error('FAIL:', e?.stack ?? e);
}

/** Prints "<label>: passed/all checks passed" and exits 1 if any failed (or none ran). */
export function finish(label) {
  console.log(`${label}: ${checks - failures}/${checks} checks passed`);
  process.exit(failures || checks === 0 ? 1 : 0);
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export async function withTimeout(p, ms, what) {
  let timer;
  const t = new Promise((_, reject) => { timer = setTimeout(() => reject(new Error(`timeout: ${what}`)), ms); });
  try { return await Promise.race([p, t]); } finally { clearTimeout(timer); }
}
