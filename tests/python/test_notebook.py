"""examples/python/small_study.ipynb: a well-formed notebook that Jupyter runs
from top to bottom (nbconvert --execute, Debian's python3-nbconvert with the
python3-ipykernel kernel of /usr/bin/python3), reproducing a small study and
writing its figures."""

import json
import os
import subprocess
import sys

from conftest import SOURCE_DIR

NOTEBOOK = SOURCE_DIR / "examples" / "python" / "small_study.ipynb"


def test_the_notebook_is_well_formed():
    nb = json.loads(NOTEBOOK.read_text())
    assert nb["nbformat"] == 4 and nb["metadata"]["kernelspec"]["language"] == "python"
    assert all(c["cell_type"] in ("markdown", "code") and "id" in c for c in nb["cells"])
    assert all(c["outputs"] == [] for c in nb["cells"] if c["cell_type"] == "code")  # committed without outputs


def test_jupyter_runs_the_notebook(tmp_path):
    out = tmp_path / "study"
    env = dict(os.environ, SILO_NOTEBOOK_OUT=str(out), MPLCONFIGDIR=str(tmp_path / "mpl"),
               PYDEVD_DISABLE_FILE_VALIDATION="1")
    result = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                             "--ExecutePreprocessor.timeout=240", "--output", "executed.ipynb", "--output-dir",
                             str(tmp_path), str(NOTEBOOK)], capture_output=True, text=True, env=env, cwd=tmp_path,
                            timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    executed = json.loads((tmp_path / "executed.ipynb").read_text())
    code = [c for c in executed["cells"] if c["cell_type"] == "code"]
    assert all(c["execution_count"] for c in code)
    assert not [o for c in code for o in c["outputs"] if o["output_type"] == "error"]
    text = "".join("".join(o.get("text", "")) for c in code for o in c["outputs"])
    assert "A = 1.5: phi = " in text and "A = 2.0: phi = " in text, text
    summary = json.loads((out / "summary.json").read_text())
    # 2 replicas x 3 stored deposits (production taps 2, 4, 6) per amplitude, each discharged once.
    assert [(a["deposits"], a["apertures"][0]["discharges"]) for a in summary["amplitudes"]] == [(6, 6), (6, 6)]
    assert (out / "index.html").exists()
    for name in ("notebook_phi_avalanches.png", "notebook_density_rings.png"):
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 5_000, name
