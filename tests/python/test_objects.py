"""Objects as Python users expect them: equality and hashing by contents, every pickle
protocol, no half-made objects, a bad __setstate__ raises, Study pickles and carries
the structure of a run, and a call in flight at the interpreter's exit ends cleanly."""

import copy
import csv
import os
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import silo

from conftest import SOURCE_DIR

TINY = SOURCE_DIR / "data" / "scenes" / "tiny.toml"


def test_packings_compare_and_hash_by_contents(small_deposit, tmp_path):
    p = small_deposit
    small_deposit.write(tmp_path / "p.packing")
    q = silo.read_packing(tmp_path / "p.packing")
    assert q is not p and q == p and hash(q) == hash(p)
    assert len({p, q, pickle.loads(pickle.dumps(p))}) == 1
    moved = silo.Packing.from_arrays(p.x + 1e-9 * (np.arange(p.n) == 0), p.y, p.r, p.width, s1=p.s1, s2=p.s2,
                                     metadata=p.metadata)
    assert moved != p
    relabelled = silo.Packing.from_arrays(p.x, p.y, p.r, p.width, s1=p.s1, s2=p.s2,
                                          metadata=dict(p.metadata, seed="8"))
    assert relabelled != p  # the header is part of the contents
    assert p != "a string" and (p == 3) is False


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_pickle_protocol_round_trips(protocol, small_deposit):
    p = silo.tap(small_deposit, 1.5, 1, seed=3)
    q = pickle.loads(pickle.dumps(p, protocol=protocol))
    assert q == p and q.metadata == p.metadata
    assert silo.tap(q, 1.5, 1, seed=None) == silo.tap(p, 1.5, 1, seed=None)  # the chain comes along
    scene = silo.load_scene(TINY)
    assert pickle.loads(pickle.dumps(scene, protocol=protocol)) == scene
    assert copy.deepcopy(p) == p and copy.copy(scene) == scene


@pytest.mark.parametrize("cls", [silo.Packing, silo.Scene, silo.Study])
def test_no_object_without_its_cpp_part(cls):
    with pytest.raises(TypeError, match=rf"silo.{cls.__name__} cannot be created directly"):
        cls.__new__(cls)
    with pytest.raises(TypeError, match=rf"silo.{cls.__name__} cannot be created directly"):
        cls()


