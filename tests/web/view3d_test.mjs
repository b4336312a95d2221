// The 3D view (web/js/flight/view3d/) on its own, in a container of its own inside the served page
// (for the importmap), fed a synthetic trace: the whole path drawn and split at the playhead
// while the trace grows and when scrubbing back; thrust arrows in the rotors' colours and the
// saturated colour; rotor health (data-failed, labels), the target (data-target), the legend, the
// text summary; and the same state without WebGL.
//   node view3d_test.mjs <octosim> <repo-root>
import { check, finish, info, openBrowser, shots, startServer, step, until } from './lib.mjs';
import { join } from 'node:path';

const srv = await startServer();

/** In the page: a 640 × 400 container, a View3D in it, a Trace with n rows of a climb. */
async function mount(page) {
  await page.goto(srv.base + '/', { waitUntil: 'load' });
  await page.evaluate(async () => {
    const { View3D } = await import('/js/flight/view3d/view.js');
    const { Trace } = await import('/js/core/telemetry.js');
    const box = document.createElement('div');
    box.id = 'v3d-test';
    box.style.cssText = 'position:fixed;left:0;top:0;width:640px;height:400px;z-index:1000';
    document.body.appendChild(box);
    const cols = ['t', 'x', 'y', 'z', 'phi', 'theta', 'psi', 'x_d', 'y_d', 'z_d', 'W1', 'W2', 'W3',
      'F1', 'F2', 'F3', 'F4', 'F5', 'F6', 'F7', 'F8'];
    const row = (k) => {
      const t = k * 0.01, s = Math.min(1, t / 8);
      return [t, 2 * s, s, 2 * s, 0.01, -0.005, 0.2 * s, 2 * s, s, 2 * s, 0.5, 0, 0,
        2.1, k % 50 === 0 ? 6 : 2.2, 0, 2.3, 2.4, 2.5, 2.6, 2.0];
    };
    window.t3 = {
      box, view: new View3D(box), trace: new Trace(cols, 16), next: 0,
      grow(n) { const rows = []; for (let k = 0; k < n; k++) rows.push(row(this.next++)); this.trace.append(rows); },
    };
    window.t3.view.setRun('run-a', { plant: { thrust_max: 6, arm: 0.23 } });
  });
}

const ds = (page) => page.evaluate(() => ({ ...window.t3.box.dataset }));
// Rows drawn bright (past) and dim (future) as [first, count], rows in the buffers.
const ranges = (page) => page.evaluate(() => {
  const v = window.t3.view, f = v.flown.drawn(), r = v.ref.drawn();
  return { past: f.past, future: f.future, refPast: r.past, refFuture: r.future, filled: v.pathFilled, rows: f.rows };
});

