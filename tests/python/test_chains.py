"""Continuing chains (silo.tap with seed=None, silo tap --continue), the tap report and
callback, and integer arguments (NumPy integers accepted, bool refused)."""

import numpy as np
import pytest

import silo


@pytest.fixture(scope="module")
def bed():
    return silo.deposit(120, 7.0, seed=5)


def test_six_continued_taps_equal_one_call_of_six(bed, tmp_path):
    whole = silo.tap(bed, 1.5, 6, seed=9)
    step = silo.tap(bed, 1.5, 1, seed=9)
    for _ in range(5):
        step = silo.tap(step, 1.5, 1, seed=None)
    assert step == whole
    whole.write(tmp_path / "whole.packing")
    step.write(tmp_path / "step.packing")
    assert (tmp_path / "step.packing").read_bytes() == (tmp_path / "whole.packing").read_bytes()
    m = whole.metadata
    assert (m["seed"], m["taps"], m["chain_seed"], m["chain_taps"]) == ("9", "6", "9", "6")
    assert m["chain_engine"] == "grid,filtered,lock-step"
    words = m["chain_rng"].split(",")
    assert len(words) == 4 and all(len(w) == 16 for w in words)
    # Restarting the seed's stream each call (what tap did before chains) gives another result.
    restarted = bed
    for _ in range(6):
        restarted = silo.tap(restarted, 1.5, 1, seed=9)
    assert restarted != whole


def test_a_chain_continues_through_its_file_and_the_command_line(bed, tmp_path, cli):
    # Python writes 2 taps, the command line continues with 2, Python with 2 more.
    silo.tap(bed, 1.5, 2, seed=4, mc_sweeps=5).write(tmp_path / "two.packing")
    cli.run("tap", "--in", tmp_path / "two.packing", "--continue", "--amplitude", 1.5, "--taps", 2,
            "--out", tmp_path / "four.packing", "--quiet")
    six = silo.tap(silo.read_packing(tmp_path / "four.packing"), 1.5, 2, seed=None)
    assert six == silo.tap(bed, 1.5, 6, seed=4, mc_sweeps=5)
    assert six.metadata["mc_sweeps"] == "5"  # the chain's, not the default 20
    # The command line's own 6 taps, then --continue on a deposit, a seed with --continue.
    bed.write(tmp_path / "bed.packing")
    cli.run("tap", "--in", tmp_path / "bed.packing", "--amplitude", 1.5, "--taps", 6, "--seed", 4,
            "--mc-sweeps", 5, "--out", tmp_path / "cli6.packing", "--quiet")
    assert silo.read_packing(tmp_path / "cli6.packing") == six
    assert "carries no chain to continue" in cli.error(
        "tap", "--in", tmp_path / "bed.packing", "--continue", "--amplitude", 1.5, "--taps", 1,
        "--out", tmp_path / "x.packing")
    assert cli.error("tap", "--in", tmp_path / "four.packing", "--continue", "--seed", 3, "--amplitude", 1.5,
                     "--taps", 1, "--out", tmp_path / "x.packing").startswith("--seed and --continue")
    assert "--mc-sweeps = 20 differs from the chain's 5" in cli.error(
        "tap", "--in", tmp_path / "four.packing", "--continue", "--mc-sweeps", 20, "--amplitude", 1.5,
        "--taps", 1, "--out", tmp_path / "x.packing")
    assert not (tmp_path / "x.packing").exists()


def test_continuing_needs_a_chain_and_its_settings(bed):
    with pytest.raises(ValueError, match=r"^packing: carries no chain to continue .*; give a seed$"):
        silo.tap(bed, 1.5, 1, seed=None)
    q = silo.tap(bed, 1.5, 1, seed=2, mc_sweeps=4, eager=True)
    for kwargs, message in [
        ({"mc_sweeps": 5}, r"mc_sweeps = 5 differs from the chain's 4"),
        ({"delta": 0.01}, r"delta = 0.01 differs from the chain's 0.0062"),
        ({"index": "delaunay"}, r"index = delaunay differs from the chain's grid"),
        ({"numeric": "double"}, r"numeric = double differs from the chain's filtered"),
        ({"eager": False}, r"eager = false differs from the chain's true"),
    ]:
        with pytest.raises(ValueError, match=message):
            silo.tap(q, 1.5, 1, seed=None, **kwargs)
    with pytest.raises(ValueError, match=r"amplitude = 2 differs from the chain's 1.5"):
        silo.tap(q, 2.0, 1, seed=None)
    # The same values given explicitly are accepted, and equal leaving them out.
    assert silo.tap(q, 1.5, 1, seed=None, mc_sweeps=4, eager=True) == silo.tap(q, 1.5, 1, seed=None)
    # A discharged packing has no chain any more.
    after, _ = silo.discharge(q, 2.0)
    assert not any(k.startswith("chain_") for k in after.metadata)


