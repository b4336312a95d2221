// The event marks along a chart's top edge. Each mark stays at its event's time; marks that would
// overlap (sensor_fusion's fault, its detection 32 ms later and the refined λ̂ 150 ms after that
// lie within a pixel or three on a 33 s chart) go down a row each, so every event keeps a mark of
// its own to see, hover and click.
import { kEventColors } from '../core/palette.js';

export const kMarkR = 5;        // half a mark's width [CSS px]
const kRowStep = 1.8 * kMarkR;  // one row below the other [CSS px]
const kMaxRows = 4;

/**
 * Rows for marks at CSS x positions: each event (in time order) takes the first row whose last
 * mark ends at least a gap before its own start. Returns [{ev, x, y, row}] with y the mark's top.
 */
export function layoutMarks(events, xOf) {
  const sorted = [...events].sort((a, b) => a.t - b.t);
  const ends = [];  // per row: the right edge of its last mark
  const out = [];
  for (const ev of sorted) {
    const x = xOf(ev.t);
    if (!Number.isFinite(x)) continue;
    let row = ends.findIndex((end) => x - kMarkR >= end + 1);
    if (row < 0) row = ends.length < kMaxRows ? ends.length : ends.indexOf(Math.min(...ends));
    ends[row] = x + kMarkR;
    out.push({ ev, x, y: row * kRowStep, row });
  }
  return out;
}

/** The mark under a point (CSS px in the plot area), or null. */
export function markAt(marks, x, y) {
  let best = null, bd = Infinity;
  for (const m of marks) {
    const dx = Math.abs(m.x - x);
    if (dx > kMarkR + 2 || y < m.y - 2 || y > m.y + kRowStep) continue;
    if (dx < bd) { bd = dx; best = m; }
  }
  return best;
}

/** A uPlot plugin drawing the marks; chart.marks keeps the last layout (hover, click, tests). */
export function eventMarks(getEvents, chart) {
  return {
    hooks: {
      draw: [(u) => {
        const { left, top, width } = u.bbox;
        const dpr = devicePixelRatio;
        const evs = getEvents().filter((e) => {
          const x = u.valToPos(e.t, 'x', true);
          return x >= left - 1 && x <= left + width + 1;
        });
        chart.marks = layoutMarks(evs, (t) => u.valToPos(t, 'x'));
        if (!chart.marks.length) return;
        const { ctx } = u;
        const r = kMarkR * dpr;
        ctx.save();
        ctx.lineWidth = dpr;
        ctx.strokeStyle = '#fff';
        for (const m of chart.marks) {
          const x = left + m.x * dpr;
          const y = top + m.y * dpr;
          ctx.fillStyle = kEventColors[m.ev.kind] ?? '#4a5568';
          ctx.beginPath();
          ctx.moveTo(x - r, y);
          ctx.lineTo(x + r, y);
          ctx.lineTo(x, y + 1.6 * r);
          ctx.closePath();
          ctx.fill();
          ctx.stroke();
        }
        ctx.restore();
      }],
    },
  };
}
