"""Packing: zero-copy read-only views, copies where promised, validation of
from_arrays, files and pickles."""

import gc
import pickle

import numpy as np
import pytest

import silo


def test_views_share_the_engines_memory_and_are_read_only(small_deposit):
    p = small_deposit
    for name, dtype in [("x", np.float64), ("y", np.float64), ("r", np.float64), ("s1", np.int32), ("s2", np.int32)]:
        a, b = getattr(p, name), getattr(p, name)
        assert a.dtype == dtype and a.shape == (p.n,)
        # Two views of one attribute are the same memory: no copy was made.
        assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
        assert np.shares_memory(a, b)
        assert a.base is p
        assert not a.flags.writeable
        assert not a.flags.owndata
        with pytest.raises(ValueError):
            a[0] = 1
        with pytest.raises(ValueError):
            a.setflags(write=True)
    # The five arrays are five different buffers.
    addresses = {getattr(p, name).__array_interface__["data"][0] for name in ["x", "y", "r", "s1", "s2"]}
    assert len(addresses) == 5


def test_positions_is_a_writable_copy(small_deposit):
    p = small_deposit
    pos = p.positions
    assert pos.shape == (p.n, 2)
    assert np.array_equal(pos[:, 0], p.x) and np.array_equal(pos[:, 1], p.y)
    assert not np.shares_memory(pos, p.x)
    pos[0, 0] = -1.0
    assert p.x[0] != -1.0


def test_a_view_keeps_its_packing_alive():
    p = silo.deposit(150, 8.0, seed=11)
    x, s1 = p.x, p.s1
    expected_x, expected_s1 = x.copy(), s1.copy()
    del p
    gc.collect()
    # Churn the allocator: freed memory would be reused and overwritten.
    junk = [silo.deposit(150, 8.0, seed=s) for s in range(3)]
    junk += [np.full(10_000, 123.0) for _ in range(50)]
    assert np.array_equal(x, expected_x)
    assert np.array_equal(s1, expected_s1)
    assert isinstance(x.base, silo.Packing) and len(x.base) == 150
    assert x.base is s1.base


def test_container_metadata_and_repr(small_deposit):
    p = small_deposit
    assert p.n == len(p) == 200
    assert p.width == 10.0 and p.aperture == 0.0 and p.periodic is False
    assert p.origin == (0.0, 0.0)
    assert p.metadata == {"seed": "7", "delta": "0.0062", "fill_fraction": "0.3"}
    p.metadata["seed"] = "changed"  # a copy
    assert p.metadata["seed"] == "7"
    assert repr(p) == "<silo.Packing n=200 width=10 aperture=0>"
    # The supports are the engine's codes: every disk is on the base or on two supports.
    on_base = p.s1 == silo.SUPPORT_BASE
    assert on_base.any()
    assert np.all(on_base | ((p.s1 != silo.SUPPORT_NONE) & (p.s2 != silo.SUPPORT_NONE)))


def test_write_and_read_round_trip_exactly(tmp_path, small_deposit):
    path = tmp_path / "p.packing"
    small_deposit.write(path)
    q = silo.read_packing(path)
    for name in ["x", "y", "r", "s1", "s2"]:
        assert np.array_equal(getattr(q, name), getattr(small_deposit, name))
    assert q.metadata == small_deposit.metadata
    again = tmp_path / "q.packing"
    q.write(str(again))
    assert again.read_bytes() == path.read_bytes()


def test_pickle_round_trips_exactly(small_deposit):
    q = pickle.loads(pickle.dumps(small_deposit))
    for name in ["x", "y", "r", "s1", "s2"]:
        assert np.array_equal(getattr(q, name), getattr(small_deposit, name))
    assert q.width == small_deposit.width and q.metadata == small_deposit.metadata


