// The Replay view's data: a finished run and its stored telemetry (GET /api/runs/{id}, then
// GET /api/runs/{id}/telemetry thinned with `every` to at most kReplayRows rows), as a Trace.
import { api, kFinished } from '../core/api.js';
import { Trace } from '../core/telemetry.js';

const kReplayRows = 8000;   // stored rows fetched for a replay (thinned with `every` beyond)

/** The run (given up to 2 s to be marked finished: a live run's end arrives first) and its telemetry. */
export async function loadReplay(id) {
  let run = await api.run(id);
  for (let k = 0; k < 10 && !kFinished.has(run.status); k++) {
    await new Promise((r) => setTimeout(r, 200));
    run = await api.run(id);
  }
  const every = Math.max(1, Math.ceil((run.telemetry_rows ?? 0) / kReplayRows));
  const tel = await api.telemetry(id, { every });
  return { run, tel };
}

/** The stored rows as a trace (columns as the server named them). */
export function replayTrace(tel) {
  const trace = new Trace(tel.columns, tel.rows.length);
  trace.append(tel.rows);
  return trace;
}
