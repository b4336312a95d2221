// The 3D view (three.js): the coaxial octorotor (four arms at 45°, eight rotors in their identity
// colours, the colours of the thrust bars and the thrust plot, each numbered and spinning with its
// sign, a thrust arrow per rotor scaled to its force, a failed or degraded rotor marked), body
// axes, the whole flown and reference paths with the part after the playhead dimmed, a 1 m ground
// grid with labelled world axes, a wind arrow while W ≠ 0, a "move to" target, a legend, an orbit
// camera and a follow camera. World frame = the inertial frame (x, y horizontal, z up), so
// camera.up is +z. Without WebGL the view keeps its state (data-t, data-run, pose, data-failed,
// data-target, describe(), the screen-reader summary) and says so; the rest of the page works.
//
// Airframe (MODEL_AND_CONTROL.md §2): arm 1 rotors 1, 2 front-right (+x, −y); arm 2 rotors 3, 4
// rear-right; arm 3 rotors 5, 6 rear-left; arm 4 rotors 7, 8 front-left; 2, 3, 6, 7 spin CW seen
// from above, the others CCW. The odd rotor of each pair is drawn on top.
//
// Per frame the view allocates nothing and draws ~20 calls: the rotors' parts are instanced, the
// labels are one mesh per group over a canvas atlas redrawn only when a text changes (a rotor's
// health, the target), and the paths copy only the rows added since the last show() into
// preallocated buffers that grow by doubling (SplitPath says how they are uploaded).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { kAxisColors, kEventColors, kRotorColors, kSaturatedColor } from '../../core/palette.js';

const kArmAngle = [-Math.PI / 4, -3 * Math.PI / 4, 3 * Math.PI / 4, Math.PI / 4];
const kSpin = [+1, -1, -1, +1, +1, -1, -1, +1];  // +1: CCW seen from above (positive about +z)
const kModelScale = 1.5;          // drawn larger than life so it reads at room scale
const kRotorRadius = 0.1;
const kPairGap = 0.035;           // half the vertical gap of a coaxial pair [m]
const kSpinPerSqrtN = 9;          // displayed spin rate [rad/s] per √N (real rotors are far faster)
const kArrowFull = 0.45;          // a thrust arrow's length at thrust_max [body units, × kModelScale in m]
const kArrowHead = 0.045;
const kArrowSide = 0.035;         // the two arrows of a pair sit side by side, ± this along the tangent
const kDiscZ = [kPairGap, -kPairGap, kPairGap, -kPairGap, kPairGap, -kPairGap, kPairGap, -kPairGap];  // odd rotor on top
const kGridHalf = 10;             // ground grid ±10 m, 1 m lines
const kAxisLength = 3.5;          // world axes drawn to 3.5 m, ticks labelled at 1, 2, 3 m
const kOrbitOffset = new THREE.Vector3(-1.35, -2.2, 1.1);  // the orbit camera's first place, from the craft [m]
const kTailRows = 4096;           // rows a path's tail buffer holds before it is folded into the base
const kSummaryEveryMs = 500;      // the screen-reader summary is rewritten at most this often
const kLegendEveryMs = 250;       // the legend's wind value likewise

// Colours of the scene's own elements (the legend shows the same ones).
const kFlownColor = '#f6ad55';
const kRefColor = '#63b3ed';
const kWindColor = '#9ae6b4';
const kTargetColor = '#f7fafc';
const kFaultColor = kEventColors.fault;
const kBackground = '#0f1720';
const kFailedDisc = '#4a5568';

const kColumns = ['t', 'x', 'y', 'z', 'phi', 'theta', 'psi', 'x_d', 'y_d', 'z_d', 'W1', 'W2', 'W3',
  'F1', 'F2', 'F3', 'F4', 'F5', 'F6', 'F7', 'F8'];

function createContext(canvas) {
  try {
    return canvas.getContext('webgl2', { antialias: true, powerPreference: 'low-power' });
  } catch {
    return null;
  }
}

/** The view's stylesheet (web/css/view3d.css), linked once next to this module's page. */
function linkStylesheet() {
  if (typeof document === 'undefined' || document.querySelector('link[href$="view3d.css"]')) return;
  const link = document.createElement('link');
  link.rel = 'stylesheet';
  link.href = new URL('../../../css/view3d.css', import.meta.url).href;
  document.head.appendChild(link);
}

/** A number with a real minus sign and no "−0.0". */
function num(v, digits) {
  if (!Number.isFinite(v)) return '–';
  const s = Math.abs(v).toFixed(digits);
  return (v < 0 && Number(s) !== 0 ? '−' : '') + s;
}

function list(nums) {
  return nums.length === 1 ? `rotor ${nums[0]}` : `rotors ${nums.join(', ')}`;
}

/**
 * A set of text labels drawn in one draw call: the texts packed into one canvas texture, each a
 * quad at its anchor (in the parent's frame) kept the same size on screen whatever its distance
 * (the vertex shader offsets the projected anchor by the quad's corner in CSS pixels). The
 * texture is redrawn only when a text changes.
 */
class LabelSet {
  static vertex = `
    uniform vec2 viewport;
    attribute vec2 corner;
    varying vec2 vUv;
    void main() {
      vUv = uv;
      vec4 clip = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
      clip.xy += corner * 2.0 / viewport * clip.w;
      gl_Position = clip;
    }`;

