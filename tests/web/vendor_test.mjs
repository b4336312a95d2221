// web/ is self-contained: web/vendor/ matches node_modules (scripts/vendor-web.mjs --check), and
// nothing in web/ points outside the server (no http(s):// or protocol-relative URLs in HTML, CSS
// or our modules; every importmap target and local import exists).
//   node vendor_test.mjs <octosim> <repo-root>
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';

const root = resolve(process.argv[3] ?? '.');
let failures = 0;
const check = (c, what) => { console.log(`  ${c ? 'ok  ' : 'FAIL'} ${what}`); if (!c) failures++; };

if (existsSync(join(root, 'node_modules', 'three'))) {
  const r = spawnSync(process.execPath, [join(root, 'scripts', 'vendor-web.mjs'), '--check'], { encoding: 'utf8' });
  check(r.status === 0, `web/vendor matches node_modules (${(r.stdout + r.stderr).trim()})`);
} else {
  console.log('  ..   node_modules/three missing: vendor check skipped (run npm ci)');
}

const web = join(root, 'web');
const ours = [];
const walk = (d) => {
  for (const e of readdirSync(d, { withFileTypes: true })) {
    const p = join(d, e.name);
    if (e.isDirectory()) { if (e.name !== 'vendor') walk(p); } else if (/\.(html|css|js|mjs|svg)$/.test(e.name)) ours.push(p);
  }
};
walk(web);
for (const f of ours) {
  const text = readFileSync(f, 'utf8');
  const urls = [...text.matchAll(/(?:src|href|url\()\s*=?\s*["']?((?:https?:)?\/\/[^"')\s]+)/g)].map((m) => m[1])
    .filter((u) => !u.startsWith('http://www.w3.org/'));
  check(urls.length === 0, `${f.slice(root.length + 1)} loads nothing from outside${urls.length ? ` (${urls})` : ''}`);
  if (/\.m?js$/.test(f)) {
    for (const m of text.matchAll(/^import[^'"]*['"](\.[^'"]+)['"]/gm)) {
      check(existsSync(resolve(dirname(f), m[1])), `${f.slice(root.length + 1)}: ${m[1]} exists`);
    }
  }
}
const html = readFileSync(join(web, 'index.html'), 'utf8');
const map = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1]);
for (const [k, v] of Object.entries(map.imports)) check(existsSync(join(web, v)), `importmap ${k} -> ${v} exists`);

console.log(failures ? `${failures} failure(s)` : 'all passed');
process.exit(failures ? 1 : 0);
