"""octosim.sweep: a sweep flown in this process, as `octosim sweep run` then `sweep report` do."""

import csv
import io
import os
import tempfile

import numpy as np

from . import _octosim


class SweepResult:
    """report: the aggregates (`octosim sweep report --json`'s, without the cases) with the sweep's
    record under "sweep"; cases: one row per flight (the columns of `sweep report --csv`), a pandas
    DataFrame when pandas is installed, else {column: NumPy array}, with the same types either way
    (case and success int64, draws and metrics float64 even when every value is whole, text
    object); csv: those bytes; text: the text report; db: the sweep file (None when it was a
    temporary one)."""

    def __init__(self, raw, keep_db):
        self.report = raw["report"]
        self.csv = raw["csv"]
        self.text = raw["text"]
        self.db = raw["db"] if keep_db else None
        self.cases = _table(self.csv.decode())

    def __repr__(self):
        return f"<octosim.SweepResult {self.report['sweep']['id']} flights={self.report['flights_recorded']}>"


def _column(values):
    try:
        return np.array([float(v) if v != "" else np.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=object)


def _table(text):
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    cols = {name: _column([r[j] for r in body]) for j, name in enumerate(header)}
    for name in ("case", "success"):
        if name in cols and cols[name].dtype == np.float64:
            cols[name] = cols[name].astype(np.int64)
    try:
        import pandas
    except ImportError:
        return cols
    return pandas.DataFrame(cols)


def sweep(spec, workers=None, out=None):
    """Flies `spec` (a dict or JSON text: a sweep spec, README "The spec") on `workers` threads
    (default: one per core) and returns a SweepResult. With `out`, a folder: the flights go to
    out/sweep.db and a rerun resumes it, as `octosim sweep run --out`; else to a temporary file.
    """
    if out is not None:
        os.makedirs(out, exist_ok=True)
        return SweepResult(_octosim._sweep(spec, workers or 0, os.path.join(out, "sweep.db")), True)
    with tempfile.TemporaryDirectory(prefix="octosim-sweep-") as d:
        return SweepResult(_octosim._sweep(spec, workers or 0, os.path.join(d, "sweep.db")), False)