  static fragment = `
    uniform sampler2D map;
    varying vec2 vUv;
    void main() {
      gl_FragColor = texture2D(map, vUv);
      if (gl_FragColor.a < 0.01) discard;
    }`;

  /** viewport: a shared uniform {value: Vector2(css width, css height)}. */
  constructor(viewport) {
    this.items = [];
    this.canvas = document.createElement('canvas');
    this.ctx = this.canvas.getContext('2d');
    this.texture = new THREE.CanvasTexture(this.canvas);
    this.texture.generateMipmaps = false;
    this.texture.minFilter = THREE.LinearFilter;
    this.material = new THREE.ShaderMaterial({
      uniforms: { viewport, map: { value: this.texture } },
      vertexShader: LabelSet.vertex, fragmentShader: LabelSet.fragment,
      transparent: true, depthTest: false, depthWrite: false,
    });
    this.mesh = new THREE.Mesh(new THREE.BufferGeometry(), this.material);
    this.mesh.frustumCulled = false;
    this.mesh.renderOrder = 10;
    this.dirty = true;
    this.uploaded = false;
  }

  /**
   * A label at anchor [x, y, z]: font size px, the anchor at fraction center = [cx, cy] of the
   * label's box (as a sprite's center: [0.5, 0] puts the label above the anchor). Returns its index.
   */
  add(anchor, { px = 13, bold = true, center = [0.5, 0.5] } = {}) {
    this.items.push({ anchor: anchor.slice(), px, font: `${bold ? '600 ' : ''}${2 * px}px system-ui, "DejaVu Sans", sans-serif`,
      center, text: '', fg: '#fff', bg: '', border: '', key: '' });
    this.dirty = true;
    return this.items.length - 1;
  }

  /** Text and style of label k: fg on a rounded bg ('' none) with an optional border colour. */
  set(k, text, { fg = '#f7fafc', bg = 'rgba(15, 23, 32, 0.82)', border = '' } = {}) {
    const it = this.items[k];
    const key = `${text}|${fg}|${bg}|${border}`;
    if (key === it.key) return;
    Object.assign(it, { text, fg, bg, border, key });
    this.dirty = true;
  }

  setAnchor(k, x, y, z) {
    const a = this.items[k].anchor;
    if (a[0] === x && a[1] === y && a[2] === z) return;
    a[0] = x; a[1] = y; a[2] = z;
    this.dirty = true;
  }

  /** Redraws the texture and the quads when something changed (call before rendering). */
  update() {
    if (!this.dirty) return;
    this.dirty = false;
    const S = 2, ctx = this.ctx, W = 512;
    // Measure and pack in rows of the atlas (CSS px; the canvas is S× that).
    let x = 0, y = 0, rowH = 0;
    const shown = this.items.filter((it) => it.text);
    for (const it of shown) {
      ctx.font = it.font;
      const bw = it.border ? 2 : 0, pad = Math.round(it.px * (it.bg ? 0.45 : 0.15));
      it.w = Math.ceil(ctx.measureText(it.text).width / S + 2 * pad + 2 * bw + 2);
      it.h = Math.ceil(it.px * 1.4 + 2 * bw + 2);
      if (x + it.w > W) { x = 0; y += rowH; rowH = 0; }
      it.ax = x; it.ay = y;
      x += it.w;
      rowH = Math.max(rowH, it.h);
    }
    const H = Math.max(1, y + rowH);
    if (this.canvas.width !== W * S || this.canvas.height !== H * S) {
      if (this.uploaded) this.texture.dispose();  // a texture's size is fixed once uploaded
      this.canvas.width = W * S;
      this.canvas.height = H * S;
    }
    ctx.clearRect(0, 0, W * S, H * S);
    const pos = [], corner = [], uv = [], index = [];
    for (const it of shown) {
      const bw = it.border ? 2 : 0;
      const x0 = it.ax * S, y0 = it.ay * S, w = it.w * S, h = it.h * S;
      if (it.bg) {
        ctx.beginPath();
        ctx.roundRect(x0 + S + bw * S / 2, y0 + S + bw * S / 2, w - 2 * S - bw * S, h - 2 * S - bw * S, 5 * S);
        ctx.fillStyle = it.bg;
        ctx.fill();
        if (it.border) {
          ctx.lineWidth = bw * S;
          ctx.strokeStyle = it.border;
          ctx.stroke();
        }
      }
      ctx.font = it.font;
      ctx.fillStyle = it.fg;
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(it.text, x0 + w / 2, y0 + h / 2 + S);
      const n = pos.length / 3, [cx, cy] = it.center;
      const l = -cx * it.w, r = (1 - cx) * it.w, b = -cy * it.h, t = (1 - cy) * it.h;
      const u0 = it.ax / W, u1 = (it.ax + it.w) / W, v1 = 1 - it.ay / H, v0 = 1 - (it.ay + it.h) / H;
      for (const [ox, oy, u, v] of [[l, b, u0, v0], [r, b, u1, v0], [r, t, u1, v1], [l, t, u0, v1]]) {
        pos.push(...it.anchor);
        corner.push(ox, oy);
        uv.push(u, v);
      }
      index.push(n, n + 1, n + 2, n, n + 2, n + 3);
    }
    this.texture.needsUpdate = true;
    this.uploaded = true;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    geo.setAttribute('corner', new THREE.Float32BufferAttribute(corner, 2));
    geo.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
    geo.setIndex(index);
    this.mesh.geometry.dispose();
    this.mesh.geometry = geo;
  }

