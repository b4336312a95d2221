// The 3D view (three.js): the coaxial octorotor (four arms at 45°, eight rotors in their identity
// colours, the colours of the thrust bars and the thrust plot, each numbered and spinning with its
// sign, a thrust arrow per rotor scaled to its force, a failed or degraded rotor marked), body
// axes, the whole flown and reference paths with the part after the playhead dimmed, a 1 m ground
// grid with labelled world axes, a wind arrow while W ≠ 0, a "move to" target, a legend, an orbit
// camera and a follow camera. World frame = the inertial frame (x, y horizontal, z up), so
// camera.up is +z. Without WebGL the view keeps its state (data-t, data-run, pose, data-failed,
// data-target, describe(), the screen-reader summary) and says so; the rest of the page works.
//
// Per frame the view allocates nothing and draws ~20 calls: the rotors' parts are instanced, the
// labels are one mesh per group over a canvas atlas redrawn only when a text changes (a rotor's
// health, the target), and the paths copy only the rows added since the last show() into
// preallocated buffers that grow by doubling (SplitPath says how they are uploaded).
import * as THREE from 'three';
import { drawHealth, placeArms, placeArrows, spinBlades } from './airframe.js';
import { buildLegend, num } from './legend.js';
import { fillPaths } from './paths.js';
import { buildScene, kOrbitOffset, kTargetColor } from './scene.js';

const kSummaryEveryMs = 500;
// The default framing: the craft (arms, rotors and their labels, kFrameMargin beyond the arm)
// spans kFrameFill of the view's smaller side, seen from kOrbitOffset's direction, as the follow
// camera shows it; the orbit camera keeps it there until the user moves the camera.
const kFrameFill = 0.58;
const kFrameFlat = 0.7;           // the craft's height on screen over its width (its labels, its arrows), seen from 25° up
const kFrameMargin = 0.22;        // m beyond the arm: the rotor (0.1 m) and its number label
const kTrackRate = 6;             // 1/s: how fast the orbit camera catches up with the craft
const kTargetNear = 0.6;          // m: a craft this close to its "move to" target has arrived      // the screen-reader summary is rewritten at most this often
const kLegendEveryMs = 250;       // the legend's wind value likewise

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


