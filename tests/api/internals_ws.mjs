// Helper of internals_test.sh: watches a live run's stream, asking for internals at connect
// (?internals=AXIS); after 5 of them asks for another axis by message (a viewer has one axis:
// the new one replaces it), after 5 of those for none (null). Writes what it got as JSON:
//   {"internals": [...], "acks": [...], "errors": [...], "log": [kinds in order], "refused", "end"}
//   node internals_ws.mjs <source tree> <ws base> <run id> <axis at connect> [axis by message]
import { createRequire } from 'node:module';
import path from 'node:path';

const [root, wsBase, id, atConnect, byMessage] = process.argv.slice(2);
const require = createRequire(path.resolve(root, 'package.json'));
const WebSocket = require('ws');

const out = { internals: [], acks: [], errors: [], log: [], refused: null, end: false };
let asked = 0;
const ws = new WebSocket(`${wsBase}/api/runs/${id}/stream?internals=${encodeURIComponent(atConnect)}`);
const done = () => { process.stdout.write(JSON.stringify(out)); process.exit(0); };
setTimeout(done, 60000);
ws.on('unexpected-response', (_req, res) => { out.refused = res.statusCode; done(); });
ws.on('error', () => done());
ws.on('close', done);
ws.on('message', (data) => {
  const m = JSON.parse(data.toString());
  out.log.push(m.type === 'internals' ? `internals:${m.axis}` : m.type === 'ack' ? `ack:${m.axis}` : m.type);
  if (m.type === 'hello') {
    // a bad request, then (if asked) a second axis by message
    ws.send(JSON.stringify({ type: 'internals', id: 'bad', axis: 'w' }));
    ws.send(JSON.stringify({ type: 'internals', id: 'bad2' }));
  } else if (m.type === 'internals') {
    out.internals.push(m);
    const n = out.internals.length;
    if (byMessage && n === 5 && asked === 0) {
      asked = 1;
      ws.send(JSON.stringify({ type: 'internals', id: 'more', axis: byMessage }));
    } else if (byMessage && asked === 1 && out.internals.filter((i) => i.axis === byMessage).length === 5) {
      asked = 2;
      ws.send(JSON.stringify({ type: 'internals', id: 'stop', axis: null }));
    }
  } else if (m.type === 'ack') {
    out.acks.push(m);
  } else if (m.type === 'error') {
    out.errors.push(m);
  } else if (m.type === 'end') {
    out.end = true;
  }
});