  dispose() {
    this.mesh.geometry.dispose();
    this.texture.dispose();
    this.material.dispose();
  }
}

/**
 * A path of the whole trace, drawn bright up to the row shown and dim after it. Rows live in two
 * buffers: a base holding rows [0, B) (grows by doubling, uploaded whole only when the tail is
 * folded into it, once every kTailRows rows) and a fixed tail holding rows [B − 1, n) (uploaded
 * whole while rows arrive: at most kTailRows rows). Whole-buffer uploads, not update ranges:
 * ANGLE on SwiftShader slows to ~10 ms a frame after a few hundred ranged updates of a buffer.
 * Each buffer is drawn by two lines sharing it (before and after the playhead), at most three
 * of the four drawn at once.
 */
class SplitPath {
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

export class View3D {
  constructor(container) {
    this.el = container;
    this.trace = null;
    this.cols = null;
    this.colIndex = null;
    this.runId = '';
    this.thrustMax = 6;
    this.armLength = 0.23;
    this.cameraMode = 'orbit';
    this.pathFilled = 0;
    this.spin = new Float64Array(8);
    this.F = new Float64Array(8);
    this.eff = new Float64Array(8).fill(1);
    this.W = new Float64Array(3);
    this.att = new Float64Array(3);  // φ, θ, ψ
    this.wn = 0;                     // |W| [m/s²]
    this.t = NaN;
    this.index = -1;
    this.pos = new THREE.Vector3();
    this.psi = 0;
    this.target = null;
    this.webgl = false;
    this.reason = '';
    this.added = [];                 // the elements this view put into the container
    this.summaryAt = -Infinity;
    this.summaryDirty = true;
    this.legendAt = -Infinity;
    this.legendWind = '';
    this.satMask = -1;               // which arrows are drawn in the saturated colour
    this.tmpV = new THREE.Vector3();
    this.tmpM = new THREE.Matrix4();
    this.tmpC = new THREE.Color();

    linkStylesheet();
    container.classList.add('v3d');  // scopes web/css/view3d.css
    if (getComputedStyle(container).position === 'static') container.style.position = 'relative';
    const ds = this.el.dataset;
    ds.failed = '';
    ds.target = '';
    this.summary = this.#add(document.createElement('div'));
    this.summary.className = 'sr-summary';
    this.summary.id = `${container.id || 'view3d'}-summary`;  // the container's aria-describedby
    this.summary.setAttribute('aria-live', 'off');
    this.summary.textContent = this.describe();

    const canvas = document.createElement('canvas');
    const gl = createContext(canvas);
    if (!gl) {
      this.reason = 'WebGL is unavailable in this browser: no 3D view (plots and thrust bars still work)';
      const p = this.#add(document.createElement('div'));
      p.className = 'nogl';
      p.textContent = this.reason;
      ds.webgl = 'no';
      return;
    }
    try {
      this.renderer = new THREE.WebGLRenderer({ canvas, context: gl, antialias: true });
    } catch (e) {
      this.reason = `WebGL failed (${e.message}): no 3D view`;
      ds.webgl = 'no';
      return;
    }
    this.webgl = true;
    ds.webgl = 'yes';
    this.el.insertBefore(canvas, this.el.firstChild);
    this.added.push(canvas);
    canvas.setAttribute('aria-hidden', 'true');
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.#buildScene();
    this.#buildLegend();
    this.#drawHealth();
    this.resize();
  }

  /** A new run: its config gives the saturation limit and the arm length; another run id clears
   *  the rotor health and the target. */
  setRun(runId, config) {
    const id = runId ?? '';
    this.el.dataset.run = id;
    this.thrustMax = config?.plant?.thrust_max ?? 6;
    this.armLength = config?.plant?.arm ?? 0.23;
    if (id !== this.runId) {
      this.runId = id;
      this.setRotorHealth(null);
      this.setTarget(null);
    }
    if (this.webgl) {
      this.#placeArms();
      this.legendThrust.textContent = `arrow length ∝ thrust, N (full = ${num(this.thrustMax, 1)} N)`;
    }
    this.summaryDirty = true;
  }

  /**
   * The data shown. The same trace again, grown (rows appended, trace.length larger), keeps what
   * is drawn and adds the new rows at the next show(); another trace restarts the paths.
   */
  setTrace(trace) {
    const same = trace && trace === this.trace && trace.length >= this.pathFilled;
    this.trace = trace;
    if (!same) {
      this.pathFilled = 0;
      this.index = -1;
      this.t = NaN;
      this.cols = trace ? Object.fromEntries(kColumns.map((c) => [c, trace.col(c)])) : null;
      this.colIndex = trace ? Int32Array.from(kColumns, (c) => trace.col(c)) : null;
      if (this.webgl) {
        for (const g of this.paths) g.reset();
        this.refDot.visible = false;
      }
    }
    this.summaryDirty = true;
  }

