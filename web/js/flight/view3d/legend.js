// The 3D view's legend overlay (what each colour and mark means) and the number text it shares
// with the view's summary.
import { kRotorColors, kSaturatedColor } from '../../core/palette.js';
import { kFaultColor } from './airframe.js';
import { kFlownColor, kRefColor, kTargetColor, kWindColor } from './scene.js';

/** A number with a real minus sign and no "−0.0". */
export function num(v, digits) {
  if (!Number.isFinite(v)) return '–';
  const s = Math.abs(v).toFixed(digits);
  return (v < 0 && Number(s) !== 0 ? '−' : '') + s;
}

/** The legend overlay (bottom-left): what each colour and mark means, the grid's scale. */
export function buildLegend(v, add) {
  const box = add(document.createElement('details'));
  box.className = 'v3d-legend';
  // Open from the start, so the wind arrow and the marks are explained; a click folds it away.
  box.open = true;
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
  v.legendWindText = item('arrow', kWindColor, 'wind (none now)').tx;
  v.legendTarget = item('ring', kTargetColor, 'move-to target: none').tx;
  const th = item('thrust', kRotorColors[0], '');
  v.legendThrust = th.tx;
  v.legendThrust.textContent = `arrow length ∝ thrust, N (full = ${num(v.thrustMax, 1)} N)`;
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
  v.legendFault = item('fault', kFaultColor, 'rotor failed, ◯ degraded').li;
  v.legendFault.hidden = true;
}
