// The 3D view (three.js): the coaxial octorotor (four arms at 45°, eight rotors shaded by thrust,
// spinning with their sign, body axes), the flown and the reference paths, a ground grid, a wind
// arrow while W ≠ 0, an orbit camera and a follow camera. World frame = the inertial frame
// (x, y horizontal, z up), so camera.up is +z. Without WebGL the view keeps its state (data-t,
// data-run, pose attributes) and says so; the rest of the page works.
//
// Airframe (MODEL_AND_CONTROL.md §2): arm 1 rotors 1, 2 front-right (+x, −y); arm 2 rotors 3, 4
// rear-right; arm 3 rotors 5, 6 rear-left; arm 4 rotors 7, 8 front-left; 2, 3, 6, 7 spin CW seen
// from above, the others CCW. The odd rotor of each pair is drawn on top.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const kArmAngle = [-Math.PI / 4, -3 * Math.PI / 4, 3 * Math.PI / 4, Math.PI / 4];
const kSpin = [+1, -1, -1, +1, +1, -1, -1, +1];  // +1: CCW seen from above (positive about +z)
const kModelScale = 1.5;          // drawn larger than life so it reads at room scale
const kRotorRadius = 0.1;
const kPairGap = 0.035;           // half the vertical gap of a coaxial pair [m]
const kSpinPerSqrtN = 9;          // displayed spin rate [rad/s] per √N (real rotors are far faster)

function createContext(canvas) {
  try {
    return canvas.getContext('webgl2', { antialias: true, powerPreference: 'low-power' });
  } catch {
    return null;
  }
}

export class View3D {
  constructor(container) {
    this.el = container;
    this.trace = null;
    this.thrustMax = 6;
    this.armLength = 0.23;
    this.cameraMode = 'orbit';
    this.pathFilled = 0;
    this.spin = new Float64Array(8);
    this.F = new Float64Array(8);
    this.index = -1;
    this.pos = new THREE.Vector3();
    this.psi = 0;
    this.webgl = false;
    this.reason = '';

    const canvas = document.createElement('canvas');
    const gl = createContext(canvas);
    if (!gl) {
      this.reason = 'WebGL is unavailable in this browser: no 3D view (plots and thrust bars still work)';
      const p = document.createElement('div');
      p.className = 'nogl';
      p.textContent = this.reason;
      this.el.appendChild(p);
      this.el.dataset.webgl = 'no';
      return;
    }
    try {
      this.renderer = new THREE.WebGLRenderer({ canvas, context: gl, antialias: true });
    } catch (e) {
      this.reason = `WebGL failed (${e.message}): no 3D view`;
      this.el.dataset.webgl = 'no';
      return;
    }
    this.webgl = true;
    this.el.dataset.webgl = 'yes';
    this.el.appendChild(canvas);
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.#buildScene();
    this.resize();
  }

  /** A new run: its config gives the saturation limit and the arm length. */
  setRun(runId, config) {
    this.el.dataset.run = runId ?? '';
    this.thrustMax = config?.plant?.thrust_max ?? 6;
    this.armLength = config?.plant?.arm ?? 0.23;
    if (this.webgl) this.#placeArms();
  }

  /** The data shown; a new trace restarts the paths. */
  setTrace(trace) {
    this.trace = trace;
    this.pathFilled = 0;
    this.index = -1;
    this.cols = trace ? Object.fromEntries(
      ['t', 'x', 'y', 'z', 'phi', 'theta', 'psi', 'x_d', 'y_d', 'z_d', 'W1', 'W2', 'W3',
        'F1', 'F2', 'F3', 'F4', 'F5', 'F6', 'F7', 'F8'].map((c) => [c, trace.col(c)])) : null;
    if (this.webgl) {
      this.flown.geometry.setDrawRange(0, 0);
      this.ref.geometry.setDrawRange(0, 0);
    }
  }

