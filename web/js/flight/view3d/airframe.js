// The octorotor in the 3D view, in the body frame: hub, arms, motors, the eight rotors in their
// identity colours (numbered, spinning with their sign), a thrust arrow per rotor scaled to its
// force (the saturated colour at the limit), a failed or degraded rotor marked, body axes.
//
// Airframe (docs/model.md §2): arm 1 rotors 1, 2 front-right (+x, −y); arm 2 rotors 3, 4
// rear-right; arm 3 rotors 5, 6 rear-left; arm 4 rotors 7, 8 front-left; 2, 3, 6, 7 spin CW seen
// from above, the others CCW. The odd rotor of each pair is drawn on top.
import * as THREE from 'three';
import { kEventColors, kRotorColors, kSaturatedColor } from '../../core/palette.js';
import { labelsIn } from './labels.js';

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
export const kFaultColor = kEventColors.fault;
const kFailedDisc = '#4a5568';

/**
 * The airframe, in the body frame (scaled by kModelScale): hub, nose, arms, motors, rotor discs
 * in the rotors' colours, blades, body axes (X red forward, Y green left, Z blue up), a thrust
 * arrow per rotor, failure marks and the rotor numbers. Repeated parts are instanced: a handful
 * of draw calls for the whole craft.
 */
export function buildBody(v, scene) {
  const body = v.body = new THREE.Group();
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
  v.armMesh = instanced(new THREE.BoxGeometry(1, 0.02, 0.02), armMat, 4);
  v.motors = instanced(new THREE.CylinderGeometry(0.015, 0.015, 2 * kPairGap + 0.01, 8).rotateX(Math.PI / 2), armMat, 4);
  v.discs = instanced(new THREE.CylinderGeometry(kRotorRadius, kRotorRadius, 0.004, 28).rotateX(Math.PI / 2),
    basic({ transparent: true, opacity: 0.72, depthWrite: false }), 8);
  v.blades = instanced(new THREE.BoxGeometry(2 * kRotorRadius, 0.016, 0.006), lambert(0xf7fafc), 8);
  // Thrust arrows along body +z from each rotor's disc: shafts scaled to F_j, heads on top.
  v.shafts = instanced(new THREE.CylinderGeometry(0.006, 0.006, 1, 8).translate(0, 0.5, 0).rotateX(Math.PI / 2), basic(), 8);
  v.heads = instanced(new THREE.ConeGeometry(0.017, kArrowHead, 12).translate(0, kArrowHead / 2, 0).rotateX(Math.PI / 2), basic(), 8);
  // Failed or degraded: a ring around the disc; a cross over it when failed.
  const faultMat = basic({ color: kFaultColor });
  v.rings = instanced(new THREE.TorusGeometry(kRotorRadius * 1.25, 0.01, 5, 32), faultMat, 8);
  v.crosses = instanced(new THREE.BoxGeometry(2.1 * kRotorRadius, 0.016, 0.008), faultMat, 16);
  for (let j = 0; j < 8; j++) {
    v.discs.setColorAt(j, v.tmpC.set(kRotorColors[j]));
    v.shafts.setColorAt(j, v.tmpC);
    v.heads.setColorAt(j, v.tmpC);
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
  v.rotorLabels = labelsIn(v, body);
  for (let j = 0; j < 8; j++) v.rotorLabels.add([0, 0, 0], { px: 13, center: j % 2 ? [0.5, 1.1] : [0.5, -0.1] });

  body.scale.setScalar(kModelScale);
  scene.add(body);
  v.rotorXY = new Float64Array(16);
  placeArms(v);
}

/** Labels, discs and marks from the rotors' effectiveness. */
export function drawHealth(v) {
  const m = v.tmpM, r = v.rotorXY;
  let rings = 0, crosses = 0;  // only the marked rotors' instances are drawn
  for (let j = 0; j < 8; j++) {
    const e = v.eff[j], n = j + 1, failed = e <= 0, weak = e < 1;
    v.discs.setColorAt(j, v.tmpC.set(failed ? kFailedDisc : kRotorColors[j]));
    const x = r[2 * j], y = r[2 * j + 1], z = kDiscZ[j] + (j % 2 ? -0.008 : 0.008);
    if (weak) v.rings.setMatrixAt(rings++, m.makeTranslation(x, y, z));
    if (failed) {
      for (const a of [Math.PI / 4, -Math.PI / 4]) v.crosses.setMatrixAt(crosses++, m.makeRotationZ(a).setPosition(x, y, z));
    }
    if (weak) {
      v.rotorLabels.set(j, failed ? `${n} ✕` : `${n} ${Math.round(e * 100)}%`, { fg: '#ffffff', bg: kFaultColor, border: kRotorColors[j] });
    } else {
      v.rotorLabels.set(j, String(n), { fg: '#ffffff', border: kRotorColors[j] });
    }
  }
  v.rings.count = rings;
  v.crosses.count = crosses;
  v.rings.visible = rings > 0;
  v.crosses.visible = crosses > 0;
  v.rings.instanceMatrix.needsUpdate = v.crosses.instanceMatrix.needsUpdate = true;
  v.discs.instanceColor.needsUpdate = true;
  const any = rings > 0;
  if (v.legendFault) v.legendFault.hidden = !any;
}

/** Arm lengths, rotor positions and everything placed at the rotors (not the spinning blades). */
export function placeArms(v) {
  const l = v.armLength, m = v.tmpM, r = v.rotorXY;
  for (let a = 0; a < 4; a++) {
    const ang = kArmAngle[a], ca = Math.cos(ang), sa = Math.sin(ang);
    m.makeRotationZ(ang).scale(v.tmpV.set(l, 1, 1)).setPosition(ca * l / 2, sa * l / 2, 0);
    v.armMesh.setMatrixAt(a, m);
    v.motors.setMatrixAt(a, m.makeTranslation(ca * l, sa * l, 0));
    for (let k = 0; k < 2; k++) {
      const j = 2 * a + k;
      r[2 * j] = ca * l;
      r[2 * j + 1] = sa * l;
      v.discs.setMatrixAt(j, m.makeTranslation(ca * l, sa * l, kDiscZ[j]));
      const lr = l + kRotorRadius + 0.08;
      v.rotorLabels.setAnchor(j, ca * lr, sa * lr, kDiscZ[j]);
    }
  }
  for (const o of [v.armMesh, v.motors, v.discs]) o.instanceMatrix.needsUpdate = true;
  placeArrows(v);
  drawHealth(v);
}

/** Each thrust arrow's length from F_j / thrust_max; the saturated colour at F_j ≥ 0.999 max. */
export function placeArrows(v) {
  const fmax = v.thrustMax > 0 ? v.thrustMax : 6, m = v.tmpM, r = v.rotorXY;
  let mask = 0;
  for (let j = 0; j < 8; j++) {
    const a = Math.floor(j / 2), side = j % 2 ? -kArrowSide : kArrowSide;  // along the tangent
    const x = r[2 * j] - Math.sin(kArmAngle[a]) * side, y = r[2 * j + 1] + Math.cos(kArmAngle[a]) * side;
    const len = kArrowFull * Math.min(1.2, Math.max(0, v.F[j] / fmax));
    const on = len > 0.004;
    const head = on ? Math.min(kArrowHead, len * 0.6) : 0;
    v.shafts.setMatrixAt(j, m.makeScale(on ? 1 : 0, on ? 1 : 0, len - head).setPosition(x, y, kDiscZ[j]));
    v.heads.setMatrixAt(j, m.makeScale(on ? 1 : 0, on ? 1 : 0, head / kArrowHead).setPosition(x, y, kDiscZ[j] + len - head));
    if (v.F[j] >= 0.999 * fmax) mask |= 1 << j;
  }
  v.shafts.instanceMatrix.needsUpdate = v.heads.instanceMatrix.needsUpdate = true;
  if (mask !== v.satMask) {
    v.satMask = mask;
    for (let j = 0; j < 8; j++) {
      v.tmpC.set(mask & (1 << j) ? kSaturatedColor : kRotorColors[j]);
      v.shafts.setColorAt(j, v.tmpC);
      v.heads.setColorAt(j, v.tmpC);
    }
    v.shafts.instanceColor.needsUpdate = v.heads.instanceColor.needsUpdate = true;
  }
}

/** Turns each rotor's blades by its spin rate (∝ √F_j) over dt wall seconds. */
export function spinBlades(v, dt) {
  const m = v.tmpM, r = v.rotorXY;
  for (let j = 0; j < 8; j++) {
    const rate = kSpinPerSqrtN * Math.sqrt(Math.max(0, v.F[j]));
    v.spin[j] = (v.spin[j] + kSpin[j] * rate * dt) % (2 * Math.PI);
    m.makeRotationZ(v.spin[j]).setPosition(r[2 * j], r[2 * j + 1], kDiscZ[j] + (j % 2 ? -0.004 : 0.004));
    v.blades.setMatrixAt(j, m);
  }
  v.blades.instanceMatrix.needsUpdate = true;
}
