"""examples/python/deposit_tap_discharge.py runs and writes its figures."""

import json
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def test_the_example_deposits_taps_discharges_and_plots(tmp_path):
    script = SOURCE_DIR / "examples" / "python" / "deposit_tap_discharge.py"
    env = dict(os.environ, MPLCONFIGDIR=str(tmp_path / "mpl"))
    result = subprocess.run([sys.executable, str(script), "--n", "300", "--width", "10", "--taps", "2", "--runs", "3",
                             "--aperture", "2", "--out", str(tmp_path / "out")],
                            capture_output=True, text=True, env=env, timeout=120)
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    assert summary["runs"] == 3 and 0 <= summary["clogged"] <= 3
    assert all(0.7 < phi < 0.91 for phi in summary["phi_bulk"])
    for name in summary["files"]:
        data = (tmp_path / "out" / name).read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000, name
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == summary
