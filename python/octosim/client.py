"""octosim.Client: a client of a running `octosim serve` (README "REST endpoints", "WebSocket").

Needs nothing but the standard library, NumPy and, for stream(), Debian's python3-websockets.
"""

import asyncio
import json
import sys
import threading
import time
import urllib.error
import urllib.parse
import urllib.request

import numpy as np

from ._octosim import ConfigError

_LIVE = ("queued", "running")


class ServerError(RuntimeError):
    """A non-2xx answer: .status, .problem (the application/problem+json body, or None)."""

    def __init__(self, status, problem, text):
        self.status = status
        self.problem = problem
        detail = problem.get("detail") if isinstance(problem, dict) else None
        super().__init__(f"HTTP {status}: {detail or text}")


class Client:
    """A client of the server at `url` ("http://host:port").

    token: the server's --token (sent as Authorization: Bearer). student: in a lab class
    (serve --students), the name to fly as: the client asks the server for a student identity
    (POST /api/session {"name": ...}), keeps its cookie and sends it with every request and
    stream, so its runs are owned by that student, as a student's dashboard does.
    """

    def __init__(self, url, token=None, student=None, timeout=30.0):
        self.url = url.rstrip("/")
        self.token = token
        self.timeout = timeout
        self.cookie = None
        if student is not None:
            self.sign_in(student)

    # --- plumbing ---------------------------------------------------------------------------

    def _headers(self, extra=None):
        h = {"Accept": "application/json"}
        if self.token:
            h["Authorization"] = f"Bearer {self.token}"
        if self.cookie:
            h["Cookie"] = self.cookie
        h.update(extra or {})
        return h

    def _request(self, method, path, body=None, raw=False, params=None):
        url = self.url + path
        if params:
            url += "?" + urllib.parse.urlencode({k: v for k, v in params.items() if v is not None})
        data = None
        headers = self._headers()
        if body is not None:
            data = body if isinstance(body, bytes) else json.dumps(body, allow_nan=False).encode()
            headers["Content-Type"] = "application/json"
        req = urllib.request.Request(url, data=data, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                payload = resp.read()
                cookie = resp.headers.get("Set-Cookie")
        except urllib.error.HTTPError as e:
            text = e.read().decode(errors="replace")
            try:
                problem = json.loads(text)
            except ValueError:
                problem = None
            errors = problem.get("errors") if isinstance(problem, dict) else None
            if e.code == 400 and errors and all("pointer" in x for x in errors):
                err = ConfigError("; ".join((x["pointer"] + ": " if x["pointer"] else "") + x["detail"]
                                            for x in errors))
                err.pointer = errors[0]["pointer"]
                err.errors = [(x["pointer"], x["detail"]) for x in errors]
                err.status = 400
                raise err from None
            raise ServerError(e.code, problem, text) from None
        if cookie and "octosim_student=" in cookie:
            self.cookie = cookie.split(";", 1)[0]
        if raw:
            return payload
        return json.loads(payload) if payload else None

    # --- the server -------------------------------------------------------------------------

    def health(self):
        return self._request("GET", "/api/health")

    def session(self):
        """The server's mode and who this client is (GET /api/session)."""
        return self._request("GET", "/api/session")

    def sign_in(self, name):
        """A student identity in a lab class: its cookie is kept for every later request."""
        return self._request("POST", "/api/session", {"name": name})

    def scenarios(self):
        return self._request("GET", "/api/scenarios")

    # --- runs -------------------------------------------------------------------------------

    def create_run(self, config=None):
        """Queues a run of `config` (POST /api/runs): its id. A refused config raises ConfigError."""
        return self._request("POST", "/api/runs", {} if config is None else config)["id"]

    def get_run(self, run_id):
        return self._request("GET", f"/api/runs/{run_id}")

    def runs(self, **params):
        """GET /api/runs (status=, limit=, cursor=, owner=)."""
        return self._request("GET", "/api/runs", params=params)

    def wait(self, run_id, timeout=600.0, poll=0.05):
        """Waits for the run to end; returns GET /api/runs/{id}'s body."""
        deadline = time.monotonic() + timeout
        while True:
            r = self.get_run(run_id)
            if r["status"] not in _LIVE:
                return r
            if time.monotonic() > deadline:
                raise TimeoutError(f"run {run_id} still {r['status']} after {timeout} s")
            time.sleep(poll)
            poll = min(poll * 1.5, 0.5)

    def run(self, config=None, timeout=600.0):
        """create_run then wait."""
        return self.wait(self.create_run(config), timeout)

    def telemetry(self, run_id, every=None, start=None, end=None):
        """The run's recorded rows: {column: NumPy array}, each a view on one rows × columns array
        (under the key None)."""
        body = self._request("GET", f"/api/runs/{run_id}/telemetry",
                             params={"format": "json", "every": every, "from": start, "to": end})
        cols = body["columns"]
        a = np.array(body["rows"], dtype=np.float64).reshape(-1, len(cols))
        out = {name: a[:, j] for j, name in enumerate(cols)}
        out[None] = a
        return out

    def telemetry_csv(self, run_id):
        return self._request("GET", f"/api/runs/{run_id}/telemetry", raw=True, params={"format": "csv"})

    def command(self, run_id, command, **fields):
        """A live command (POST /api/runs/{id}/commands): command(id, "gust", accel=[1, 0, 0])."""
        return self._request("POST", f"/api/runs/{run_id}/commands", dict(fields, command=command))

    def cancel(self, run_id):
        return self._request("POST", f"/api/runs/{run_id}/cancel")

    def delete(self, run_id):
        return self._request("DELETE", f"/api/runs/{run_id}")

    def stream(self, run_id, internals=None):
        """The run's WebSocket: iterate it for its messages (hello, frame, event, ack, end, ...) as
        dicts; the iteration stops after "end". send(dict) sends a command message."""
        return Stream(self, run_id, internals)

    # --- sweeps -----------------------------------------------------------------------------

    def create_sweep(self, spec):
        return self._request("POST", "/api/sweeps", spec)["id"]

    def get_sweep(self, sweep_id, **params):
        return self._request("GET", f"/api/sweeps/{sweep_id}", params=params)

    def wait_sweep(self, sweep_id, timeout=3600.0, poll=0.1):
        deadline = time.monotonic() + timeout
        while True:
            s = self.get_sweep(sweep_id, aggregates="false")
            if s["status"] not in _LIVE:
                return self.get_sweep(sweep_id)
            if time.monotonic() > deadline:
                raise TimeoutError(f"sweep {sweep_id} still {s['status']} after {timeout} s")
            time.sleep(poll)
            poll = min(poll * 1.5, 1.0)

    def sweep_csv(self, sweep_id):
        """The bytes of `octosim sweep report --csv` (GET /api/sweeps/{id}/results.csv)."""
        return self._request("GET", f"/api/sweeps/{sweep_id}/results.csv", raw=True)

    def sweep(self, spec, timeout=3600.0):
        """Flies a sweep on the server: (its body with the aggregates, the per-case table as
        octosim.sweep returns it)."""
        from .sweeps import _table
        sid = self.create_sweep(spec)
        report = self.wait_sweep(sid, timeout)
        return report, _table(self.sweep_csv(sid).decode())


class Stream:
    """An iterator over a run's WebSocket messages, on python3-websockets' asyncio client. The
    client's event loop runs on a private thread, so the stream reads the same from a plain
    script and from inside a running event loop (a Jupyter kernel's)."""

    def __init__(self, client, run_id, internals=None):
        import websockets  # python3-websockets; only the stream needs it

        self._websockets = websockets
        base = "ws" + client.url[len("http"):]
        url = f"{base}/api/runs/{run_id}/stream"
        if internals:
            url += "?internals=" + urllib.parse.quote(internals)
        headers = {k: v for k, v in client._headers().items() if k in ("Authorization", "Cookie")}
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, name="octosim-stream", daemon=True)
        self._thread.start()
        self._ended = False
        self._ws = None
        self._close_timeout = client.timeout

        async def connect():  # websockets 10 binds a connection to the loop running it
            return await websockets.connect(url, extra_headers=headers, max_size=None, open_timeout=client.timeout)

        try:
            self._ws = self._call(connect())
        except BaseException:
            self._stop_loop()
            raise

    def _call(self, coroutine, timeout=None):
        future = asyncio.run_coroutine_threadsafe(coroutine, self._loop)
        try:
            return future.result(timeout)
        except BaseException:  # interrupted (Ctrl-C, a kernel's interrupt): leave no recv() pending
            future.cancel()
            raise

    def _stop_loop(self):
        self._loop.call_soon_threadsafe(self._loop.stop)
        self._thread.join()
        self._loop.close()

    def __iter__(self):
        return self

    def __next__(self):
        if self._ended:
            raise StopIteration
        try:
            msg = json.loads(self._call(self._ws.recv()))
        except self._websockets.ConnectionClosed:
            self.close()
            raise StopIteration from None
        if msg.get("type") == "end":
            self._ended = True
        return msg

    def send(self, message):
        """Sends one message ({"type": "command", "id": ..., "command": ..., ...})."""
        self._call(self._ws.send(json.dumps(message)))

    def close(self):
        if self._loop.is_closed():
            return
        try:
            if self._ws is not None:
                self._call(self._ws.close(), timeout=self._close_timeout)
        finally:
            self._stop_loop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        # At interpreter exit the loop's daemon thread is frozen: nothing sent could be awaited.
        thread = getattr(self, "_thread", None)
        if thread is None or sys.is_finalizing() or not thread.is_alive():
            return
        try:
            self.close()
        except Exception:
            pass