def test_new_then_check_does_not_crash_the_interpreter():
    """In a child: what segfaulted before (an uninitialised Packing given to check)."""
    code = textwrap.dedent("""
        import silo
        try:
            p = silo.Packing.__new__(silo.Packing)
        except TypeError as e:
            print("refused:", e)
        else:
            silo.check(p)
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("refused: silo.Packing cannot be created directly")


def test_a_bad_setstate_raises(small_deposit):
    with pytest.raises(ValueError, match=r"__setstate__:1"):
        small_deposit.__setstate__(b"garbage")
    with pytest.raises(TypeError, match=r"expected the bytes of a packing file, got int"):
        small_deposit.__setstate__(3)
    with pytest.raises(TypeError, match=r"a Packing never changes"):
        small_deposit.__setstate__(small_deposit.__reduce__()[1][0])
    with pytest.raises(ValueError):
        pickle.loads(pickle.dumps(small_deposit).replace(b"silo-packing 1", b"silo-packing 9"))


def test_a_call_in_a_daemon_thread_ends_cleanly_at_exit():
    """A long tap, a deposit and a whole run in daemon threads when the interpreter exits:
    exit status 0, no crash, no traceback."""
    code = textwrap.dedent(f"""
        import threading, time, silo
        p = silo.deposit(2000, 30.0, seed=1)
        started = threading.Event()
        def tap():
            started.set()
            silo.tap(p, 1.5, 100000)
        def deposit():
            silo.deposit(200000, 300.0)
        def loop():
            while True:
                silo.tap(p, 1.5, 1)
        for f in (tap, deposit, loop):
            threading.Thread(target=f, daemon=True).start()
        started.wait()
        time.sleep(0.3)
        print("exit")
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "exit\n" and "Traceback" not in r.stderr and "terminate" not in r.stderr, r.stderr


def test_a_run_in_a_daemon_thread_ends_cleanly_at_exit(tmp_path):
    code = textwrap.dedent(f"""
        import threading, time, silo
        scene = silo.load_scene({str(TINY)!r}).replace({{"particles": {{"count": 400}}, "tapping": {{"production_taps": 400}}}})
        threading.Thread(target=lambda: silo.run(scene, {str(tmp_path / "run")!r}), daemon=True).start()
        time.sleep(1.0)
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ),
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr, r.stderr


@pytest.fixture(scope="module")
def structure_run(tmp_path_factory):
    scene = silo.load_scene(TINY).replace({"structure": {"psi6": "cell-edges"}, "figures": {"enabled": False}})
    return silo.run(scene, tmp_path_factory.mktemp("structure") / "run")


def test_study_results_carry_the_structure_of_the_run(structure_run):
    study = structure_run
    (a,) = study.results
    with open(study.out / "structure" / "configurations.csv") as f:
        rows = list(csv.DictReader(f))
    deposits = a["structure"]
    assert deposits["configurations"] == len(a["deposit_files"])
    for region, got in deposits["regions"].items():
        mine = [r for r in rows if r["stage"] == "deposit" and r["region"] == region]
        assert len(mine) == deposits["configurations"]
        for key in ("mean_coordination", "psi6_mean", "mean_local_phi", "phi", "anisotropy", "fabric_major"):
            assert list(got[key]) == [float(r[key]) for r in mine], (region, key)
        assert got["disks"] == sum(int(r["disks"]) for r in mine)
        assert got["contacts"] == sum(int(r["contacts"]) for r in mine)
        assert got["coordination_counts"].sum() == got["disks"]  # every disk counted once
    assert list(deposits["psi6_global"]) == [float(r["psi6_global"]) for r in rows
                                             if r["stage"] == "deposit" and r["region"] == "all"]
    (ap,) = a["apertures"]
    clogged = int(ap["clogged"].sum())
    assert ap["structure_before"]["configurations"] == clogged == ap["structure_after"]["configurations"]


@pytest.mark.parametrize("protocol", [0, 2, pickle.HIGHEST_PROTOCOL])
def test_a_study_pickles_with_its_results(structure_run, protocol):
    study = structure_run
    back = pickle.loads(pickle.dumps(study, protocol=protocol))
    assert back.scene == study.scene and back.out == study.out and back.figures == study.figures
    assert repr(back) == repr(study)
    got, want = back.results[0], study.results[0]
    assert list(got) == list(want)
    np.testing.assert_array_equal(got["phi_bulk"], want["phi_bulk"])
    np.testing.assert_array_equal(got["apertures"][0]["removed"], want["apertures"][0]["removed"])
    np.testing.assert_array_equal(got["structure"]["regions"]["bulk"]["phi"],
                                  want["structure"]["regions"]["bulk"]["phi"])
    assert back.deposits(0) == study.deposits(0)
    assert back.summary == study.summary


def test_a_damaged_study_pickle_raises(structure_run):
    state = structure_run.__reduce__()[1][0]
    damaged = state[:4] + ([(a, files, b"x" + data[1:]) for a, files, data in state[4]],)
    with pytest.raises(ValueError, match=r"results of amplitude 0 are not of this scene"):
        silo._study_from_state(damaged)


def test_an_output_that_is_no_folder_is_an_os_error(tmp_path):
    with pytest.raises(NotADirectoryError, match=r"^/dev/null: cannot create folder: /dev/null exists and is not a folder"):
        silo.run(TINY, "/dev/null")
    (tmp_path / "file").write_text("x")
    with pytest.raises(OSError, match=r"exists and is not a folder"):
        silo.run(TINY, tmp_path / "file" / "run")
