// What the conformance tests share: their arguments, the committed node_modules, a scratch
// folder, and the tally. The tally counts every compared value per form (CSV, JSON, stream,
// MCAP, Foxglove, ...), prints each disagreement with its form, place, field and both values,
// and goes on after one, so a single run lists every disagreement; at the end it prints the
// count of compared values per form and exits 1 if any differed.
import { mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';

/** The test's arguments and a require() of the project's packages: {octosim, root, require, dir}. */
export function setup(name) {
  const [octosim, root] = process.argv.slice(2);
  if (!octosim || !root) {
    console.error(`usage: node ${name}.mjs <octosim binary> <source tree>`);
    process.exit(2);
  }
  const require = createRequire(path.resolve(root, 'package.json'));
  const dir = mkdtempSync(path.join(tmpdir(), `octosim-${name}-`));
  return { octosim: path.resolve(octosim), root: path.resolve(root), require, dir, cleanup: () => rmSync(dir, { recursive: true, force: true }) };
}

/** A value as a message shows it: numbers in their shortest round-trip text, strings quoted. */
export function show(v) {
  if (v === undefined) return '(absent)';
  if (typeof v === 'number') return Object.is(v, -0) ? '-0' : String(v);
  if (typeof v === 'bigint') return `${v}n`;
  const s = JSON.stringify(v);
  return s.length > 160 ? `${s.slice(0, 157)}...` : s;
}

/**
 * Two leaves the same: numbers bit for bit (Object.is: -0 is not 0), a JSON null standing for
 * a number that is not finite (JSON has no NaN; the CSV writes nan, inf), everything else ===.
 */
export function sameLeaf(a, b) {
  if (typeof a === 'number' && typeof b === 'number') return Object.is(a, b) || (Number.isNaN(a) && Number.isNaN(b));
  if (a === null && typeof b === 'number') return !Number.isFinite(b);
  if (b === null && typeof a === 'number') return !Number.isFinite(a);
  return a === b;
}

const MAX_SHOWN = 6; // disagreements printed per (form, kind of field); the rest are counted

export class Tally {
  constructor(label) {
    this.label = label;
    this.forms = new Map(); // form -> {compared, unequal}
    this.groups = new Map(); // form + field -> {shown, more}
    this.checks = 0;
    this.failed = 0;
    this.scope = ''; // the flight being compared (a scenario), put before every place
  }

  form(name) {
    if (!this.forms.has(name)) this.forms.set(name, { compared: 0, unequal: 0, checks: 0, failed: 0 });
    return this.forms.get(name);
  }

  report(form, group, line) {
    const key = `${form}\u0000${this.scope ? `${this.scope}: ` : ''}${group}`;
    const g = this.groups.get(key) ?? { shown: 0, more: 0 };
    this.groups.set(key, g);
    if (g.shown < MAX_SHOWN) {
      g.shown++;
      console.error(`FAIL [${form}] ${this.scope ? `${this.scope}: ` : ''}${line}`);
    } else {
      g.more++;
    }
  }

  /** One compared value: `where` says which row/message/time, `field` which value. */
  value(form, where, field, got, want, group = field) {
    const f = this.form(form);
    f.compared++;
    if (sameLeaf(got, want)) return true;
    f.unequal++;
    this.report(form, group, `${where}: ${field}: ${show(got)}, reference ${show(want)}`);
    return false;
  }

  /**
   * Two JSON values leaf by leaf (objects by key, arrays by index): each leaf is one compared
   * value, a key on one side only a disagreement. `skip(path)` leaves a path out.
   */
  deep(form, where, got, want, skip = () => false, at = '', group = null) {
    if (skip(at)) return;
    const grp = group ?? (at.replace(/\/\d+(?=\/|$)/g, '/#') || '(whole)');
    const isObj = (v) => v !== null && typeof v === 'object';
    if (isObj(got) && isObj(want) && Array.isArray(got) === Array.isArray(want)) {
      if (Array.isArray(got)) {
        if (got.length !== want.length) {
          this.value(form, where, `${at || '(whole)'} length`, got.length, want.length, grp);
        }
        for (let i = 0; i < Math.min(got.length, want.length); i++) this.deep(form, where, got[i], want[i], skip, `${at}/${i}`);
        return;
      }
      for (const k of new Set([...Object.keys(want), ...Object.keys(got)])) {
        const p = `${at}/${k}`;
        if (skip(p)) continue;
        if (!(k in got) || !(k in want)) {
          this.value(form, where, p, k in got ? got[k] : undefined, k in want ? want[k] : undefined, p.replace(/\/\d+(?=\/|$)/g, '/#'));
          continue;
        }
        this.deep(form, where, got[k], want[k], skip, p);
      }
      return;
    }
    this.value(form, where, at || '(whole)', got, want, grp);
  }

  /** One value compared within a tolerance, where a form computes it rather than copies it (say why at the call). */
  near(form, where, field, got, want, tol, group = field) {
    const f = this.form(form);
    f.compared++;
    if (typeof got === 'number' && typeof want === 'number' && Math.abs(got - want) <= tol) return true;
    f.unequal++;
    this.report(form, group, `${where}: ${field}: ${show(got)}, reference ${show(want)} (tolerance ${tol})`);
    return false;
  }

  /** A check that is not a comparison of values (a status, an exit code, a count). */
  check(form, what, ok, extra = '') {
    this.checks++;
    const f = this.form(form);
    f.checks++;
    if (!ok) {
      this.failed++;
      f.failed++;
      this.report(form, `check: ${what}`, `${what}${extra ? `: ${extra}` : ''}`);
    }
    return ok;
  }

  /** An exception that ended part of the test early. */
  crash(form, e) {
    this.failed++;
    this.form(form).failed++;
    console.error(`FAIL [${form}] ${this.scope ? `${this.scope}: ` : ''}stopped by an error: ${e?.stack ?? e}`);
  }

  /** Prints the disagreements not shown, the table of compared values per form, and exits. */
  finish() {
    for (const [key, g] of this.groups)
      if (g.more) console.error(`FAIL [${key.split('\u0000')[0]}] ... and ${g.more} more of ${key.split('\u0000')[1]}`);
    const rows = [...this.forms.entries()];
    const w = Math.max(4, ...rows.map(([n]) => n.length));
    console.log(`\n${this.label}: compared values per form`);
    const line = (n, f) => console.log(`${n.padEnd(w)}  ${String(f.compared).padStart(9)}  ${String(f.unequal).padStart(8)}  ${String(f.checks).padStart(7)}  ${String(f.failed).padStart(7)}`);
    console.log(`${'form'.padEnd(w)}  ${'compared'.padStart(9)}  ${'unequal'.padStart(8)}  ${'checks'.padStart(7)}  ${'failed'.padStart(7)}`);
    const all = { compared: 0, unequal: 0, checks: 0, failed: 0 };
    for (const [n, f] of rows) {
      line(n, f);
      for (const k of Object.keys(all)) all[k] += f[k];
    }
    line('all', all);
    const { compared, unequal } = all;
    const ok = unequal === 0 && this.failed === 0 && compared + this.checks > 0;
    console.log(`${this.label}: ${ok ? 'all equal' : `${unequal} values differ, ${this.failed} of ${this.checks} checks failed`}`);
    process.exit(ok ? 0 : 1);
  }
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export async function withTimeout(p, ms, what) {
  let timer;
  const t = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`timeout after ${ms} ms: ${what}`)), ms);
  });
  try {
    return await Promise.race([p, t]);
  } finally {
    clearTimeout(timer);
  }
}

/**
 * Timing figures differ from one flight to the next: left out of every comparison (wall and CPU
 * time, the real-time factor, and any other `*_time_s` or rate a renaming may bring).
 */
export const isTimingKey = (k) => /wall|cpu|realtime|elapsed|compute|stepping|_time_s$|_per_s$/.test(k);