  /**
   * Shows the state of row i of the trace: pose, thrusts, wind; the paths whole (every row loaded
   * so far), bright up to row i and dimmed after it.
   */
  show(i) {
    const tr = this.trace;
    if (!tr || i < 0 || i >= tr.length) return;
    this.index = i;
    const c = this.colIndex, d = tr.data;
    const at = View3D.#at;
    const t = at(d, c[0], i), x = at(d, c[1], i), y = at(d, c[2], i), z = at(d, c[3], i);
    const phi = at(d, c[4], i), theta = at(d, c[5], i), psi = at(d, c[6], i);
    const W = this.W;
    W[0] = at(d, c[10], i); W[1] = at(d, c[11], i); W[2] = at(d, c[12], i);
    for (let j = 0; j < 8; j++) this.F[j] = at(d, c[13 + j], i);
    const wn = Math.hypot(W[0], W[1], W[2]);
    this.t = t;
    this.att[0] = phi; this.att[1] = theta; this.att[2] = psi;
    this.pos.set(x, y, z);
    this.psi = psi;
    this.wn = wn;
    const ds = this.el.dataset;
    ds.t = String(t);
    ds.x = String(x); ds.y = String(y); ds.z = String(z);
    ds.phi = String(phi); ds.theta = String(theta); ds.psi = String(psi);
    ds.wind = String(wn);
    this.summaryDirty = true;
    if (!this.webgl) return;

    this.body.position.copy(this.pos);
    this.body.rotation.set(phi, theta, psi, 'ZYX');  // R = Rz(ψ) Ry(θ) Rx(φ)
    this.#placeArrows();
    this.#fillPaths(i);
    if (wn > 1e-6) {
      const dir = this.tmpV.set(W[0] / wn, W[1] / wn, W[2] / wn);
      const len = 0.4 + 0.5 * Math.min(wn, 3);
      this.wind.visible = true;
      this.wind.setDirection(dir);
      this.wind.setLength(len, 0.18, 0.1);
      this.wind.position.copy(this.pos).addScaledVector(dir, -(len + 0.45));
    } else {
      this.wind.visible = false;
    }
  }

  /**
   * Marks failed or degraded rotors: eff = 8 effectiveness values in [0, 1] (1 healthy; null: all
   * healthy). A rotor with eff < 1 gets a ring (and a cross, its disc greyed, when eff = 0) and
   * its label says "3 ✕" or "3 50%"; data-failed lists the rotors with eff < 1 ("3,5"; "" none).
   */
  setRotorHealth(eff) {
    for (let j = 0; j < 8; j++) {
      const e = Number(eff?.[j] ?? 1);
      this.eff[j] = Number.isFinite(e) ? Math.max(0, Math.min(1, e)) : 1;
    }
    const failed = [];
    for (let j = 0; j < 8; j++) if (this.eff[j] < 1) failed.push(j + 1);
    this.el.dataset.failed = failed.join(',');
    this.summaryDirty = true;
    if (this.webgl) this.#drawHealth();
  }

  /** The "move to" target, p = {x, y, z} in m, or null: a ring at it, a dashed line to the
   *  ground and a label "move to (x, y, z) m"; data-target = "x,y,z" or "". */
  setTarget(p) {
    const ok = p && [p.x, p.y, p.z].every((v) => v !== null && v !== '' && Number.isFinite(Number(v)));
    this.target = ok ? { x: Number(p.x), y: Number(p.y), z: Number(p.z) } : null;
    const tg = this.target;
    this.el.dataset.target = tg ? `${tg.x},${tg.y},${tg.z}` : '';
    this.summaryDirty = true;
    if (!this.webgl) return;
    this.targetGroup.visible = !!tg;
    if (tg) {
      const text = `(${num(tg.x, 2)}, ${num(tg.y, 2)}, ${num(tg.z, 2)}) m`;
      this.targetGroup.position.set(tg.x, tg.y, 0);
      this.targetRing.position.z = tg.z;
      this.targetLabels.setAnchor(0, 0, 0, tg.z + 0.22);
      this.targetLabels.set(0, `move to ${text}`, { fg: '#0f1720', bg: kTargetColor });
      const pos = this.targetLine.geometry.getAttribute('position');
      pos.setXYZ(1, 0, 0, tg.z);
      pos.needsUpdate = true;
      this.targetLine.computeLineDistances();
      this.legendTarget.textContent = `move-to target ${text}`;
    } else {
      this.legendTarget.textContent = 'move-to target: none';
    }
  }

  /** A short sentence of the state shown (for screen readers; also kept in .sr-summary). */
  describe() {
    if (!this.trace || !Number.isFinite(this.t)) {
      return this.el.dataset.run ? `run ${this.el.dataset.run}: no telemetry shown yet` : 'no run shown';
    }
    const deg = 180 / Math.PI, p = this.pos;
    const parts = [
      `t = ${num(this.t, 2)} s`,
      `position x ${num(p.x, 2)} m, y ${num(p.y, 2)} m, z ${num(p.z, 2)} m`,
      `roll ${num(this.att[0] * deg, 1)}°, pitch ${num(this.att[1] * deg, 1)}°, yaw ${num(this.att[2] * deg, 1)}°`,
    ];
    let lo = Infinity, hi = -Infinity, sat = 0;
    const failed = [], degraded = [];
    for (let j = 0; j < 8; j++) {
      if (this.eff[j] <= 0) { failed.push(j + 1); continue; }
      if (this.eff[j] < 1) degraded.push(`${j + 1} at ${Math.round(this.eff[j] * 100)}%`);
      lo = Math.min(lo, this.F[j]);
      hi = Math.max(hi, this.F[j]);
      if (this.F[j] >= 0.999 * this.thrustMax) sat++;
    }
    if (lo <= hi) parts.push(num(lo, 1) === num(hi, 1) ? `thrusts ${num(lo, 1)} N` : `thrusts ${num(lo, 1)}–${num(hi, 1)} N`);
    if (sat) parts.push(`${sat} rotor${sat > 1 ? 's' : ''} saturated`);
    if (failed.length) parts.push(`${list(failed)} failed`);
    if (degraded.length) parts.push(`${degraded.length === 1 ? 'rotor' : 'rotors'} ${degraded.join(', ')}`);
    parts.push(this.wn > 1e-6 ? `wind ${num(this.wn, 2)} m/s²` : 'no wind');
    const tg = this.target;
    if (tg) parts.push(`moving to (${num(tg.x, 2)}, ${num(tg.y, 2)}, ${num(tg.z, 2)}) m`);
    return parts.join('; ');
  }

