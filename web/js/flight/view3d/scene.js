// The 3D view's scene: camera and orbit controls, lights, the ground grid with labelled world
// axes, the octorotor (airframe.js), the flown and reference paths (paths.js), the wind arrow and
// the "move to" target. World frame = the inertial frame (x, y horizontal, z up), so camera.up is +z.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { kAxisColors } from '../../core/palette.js';
import { buildBody } from './airframe.js';
import { labelsIn } from './labels.js';
import { SplitPath } from './paths.js';

const kGridHalf = 10;             // ground grid ±10 m, 1 m lines
const kAxisLength = 3.5;          // world axes drawn to 3.5 m, ticks labelled at 1, 2, 3 m
export const kOrbitOffset = new THREE.Vector3(-1.35, -2.2, 1.1);  // the orbit camera's first place, from the craft [m]

// Colours of the scene's own elements (the legend shows the same ones).
export const kFlownColor = '#f6ad55';
export const kRefColor = '#63b3ed';
export const kWindColor = '#9ae6b4';
export const kTargetColor = '#f7fafc';
const kBackground = '#0f1720';

export function buildScene(v) {
  const scene = v.scene = new THREE.Scene();
  scene.background = new THREE.Color(kBackground);
  const camera = v.camera = new THREE.PerspectiveCamera(50, 1, 0.05, 200);
  camera.up.set(0, 0, 1);
  camera.position.copy(kOrbitOffset).add(new THREE.Vector3(0, 0, 0.3));
  v.controls = new OrbitControls(camera, v.renderer.domElement);
  v.controls.target.set(0, 0, 0.3);
  v.controls.enableDamping = true;
  v.controls.update();
  v.viewport = { value: new THREE.Vector2(1, 1) };
  v.reserve = { value: new THREE.Vector4(0, 0, 0, 0) };  // the caption's box (resize() measures it)
  v.labelSets = [];

  scene.add(new THREE.HemisphereLight(0xdde8ff, 0x334455, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(3, -4, 8);
  scene.add(sun);

  buildGround(v, scene);
  buildBody(v, scene);

  // Paths: the whole trace loaded so far; bright up to the row shown, dimmed after it.
  v.flown = new SplitPath(new THREE.LineBasicMaterial({ color: kFlownColor }),
    new THREE.LineBasicMaterial({ color: kFlownColor, transparent: true, opacity: 0.4 }), false);
  v.ref = new SplitPath(
    new THREE.LineDashedMaterial({ color: kRefColor, dashSize: 0.08, gapSize: 0.05, transparent: true, opacity: 0.9 }),
    new THREE.LineDashedMaterial({ color: kRefColor, dashSize: 0.08, gapSize: 0.05, transparent: true, opacity: 0.4 }), true);
  v.paths = [v.flown, v.ref];
  scene.add(...v.flown.objects, ...v.ref.objects);
  v.refDist = new Float32Array(4096);  // the reference's cumulative length per row (its dashes)
  v.refDot = new THREE.Mesh(new THREE.SphereGeometry(0.035, 12, 8), new THREE.MeshBasicMaterial({ color: kRefColor }));
  v.refDot.visible = false;
  scene.add(v.refDot);

  v.wind = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, kWindColor, 0.18, 0.1);
  v.wind.visible = false;
  scene.add(v.wind);

  // The "move to" target: a ring at it, a dashed line down to the ground, a label.
  const tg = v.targetGroup = new THREE.Group();
  const tmat = new THREE.MeshBasicMaterial({ color: kTargetColor, side: THREE.DoubleSide });
  v.targetRing = new THREE.Mesh(new THREE.RingGeometry(0.16, 0.2, 40), tmat);
  tg.add(v.targetRing);
  const lg = new THREE.BufferGeometry();
  lg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
  v.targetLine = new THREE.Line(lg, new THREE.LineDashedMaterial({ color: kTargetColor, dashSize: 0.1, gapSize: 0.07 }));
  v.targetLine.frustumCulled = false;
  tg.add(v.targetLine);
  v.targetLabels = labelsIn(v, tg);
  v.targetLabels.add([0, 0, 0], { px: 14, center: [0.5, 0] });
  tg.visible = false;
  scene.add(tg);
}

/** The ground: a 1 m grid, world axes x, y, z with a tick at each metre, labelled. */
function buildGround(v, scene) {
  const grid = new THREE.GridHelper(2 * kGridHalf, 2 * kGridHalf, 0x60728c, 0x3d4b60);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in XZ; the ground is XY
  scene.add(grid);
  const labels = labelsIn(v, scene);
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
      labels.set(labels.add(p, { px: 15, bold: false, center: name === 'z' ? [1.2, 0.5] : [0.5, 1.15] }),
        `${m}`, { fg: '#e2e8f0', bg: 'rgba(15, 23, 32, 0.6)' });
    }
    labels.set(labels.add(u.map((v) => v * (kAxisLength + 0.3)), { px: 17 }), `${name} [m]`,
      { fg: kAxisColors[name], bg: 'rgba(15, 23, 32, 0.75)' });
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
  geo.setAttribute('color', new THREE.Float32BufferAttribute(cols, 3));
  const axesLines = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ vertexColors: true }));
  axesLines.position.z = 0.002;  // above the grid
  scene.add(axesLines);
}