  /** Shows the state of row i of the trace (pose, thrusts, paths up to it, wind). */
  show(i) {
    const tr = this.trace;
    if (!tr || i < 0 || i >= tr.length) return;
    this.index = i;
    const c = this.cols, d = tr.data;
    const get = (k) => (c[k] >= 0 ? d[c[k]][i] : 0);
    const t = get('t'), x = get('x'), y = get('y'), z = get('z');
    const phi = get('phi'), theta = get('theta'), psi = get('psi');
    for (let j = 0; j < 8; j++) this.F[j] = get(`F${j + 1}`);
    const w = [get('W1'), get('W2'), get('W3')];
    this.pos.set(x, y, z);
    this.psi = psi;
    const ds = this.el.dataset;
    ds.t = String(t);
    ds.x = String(x); ds.y = String(y); ds.z = String(z);
    ds.phi = String(phi); ds.theta = String(theta); ds.psi = String(psi);
    ds.wind = String(Math.hypot(w[0], w[1], w[2]));
    if (!this.webgl) return;

    this.body.position.copy(this.pos);
    this.body.rotation.set(phi, theta, psi, 'ZYX');  // R = Rz(ψ) Ry(θ) Rx(φ)
    for (let j = 0; j < 8; j++) {
      const f = Math.max(0, Math.min(1, this.F[j] / this.thrustMax));
      this.discs[j].material.color.setHSL(0.62 * (1 - f), 0.85, 0.3 + 0.3 * f);
    }
    this.#fillPaths(i);
    const wn = Math.hypot(w[0], w[1], w[2]);
    if (wn > 1e-6) {
      const dir = new THREE.Vector3(w[0] / wn, w[1] / wn, w[2] / wn);
      const len = 0.4 + 0.5 * Math.min(wn, 3);
      this.wind.visible = true;
      this.wind.setDirection(dir);
      this.wind.setLength(len, 0.18, 0.1);
      this.wind.position.copy(this.pos).addScaledVector(dir, -(len + 0.45));
    } else {
      this.wind.visible = false;
    }
  }

  setCamera(mode) {
    this.cameraMode = mode === 'follow' ? 'follow' : 'orbit';
    if (!this.webgl) return;
    this.controls.enabled = this.cameraMode === 'orbit';
    if (this.cameraMode === 'orbit') {
      this.controls.target.copy(this.pos);
      this.camera.position.copy(this.pos).add(new THREE.Vector3(-1.6, -2.6, 1.3));
      this.controls.update();
    }
  }

  /** Advances the animation by dt wall seconds and draws. */
  frame(dt) {
    if (!this.webgl) return;
    for (let j = 0; j < 8; j++) {
      const rate = kSpinPerSqrtN * Math.sqrt(Math.max(0, this.F[j]));
      this.spin[j] = (this.spin[j] + kSpin[j] * rate * dt) % (2 * Math.PI);
      this.blades[j].rotation.z = this.spin[j];
    }
    if (this.cameraMode === 'follow') {
      const back = new THREE.Vector3(-Math.cos(this.psi) * 1.8, -Math.sin(this.psi) * 1.8, 0.9);
      const want = this.pos.clone().add(back);
      this.camera.position.lerp(want, Math.min(1, dt * 4));
      this.camera.lookAt(this.pos);
    } else {
      // The orbit camera keeps its angle and distance (the user's) and tracks the craft.
      const d = this.pos.clone().sub(this.controls.target).multiplyScalar(Math.min(1, dt * 2));
      this.controls.target.add(d);
      this.camera.position.add(d);
      this.controls.update();
    }
    this.renderer.render(this.scene, this.camera);
  }

  resize() {
    if (!this.webgl) return;
    const w = Math.max(1, this.el.clientWidth), h = Math.max(1, this.el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  dispose() {
    if (!this.webgl) return;
    this.controls.dispose();
    this.scene.traverse((o) => {
      o.geometry?.dispose();
      if (o.material) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => m.dispose());
    });
    this.renderer.dispose();
  }

  #buildScene() {
    const scene = this.scene = new THREE.Scene();
    scene.background = new THREE.Color(0x0f1720);
    const camera = this.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 200);
    camera.up.set(0, 0, 1);
    camera.position.set(-1.6, -2.6, 1.6);
    this.controls = new OrbitControls(camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 0.3);
    this.controls.enableDamping = true;
    this.controls.update();

