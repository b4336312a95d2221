// Columnar telemetry store: one growable Float64Array per column (the layout uPlot wants),
// column positions taken from the server's `columns` (hello message or telemetry JSON).

export class Trace {
  constructor(columns, capacity = 4096) {
    this.columns = columns.slice();
    this.index = new Map(this.columns.map((c, i) => [c, i]));
    this.capacity = Math.max(16, capacity);
    this.data = this.columns.map(() => new Float64Array(this.capacity));
    this.length = 0;
    this.version = 0;  // bumped on every change, so views know when to redraw
  }

  has(name) { return this.index.has(name); }
  col(name) { return this.index.has(name) ? this.index.get(name) : -1; }

  /** Appends rows ([[t, x, ...], ...] in column order); null becomes NaN. */
  append(rows) {
    if (!rows || rows.length === 0) return;
    const need = this.length + rows.length;
    if (need > this.capacity) this.#grow(need);
    const nc = this.columns.length;
    for (const r of rows) {
      const k = this.length++;
      for (let c = 0; c < nc; c++) {
        const v = r[c];
        this.data[c][k] = v === null || v === undefined ? NaN : v;
      }
    }
    this.version++;
  }

  /** The first n values of a column (a view, no copy). */
  column(name, n = this.length) {
    const c = this.col(name);
    return c < 0 ? null : this.data[c].subarray(0, n);
  }

  /**
   * The first n values of a column, at most about maxPoints of them: every k-th row (k the
   * smallest stride that fits) and always the last. Every column sampled with the same (n,
   * maxPoints) takes the same rows, so a chart's series stay aligned on t. Within maxPoints it is
   * column(name, n) itself.
   */
  sample(name, n, maxPoints) {
    const all = this.column(name, n);
    if (!all || n <= maxPoints) return all;
    const k = Math.ceil(n / maxPoints);
    const m = Math.ceil(n / k);  // rows 0, k, …, (m − 1) k
    const lastTaken = (m - 1) * k === n - 1;
    const out = new Float64Array(lastTaken ? m : m + 1);
    for (let j = 0; j < m; j++) out[j] = all[j * k];
    if (!lastTaken) out[m] = all[n - 1];
    return out;
  }

  value(i, name) {
    const c = this.col(name);
    return c < 0 || i < 0 || i >= this.length ? NaN : this.data[c][i];
  }

  /** The last row index with t <= time (0 when time precedes every row; -1 when empty). */
  indexAtTime(time) {
    const t = this.data[0];
    let lo = 0, hi = this.length - 1;
    if (hi < 0) return -1;
    if (time >= t[hi]) return hi;
    if (time <= t[0]) return 0;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid; else hi = mid;
    }
    return lo;
  }

  get lastTime() { return this.length ? this.data[0][this.length - 1] : 0; }

  #grow(need) {
    let cap = this.capacity;
    while (cap < need) cap *= 2;
    this.data = this.data.map((a) => {
      const b = new Float64Array(cap);
      b.set(a.subarray(0, this.length));
      return b;
    });
    this.capacity = cap;
  }
}

/** ψ errors wrapped to (−π, π], like the server's metrics. */
export function wrapAngle(a) {
  let w = a % (2 * Math.PI);
  if (w > Math.PI) w -= 2 * Math.PI;
  else if (w <= -Math.PI) w += 2 * Math.PI;
  return w;
}