{
  const { page, consoleErrors } = await openBrowser(srv, { viewport: { width: 1280, height: 720 } });
  await mount(page);

  await step('WebGL: the view, its legend and its summary are there', async () => {
    const d = await ds(page);
    check(d.webgl === 'yes' && d.failed === '' && d.target === '', `data-webgl=${d.webgl}, data-failed="${d.failed}", data-target="${d.target}"`);
    const legend = await page.$eval('#v3d-test .v3d-legend', (e) => ({ text: e.textContent, open: e.open, pos: getComputedStyle(e).position }));
    for (const s of ['flown path', 'reference path', 'wind', 'move-to target', 'arrow length ∝ thrust, N', 'rotor colours = bars', 'grid: 1 m']) {
      check(legend.text.includes(s), `the legend says "${s}"`);
    }
    check(legend.open && legend.pos === 'absolute',
      `the legend starts open, whatever the view's size, positioned over the view (web/css/view3d.css applied)`);
    const sr = await page.$eval('#v3d-test .sr-summary', (e) => ({ live: e.getAttribute('aria-live'), w: e.getBoundingClientRect().width }));
    check(sr.live === 'off' && sr.w <= 1, `the summary is visually hidden, aria-live=${sr.live}`);
  });

  await step('a growing trace: the whole path drawn, split at the playhead', async () => {
    await page.evaluate(() => { const s = window.t3; s.grow(100); s.view.setTrace(s.trace); s.view.show(99); });
    let r = await ranges(page);
    check(r.past[0] === 0 && r.past[1] === 100 && r.future[1] <= 1 && r.filled === 100, `100 rows, row 99 shown: past ${r.past}, nothing after it (future ${r.future})`);
    await page.evaluate(() => { const s = window.t3; s.grow(5000); s.view.setTrace(s.trace); s.view.show(5099); });
    r = await ranges(page);
    check(r.past[0] === 0 && r.past[1] === 5100 && r.filled === 5100 && r.rows === 5100, `grown to 5100 rows: past ${r.past}`);
    await page.evaluate(() => { const s = window.t3; for (let k = 0; k < 40; k++) { s.grow(3); s.view.setTrace(s.trace); s.view.show(s.trace.length - 1); } });
    r = await ranges(page);
    check(r.past[1] === 5220 && r.rows === 5220, `and by 3 rows a frame, live: past ${r.past}`);
    const kept = await page.evaluate(() => {
      const v = window.t3.view, tr = window.t3.trace;
      return [10, 99, 4000, 5099, 5100, 5219].every((k) => {
        const [x, , z] = v.flown.rowAt(k);
        return Math.abs(x - tr.value(k, 'x')) < 1e-6 && Math.abs(z - tr.value(k, 'z')) < 1e-6;
      });
    });
    check(kept, 'every row drawn where the trace has it, across buffer growth');
    await page.evaluate(() => window.t3.view.show(1200));
    r = await ranges(page);
    check(r.past[0] === 0 && r.past[1] === 1201 && r.future[0] === 1200 && r.future[1] === 4020,
      `scrubbed back to row 1200: bright 0..1200, dim 1200..5219 (past ${r.past}, future ${r.future})`);
    check(r.refPast[1] === 1201 && r.refFuture[1] === 4020, 'the reference path likewise');
    const d = await ds(page);
    check(Math.abs(Number(d.t) - 12) < 1e-9 && Math.abs(Number(d.x) - 2) < 1e-9, `data-t = ${d.t}, data-x = ${d.x} at row 1200`);
    await page.evaluate(() => window.t3.view.setTrace(window.t3.trace));  // the same trace again keeps the paths
    r = await ranges(page);
    check(r.filled === 5220, 'setTrace with the same trace keeps what is drawn');
  });

  await step('thrust arrows: length ∝ F/thrust_max, rotor colours, saturated colour', async () => {
    const a = await page.evaluate(async () => {
      const { kRotorColors, kSaturatedColor } = await import('/js/core/palette.js');
      const v = window.t3.view;
      const THREE = await import('three');
      const m = new THREE.Matrix4(), c = new THREE.Color();
      const len = (j) => { v.shafts.getMatrixAt(j, m); const s = m.elements[10]; v.heads.getMatrixAt(j, m); return s + 0.045 * m.elements[10]; };
      const hex = (mesh, j) => { mesh.getColorAt(j, c); return `#${c.getHexString()}`; };
      v.show(5000);  // row 5000: F2 = 6 = thrust_max (saturated)
      const out = { l1: len(0), l2: len(1), l3: len(2), l8: len(7), c1: hex(v.shafts, 0), c2: hex(v.shafts, 1), want1: kRotorColors[0], sat: kSaturatedColor };
      v.show(5001);
      out.c2after = hex(v.shafts, 1);
      out.want2 = kRotorColors[1];
      return out;
    });
    check(Math.abs(a.l2 / a.l1 - 6 / 2.1) < 1e-3 && Math.abs(a.l8 / a.l1 - 2.0 / 2.1) < 1e-3, `arrow lengths ∝ F (${a.l1.toFixed(3)}, ${a.l2.toFixed(3)}, ${a.l8.toFixed(3)})`);
    check(a.l3 === 0, 'no arrow for zero thrust');
    check(a.c1 === a.want1 && a.c2 === a.sat && a.c2after === a.want2, `colours: rotor 1 ${a.c1}, rotor 2 saturated ${a.c2}, then ${a.c2after}`);
  });

  await step('rotor health: data-failed, labels, summary', async () => {
    await page.evaluate(() => window.t3.view.setRotorHealth([1, 1, 0, 1, 0.5, 1, 1, 1]));
    let d = await ds(page);
    check(d.failed === '3,5', `data-failed="${d.failed}"`);
    const labels = await page.evaluate(() => window.t3.view.rotorLabels.items.map((it) => it.text));
    check(labels[2] === '3 ✕' && labels[4] === '5 50%' && labels[0] === '1', `labels ${labels.join(' | ')}`);
    const text = await page.evaluate(() => window.t3.view.describe());
    info(text);
    check(/rotor 3 failed/.test(text) && /rotor 5 at 50%/.test(text), 'describe() names the failed and the degraded rotor');
    check(/^t = 50\.01 s; position x 2\.00 m, y 1\.00 m, z 2\.00 m; roll 0\.6°, pitch −0\.3°, yaw 11\.5°; thrusts 2\.0–2\.6 N;/.test(text),
      'describe() gives t, position, attitude in degrees with a real minus sign, the thrust range');
    check(/wind 0\.50 m\/s²/.test(text), 'describe() gives the wind in m/s²');
    const legendFault = await page.$eval('#v3d-test .v3d-legend', (e) => [...e.querySelectorAll('li')].some((li) => !li.hidden && /failed/.test(li.textContent)));
    check(legendFault, 'the legend explains the failure marks');
    await page.evaluate(() => window.t3.view.setRotorHealth(null));
    d = await ds(page);
    check(d.failed === '', 'all healthy: data-failed=""');
  });

  await step('target: data-target, label, summary', async () => {
    await page.evaluate(() => window.t3.view.setTarget({ x: 1, y: -2, z: 1.5 }));
    const d = await ds(page);
    check(d.target === '1,-2,1.5', `data-target="${d.target}"`);
    const s = await page.evaluate(() => ({ label: window.t3.view.targetLabels.items[0].text, text: window.t3.view.describe(),
      legend: window.t3.box.querySelector('.v3d-legend').textContent }));
    check(s.label === 'move to (1.00, −2.00, 1.50) m' && s.legend.includes('(1.00, −2.00, 1.50) m'), `label "${s.label}"`);
    check(s.text.includes('moving to (1.00, −2.00, 1.50) m'), 'describe() names the target');
    await page.evaluate(() => window.t3.view.setTarget(null));
    check((await ds(page)).target === '', 'no target: data-target=""');
  });

  await step('the summary element follows describe(), at most every 0.5 s', async () => {
    await page.evaluate(() => window.t3.view.frame(0.016));  // the first frame compiles the shaders
    await page.waitForTimeout(550);
    await page.evaluate(() => { const v = window.t3.view; v.show(300); v.frame(0.016); v.show(400); v.frame(0.016); });
    const first = await page.evaluate(() => window.t3.view.summary.textContent);
    await page.waitForTimeout(550);
    const second = await page.evaluate(() => { const v = window.t3.view; v.frame(0.016); return [v.summary.textContent, v.describe()]; });
    check(second[0] === second[1] && /^t = 4\.00 s/.test(second[0]), `after 0.5 s: "${second[0].slice(0, 40)}…"`);
    check(/^t = 3\.00 s/.test(first), `not rewritten within 0.5 s of the last write ("${first.slice(0, 20)}…")`);
  });

  await step('draws, then dispose removes what it added', async () => {
    await page.evaluate(() => { const v = window.t3.view; v.setRotorHealth([1, 1, 0, 1, 1, 1, 1, 1]); v.setTarget({ x: 1, y: 2, z: 1.5 }); v.show(900); v.frame(0.016); });
    await page.locator('#v3d-test').screenshot({ path: join(shots, 'view3d-test.png') });
    const calls = await page.evaluate(() => window.t3.view.renderer.info.render.calls);
    info(`draw calls per frame: ${calls}`);
    check(calls > 0 && calls <= 40, `a frame is a few dozen draw calls at most (${calls})`);
    const left = await page.evaluate(() => { window.t3.view.dispose(); return window.t3.box.children.length; });
    check(left === 0, 'dispose() leaves the container empty');
  });
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
}

