// Eight thrust bars (thrust-1 … thrust-8, data-value in newtons) against the saturation limit
// plant.thrust_max of the run's config (dashed line); a saturated bar turns red; a failed or
// degraded rotor is outlined and its label says so; a rotor that fault detection isolated carries
// a badge with its estimated effectiveness λ̂ (data-detected). Bar colours are the rotors' colours
// everywhere.
import { kRotorColors } from '../core/palette.js';

const kHeadroom = 1.15;  // the bar's full height is this × thrust_max, so the limit line shows

export class ThrustBars {
  constructor(container) {
    this.el = container;
    this.thrustMax = 6;
    this.bars = [];
    for (let j = 1; j <= 8; j++) {
      const cell = document.createElement('div');
      cell.className = 'thrust';
      cell.setAttribute('data-testid', `thrust-${j}`);
      cell.dataset.value = '';
      cell.title = `rotor ${j}`;
      const val = document.createElement('span');
      val.className = 'val';
      val.textContent = '–';
      const bar = document.createElement('div');
      bar.className = 'bar';
      const fill = document.createElement('div');
      fill.className = 'fill';
      fill.style.background = kRotorColors[j - 1];
      fill.style.height = '0%';
      const limit = document.createElement('div');
      limit.className = 'limit';
      bar.append(fill, limit);
      const lbl = document.createElement('span');
      lbl.className = 'lbl';
      lbl.textContent = String(j);
      const fdi = document.createElement('span');
      fdi.className = 'fdi';
      fdi.hidden = true;
      cell.append(val, bar, lbl, fdi);
      this.el.appendChild(cell);
      this.bars.push({ cell, val, fill, limit, lbl, fdi, last: NaN, health: '' });
    }
    this.setLimit(6);
  }

  setLimit(thrustMax) {
    this.thrustMax = thrustMax > 0 ? thrustMax : 6;
    this.el.dataset.limit = String(this.thrustMax);
    for (const b of this.bars) b.limit.style.bottom = `${(100 / kHeadroom).toFixed(2)}%`;
  }

  /** F: eight thrusts [N] (any indexable). */
  set(F) {
    const top = this.thrustMax * kHeadroom;
    for (let j = 0; j < 8; j++) {
      const b = this.bars[j];
      const v = F[j];
      if (v === b.last) continue;
      b.last = v;
      b.cell.dataset.value = String(v);
      b.val.textContent = Number.isFinite(v) ? v.toFixed(2) : '–';
      b.fill.style.height = `${Math.max(0, Math.min(100, (100 * v) / top)).toFixed(1)}%`;
      const sat = v >= this.thrustMax * 0.999;
      b.fill.classList.toggle('sat', sat);
      b.fill.style.background = sat ? '' : kRotorColors[j];
    }
  }

  /** Marks rotors whose effectiveness is below 1 (a failed or degraded rotor). */
  setHealth(eff) {
    for (let j = 0; j < 8; j++) {
      const b = this.bars[j];
      const e = eff?.[j] ?? 1;
      const bad = e < 1;
      b.cell.classList.toggle('degraded', bad);
      b.cell.dataset.effectiveness = String(e);
      b.lbl.textContent = bad ? `${j + 1} ${e <= 0 ? '✕' : `${Math.round(100 * e)}%`}` : String(j + 1);
      b.health = bad ? `rotor ${j + 1}: effectiveness ${e}` : `rotor ${j + 1}`;
      b.cell.title = b.health;
    }
  }

  /** Marks the rotors fault detection isolated, with their λ̂ (null: nothing detected). */
  setDetected(lambdaHat) {
    for (let j = 0; j < 8; j++) {
      const b = this.bars[j];
      const l = lambdaHat?.[j];
      const on = l !== null && l !== undefined && Number.isFinite(l);
      b.cell.classList.toggle('detected', on);
      b.fdi.hidden = !on;
      if (on) {
        b.cell.dataset.detected = String(l);
        b.fdi.textContent = `λ̂ ${l.toFixed(2)}`;
        b.cell.title = `${b.health || `rotor ${j + 1}`}; fault detection: λ̂ = ${l}`;
      } else {
        delete b.cell.dataset.detected;
        b.fdi.textContent = '';
      }
    }
  }

  clear() {
    for (const b of this.bars) {
      b.last = NaN;
      b.cell.dataset.value = '';
      b.val.textContent = '–';
      b.fill.style.height = '0%';
    }
  }
}
