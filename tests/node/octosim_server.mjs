// Starts `octosim serve --port 0 ...` for the Node.js test and benchmark scripts and resolves once
// it prints the port it chose. Returns {proc, port, base}; the caller stops proc. Also api(), a
// REST call against such a server.
import { spawn } from 'node:child_process';

export async function startOctosim(bin, args) {
  const proc = spawn(bin, ['serve', '--port', '0', ...args], { stdio: ['ignore', 'ignore', 'pipe'] });
  const port = await new Promise((resolve, reject) => {
    let err = '';
    proc.stderr.on('data', (d) => {
      err += d;
      const m = /serving http:\/\/127\.0\.0\.1:(\d+)\//.exec(err);
      if (m) resolve(Number(m[1]));
    });
    proc.on('exit', () => reject(new Error(`server exited: ${err}`)));
  });
  return { proc, port, base: `http://127.0.0.1:${port}` };
}

// A REST call: {status, json (null when the body is not JSON), text, headers}.
export async function api(base, method, p, body) {
  const res = await fetch(base + p, {
    method,
    headers: body === undefined ? {} : { 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text, headers: res.headers };
}