function list(nums) {
  return nums.length === 1 ? `rotor ${nums[0]}` : `rotors ${nums.join(', ')}`;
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
    this.userMoved = false;          // the user turned or zoomed the orbit camera: keep it
    this.legendShift = 0;            // px the picture is moved up, clear of the open legend
    this.snap = true;                // the next frame puts the camera on the craft at once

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
    buildScene(this);
    buildLegend(this, (node) => this.#add(node));
    this.controls.addEventListener('start', () => { this.userMoved = true; });
    this.legend = this.el.querySelector('.v3d-legend');
    this.legend?.addEventListener('toggle', () => this.resize());
    drawHealth(this);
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
      placeArms(this);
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
      this.snap = true;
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
    placeArrows(this);
    fillPaths(this, i);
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
    this.#placeTargetLabel();
  }

  // The "move to" label sits above the target's ring while the craft is on its way, and at the
  // foot of its line on the ground once the craft has arrived (else it would cover the craft);
  // a target that low is named by the legend only.
  #placeTargetLabel() {
    const tg = this.target;
    if (!tg || !this.targetText) return;
    const arrived = Math.hypot(this.pos.x - tg.x, this.pos.y - tg.y, this.pos.z - tg.z) < kTargetNear;
    const where = !arrived ? 'above' : tg.z > 2 * kTargetNear ? 'ground' : 'none';
    if (where === this.targetWhere) return;
    this.targetWhere = where;
    const L = this.targetLabels, it = L.items[0];
    it.center = where === 'ground' ? [0.5, 1.1] : [0.5, 0];
    L.setAnchor(0, 0, 0, where === 'ground' ? 0 : tg.z + 0.22);
    L.set(0, where === 'none' ? '' : this.targetText, { fg: '#0f1720', bg: kTargetColor });
    L.dirty = true;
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
    if (this.webgl) drawHealth(this);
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
      this.targetText = `move to ${text}`;
      this.targetWhere = '';
      this.#placeTargetLabel();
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
      this.userMoved = false;
      this.#frameCraft();
    }
  }

  /** The default framing (kFrameFill): the orbit camera on the craft, at the distance that makes it that large. */
  #frameCraft() {
    const c = this.camera;
    const half = Math.tan((c.fov * Math.PI) / 360);
    // The part of the view the open legend leaves free (resize() shifts the picture into it).
    const free = Math.max(0.5, 1 - this.legendShift / Math.max(1, this.el.clientHeight));
    // Seen from kOrbitOffset's height the craft is kFrameFlat as high as it is wide: its width
    // fits the view's width, its height the free height, each to kFrameFill.
    const r = this.armLength + kFrameMargin;
    const d = Math.max(r / (kFrameFill * half * c.aspect), (kFrameFlat * r) / (kFrameFill * half * free));
    this.controls.target.copy(this.pos);
    c.position.copy(kOrbitOffset).setLength(d).add(this.pos);
    this.controls.update();
  }

  /**
   * Where the craft is on the canvas (CSS px from its top-left): the box around its rotors and
   * their labels, and the canvas's size; null without WebGL. For tests and for a look at the framing.
   */
  craftOnScreen() {
    if (!this.webgl) return null;
    const w = this.el.clientWidth, h = this.el.clientHeight, r = this.armLength + kFrameMargin;
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const p = new THREE.Vector3();
    for (let k = 0; k < 16; k++) {
      const a = (k * Math.PI) / 8;
      p.set(this.pos.x + r * Math.cos(a), this.pos.y + r * Math.sin(a), this.pos.z + (k % 2 ? 0.12 : -0.06)).project(this.camera);
      const sx = ((p.x + 1) / 2) * w, sy = ((1 - p.y) / 2) * h;
      x0 = Math.min(x0, sx); x1 = Math.max(x1, sx); y0 = Math.min(y0, sy); y1 = Math.max(y1, sy);
    }
    return { x0, y0, x1, y1, w, h };
  }

  /** The "move to" label's box on the canvas (CSS px), or null when it is not drawn. */
  targetLabelOnScreen() {
    const it = this.targetLabels?.items[0];
    if (!this.webgl || !this.targetGroup.visible || !it?.text || !it.w) return null;
    const w = this.el.clientWidth, h = this.el.clientHeight;
    const p = new THREE.Vector3(...it.anchor);
    this.targetGroup.localToWorld(p).project(this.camera);
    const sx = ((p.x + 1) / 2) * w, sy = ((1 - p.y) / 2) * h;
    const [cx, cy] = it.center;
    return { x0: sx - cx * it.w, x1: sx + (1 - cx) * it.w, y0: sy - (1 - cy) * it.h, y1: sy + cy * it.h };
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
    spinBlades(this, dt);
    if (this.cameraMode === 'follow') {
      const want = this.tmpV.set(-Math.cos(this.psi) * 1.8, -Math.sin(this.psi) * 1.8, 0.9).add(this.pos);
      this.camera.position.lerp(want, Math.min(1, dt * 4));
      this.camera.lookAt(this.pos);
    } else {
      // The orbit camera keeps its angle and distance (the default framing's, or the user's)
      // and tracks the craft; a new run (or the first frame) puts it on the craft at once.
      if (this.snap && !this.userMoved && Number.isFinite(this.t)) this.#frameCraft();
      const d = this.tmpV.copy(this.pos).sub(this.controls.target).multiplyScalar(this.snap ? 1 : Math.min(1, dt * kTrackRate));
      if (Number.isFinite(this.t)) this.snap = false;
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
    // The craft is centred in what the open legend (bottom-left) leaves of the view: the picture
    // moves up by half the legend's height.
    this.legendShift = this.legend?.open ? Math.min(h / 2, this.legend.offsetHeight + 6) : 0;
    if (this.legendShift > 0) this.camera.setViewOffset(w, h, 0, this.legendShift / 2, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
    this.viewport.value.set(w, h);
    this.#reserveCaption();
    if (this.cameraMode === 'orbit' && !this.userMoved) this.#frameCraft();
  }

  /**
   * The caption over the view's top left ("no run selected", "t = 1.23 s"): the labels keep out
   * of its box, as wide as its widest text ("t = 123.45 s" or the idle line) and a margin.
   */
  #reserveCaption() {
    const cap = this.el.parentElement?.querySelector('.view-overlay');
    if (!cap || !this.reserve) return;
    const at = this.el.getBoundingClientRect(), r = cap.getBoundingClientRect();
    const px = parseFloat(getComputedStyle(cap).fontSize) || 16;
    const w = Math.max(r.width, 7.5 * px);
    this.reserve.value.set(r.left - at.left - 4, r.top - at.top - 2, r.left - at.left + w + 6, r.bottom - at.top + 4);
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
}