def test_from_arrays_copies_its_input():
    x = np.array([0.5, 1.5, 1.0])
    y = np.array([0.5, 0.5, 0.5 + np.sqrt(0.75)])
    r = np.full(3, 0.5)
    p = silo.Packing.from_arrays(x, y, r, 4.0, s1=[silo.SUPPORT_BASE, silo.SUPPORT_BASE, 0], s2=[-1, -1, 1],
                                 metadata={"note": "hand-made"})
    assert not np.shares_memory(p.x, x)
    x[0] = 3.0
    assert p.x[0] == 0.5
    assert list(p.s1) == [silo.SUPPORT_BASE, silo.SUPPORT_BASE, 0]
    assert list(p.s2) == [silo.SUPPORT_NONE, silo.SUPPORT_NONE, 1]
    assert p.metadata == {"note": "hand-made"}
    assert silo.check(p)["valid"]
    # Lists and integer arrays are real numbers too.
    q = silo.Packing.from_arrays([1, 3], np.array([1, 1], dtype=np.int64), np.array([0.5, 0.5], np.float32), 5)
    assert q.x.dtype == np.float64 and list(q.x) == [1.0, 3.0]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(x=np.array([1.0 + 0j]), y=[1.0], r=[0.5]), "x: dtype complex128 is not a real number type"),
        (dict(x=["a"], y=[1.0], r=[0.5]), "x: dtype <U1 is not a real number type"),
        (dict(x=[1.0], y=[[1.0]], r=[0.5]), "y: shape (1, 1) is not one-dimensional (N,)"),
        (dict(x=[1.0, 2.0], y=[1.0], r=[0.5]), "x, y and r have different lengths (2, 1, 1)"),
        (dict(x=[np.nan], y=[1.0], r=[0.5]), "from_arrays: disk 0 has a center (nan, 1) that is not finite"),
        (dict(x=[1.0], y=[1.0], r=[0.0]), "from_arrays: disk 0 has radius 0 (must be > 0)"),
        (dict(x=[1.0], y=[0.2], r=[0.5]), "from_arrays: disk 0 crosses the base by 0.3 (tolerance 1e-09)"),
        (dict(x=[4.8], y=[1.0], r=[0.5]), "from_arrays: disk 0 crosses the right wall by 0.3 (tolerance 1e-09)"),
        (dict(x=[1.0, 1.5], y=[1.0, 1.0], r=[0.5, 0.5]), "from_arrays: disks 0 and 1 overlap by 0.5"),
        (dict(x=[1.0], y=[1.0], r=[0.5], s1=[0]), "from_arrays: disk 0 names itself as support"),
        (dict(x=[1.0], y=[1.0], r=[0.5], s1=[5]), "from_arrays: disk 0 has support 5, which is neither"),
        (dict(x=[1.0], y=[1.0], r=[0.5], s1=[1.5]), "s1: dtype float64 is not an integer type"),
        (dict(x=[1.0], y=[1.0], r=[0.5], s1=[-1, -1]), "s1: shape (2,) is not (1,), the shape of x"),
        (dict(x=[1.0], y=[1.0], r=[0.5], s2=[-2]), "from_arrays: disk 0 has s2 without s1"),
        (dict(x=[1.0], y=[1.0], r=[0.5], width=np.inf), "from_arrays: width inf is not a positive number"),
        (dict(x=[1.0], y=[1.0], r=[0.5], aperture=5.0), "from_arrays: aperture 5 must be a number >= 0 and smaller"),
        (dict(x=[1.0], y=[1.0], r=[0.5], metadata={"width": "3"}), "packing metadata key 'width' is reserved"),
        (dict(x=[1.0], y=[1.0], r=[0.5], metadata={"a b": "3"}), "packing metadata 'a b' = '3' cannot be written"),
        (dict(x=[1.0], y=[1.0], r=[0.5], metadata={"a": 3}), "metadata: keys and values must be str, got ('a', 3)"),
        (dict(x=[1.0], y=[1.0], r=[0.5], metadata=[1]), "metadata: expected a dict of str to str"),
    ],
)
def test_from_arrays_rejects_bad_input(kwargs, message):
    kwargs.setdefault("width", 5.0)
    with pytest.raises(ValueError) as error:
        silo.Packing.from_arrays(**kwargs)
    assert str(error.value).startswith(message), str(error.value)


def test_from_arrays_accepts_periodic_disks_across_the_seam():
    # 0.3 and 2.8 are 1 apart across the seam: touching, not overlapping.
    p = silo.Packing.from_arrays([0.3, 2.8], [0.5, 0.5], [0.5, 0.5], 3.5, periodic=True)
    assert p.periodic and p.n == 2
    # 0.2 and 2.9 are 2.7 apart inside the box but 0.8 apart across the seam.
    with pytest.raises(ValueError, match=r"^from_arrays: disks 0 and 1 overlap by 0.2"):
        silo.Packing.from_arrays([0.2, 2.9], [0.5, 0.5], [0.5, 0.5], 3.5, periodic=True)


def test_an_empty_packing_has_empty_views():
    p = silo.Packing.from_arrays([], [], [], 3.0)
    assert p.n == 0 and p.x.shape == (0,) and p.x.base is p and p.positions.shape == (0, 2)
