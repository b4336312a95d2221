"""octosim.Client against real servers that the tests start (octosim serve, a free port)."""

import asyncio
import threading

import numpy as np
import pytest

import octosim

HOVER = {"scenario": "hover", "duration": 2}


def test_runs_telemetry_and_errors(server_factory):
    s = server_factory()
    c = octosim.Client(s.url)
    assert c.health()["status"] == "ok"
    rid = c.create_run(HOVER)
    done = c.wait(rid)
    assert done["status"] == "completed"
    tel = c.telemetry(rid)
    local = octosim.run(HOVER)
    assert list(k for k in tel if k is not None) == local.columns
    for name in local.columns:
        assert np.array_equal(tel[name], local.telemetry[name]), name
        assert np.shares_memory(tel[name], tel[None])
    assert c.telemetry_csv(rid) == local.csv()
    assert done["metrics"]["rmse"] == local.metrics["rmse"]
    with pytest.raises(octosim.ConfigError) as e:
        c.create_run({"plant": {"mass": -1}})
    with pytest.raises(octosim.ConfigError) as local_e:
        octosim.run({"plant": {"mass": -1}})
    assert e.value.pointer == local_e.value.pointer == "/plant/mass" and str(e.value) == str(local_e.value)
    with pytest.raises(octosim.ServerError) as e:
        c.get_run("nosuchrun")
    assert e.value.status == 404


def test_stream_with_a_live_command(server_factory):
    s = server_factory()
    c = octosim.Client(s.url)
    rid = c.create_run({"scenario": "hover", "duration": 1.5, "pace": 1})
    kinds, acked = [], False
    with c.stream(rid) as st:
        for msg in st:
            kinds.append(msg["type"])
            if msg["type"] == "hello":
                assert msg["columns"][0] == "t"
                st.send({"type": "command", "id": "g1", "command": "gust", "accel": [1, 0, 0], "duration": 0.2})
            if msg["type"] == "ack":
                acked = msg["id"] == "g1"
    assert kinds[0] == "hello" and kinds[-1] == "end" and "frame" in kinds and acked
    assert any(e["kind"] == "gust" for e in c.get_run(rid)["events"])


def test_stream_inside_a_running_event_loop(server_factory):
    # A Jupyter kernel's main thread runs an asyncio loop: the stream must read there as in a script.
    s = server_factory()
    c = octosim.Client(s.url)
    rid = c.create_run({"scenario": "hover", "duration": 0.5})

    async def read_inside_a_loop():
        with c.stream(rid) as st:
            return [m["type"] for m in st]

    kinds = asyncio.run(read_inside_a_loop())
    assert kinds[0] == "hello" and kinds[-1] == "end"
    assert all(t.name != "octosim-stream" for t in threading.enumerate())  # closed: its thread joined


def test_sweep_on_the_server_equals_the_local_one(server_factory):
    s = server_factory()
    spec = {"base": HOVER, "controllers": ["it2_adaptive", "pid"], "grid": {"/plant/mass": [1.4, 1.8]},
            "metrics": ["rmse/z"]}
    report, cases = octosim.Client(s.url).sweep(spec, timeout=120)
    local = octosim.sweep(spec, workers=2)
    assert report["status"] == "completed"
    assert octosim.Client(s.url).sweep_csv(report["id"]) == local.csv
    assert np.array_equal(np.asarray(cases["rmse/z"]), np.asarray(local.cases["rmse/z"]))


def test_a_students_identity(server_factory):
    s = server_factory("--students", "--token", "teacher-secret")
    ada = octosim.Client(s.url, student="Ada")
    me = ada.session()
    assert me["mode"] == "students" and me["identity"]["kind"] == "student" and me["identity"]["name"] == "Ada"
    rid = ada.create_run({"scenario": "hover", "duration": 30, "pace": 1})
    assert ada.get_run(rid)["owner"]["name"] == "Ada"
    bob = octosim.Client(s.url, student="Bob")
    with pytest.raises(octosim.ServerError) as e:
        bob.cancel(rid)
    assert e.value.status == 403
    assert [r["id"] for r in ada.runs(owner="me")["runs"]] == [rid]
    ada.cancel(rid)
    assert ada.wait(rid)["status"] == "cancelled"
    with pytest.raises(octosim.ServerError) as e:
        octosim.Client(s.url).create_run(HOVER)  # neither the token nor a student
    assert e.value.status == 401
    teacher = octosim.Client(s.url, token="teacher-secret")
    assert teacher.wait(teacher.create_run(HOVER))["status"] == "completed"
