"""silo.run and scenes: the pipeline of `silo run` (the same files, byte for
byte), its results as arrays and dicts, progress, errors and Ctrl-C."""

import filecmp
import json
import os
import pickle
import signal
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import numpy as np
import pytest

import silo
from conftest import SOURCE_DIR

TINY = SOURCE_DIR / "data" / "scenes" / "tiny.toml"


def tree(folder):
    """Every file under `folder`, relative paths, sorted."""
    return sorted(str(p.relative_to(folder)) for p in Path(folder).rglob("*") if p.is_file())


def assert_same_files(a, b):
    assert tree(a) == tree(b)
    _, mismatch, errors = filecmp.cmpfiles(a, b, tree(a), shallow=False)
    assert not mismatch and not errors, (mismatch, errors)


@pytest.fixture(scope="module")
def tiny_runs(tmp_path_factory):
    """The tiny scene run by the command line (1 thread) and by silo.run (2 threads)."""
    base = tmp_path_factory.mktemp("study")
    cli_out, py_out = base / "cli", base / "py"
    subprocess.run([os.environ["SILO_BINARY"], "run", str(TINY), "--out", str(cli_out), "--threads", "1", "--quiet"],
                   check=True, capture_output=True)
    events = []
    study = silo.run(TINY, py_out, progress=events.append, threads=2)
    return cli_out, py_out, study, events


def test_run_writes_the_bytes_of_the_command_line(tiny_runs):
    cli_out, py_out, study, _ = tiny_runs
    assert "summary.json" in tree(py_out) and "index.html" in tree(py_out)
    assert any(f.startswith("density/") for f in tree(py_out))
    assert_same_files(cli_out, py_out)


def test_results_are_the_summary_as_arrays(tiny_runs):
    _, py_out, study, _ = tiny_runs
    assert study.out == py_out and study.scene == silo.load_scene(TINY)
    summary = study.summary
    assert summary == json.loads((py_out / "summary.json").read_text())
    (a,) = study.results
    (s,) = summary["amplitudes"]
    assert a["amplitude"] == s["amplitude"] == 1.5
    n = s["deposits"]
    assert a["phi_bulk"].dtype == np.float64 and a["phi_bulk"].shape == (n,)
    assert np.isclose(a["phi_bulk"].mean(), s["packing_fraction_mean"], rtol=0, atol=1e-15)
    assert np.isclose(a["fraction_in_arches"].mean(), s["fraction_in_arches"], rtol=0, atol=1e-15)
    deposits = study.deposits(0)
    assert len(deposits) == n and [str(f) for f in a["deposit_files"]] == [str(f) for f in a["deposit_files"]]
    assert silo.packing_fraction(deposits[0]) == a["phi_bulk"][0]
    assert deposits[0].metadata == silo.read_packing(a["deposit_files"][0]).metadata
    (d,) = a["apertures"]
    (sd,) = s["apertures"]
    assert d["aperture"] == sd["aperture"] == 2.5
    assert d["clogged"].dtype == np.bool_ and int(d["clogged"].sum()) == sd["clogged"]
    assert d["removed"].dtype == np.int64 and np.isclose(d["removed"].mean(), sd["mean_avalanche"], atol=1e-12)
    after = study.discharged(0, 0)
    assert [p.n for p in after] == [dep.n - k for dep, k in zip(deposits, d["removed"])]
    assert [silo.arches(p)["fraction_in_arches"] for p in after] == list(d["fraction_in_arches_after"])
    # The density maps are the CSVs' numbers.
    assert sorted(d["density"]) == sorted(Path(f).stem.split("_D2.5_", 1)[1] for f in d["density_csvs"])
    for f in d["density_csvs"]:
        rows = (py_out / "density" / f).read_text().splitlines()
        header = rows[0].split(",")
        maps = d["density"][Path(f).stem.split("_D2.5_", 1)[1]]
        for stage in ("before", "after"):
            values = [v for v in (dict(zip(header, r.split(","))) for r in rows[1:]) if v["stage"] == stage]
            m = maps[stage]
            assert len(values) == len(m["density"]) > 0
            # Shortest round-trip decimals read back: the same doubles (nan where a cell has no area).
            np.testing.assert_array_equal([float(v["density"]) for v in values], m["density"])
            np.testing.assert_array_equal([float(v["r_in"]) for v in values], m["r_in"])
    with pytest.raises(ValueError, match="amplitude = 3"):
        study.deposits(3)
    with pytest.raises(ValueError, match="aperture = 1"):
        study.discharged(0, 1)
    assert [f.name for f in study.figures] == summary["figures"] and all(f.exists() for f in study.figures)