  setCamera(mode) {
    this.cameraMode = mode === 'follow' ? 'follow' : 'orbit';
    if (!this.webgl) return;
    this.controls.enabled = this.cameraMode === 'orbit';
    if (this.cameraMode === 'orbit') {
      this.controls.target.copy(this.pos);
      this.camera.position.copy(this.pos).add(kOrbitOffset);
      this.controls.update();
    }
  }

  /** Advances the animation by dt wall seconds and draws; keeps the text summary current. */
  frame(dt) {
    const now = performance.now();
    if (this.summaryDirty && now - this.summaryAt >= kSummaryEveryMs) {
      this.summary.textContent = this.describe();
      this.summaryAt = now;
      this.summaryDirty = false;
    }
    if (!this.webgl) return;
    if (now - this.legendAt >= kLegendEveryMs) {
      const w = this.wn > 1e-6 ? `wind ${num(this.wn, 2)} m/s²` : 'wind (none now)';
      if (w !== this.legendWind) { this.legendWindText.textContent = w; this.legendWind = w; }
      this.legendAt = now;
    }
    const m = this.tmpM, r = this.rotorXY;
    for (let j = 0; j < 8; j++) {
      const rate = kSpinPerSqrtN * Math.sqrt(Math.max(0, this.F[j]));
      this.spin[j] = (this.spin[j] + kSpin[j] * rate * dt) % (2 * Math.PI);
      m.makeRotationZ(this.spin[j]).setPosition(r[2 * j], r[2 * j + 1], kDiscZ[j] + (j % 2 ? -0.004 : 0.004));
      this.blades.setMatrixAt(j, m);
    }
    this.blades.instanceMatrix.needsUpdate = true;
    if (this.cameraMode === 'follow') {
      const want = this.tmpV.set(-Math.cos(this.psi) * 1.8, -Math.sin(this.psi) * 1.8, 0.9).add(this.pos);
      this.camera.position.lerp(want, Math.min(1, dt * 4));
      this.camera.lookAt(this.pos);
    } else {
      // The orbit camera keeps its angle and distance (the user's) and tracks the craft.
      const d = this.tmpV.copy(this.pos).sub(this.controls.target).multiplyScalar(Math.min(1, dt * 2));
      this.controls.target.add(d);
      this.camera.position.add(d);
      this.controls.update();
    }
    for (const l of this.labelSets) l.update();
    this.renderer.render(this.scene, this.camera);
  }

  resize() {
    if (!this.webgl) return;
    const w = Math.max(1, this.el.clientWidth), h = Math.max(1, this.el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.viewport.value.set(w, h);
  }

  dispose() {
    if (this.webgl) {
      this.controls.dispose();
      for (const l of this.labelSets) l.dispose();
      this.scene.traverse((o) => {
        o.geometry?.dispose();
        if (o.material) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => m.dispose());
      });
      this.renderer.dispose();
    }
    for (const e of this.added) e.remove();
    this.added = [];
    this.el.classList.remove('v3d');
  }

  static #at(d, c, i) { return c >= 0 ? d[c][i] : 0; }

  #add(node) {
    this.el.appendChild(node);
    this.added.push(node);
    return node;
  }

