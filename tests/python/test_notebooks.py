"""Every notebook under docs/notebooks/ executed by nbclient on Debian's python3 kernel (ctest:
python.notebooks; README "Python", docs/notebooks/README.md).

Each one runs as a reader would run it, from its own folder, with the built module on PYTHONPATH,
no `octosim` executable on PATH (conftest.py), matplotlib on Agg and OCTOSIM_URL naming a server
this test starts for it (octosim serve --port 0, stopped by its PID). A cell that raises fails
the test with that cell's error. A notebook must end in a cell that asserts what it showed.
"""

import ast
import json
import os
import re
import shutil
import sys
import time

import nbclient
import nbformat
import pytest

from conftest import SOURCE

NOTEBOOK_DIR = os.path.join(SOURCE, "docs", "notebooks")
NOTEBOOKS = sorted(f for f in os.listdir(NOTEBOOK_DIR) if f.endswith(".ipynb"))
_ANSI = re.compile(r"\x1b\[[0-9;]*m")

# Run first in the kernel: what it imports and where it runs, reported back as JSON.
_PROBE = """\
import json as _json, os as _os, shutil as _shutil, sys as _sys
import octosim as _octosim
print(_json.dumps({"which": _shutil.which("octosim"), "module": _octosim.__file__,
                   "python": _os.path.realpath(_sys.executable), "cwd": _os.getcwd(),
                   "backend": __import__("matplotlib").get_backend()}))
del _json, _os, _shutil, _sys, _octosim
"""


def _code(cell):
    """A cell's source as Python: IPython's %magic and !shell lines left out."""
    return "\n".join("" if line.lstrip().startswith(("%", "!")) else line for line in cell.source.splitlines())


def test_the_notebooks_are_there():
    assert {"monte_carlo.ipynb", "live_server.ipynb"} <= set(NOTEBOOKS), NOTEBOOKS


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_and_its_last_cell_asserts(name, cli, server_factory, monkeypatch):
    path = os.path.join(NOTEBOOK_DIR, name)
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, f"{name} has no code cell"
    last = ast.parse(_code(code[-1]), filename=f"{name}: last code cell")
    assert any(isinstance(n, ast.Assert) for n in ast.walk(last)), f"{name}: the last code cell asserts nothing"

    server = server_factory()
    monkeypatch.setenv("OCTOSIM_URL", server.url)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # ipykernel's debugger note on stderr
    monkeypatch.delenv("OCTOSIM_TOKEN", raising=False)
    monkeypatch.delenv("OCTOSIM_STUDENT", raising=False)
    assert shutil.which("octosim") is None

    nb.cells.insert(0, nbformat.v4.new_code_cell(_PROBE))
    client = nbclient.NotebookClient(nb, kernel_name="python3", timeout=300,
                                     resources={"metadata": {"path": NOTEBOOK_DIR}})
    t0 = time.monotonic()
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as e:
        pytest.fail(f"{name}: a cell failed:\n{_ANSI.sub('', str(e))}", pytrace=False)
    print(f"{name}: {time.monotonic() - t0:.1f} s")

    probe = json.loads("".join(o.get("text", "") for o in nb.cells[0].outputs if o.output_type == "stream"))
    assert probe["which"] is None, f"the kernel finds an octosim executable: {probe['which']}"
    built = os.path.realpath(os.environ["PYTHONPATH"].split(os.pathsep)[0])
    assert os.path.realpath(probe["module"]).startswith(built + os.sep), (probe["module"], built)
    assert probe["python"] == os.path.realpath(sys.executable)
    assert os.path.realpath(probe["cwd"]) == os.path.realpath(NOTEBOOK_DIR)
    assert probe["backend"].lower() == "agg"
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
