// The address bar as the dashboard's view: what an address names, and the history entries the
// views write. #run=ID a run, #sweep=ID a sweep, #class, #lessons, #sweeps, #compare a view of its
// own; none is Live.

/** The views an address names by themselves (#class …); a run's is #run=…, none is Live. */
const kAddressed = new Set(['class', 'lessons', 'sweeps', 'compare']);

/** What the address names: {run}, {sweep}, {view} or null (nothing: Live). */
export function addressed(hash = location.hash) {
  const run = /run=([\w-]+)/.exec(hash);
  if (run) return { run: run[1] };
  const sweep = /sweep=([\w-]+)/.exec(hash);
  if (sweep) return { sweep: sweep[1] };
  return kAddressed.has(hash.slice(1)) ? { view: hash.slice(1) } : null;
}

/** A run's address; from a view of its own (a class tile, a lesson) a new entry, so Back returns there. */
export function addressRun(id) {
  if (kAddressed.has(location.hash.slice(1))) history.pushState(null, '', `#run=${id}`);
  else history.replaceState(null, '', `#run=${id}`);
}

/**
 * A tab's address, a new history entry (so Back returns to the view before). Live and Replay
 * name the run shown when it is in that mode.
 */
export function addressView(view, runId, mode) {
  const hash = kAddressed.has(view) ? `#${view}`
    : (view === 'live' || view === 'replay') && runId && view === mode ? `#run=${runId}` : '';
  if (location.hash === hash) return;
  history.pushState(null, '', hash || location.pathname + location.search);
}
