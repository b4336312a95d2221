// The dashboard's columnar trace (web/js/core/telemetry.js), without a browser: rows appended keep
// their values, and the thinned columns the charts draw of a long run keep the first and the
// newest row, stay aligned across columns, and are the column itself while short.
//   node trace_test.mjs
const { Trace } = await import(new URL('../../web/js/core/telemetry.js', import.meta.url));

let failures = 0;
function check(cond, what) {
  console.log(`  ${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures++;
}

const tr = new Trace(['t', 'x', 'y']);
const n = 100003;
const rows = [];
for (let i = 0; i < n; i++) rows.push([i * 1e-3, 2 * i, i % 7 === 0 ? null : -i]);
tr.append(rows);
check(tr.length === n && tr.value(n - 1, 'x') === 2 * (n - 1) && Number.isNaN(tr.value(7, 'y')),
  `${n} rows appended, values kept, null as NaN`);

const short = tr.sample('t', 1000, 20000);
check(short.length === 1000 && short.buffer === tr.column('t', 1000).buffer,
  'a short trace is drawn whole (a view of the column itself)');

for (const limit of [20000, 333, 2]) {
  const t = tr.sample('t', n, limit), x = tr.sample('x', n, limit);
  const k = Math.ceil(n / limit);
  let rowsOk = true, aligned = true, rising = true;
  for (let j = 0; j < t.length; j++) {
    const i = Math.round(t[j] / 1e-3);
    if (!(j === t.length - 1 ? i === n - 1 : i === j * k)) rowsOk = false;
    if (x[j] !== 2 * i) aligned = false;
    if (j > 0 && !(t[j] > t[j - 1])) rising = false;
  }
  check(t.length <= limit + 1 && t.length >= Math.min(n, limit) / 2, `limit ${limit}: ${t.length} points drawn of ${n}`);
  check(t[0] === 0 && t[t.length - 1] === (n - 1) * 1e-3, `limit ${limit}: the first and the newest row are kept`);
  check(rowsOk && rising, `limit ${limit}: every ${k}th row, in order`);
  check(aligned, `limit ${limit}: columns sampled at the same rows`);
}

if (failures) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('all checks passed');
