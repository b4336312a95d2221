// Conformance (issue 21): a run changed by live commands is the same in every server form (the
// command line has no live commands, so only the server's forms are compared). scenarios.mjs's
// LIVE flight is followed from its first row by a stream viewer and a Foxglove viewer; while it
// flies it gets a gust through POST /api/runs/{id}/commands, a rotor fault through the stream
// and a mass change published on the Foxglove feed's /commands. Then:
//   - its rows, events and metrics in every server form, as for the scenarios (checks.mjs);
//   - each command answered once, on the channel it came by, at the simulated time its event
//     has (REST and stream acks carry t as a double: exact; the Foxglove status prints it to
//     the millisecond, "mass applied at t = 5.504 s", so that one is compared to 1e-3 s), and
//     each event at or after the row that triggered the command.
//   node live_commands_test.mjs <octosim binary> <source tree>
import { Tally, setup } from './harness.mjs';
import { downloads, flyOnServer, withServer } from './forms.mjs';
import { compareServerEventsMetrics, compareServerRows, serverForms } from './checks.mjs';
import { LIVE } from './scenarios.mjs';

const ctx = setup('live_commands_test');
const tally = new Tally('conformance.live_commands_test');

await withServer(ctx, tally, async (server) => {
  tally.scope = LIVE.name;
  const f = await flyOnServer(server, LIVE.config, { commands: LIVE.commands });
  tally.check('server', 'the run waited in the queue while its viewers attached', f.queuedAtAttach === 'queued', f.queuedAtAttach);
  tally.check('server', 'the run completed', f.run.status === 'completed', `${f.run.status} ${f.run.error ?? ''}`);
  tally.check('server', 'every command was sent while the run flew', f.unsent.length === 0, JSON.stringify(f.unsent));
  const d = await downloads(server, f.id, LIVE.slice);
  const forms = await serverForms(ctx, f, d, LIVE);
  compareServerRows(tally, f, d, forms, LIVE);
  const events = compareServerEventsMetrics(tally, f, forms, LIVE);

  for (const c of LIVE.commands) {
    const kind = c.body.command;
    const ev = events.filter((e) => e.kind === kind);
    if (!tally.check('REST events', `${kind}: one event`, ev.length === 1, JSON.stringify(events))) continue;
    const t = ev[0].t;
    tally.check('REST events', `${kind}: at or after the row that triggered it (t = ${c.at})`, t >= c.at, `event at t=${t}`);
    if (c.via === 'rest') {
      const r = f.replies.find((x) => x.body.id === c.body.id)?.reply;
      tally.check('REST ack', `${kind}: POST …/commands answers 200 with an ack`, r?.status === 200 && r.json?.type === 'ack', `${r?.status} ${r?.text}`);
      tally.value('REST ack', `${kind} ack`, 't', r?.json?.t, t, 'ack t');
      tally.value('REST ack', `${kind} ack`, 'id', r?.json?.id, c.body.id, 'ack id');
    } else if (c.via === 'stream') {
      const acks = f.stream.acks.filter((a) => a.id === c.body.id);
      tally.check('stream ack', `${kind}: one ack on the stream`, acks.length === 1, JSON.stringify(f.stream.acks));
      tally.value('stream ack', `${kind} ack`, 't', acks[0]?.t, t, 'ack t');
      tally.value('stream ack', `${kind} ack`, 'command', acks[0]?.command, kind, 'ack command');
      tally.check('stream ack', 'no command refused', f.stream.errors.length === 0, JSON.stringify(f.stream.errors));
    } else {
      const st = f.fox.statuses.filter((s) => s.message.startsWith(`${kind} applied at t = `));
      tally.check('Foxglove status', `${kind}: one status "${kind} applied at t = ..."`, st.length === 1, JSON.stringify(f.fox.statuses));
      const shown = Number(/t = ([-\d.e+]+) s/.exec(st[0]?.message ?? '')?.[1]);
      tally.near('Foxglove status', `${kind} status`, 't (to the millisecond it is printed with)', shown, t, 0.0005 + 1e-12, 'status t');
      tally.value('Foxglove status', `${kind} status`, 'level (info)', st[0]?.level, 0, 'status level');
    }
  }
});