  #buildScene() {
    const scene = this.scene = new THREE.Scene();
    scene.background = new THREE.Color(kBackground);
    const camera = this.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 200);
    camera.up.set(0, 0, 1);
    camera.position.copy(kOrbitOffset).add(new THREE.Vector3(0, 0, 0.3));
    this.controls = new OrbitControls(camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 0.3);
    this.controls.enableDamping = true;
    this.controls.update();
    this.viewport = { value: new THREE.Vector2(1, 1) };
    this.labelSets = [];

    scene.add(new THREE.HemisphereLight(0xdde8ff, 0x334455, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, -4, 8);
    scene.add(sun);

    this.#buildGround(scene);
    this.#buildBody(scene);

    // Paths: the whole trace loaded so far; bright up to the row shown, dimmed after it.
    this.flown = new SplitPath(new THREE.LineBasicMaterial({ color: kFlownColor }),
      new THREE.LineBasicMaterial({ color: kFlownColor, transparent: true, opacity: 0.4 }), false);
    this.ref = new SplitPath(
      new THREE.LineDashedMaterial({ color: kRefColor, dashSize: 0.08, gapSize: 0.05, transparent: true, opacity: 0.9 }),
      new THREE.LineDashedMaterial({ color: kRefColor, dashSize: 0.08, gapSize: 0.05, transparent: true, opacity: 0.4 }), true);
    this.paths = [this.flown, this.ref];
    scene.add(...this.flown.objects, ...this.ref.objects);
    this.refDist = new Float32Array(4096);  // the reference's cumulative length per row (its dashes)
    this.refDot = new THREE.Mesh(new THREE.SphereGeometry(0.035, 12, 8), new THREE.MeshBasicMaterial({ color: kRefColor }));
    this.refDot.visible = false;
    scene.add(this.refDot);

    this.wind = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, kWindColor, 0.18, 0.1);
    this.wind.visible = false;
    scene.add(this.wind);

    // The "move to" target: a ring at it, a dashed line down to the ground, a label.
    const tg = this.targetGroup = new THREE.Group();
    const tmat = new THREE.MeshBasicMaterial({ color: kTargetColor, side: THREE.DoubleSide });
    this.targetRing = new THREE.Mesh(new THREE.RingGeometry(0.16, 0.2, 40), tmat);
    tg.add(this.targetRing);
    const lg = new THREE.BufferGeometry();
    lg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
    this.targetLine = new THREE.Line(lg, new THREE.LineDashedMaterial({ color: kTargetColor, dashSize: 0.1, gapSize: 0.07 }));
    this.targetLine.frustumCulled = false;
    tg.add(this.targetLine);
    this.targetLabels = this.#labels(tg);
    this.targetLabels.add([0, 0, 0], { px: 13, center: [0.5, 0] });
    tg.visible = false;
    scene.add(tg);
  }

  #labels(parent) {
    const set = new LabelSet(this.viewport);
    parent.add(set.mesh);
    this.labelSets.push(set);
    return set;
  }

  /**
   * The airframe, in the body frame (scaled by kModelScale): hub, nose, arms, motors, rotor discs
   * in the rotors' colours, blades, body axes (X red forward, Y green left, Z blue up), a thrust
   * arrow per rotor, failure marks and the rotor numbers. Repeated parts are instanced: a handful
   * of draw calls for the whole craft.
   */
  #buildBody(scene) {
    const body = this.body = new THREE.Group();
    const lambert = (color) => new THREE.MeshLambertMaterial({ color });
    const basic = (opts = {}) => new THREE.MeshBasicMaterial({ color: 0xffffff, ...opts });
    const instanced = (geo, mat, n) => {
      const m = new THREE.InstancedMesh(geo, mat, n);
      m.frustumCulled = false;
      m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      body.add(m);
      return m;
    };
    const hub = new THREE.Mesh(new THREE.CylinderGeometry(0.06, 0.07, 0.05, 16).rotateX(Math.PI / 2), lambert(0xcbd5e0));
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.025, 0.06, 10).rotateZ(-Math.PI / 2), lambert(0xf56565));
    nose.position.set(0.09, 0, 0);
    body.add(hub, nose);
    const armMat = lambert(0x718096);
    this.armMesh = instanced(new THREE.BoxGeometry(1, 0.02, 0.02), armMat, 4);
    this.motors = instanced(new THREE.CylinderGeometry(0.015, 0.015, 2 * kPairGap + 0.01, 8).rotateX(Math.PI / 2), armMat, 4);
    this.discs = instanced(new THREE.CylinderGeometry(kRotorRadius, kRotorRadius, 0.004, 28).rotateX(Math.PI / 2),
      basic({ transparent: true, opacity: 0.72, depthWrite: false }), 8);
    this.blades = instanced(new THREE.BoxGeometry(2 * kRotorRadius, 0.016, 0.006), lambert(0xf7fafc), 8);
    // Thrust arrows along body +z from each rotor's disc: shafts scaled to F_j, heads on top.
    this.shafts = instanced(new THREE.CylinderGeometry(0.006, 0.006, 1, 8).translate(0, 0.5, 0).rotateX(Math.PI / 2), basic(), 8);
    this.heads = instanced(new THREE.ConeGeometry(0.017, kArrowHead, 12).translate(0, kArrowHead / 2, 0).rotateX(Math.PI / 2), basic(), 8);
    // Failed or degraded: a ring around the disc; a cross over it when failed.
    const faultMat = basic({ color: kFaultColor });
    this.rings = instanced(new THREE.TorusGeometry(kRotorRadius * 1.25, 0.01, 5, 32), faultMat, 8);
    this.crosses = instanced(new THREE.BoxGeometry(2.1 * kRotorRadius, 0.016, 0.008), faultMat, 16);
    for (let j = 0; j < 8; j++) {
      this.discs.setColorAt(j, this.tmpC.set(kRotorColors[j]));
      this.shafts.setColorAt(j, this.tmpC);
      this.heads.setColorAt(j, this.tmpC);
    }
    // Body axes: three short lines (X red forward, Y green left, Z blue up; the nose marks forward).
    const ag = new THREE.BufferGeometry();
    ag.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 0.3, 0, 0, 0, 0, 0, 0, 0.22, 0, 0, 0, 0, 0, 0, 0.22], 3));
    ag.setAttribute('color', new THREE.Float32BufferAttribute([0xf56565, 0x48bb78, 0x4299e1].flatMap((h) => {
      const c = new THREE.Color(h);
      return [c.r, c.g, c.b, c.r, c.g, c.b];
    }), 3));
    body.add(new THREE.LineSegments(ag, new THREE.LineBasicMaterial({ vertexColors: true })));
    // Rotor numbers beside each disc, outward; the top rotor's label above, the bottom one's below.
    this.rotorLabels = this.#labels(body);
    for (let j = 0; j < 8; j++) this.rotorLabels.add([0, 0, 0], { px: 13, center: j % 2 ? [0.5, 1.1] : [0.5, -0.1] });

    body.scale.setScalar(kModelScale);
    scene.add(body);
    this.rotorXY = new Float64Array(16);
    this.#placeArms();
  }

  /** The ground: a 1 m grid, world axes x, y, z with a tick at each metre, labelled. */
  #buildGround(scene) {
    const grid = new THREE.GridHelper(2 * kGridHalf, 2 * kGridHalf, 0x3a4759, 0x243040);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in XZ; the ground is XY
    scene.add(grid);
    const labels = this.#labels(scene);
    const pts = [], cols = [];
    const c = new THREE.Color();
    const seg = (a, b) => {
      pts.push(...a, ...b);
      cols.push(c.r, c.g, c.b, c.r, c.g, c.b);
    };
    const axes = [['x', [1, 0, 0], [0, 1, 0]], ['y', [0, 1, 0], [1, 0, 0]], ['z', [0, 0, 1], [0.7, -0.7, 0]]];
    for (const [name, u, side] of axes) {
      c.set(kAxisColors[name]);
      seg([0, 0, 0], u.map((v) => v * kAxisLength));
      for (let m = 1; m < kAxisLength; m++) {
        const p = u.map((v) => v * m);
        seg(p.map((v, i) => v - side[i] * 0.07), p.map((v, i) => v + side[i] * 0.07));
        labels.set(labels.add(p, { px: 11, bold: false, center: name === 'z' ? [1.2, 0.5] : [0.5, 1.15] }),
          `${m}`, { fg: '#cbd5e0', bg: '' });
      }
      labels.set(labels.add(u.map((v) => v * (kAxisLength + 0.3)), { px: 14 }), `${name} [m]`,
        { fg: kAxisColors[name], bg: 'rgba(15, 23, 32, 0.75)' });
    }
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(cols, 3));
    const axesLines = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ vertexColors: true }));
    axesLines.position.z = 0.002;  // above the grid
    scene.add(axesLines);
  }

  /** The legend overlay (bottom-left): what each colour and mark means, the grid's scale. */
  #buildLegend() {
    const box = this.#add(document.createElement('details'));
    box.className = 'v3d-legend';
    // Open where it leaves room for the craft (a large view, a projector); a click opens it anywhere.
    box.open = (this.el.clientHeight || 0) >= 520;
    box.dataset.testid = 'view3d-legend';
    const sum = document.createElement('summary');
    sum.textContent = 'legend';
    box.appendChild(sum);
    const ul = document.createElement('ul');
    box.appendChild(ul);
    const item = (swatchClass, color, text, cls = '') => {
      const li = document.createElement('li');
      if (cls) li.className = cls;
      const sw = document.createElement('span');
      sw.className = `sw ${swatchClass}`;
      sw.style.setProperty('--c', color);
      sw.setAttribute('aria-hidden', 'true');
      const tx = document.createElement('span');
      tx.textContent = text;
      li.append(sw, tx);
      ul.appendChild(li);
      return { li, tx };
    };
    item('line', kFlownColor, 'flown path');
    item('dash', kRefColor, 'reference path');
    item('dim', kFlownColor, 'after the playhead');
    this.legendWindText = item('arrow', kWindColor, 'wind (none now)').tx;
    this.legendTarget = item('ring', kTargetColor, 'move-to target: none').tx;
    const th = item('thrust', kRotorColors[0], '');
    this.legendThrust = th.tx;
    this.legendThrust.textContent = `arrow length ∝ thrust, N (full = ${num(this.thrustMax, 1)} N)`;
    const sat = document.createElement('span');
    sat.className = 'sat';
    sat.style.setProperty('--c', kSaturatedColor);
    sat.textContent = 'saturated';
    th.li.appendChild(sat);
    const rot = document.createElement('li');
    rot.className = 'rotors';
    const lead = document.createElement('span');
    lead.textContent = 'rotor colours = bars';
    rot.appendChild(lead);
    for (let j = 0; j < 8; j++) {
      const s = document.createElement('span');
      s.className = 'rotor';
      s.style.setProperty('--c', kRotorColors[j]);
      s.textContent = String(j + 1);
      rot.appendChild(s);
    }
    ul.appendChild(rot);
    item('grid', '#5a6b82', 'grid: 1 m');
    this.legendFault = item('fault', kFaultColor, 'rotor failed, ◯ degraded').li;
    this.legendFault.hidden = true;
  }

  /** Labels, discs and marks from the rotors' effectiveness. */
  #drawHealth() {
    const m = this.tmpM, r = this.rotorXY;
    let rings = 0, crosses = 0;  // only the marked rotors' instances are drawn
    for (let j = 0; j < 8; j++) {
      const e = this.eff[j], n = j + 1, failed = e <= 0, weak = e < 1;
      this.discs.setColorAt(j, this.tmpC.set(failed ? kFailedDisc : kRotorColors[j]));
      const x = r[2 * j], y = r[2 * j + 1], z = kDiscZ[j] + (j % 2 ? -0.008 : 0.008);
      if (weak) this.rings.setMatrixAt(rings++, m.makeTranslation(x, y, z));
      if (failed) {
        for (const a of [Math.PI / 4, -Math.PI / 4]) this.crosses.setMatrixAt(crosses++, m.makeRotationZ(a).setPosition(x, y, z));
      }
      if (weak) {
        this.rotorLabels.set(j, failed ? `${n} ✕` : `${n} ${Math.round(e * 100)}%`, { fg: '#ffffff', bg: kFaultColor, border: kRotorColors[j] });
      } else {
        this.rotorLabels.set(j, String(n), { fg: '#ffffff', border: kRotorColors[j] });
      }
    }
    this.rings.count = rings;
    this.crosses.count = crosses;
    this.rings.visible = rings > 0;
    this.crosses.visible = crosses > 0;
    this.rings.instanceMatrix.needsUpdate = this.crosses.instanceMatrix.needsUpdate = true;
    this.discs.instanceColor.needsUpdate = true;
    const any = rings > 0;
    if (this.legendFault) this.legendFault.hidden = !any;
  }

  /** Arm lengths, rotor positions and everything placed at the rotors (not the spinning blades). */
  #placeArms() {
    const l = this.armLength, m = this.tmpM, r = this.rotorXY;
    for (let a = 0; a < 4; a++) {
      const ang = kArmAngle[a], ca = Math.cos(ang), sa = Math.sin(ang);
      m.makeRotationZ(ang).scale(this.tmpV.set(l, 1, 1)).setPosition(ca * l / 2, sa * l / 2, 0);
      this.armMesh.setMatrixAt(a, m);
      this.motors.setMatrixAt(a, m.makeTranslation(ca * l, sa * l, 0));
      for (let k = 0; k < 2; k++) {
        const j = 2 * a + k;
        r[2 * j] = ca * l;
        r[2 * j + 1] = sa * l;
        this.discs.setMatrixAt(j, m.makeTranslation(ca * l, sa * l, kDiscZ[j]));
        const lr = l + kRotorRadius + 0.08;
        this.rotorLabels.setAnchor(j, ca * lr, sa * lr, kDiscZ[j]);
      }
    }
    for (const o of [this.armMesh, this.motors, this.discs]) o.instanceMatrix.needsUpdate = true;
    this.#placeArrows();
    this.#drawHealth();
  }

  /** Each thrust arrow's length from F_j / thrust_max; the saturated colour at F_j ≥ 0.999 max. */
  #placeArrows() {
    const fmax = this.thrustMax > 0 ? this.thrustMax : 6, m = this.tmpM, r = this.rotorXY;
    let mask = 0;
    for (let j = 0; j < 8; j++) {
      const a = Math.floor(j / 2), side = j % 2 ? -kArrowSide : kArrowSide;  // along the tangent
      const x = r[2 * j] - Math.sin(kArmAngle[a]) * side, y = r[2 * j + 1] + Math.cos(kArmAngle[a]) * side;
      const len = kArrowFull * Math.min(1.2, Math.max(0, this.F[j] / fmax));
      const on = len > 0.004;
      const head = on ? Math.min(kArrowHead, len * 0.6) : 0;
      this.shafts.setMatrixAt(j, m.makeScale(on ? 1 : 0, on ? 1 : 0, len - head).setPosition(x, y, kDiscZ[j]));
      this.heads.setMatrixAt(j, m.makeScale(on ? 1 : 0, on ? 1 : 0, head / kArrowHead).setPosition(x, y, kDiscZ[j] + len - head));
      if (this.F[j] >= 0.999 * fmax) mask |= 1 << j;
    }
    this.shafts.instanceMatrix.needsUpdate = this.heads.instanceMatrix.needsUpdate = true;
    if (mask !== this.satMask) {
      this.satMask = mask;
      for (let j = 0; j < 8; j++) {
        this.tmpC.set(mask & (1 << j) ? kSaturatedColor : kRotorColors[j]);
        this.shafts.setColorAt(j, this.tmpC);
        this.heads.setColorAt(j, this.tmpC);
      }
      this.shafts.instanceColor.needsUpdate = this.heads.instanceColor.needsUpdate = true;
    }
  }

  /** Copies the rows loaded since the last call into the paths, then splits them at row i. */
  #fillPaths(i) {
    const tr = this.trace, c = this.cols, d = tr.data, n = tr.length;
    const X = d[c.x], Y = d[c.y], Z = d[c.z];
    const Xd = c.x_d >= 0 ? d[c.x_d] : X, Yd = c.y_d >= 0 ? d[c.y_d] : Y, Zd = c.z_d >= 0 ? d[c.z_d] : Z;
    const from = this.pathFilled;
    if (from < n) {
      if (this.refDist.length < n) {
        let cap = this.refDist.length;
        while (cap < n) cap *= 2;
        const grown = new Float32Array(cap);
        grown.set(this.refDist);
        this.refDist = grown;
      }
      const D = this.refDist;
      let acc = from > 0 ? D[from - 1] : 0;
      for (let k = from; k < n; k++) {
        if (k > 0) {
          const s = Math.hypot(Xd[k] - Xd[k - 1], Yd[k] - Yd[k - 1], Zd[k] - Zd[k - 1]);
          if (Number.isFinite(s)) acc += s;
        }
        D[k] = acc;
      }
      this.flown.append(X, Y, Z, null, from, n);
      this.ref.append(Xd, Yd, Zd, D, from, n);
      this.pathFilled = n;
    }
    this.flown.split(i);
    this.ref.split(i);
    this.refDot.visible = c.x_d >= 0 && Number.isFinite(Xd[i]);
    this.refDot.position.set(Xd[i], Yd[i], Zd[i]);
  }
}