def test_progress_reports_every_task_in_the_calling_thread(tiny_runs):
    _, _, _, events = tiny_runs
    assert {e["kind"] for e in events} <= {"start", "advance", "finish", "cancel"}
    started = [e["task"] for e in events if e["kind"] == "start"]
    finished = [e["task"] for e in events if e["kind"] == "finish"]
    assert started and sorted(started) == sorted(finished)
    assert any(e["task"].startswith("discharge") for e in events)
    assert set(events[0]) == {"kind", "task", "unit", "done", "total", "note"}

    threads = set()
    silo.run(TINY, tiny_runs[1], progress=lambda e: threads.add(threading.get_ident()))
    assert threads == {threading.get_ident()}


def test_a_second_run_resumes_to_the_same_files(tiny_runs, tmp_path):
    cli_out, py_out, _, _ = tiny_runs
    again = silo.run(silo.load_scene(TINY), py_out)
    assert_same_files(cli_out, py_out)
    assert again.summary == json.loads((cli_out / "summary.json").read_text())


def test_scenes_from_dicts_text_and_files():
    scene = silo.load_scene(TINY)
    assert scene.name == "tiny"
    assert silo.Scene.from_toml(scene.to_toml()) == scene
    d = scene.to_dict()
    assert d["container"]["aperture"] == [2.5] and d["tapping"]["amplitudes"] == [1.5]
    assert silo.Scene.from_dict(d) == scene
    changed = scene.replace({"tapping": {"production_taps": 8}, "analysis": None})
    assert changed.to_dict()["tapping"]["production_taps"] == 8 and "analysis" not in changed.to_dict()
    assert changed.to_dict()["tapping"]["mc_sweeps"] == d["tapping"]["mc_sweeps"]
    assert changed != scene
    assert pickle.loads(pickle.dumps(scene)) == scene
    minimal = silo.Scene.from_dict({"container": {"width": 8.0}, "particles": {"count": 30}, "tapping": {"amplitudes": [1.5]}})
    assert minimal.to_dict()["deposition"]["delta"] == 0.0062


def test_bad_scenes_raise_value_error_naming_the_key(tmp_path):
    scene = silo.load_scene(TINY)
    with pytest.raises(ValueError, match=r"^<replace>: tapping.mc_sweeps = -1 must be"):
        scene.replace({"tapping": {"mc_sweeps": -1}})
    with pytest.raises(ValueError, match=r"unknown key 'tapping.mc_sweep'"):
        scene.replace({"tapping": {"mc_sweep": 3}})
    with pytest.raises(ValueError, match=r"key 'tapping.amplitudes': dict is not a scene value"):
        silo.Scene.from_dict({"tapping": {"amplitudes": {}}})
    with pytest.raises(ValueError, match=r"^<scene>:1: "):
        silo.Scene.from_toml("[container\n")
    with pytest.raises(FileNotFoundError, match="nope.toml"):
        silo.load_scene(tmp_path / "nope.toml")
    with pytest.raises(ValueError, match="scene: expected a silo.Scene or the path"):
        silo.run(42, tmp_path / "x")
    with pytest.raises(ValueError, match=r"^threads = -1 must be an integer in \[0, 1024\]"):
        silo.run(scene, tmp_path / "x", threads=-1)
    with pytest.raises(ValueError, match="progress: expected a callable"):
        silo.run(scene, tmp_path / "x", progress=3)
    with pytest.raises(ValueError, match="has no run.name"):
        silo.run(silo.Scene.from_toml(TINY.read_text().replace('name = "tiny"', "")))
    assert not (tmp_path / "x").exists()