{
  const { page, consoleErrors } = await openBrowser(srv, { webgl: false });
  await step('without WebGL: state, attributes, summary still work', async () => {
    await mount(page);
    await page.evaluate(() => { const s = window.t3; s.grow(600); s.view.setTrace(s.trace); s.view.show(500);
      s.view.setRotorHealth([1, 1, 1, 1, 1, 1, 0.25, 1]); s.view.setTarget({ x: 0, y: 0, z: 2 }); });
    const d = await ds(page);
    check(d.webgl === 'no' && d.t === '5' && d.failed === '7' && d.target === '0,0,2', `data-webgl=${d.webgl}, data-t=${d.t}, data-failed=${d.failed}, data-target=${d.target}`);
    const text = await page.evaluate(() => window.t3.view.describe());
    check(/^t = 5\.00 s;/.test(text) && /rotor 7 at 25%/.test(text) && /moving to \(0\.00, 0\.00, 2\.00\) m/.test(text), `describe(): ${text}`);
    await until('the summary element', () => page.evaluate(() => { window.t3.view.frame(0.016); return window.t3.view.summary.textContent === window.t3.view.describe(); }), 3000);
    check(true, 'the summary element is kept without WebGL');
    check(await page.$('#v3d-test .nogl') !== null, 'the view says why there is no 3D');
  });
  check(consoleErrors.length === 0, `no console errors (${consoleErrors.join(' | ')})`);
}

await finish();