def test_a_damaged_chain_is_refused(bed):
    q = silo.tap(bed, 1.5, 1, seed=2)
    meta = dict(q.metadata, chain_rng="0,0,0,0")
    bad = silo.Packing.from_arrays(q.x, q.y, q.r, q.width, s1=q.s1, s2=q.s2, metadata=meta)
    with pytest.raises(ValueError, match=r"header chain_rng=0,0,0,0 is not a chain's value"):
        silo.tap(bad, 1.5, 1, seed=None)
    # A new seed starts a new chain from it.
    assert silo.tap(bad, 1.5, 1, seed=3).metadata["chain_taps"] == "1"


def test_the_report_has_one_value_per_tap_equal_to_the_command_line(bed, tmp_path, cli):
    seen = []
    q, report = silo.tap(bed, 1.5, 4, seed=3, report=True, callback=seen.append)
    assert set(report) == {"phi_bulk", "mc_acceptance"}
    assert report["phi_bulk"].shape == (4,) and report["mc_acceptance"].shape == (4,)
    assert [e["tap"] for e in seen] == [1, 2, 3, 4] and [e["chain_taps"] for e in seen] == [1, 2, 3, 4]
    assert [e["phi_bulk"] for e in seen] == list(report["phi_bulk"])
    assert report["phi_bulk"][-1] == silo.packing_fraction(q)
    assert np.all((report["mc_acceptance"] > 0) & (report["mc_acceptance"] < 1))
    # Each tap's value is that of the packing after that tap: the chain one tap at a time.
    p = silo.tap(bed, 1.5, 1, seed=3)
    phis = [silo.packing_fraction(p)]
    for _ in range(3):
        p = silo.tap(p, 1.5, 1, seed=None)
        phis.append(silo.packing_fraction(p))
    assert phis == list(report["phi_bulk"])
    # The command line prints the last phi_bulk and the acceptance of all trials (equal per tap).
    bed.write(tmp_path / "bed.packing")
    j = cli.json("tap", "--in", tmp_path / "bed.packing", "--amplitude", 1.5, "--taps", 4, "--seed", 3,
                 "--out", tmp_path / "q.packing", "--quiet")
    assert j["phi_bulk"] == report["phi_bulk"][-1]
    assert j["mc_acceptance"] == pytest.approx(report["mc_acceptance"].mean(), rel=1e-12)
    assert silo.tap(bed, 1.5, 4, seed=3) == q  # report=False returns the Packing alone, the same one
    # A continued chain counts its taps on.
    _, more = silo.tap(q, 1.5, 2, seed=None, report=True, callback=seen.append)
    assert [e["chain_taps"] for e in seen[-2:]] == [5, 6] and len(more["phi_bulk"]) == 2


def test_a_callback_that_raises_stops_the_call(bed):
    def stop(event):
        if event["tap"] == 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        silo.tap(bed, 1.5, 5, callback=stop)
    with pytest.raises(ValueError, match=r"callback: expected a callable or None, got int"):
        silo.tap(bed, 1.5, 1, callback=3)


@pytest.mark.parametrize("kind", [np.int8, np.int16, np.int32, np.int64, np.uint16, np.uint64])
def test_numpy_integers_are_counts_and_seeds(kind, bed):
    assert silo.deposit(kind(30), 5.0, seed=kind(3)) == silo.deposit(30, 5.0, seed=3)
    assert silo.tap(bed, 1.5, kind(2), mc_sweeps=kind(3), seed=kind(4)) == silo.tap(bed, 1.5, 2, mc_sweeps=3, seed=4)
    after, _ = silo.discharge(bed, 2.0, seed=kind(2))
    assert after == silo.discharge(bed, 2.0, seed=2)[0]


def test_a_list_comprehension_over_arange(bed):
    packings = [silo.deposit(n, 6.0) for n in np.arange(10, 30, 10)]
    assert [p.n for p in packings] == [10, 20]


class Index:
    def __index__(self):
        return 2


@pytest.mark.parametrize("value", [True, False, np.bool_(True)])
def test_bool_is_refused_everywhere(value, bed):
    for call, name in [
        (lambda: silo.deposit(value, 6.0), "n"),
        (lambda: silo.deposit(10, 6.0, seed=value), "seed"),
        (lambda: silo.tap(bed, 1.5, value), "taps"),
        (lambda: silo.tap(bed, 1.5, 1, mc_sweeps=value), "mc_sweeps"),
        (lambda: silo.discharge(bed, 2.0, seed=value), "seed"),
        (lambda: silo.run("x.toml", "out", threads=value), "threads"),
    ]:
        with pytest.raises(TypeError, match=rf"^{name}: expected an integer, got bool"):
            call()


def test_other_types_are_refused_and_index_objects_accepted(bed):
    with pytest.raises(TypeError, match=r"^n: expected an integer, got float"):
        silo.deposit(10.0, 6.0)
    with pytest.raises(TypeError, match=r"^taps: expected an integer, got str"):
        silo.tap(bed, 1.5, "2")
    assert silo.tap(bed, 1.5, Index()) == silo.tap(bed, 1.5, 2)
    with pytest.raises(ValueError, match=r"seed = -1 must be an integer in \[0, 2\*\*64\)"):
        silo.deposit(10, 6.0, seed=np.int64(-1))
