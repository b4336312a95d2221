#!/usr/bin/env node
// Copies the dashboard's third-party modules from node_modules (pinned by package-lock.json) into
// web/vendor/, so the server serves them itself (no CDN; the dashboard works offline).
//   node scripts/vendor-web.mjs          copy (after `npm ci`)
//   node scripts/vendor-web.mjs --check  exit 1 if web/vendor/ differs from node_modules
// The copies are committed, so a fresh checkout serves the dashboard without npm.
import { createHash } from 'node:crypto';
import { copyFileSync, existsSync, mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const nm = join(root, 'node_modules');
const out = join(root, 'web', 'vendor');

// [package, file in the package, file under web/vendor]
const kFiles = [
  ['three', 'build/three.module.js', 'three/three.module.js'],
  ['three', 'build/three.core.js', 'three/three.core.js'],
  ['three', 'examples/jsm/controls/OrbitControls.js', 'three/addons/controls/OrbitControls.js'],
  ['three', 'LICENSE', 'three/LICENSE.txt'],
  ['uplot', 'dist/uPlot.esm.js', 'uplot/uPlot.esm.js'],
  ['uplot', 'dist/uPlot.min.css', 'uplot/uPlot.min.css'],
  ['uplot', 'LICENSE', 'uplot/LICENSE.txt'],
  // KaTeX (the controller panel's formulas): its ES module, its CSS and the woff2 fonts the CSS
  // names first (every browser that runs the dashboard's ES modules reads woff2).
  ['katex', 'dist/katex.mjs', 'katex/katex.mjs'],
  ['katex', 'dist/katex.min.css', 'katex/katex.min.css'],
  ['katex', 'LICENSE', 'katex/LICENSE.txt'],
  ...(() => {
    const dir = join(nm, 'katex', 'dist', 'fonts');
    return existsSync(dir) ? readdirSync(dir).filter((f) => f.endsWith('.woff2')).sort()
      .map((f) => ['katex', `dist/fonts/${f}`, `katex/fonts/${f}`]) : [];
  })(),
];

const sha = (p) => createHash('sha256').update(readFileSync(p)).digest('hex');
const check = process.argv.includes('--check');
const versions = {};
let stale = [];
for (const [pkg, src, dst] of kFiles) {
  const from = join(nm, pkg, src);
  if (!existsSync(from)) {
    console.error(`vendor-web: ${from} is missing (run npm ci first)`);
    process.exit(2);
  }
  versions[pkg] = JSON.parse(readFileSync(join(nm, pkg, 'package.json'), 'utf8')).version;
  const to = join(out, dst);
  if (check) {
    if (!existsSync(to) || sha(to) !== sha(from)) stale.push(dst);
  } else {
    mkdirSync(dirname(to), { recursive: true });
    copyFileSync(from, to);
  }
}
const manifest = JSON.stringify({ note: 'written by scripts/vendor-web.mjs from node_modules', versions,
  files: Object.fromEntries(kFiles.map(([pkg, src, dst]) => [dst, `${pkg}/${src}`])) }, null, 2) + '\n';
const manifestPath = join(out, 'versions.json');
if (check) {
  if (!existsSync(manifestPath) || readFileSync(manifestPath, 'utf8') !== manifest) stale.push('versions.json');
  if (stale.length) {
    console.error(`vendor-web: web/vendor is stale (${stale.join(', ')}); run node scripts/vendor-web.mjs`);
    process.exit(1);
  }
  console.log('vendor-web: web/vendor matches node_modules', JSON.stringify(versions));
} else {
  writeFileSync(manifestPath, manifest);
  console.log('vendor-web: copied', kFiles.length, 'files', JSON.stringify(versions));
}