    scene.add(new THREE.HemisphereLight(0xdde8ff, 0x334455, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, -4, 8);
    scene.add(sun);

    const grid = new THREE.GridHelper(12, 24, 0x4a5a70, 0x26313f);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in XZ; the ground is XY
    scene.add(grid);
    const world = new THREE.AxesHelper(0.6);
    scene.add(world);

    // Body: hub, arms, rotors, body axes (X red forward, Y green left, Z blue up).
    const body = this.body = new THREE.Group();
    const hub = new THREE.Mesh(new THREE.CylinderGeometry(0.06, 0.07, 0.05, 16),
      new THREE.MeshLambertMaterial({ color: 0xcbd5e0 }));
    hub.rotation.x = Math.PI / 2;
    body.add(hub);
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.025, 0.06, 10),
      new THREE.MeshLambertMaterial({ color: 0xf56565 }));
    nose.rotation.z = -Math.PI / 2;
    nose.position.set(0.09, 0, 0);
    body.add(nose);
    this.arms = [];
    this.discs = [];
    this.blades = [];
    this.rotorGroups = [];
    const armMat = new THREE.MeshLambertMaterial({ color: 0x718096 });
    const bladeMat = new THREE.MeshLambertMaterial({ color: 0xf7fafc });
    for (let a = 0; a < 4; a++) {
      const arm = new THREE.Mesh(new THREE.BoxGeometry(1, 0.02, 0.02), armMat);
      body.add(arm);
      this.arms.push(arm);
      for (let k = 0; k < 2; k++) {
        const j = 2 * a + k;
        const g = new THREE.Group();
        const motor = new THREE.Mesh(new THREE.CylinderGeometry(0.015, 0.015, 2 * kPairGap + 0.01, 8), armMat);
        motor.rotation.x = Math.PI / 2;
        if (k === 0) g.add(motor);
        const disc = new THREE.Mesh(new THREE.CylinderGeometry(kRotorRadius, kRotorRadius, 0.004, 28),
          new THREE.MeshLambertMaterial({ color: 0x3182ce, transparent: true, opacity: 0.55 }));
        disc.rotation.x = Math.PI / 2;
        disc.position.z = k === 0 ? kPairGap : -kPairGap;
        g.add(disc);
        const blade = new THREE.Group();
        const b = new THREE.Mesh(new THREE.BoxGeometry(2 * kRotorRadius, 0.016, 0.006), bladeMat);
        blade.add(b);
        blade.position.z = disc.position.z + (k === 0 ? 0.004 : -0.004);
        g.add(blade);
        body.add(g);
        this.discs.push(disc);
        this.blades.push(blade);
        this.rotorGroups.push(g);
      }
    }
    const axis = (dir, color) => new THREE.ArrowHelper(new THREE.Vector3(...dir), new THREE.Vector3(), 0.32, color, 0.06, 0.035);
    body.add(axis([1, 0, 0], 0xf56565), axis([0, 1, 0], 0x48bb78), axis([0, 0, 1], 0x4299e1));
    body.scale.setScalar(kModelScale);
    scene.add(body);
    this.#placeArms();

    // Paths: preallocated buffers, filled as rows arrive, drawn up to the row shown.
    this.flown = this.#makeLine(0xf6ad55);
    this.ref = this.#makeLine(0x63b3ed, 0.7);
    scene.add(this.flown, this.ref);

    this.wind = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0x9ae6b4, 0.18, 0.1);
    this.wind.visible = false;
    scene.add(this.wind);
  }

  #placeArms() {
    const l = this.armLength;
    for (let a = 0; a < 4; a++) {
      const ang = kArmAngle[a];
      const arm = this.arms[a];
      arm.scale.x = l;
      arm.position.set(Math.cos(ang) * l / 2, Math.sin(ang) * l / 2, 0);
      arm.rotation.z = ang;
      for (let k = 0; k < 2; k++) this.rotorGroups[2 * a + k].position.set(Math.cos(ang) * l, Math.sin(ang) * l, 0);
    }
  }

  #makeLine(color, opacity = 1) {
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * 4096), 3));
    geo.setDrawRange(0, 0);
    const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
    line.frustumCulled = false;
    return line;
  }

  #ensureCapacity(line, n) {
    const attr = line.geometry.getAttribute('position');
    if (attr.count >= n) return attr;
    let cap = attr.count;
    while (cap < n) cap *= 2;
    const a = new Float32Array(3 * cap);
    a.set(attr.array);
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(a, 3));
    line.geometry.dispose();
    line.geometry = geo;
    return geo.getAttribute('position');
  }

  #fillPaths(i) {
    const tr = this.trace, c = this.cols, d = tr.data, n = tr.length;
    if (this.pathFilled < n) {
      const fa = this.#ensureCapacity(this.flown, n), ra = this.#ensureCapacity(this.ref, n);
      const X = d[c.x], Y = d[c.y], Z = d[c.z];
      const Xd = c.x_d >= 0 ? d[c.x_d] : X, Yd = c.y_d >= 0 ? d[c.y_d] : Y, Zd = c.z_d >= 0 ? d[c.z_d] : Z;
      for (let k = this.pathFilled; k < n; k++) {
        fa.array[3 * k] = X[k]; fa.array[3 * k + 1] = Y[k]; fa.array[3 * k + 2] = Z[k];
        ra.array[3 * k] = Xd[k]; ra.array[3 * k + 1] = Yd[k]; ra.array[3 * k + 2] = Zd[k];
      }
      fa.needsUpdate = true;
      ra.needsUpdate = true;
      this.pathFilled = n;
    }
    this.flown.geometry.setDrawRange(0, i + 1);
    this.ref.geometry.setDrawRange(0, i + 1);
  }
}
