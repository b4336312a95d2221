// The 3D view's flown and reference paths: the whole trace loaded so far, bright up to the row
// shown and dim after it, copied into preallocated buffers row by row as the trace grows.
import * as THREE from 'three';

const kTailRows = 4096;           // rows a path's tail buffer holds before it is folded into the base

/**
 * A path of the whole trace, drawn bright up to the row shown and dim after it. Rows live in two
 * buffers: a base holding rows [0, B) (grows by doubling, uploaded whole only when the tail is
 * folded into it, once every kTailRows rows) and a fixed tail holding rows [B − 1, n) (uploaded
 * whole while rows arrive: at most kTailRows rows). Whole-buffer uploads, not update ranges:
 * ANGLE on SwiftShader slows to ~10 ms a frame after a few hundred ranged updates of a buffer.
 * Each buffer is drawn by two lines sharing it (before and after the playhead), at most three
 * of the four drawn at once.
 */
export class SplitPath {
  constructor(pastMat, futureMat, dashed) {
    this.dashed = dashed;
    this.mats = [pastMat, futureMat];
    this.base = this.#part(4096, null);
    this.tail = this.#part(kTailRows, null);
    this.objects = [this.base.past, this.base.future, this.tail.past, this.tail.future];
    this.reset();
  }

  reset() {
    this.baseRows = 0;   // B
    this.tailStart = 0;  // first row in the tail: max(0, B − 1)
    this.rows = 0;       // n
    for (const o of this.objects) o.visible = false;
  }

  /** Rows [from, n) of X, Y, Z (trace columns) and D (cumulative distance, dashed paths). */
  append(X, Y, Z, D, from, n) {
    if (n - this.tailStart > kTailRows) {
      // Fold everything into the base (rows [B, n) from the trace), the tail restarts at n − 1.
      if (this.base.cap < n) {
        let cap = this.base.cap;
        while (cap < n) cap *= 2;
        this.base = this.#part(cap, this.base);
      }
      this.#copy(this.base, X, Y, Z, D, this.baseRows, n, 0);
      this.baseRows = n;
      this.tailStart = n - 1;
      from = n - 1;
    }
    this.#copy(this.tail, X, Y, Z, D, from, n, this.tailStart);
    this.rows = n;
  }

  /** Bright rows [0, i], dim rows [i, n). */
  split(i) {
    const B = this.baseRows, s = this.tailStart, n = this.rows, b = this.base, t = this.tail;
    const set = (line, start, count) => {
      line.visible = count >= 2;
      line.geometry.setDrawRange(start, count);
    };
    set(b.past, 0, Math.min(i + 1, B));
    set(b.future, i, i < B ? B - i : 0);
    set(t.past, 0, i >= s ? i - s + 1 : 0);
    set(t.future, Math.max(0, i - s), i >= s ? n - i : n - s);
  }

  /** Row k as drawn, [x, y, z] (for tests). */
  rowAt(k) {
    const p = k < this.baseRows ? this.base : this.tail, j = k < this.baseRows ? k : k - this.tailStart;
    const a = p.pos.array;
    return [a[3 * j], a[3 * j + 1], a[3 * j + 2]];
  }

  /** The rows drawn bright and dim, as [first, count] over the whole path (for tests). */
  drawn() {
    const r = (line, off) => (line.visible ? [line.geometry.drawRange.start + off, line.geometry.drawRange.count] : null);
    const parts = [r(this.base.past, 0), r(this.tail.past, this.tailStart)].filter(Boolean);
    const fut = [r(this.base.future, 0), r(this.tail.future, this.tailStart)].filter(Boolean);
    const join = (a) => (a.length ? [a[0][0], a[a.length - 1][0] + a[a.length - 1][1] - a[0][0]] : [0, 0]);
    return { past: join(parts), future: join(fut), rows: this.rows };
  }

  #copy(part, X, Y, Z, D, from, n, offset) {
    const a = part.pos.array, d = part.dist?.array;
    for (let k = from; k < n; k++) {
      const j = k - offset;
      a[3 * j] = X[k]; a[3 * j + 1] = Y[k]; a[3 * j + 2] = Z[k];
      if (d) d[j] = D[k];
    }
    part.pos.needsUpdate = true;
    if (part.dist) part.dist.needsUpdate = true;
  }

  /** A buffer of cap rows and its two lines; from an old part, its rows and its lines kept. */
  #part(cap, old) {
    const pos = new THREE.BufferAttribute(new Float32Array(3 * cap), 3).setUsage(THREE.DynamicDrawUsage);
    const dist = this.dashed ? new THREE.BufferAttribute(new Float32Array(cap), 1).setUsage(THREE.DynamicDrawUsage) : null;
    if (old) {
      pos.array.set(old.pos.array);
      if (dist) dist.array.set(old.dist.array);
    }
    const part = { cap, pos, dist };
    ['past', 'future'].forEach((name, k) => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', pos);
      if (dist) geo.setAttribute('lineDistance', dist);
      geo.setDrawRange(0, 0);
      if (old) {
        part[name] = old[name];
        part[name].geometry.dispose();
        part[name].geometry = geo;
      } else {
        part[name] = new THREE.Line(geo, this.mats[k]);
        part[name].frustumCulled = false;
        part[name].visible = false;
      }
    });
    return part;
  }
}

/** Copies the rows loaded since the last call into the paths, then splits them at row i. */
export function fillPaths(v, i) {
  const tr = v.trace, c = v.cols, d = tr.data, n = tr.length;
  const X = d[c.x], Y = d[c.y], Z = d[c.z];
  const Xd = c.x_d >= 0 ? d[c.x_d] : X, Yd = c.y_d >= 0 ? d[c.y_d] : Y, Zd = c.z_d >= 0 ? d[c.z_d] : Z;
  const from = v.pathFilled;
  if (from < n) {
    if (v.refDist.length < n) {
      let cap = v.refDist.length;
      while (cap < n) cap *= 2;
      const grown = new Float32Array(cap);
      grown.set(v.refDist);
      v.refDist = grown;
    }
    const D = v.refDist;
    let acc = from > 0 ? D[from - 1] : 0;
    for (let k = from; k < n; k++) {
      if (k > 0) {
        const s = Math.hypot(Xd[k] - Xd[k - 1], Yd[k] - Yd[k - 1], Zd[k] - Zd[k - 1]);
        if (Number.isFinite(s)) acc += s;
      }
      D[k] = acc;
    }
    v.flown.append(X, Y, Z, null, from, n);
    v.ref.append(Xd, Yd, Zd, D, from, n);
    v.pathFilled = n;
  }
  v.flown.split(i);
  v.ref.split(i);
  v.refDot.visible = c.x_d >= 0 && Number.isFinite(Xd[i]);
  v.refDot.position.set(Xd[i], Yd[i], Zd[i]);
}
