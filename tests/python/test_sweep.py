"""octosim.sweep: the CLI's sweep, flown in this process."""

import io
import json
import subprocess
import sys

import numpy as np

import octosim

SPEC = {"name": "py test", "base": {"scenario": "hover", "duration": 2},
        "controllers": ["it2_adaptive", "pid"],
        "grid": {"/plant/mass": [1.4, 1.8]},
        "random": {"n": 2, "seed": 7, "draws": {"/plant/Ix": {"dist": "uniform", "min": 0.03, "max": 0.06}}},
        "metrics": ["rmse/z", "max_abs_error/z", "max_tilt"]}


def test_sweep_equals_the_clis_report(cli, tmp):
    (tmp / "spec.json").write_text(json.dumps(SPEC))
    p = subprocess.run([cli, "sweep", "run", tmp / "spec.json", "--out", tmp / "cli", "--workers", "2"],
                       capture_output=True)
    assert p.returncode == 0, p.stderr
    csv = subprocess.run([cli, "sweep", "report", tmp / "cli", "--csv"], capture_output=True, check=True).stdout
    full = json.loads(subprocess.run([cli, "sweep", "report", tmp / "cli", "--json"], capture_output=True,
                                     check=True).stdout)
    r = octosim.sweep(SPEC, workers=2)
    assert r.csv == csv
    assert r.report["controllers"] == full["aggregates"]["controllers"]
    assert r.report["flights_recorded"] == 8 and r.db is None
    cases = r.cases
    col = cases["rmse/z"]
    assert len(col) == 8 and np.asarray(col).dtype == np.float64
    assert list(np.asarray(cases["controller"])) == ["it2_adaptive", "pid"] * 4
    # out= keeps the file, and a second call resumes it (nothing flown again, same bytes).
    kept = octosim.sweep(SPEC, workers=1, out=tmp / "py")
    assert kept.csv == csv and (tmp / "py" / "sweep.db").exists()
    assert octosim.sweep(SPEC, workers=1, out=tmp / "py").csv == csv


def test_spec_errors_name_the_pointer():
    bad = dict(SPEC, grid={"/plant/nosuch": [1]})
    try:
        octosim.sweep(bad)
    except octosim.ConfigError as e:
        assert e.pointer.startswith("/grid") and str(e).startswith("bad sweep spec: /grid")
    else:
        raise AssertionError("no error")


def test_cases_are_a_pandas_dataframe():
    import pandas  # Debian's python3-pandas (scripts/install-deps.sh python, test)

    r = octosim.sweep(SPEC, workers=2)
    cases = r.cases
    assert isinstance(cases, pandas.DataFrame)
    # The table is the CSV's, value for value, as pandas itself reads it (shortest round-trip text).
    read = pandas.read_csv(io.BytesIO(r.csv), float_precision="round_trip")
    # pandas guesses int64 for a metric column that happens to hold only whole numbers; the table
    # keeps every metric float64, whatever its values.
    pandas.testing.assert_frame_equal(cases, read, check_dtype=False)
    assert {c: str(t) for c, t in cases.dtypes.items()} == dict(
        {c: "float64" for c in cases.columns}, case="int64", success="int64", controller="object", status="object")
    # What a study does with it: per controller, the paired cases side by side.
    wide = cases.pivot(index="case", columns="controller", values="rmse/z")
    assert list(wide.columns) == ["it2_adaptive", "pid"] and len(wide) == 4
    rates = cases.groupby("controller")["success"].mean()
    by_report = {c["label"]: c["success_rate"] for c in r.report["controllers"]}
    assert rates.to_dict() == by_report


# In a fresh interpreter where `import pandas` fails (None in sys.modules is how Python itself
# marks a module as unimportable), the same sweep gives {column: NumPy array}.
_WITHOUT_PANDAS = """
import json, sys
sys.modules["pandas"] = None
import numpy as np
import octosim
r = octosim.sweep(json.loads(sys.argv[1]), workers=2)
t = r.cases
assert "pandas" not in sys.modules or sys.modules["pandas"] is None
print(json.dumps({"type": type(t).__name__,
                  "arrays": all(isinstance(v, np.ndarray) for v in t.values()),
                  "dtypes": {k: str(v.dtype) for k, v in t.items()},
                  "values": {k: [None if isinstance(x, float) and x != x else x for x in v.tolist()] for k, v in t.items()}}))
"""


def test_cases_are_numpy_arrays_without_pandas():
    p = subprocess.run([sys.executable, "-c", _WITHOUT_PANDAS, json.dumps(SPEC)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    assert got["type"] == "dict" and got["arrays"]
    frame = octosim.sweep(SPEC, workers=2).cases
    assert list(got["values"]) == list(frame.columns)
    for name in frame.columns:
        assert got["dtypes"][name] == str(frame[name].dtype), name
        want = [None if isinstance(x, float) and x != x else x for x in frame[name].tolist()]
        assert got["values"][name] == want, name