def test_a_folder_of_another_scene_is_refused(tiny_runs):
    _, py_out, _, _ = tiny_runs
    other = silo.load_scene(TINY).replace({"run": {"seed": 8}})
    before = (py_out / "summary.json").read_bytes()
    with pytest.raises(ValueError, match="holds a run of another scene") as refused:
        silo.run(other, py_out)
    # Named in Python's terms, not the command line's --out.
    assert str(refused.value).endswith("; choose another out or remove it")
    assert (py_out / "summary.json").read_bytes() == before


def test_an_exception_in_progress_stops_the_run(tmp_path):
    class Enough(Exception):
        pass

    def progress(event):
        if event["kind"] == "advance":
            raise Enough()

    with pytest.raises(Enough):
        silo.run(TINY, tmp_path / "stopped", progress=progress)
    assert not (tmp_path / "stopped" / "summary.json").exists()
    assert silo.run(TINY, tmp_path / "stopped").summary["amplitudes"][0]["deposits"] == 2


CHILD = textwrap.dedent("""
    import sys, time
    import silo
    scene = silo.load_scene(sys.argv[1]).replace({"tapping": {"production_taps": 10**8}, "run": {"threads": 1}})
    started = False
    def progress(event):
        global started
        if not started and event["kind"] == "advance" and event["unit"] == "taps":
            started = True
            print("started", flush=True)
    try:
        silo.run(scene, sys.argv[2], progress=progress)
        print("not interrupted")
        sys.exit(1)
    except KeyboardInterrupt as e:
        print("interrupted:", " ".join(getattr(e, "__notes__", [])), flush=True)
""")


def test_sigint_stops_a_run_with_keyboard_interrupt(tmp_path):
    out = tmp_path / "long"
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(TINY), str(out)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    child.send_signal(signal.SIGINT)
    try:
        out_text, err = child.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        child.communicate()
        raise
    assert child.returncode == 0, out_text + err
    assert out_text.startswith("interrupted: silo.run: stopped; finished work is kept in"), out_text + err
    # A checkpoint of the chain is on disk, no summary.
    assert (out / "scene.toml").exists() and not (out / "summary.json").exists()
    assert any(out.glob("ensembles/**/*.packing")) or any(out.glob("ensembles/**/*.csv"))


RESUME_CHILD = textwrap.dedent("""
    import os, signal, sys
    from pathlib import Path
    import silo
    scene, out = silo.load_scene(sys.argv[1]), Path(sys.argv[2])
    sent = False
    def progress(event):
        global sent
        if not sent and event["kind"] == "advance" and event["unit"] == "taps":
            sent = True
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C, through Python's own handler
    try:
        silo.run(scene, out, progress=progress, threads=1)
        sys.exit("not interrupted")
    except KeyboardInterrupt:
        print("interrupted", "summary" if (out / "summary.json").exists() else "no-summary", flush=True)
    silo.run(scene, out, threads=2)
    print("resumed", flush=True)
""")


def test_a_run_stopped_by_ctrl_c_resumes_to_the_files_of_the_command_line(tiny_runs, tmp_path):
    cli_out = tiny_runs[0]
    out = tmp_path / "resumed"
    result = subprocess.run([sys.executable, "-c", RESUME_CHILD, str(TINY), str(out)], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.split() == ["interrupted", "no-summary", "resumed"], result.stdout + result.stderr
    assert_same_files(cli_out, out)


def test_run_releases_the_gil(tmp_path, count_ticks):
    """Another Python thread runs freely while silo.run works (no progress callback)."""
    # a few seconds of C++ work
    during = count_ticks(lambda: silo.run(TINY, tmp_path / "gil", threads=1))
    # Holding the GIL, the pipeline would let the counter run only at the GIL's switch interval.
    assert during > 10_000, during
    assert (tmp_path / "gil" / "summary.json").exists()
