// A class on one server (issue 22). Benchmark, not a test: prints figures and a verdict against
// the targets; exits 0 whatever the verdict unless --strict.
//   node tests/bench/classroom_bench.mjs <octosim> <source tree> [--students 100] [--duration 20]
//        [--pace0 20] [--sweep 200] [--chromium 3] [--client-nice 10] [--stream-hz 30] [--max-wall S] [--seed 1]
//        [--mode auto|open|students] [--server-arg ARG ...] [--json OUT.json] [--strict]
// Its own server (the real binary, a temporary database, --host 127.0.0.1, --workers 2; with
// --mode students or when `serve --help` lists --students, `--students --token T`). Students
// mode is then confirmed by GET /api/session answering 200 with mode "students"; each student
// gets its own cookie from POST /api/session, the background work the teacher's token.
// Within the first second, --students students press Launch: each POSTs a paced `paper` run
// (pace 1, --duration s, stream_hz 30), watches its stream, and at two random moments sends a
// gust and a rotor fault over the WebSocket; --chromium of them are real dashboards (Chromium)
// instead of Node clients. At the same moment --pace0 full `paper` runs at pace 0 and a sweep of
// --sweep full `paper` flights are posted. A 429/503 to a POST is answered by waiting its
// Retry-After and posting again, until --max-wall (default: duration + 40 s) after the start,
// when the bench stops waiting: a run not started by then is reported as never started.
// Measured: start latency (the student's first POST to the server's timings.started_at), runs
// that waited for a slot, frame gaps, dropped frames (/metrics), command ack latency, 429/503,
// refused WebSockets (past --max-ws-clients), the server's CPU per core and peak RSS, and the
// CPU of the clients (this process and the Chromiums), which share the cores with the server.
import { execFileSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { loadAvg, sleep, startServer } from './bench_lib.mjs';
import { closeDashboard, launchFromDashboard, openDashboard, readDashboard } from './classroom_browsers.mjs';
import { epoch, finishBackground, newStudent, rng, sessionMode, settleRecords, startBackground, student } from './classroom_clients.mjs';
import { summarise, textReport } from './classroom_report.mjs';
import { descendantsCpuSeconds, measure, serverFigures, startSampler } from './classroom_server.mjs';

const kUsage = 'usage: node classroom_bench.mjs <octosim> <source tree> [--students 100] [--duration 20] [--pace0 20] ' +
  '[--sweep 200] [--chromium 3] [--client-nice 10] [--stream-hz 30] [--max-wall S] [--seed 1] [--mode auto|open|students] ' +
  '[--server-arg ARG ...] [--json OUT.json] [--strict]';

function parseArgs(argv) {
  const [bin, root, ...rest] = argv;
  if (!bin || !root) { console.error(kUsage); process.exit(2); }
  const opt = { bin: path.resolve(bin), root: path.resolve(root), students: 100, duration: 20, pace0: 20, sweep: 200,
    chromium: 3, clientNice: 10, streamHz: 30, maxWall: null, seed: 1, mode: 'auto', serverArgs: [], json: null, strict: false };
  const num = (k, v, min) => {
    const x = Number(v);
    if (!Number.isFinite(x) || x < min) { console.error(`${k}: must be a number >= ${min}, got ${JSON.stringify(v)}`); process.exit(2); }
    return x;
  };
  for (let i = 0; i < rest.length; i++) {
    const k = rest[i];
    const v = () => { if (i + 1 >= rest.length) { console.error(`${k}: needs a value`); process.exit(2); } return rest[++i]; };
    if (k === '--students') opt.students = num(k, v(), 1);
    else if (k === '--duration') opt.duration = num(k, v(), 0.1);
    else if (k === '--pace0') opt.pace0 = num(k, v(), 0);
    else if (k === '--sweep') opt.sweep = num(k, v(), 0);
    else if (k === '--chromium') opt.chromium = num(k, v(), 0);
    else if (k === '--client-nice') opt.clientNice = Math.min(19, Math.round(num(k, v(), 0)));
    else if (k === '--stream-hz') opt.streamHz = num(k, v(), 1);
    else if (k === '--max-wall') opt.maxWall = num(k, v(), 1);
    else if (k === '--seed') opt.seed = num(k, v(), 0);
    else if (k === '--mode') {
      opt.mode = v();
      if (!['auto', 'open', 'students'].includes(opt.mode)) { console.error(`--mode: must be auto, open or students, got ${opt.mode}`); process.exit(2); }
    } else if (k === '--server-arg') opt.serverArgs.push(v());
    else if (k === '--json') opt.json = v();
    else if (k === '--strict') opt.strict = true;
    else { console.error(`unknown argument ${k}\n${kUsage}`); process.exit(2); }
  }
  if (opt.chromium > opt.students) { console.error(`--chromium: at most --students (${opt.students}), got ${opt.chromium}`); process.exit(2); }
  opt.maxWall ??= opt.duration + 40;
  return opt;
}

// Whether this binary's `serve` has the students mode (today's main has not).
function serveHasStudents(bin) {
  try { return /--students\b/.test(execFileSync(bin, ['serve', '--help'], { encoding: 'utf8' })); } catch { return false; }
}

const log = (...a) => process.stderr.write(`${a.join(' ')}\n`);

async function main(opt) {
  const wantStudents = opt.mode === 'students' || (opt.mode === 'auto' && serveHasStudents(opt.bin));
  const token = `bench-teacher-${process.pid}`;
  const flags = [...(wantStudents ? ['--students', '--token', token] : []), ...opt.serverArgs];
  const loadStart = loadAvg();
  const tSetup = epoch();
  const server = await startServer(opt.bin, opt.root, flags);
  const dashboards = [];
  const cleanup = async () => {
    for (const d of dashboards) await closeDashboard(d);
    await server.stop();
  };
  process.once('SIGINT', async () => { await cleanup(); process.exit(130); });
  process.once('SIGTERM', async () => { await cleanup(); process.exit(143); });
  try {
    const reported = await sessionMode(server.base);
    const sessMode = reported === 'students';
    if (wantStudents && !sessMode) throw new Error(`started with --students but GET /api/session says mode ${reported}`);
    const mode = reported ?? 'open';
    const ctx = { base: server.base, opt, identities: [], teacher: sessMode ? { token } : null };
    const nNode = opt.students - opt.chromium;
    log(`server pid ${server.pid} on ${server.base}, ${mode} mode; ${nNode} Node students, ${opt.chromium} dashboards (Chromium at nice ${opt.clientNice})`);
    if (sessMode) {
      for (let i = 0; i < nNode; i += 20) {
        const batch = Array.from({ length: Math.min(20, nNode - i) }, (_, j) => newStudent(server.base, `student ${i + j}`));
        ctx.identities.push(...await Promise.all(batch));
      }
    } else ctx.identities = Array.from({ length: nNode }, () => null);
    for (let k = 0; k < opt.chromium; k++) {
      log(`opening dashboard ${k + 1} of ${opt.chromium}...`);
      dashboards.push(await openDashboard(opt.root, server.base, `dashboard ${k}`, sessMode, opt.clientNice));
    }
    await sleep(500);

    // The class: everyone within the first second, the background at once.
    const sampler = startSampler(server);
    const before = await measure(server);
    const cpu0 = process.cpuUsage();
    const kids0 = descendantsCpuSeconds(process.pid, server.pid);
    const t0 = epoch() + 0.2;
    const until = t0 + opt.maxWall;
    const rand = rng(opt.seed);
    const bgP = startBackground(ctx, t0, until);
    const studentsP = Array.from({ length: nNode }, (_, i) => student(ctx, i, t0 + rand(), until));
    const config = { scenario: 'paper', pace: 1, duration: opt.duration, stream_hz: opt.streamHz };
    const browserRecs = await Promise.all(dashboards.map((d) =>
      launchFromDashboard(d, t0 + rand(), until, { ...config, name: d.name })));
    // The dashboards are read near the end of their runs, while still live.
    const browserFigs = [];
    const readAt = Math.min(until, t0 + 1 + 0.85 * opt.duration) - epoch();
    if (dashboards.length) {
      await sleep(Math.max(0, readAt * 1000));
      for (const d of dashboards) {
        try { browserFigs.push(await readDashboard(d)); } catch (e) { browserFigs.push({ shows_own_run: false, error: String(e.message) }); }
      }
    }
    const records = await Promise.all(studentsP);
    const bg = await bgP;
    const wallS = epoch() - t0;
    const after = await measure(server);
    const cpu = process.cpuUsage(cpu0);
    const kids = descendantsCpuSeconds(process.pid, server.pid) - kids0;
    await sampler.stop();
    const loadEnd = loadAvg();
    const all = [...records, ...browserRecs];
    await settleRecords(ctx, all, until);
    browserRecs.forEach((r, k) => { if (browserFigs[k]) browserFigs[k].start_latency_s = Number.isFinite(r.startLatencyS) ? +r.startLatencyS.toFixed(3) : null; });
    const background = await finishBackground(ctx, bg);
    const srv = serverFigures(server, sampler, before, after, wallS);
    const cores = srv.cores;
    const clients = {
      node_cpu_s: +((cpu.user + cpu.system) / 1e6).toFixed(2),
      node_cpu_percent_per_core: +((100 * (cpu.user + cpu.system)) / 1e6 / (wallS * cores)).toFixed(1),
      chromium_cpu_s: +kids.toFixed(2),
      chromium_cpu_percent_per_core: opt.chromium ? +((100 * kids) / (wallS * cores)).toFixed(1) : null,
    };
    const sum = summarise({ opt, mode, students: all, background, server: srv, clients, browsers: browserFigs,
      wallS, loadStart, loadEnd });
    const nodeRecs = records;
    sum.setup_s = +(t0 - tSetup).toFixed(1);
    sum.students.node_clients = nodeRecs.length;
    sum.students.other_message_types = Object.assign({}, ...nodeRecs.map((r) => r.otherMessages));
    return sum;
  } finally {
    await cleanup();
  }
}

const opt = parseArgs(process.argv.slice(2));
const sum = await main(opt);
console.log(JSON.stringify(sum, null, 2));
console.log();
const { text, met } = textReport(sum);
console.log(text);
if (opt.json) writeFileSync(opt.json, JSON.stringify(sum, null, 2));
process.exit(opt.strict && !met ? 1 : 0);
