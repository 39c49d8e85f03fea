"""Bad input raises ValueError with the command line's one-line message (the
parameter named as the Python keyword), OSError for files, and never crashes."""

import os
import re

import numpy as np
import pytest

import silo


def as_keywords(message):
    """A command-line message with its flags written as Python keywords: --radius-min -> radius_min."""
    return re.sub(r"--([a-z][a-z0-9-]*)", lambda m: m.group(1).replace("-", "_"), message)


# (silo.deposit arguments, `silo deposit` flags): the same bad value each.
BAD_DEPOSITS = [
    (dict(n=0, width=10), ["--n", 0, "--width", 10]),
    (dict(n=10, width=-1), ["--n", 10, "--width", -1]),
    (dict(n=10, width=10, delta=float("nan")), ["--n", 10, "--width", 10, "--delta", "nan"]),
    (dict(n=10, width=10, delta=-0.1), ["--n", 10, "--width", 10, "--delta", -0.1]),
    (dict(n=10, width=10, delta=2), ["--n", 10, "--width", 10, "--delta", 2]),
    (dict(n=10, width=0.9), ["--n", 10, "--width", 0.9]),
    (dict(n=10, width=10, index="kdtree"), ["--n", 10, "--width", 10, "--index", "kdtree"]),
    (dict(n=10, width=10, numeric="quad"), ["--n", 10, "--width", 10, "--numeric", "quad"]),
    (dict(n=100, width=10, fill_fraction=0.9), ["--n", 100, "--width", 10, "--fill-fraction", 0.9]),
    (dict(n=100_000_000, width=10), ["--n", 100_000_000, "--width", 10]),
    (dict(n=10, width=10, radius=0), ["--n", 10, "--width", 10, "--radius", 0]),
    (dict(n=10, width=10, fraction2=1.5), ["--n", 10, "--width", 10, "--fraction2", 1.5]),
    (dict(n=10, width=10, distribution="cubic"), ["--n", 10, "--width", 10, "--distribution", "cubic"]),
]


@pytest.mark.parametrize("kwargs, flags", BAD_DEPOSITS)
def test_deposit_errors_are_the_cli_messages(tmp_path, cli, kwargs, flags):
    expected = cli.error("deposit", *flags, "--quiet", "--out", tmp_path / "never.packing")
    with pytest.raises(ValueError) as error:
        silo.deposit(**kwargs)
    assert str(error.value) == as_keywords(expected)
    assert not (tmp_path / "never.packing").exists()


def test_distribution_errors_name_the_keywords():
    with pytest.raises(ValueError, match=r"^fraction2 and radius2 need distribution='bidisperse'$"):
        silo.deposit(10, 10, distribution="uniform", radius_min=0.4, radius_max=0.5, radius2=0.7)
    with pytest.raises(ValueError, match=r"^radius_min and radius_max need distribution 'uniform' or 'gaussian'$"):
        silo.deposit(10, 10, radius_min=0.3, radius_max=0.4)
    with pytest.raises(ValueError, match=r"^sigma = 0 must be > 0 \(a gaussian of zero width is distribution mono"):
        silo.deposit(10, 10, distribution="gaussian", radius_min=0.4, radius_max=0.5)


def test_tap_and_discharge_errors_are_the_cli_messages(tmp_path, cli, small_deposit):
    path = tmp_path / "d.packing"
    small_deposit.write(path)
    cases = [
        (lambda: silo.tap(small_deposit, 1.0, 1), ["tap", "--amplitude", 1.0, "--taps", 1]),
        (lambda: silo.tap(small_deposit, float("inf"), 1), ["tap", "--amplitude", "inf", "--taps", 1]),
        (lambda: silo.tap(small_deposit, 1.5, -1), ["tap", "--amplitude", 1.5, "--taps", -1]),
        (lambda: silo.tap(small_deposit, 1.5, 1, mc_sweeps=-2), ["tap", "--amplitude", 1.5, "--taps", 1,
                                                                 "--mc-sweeps", -2]),
        (lambda: silo.tap(small_deposit, 1.5, 1, delta=0), ["tap", "--amplitude", 1.5, "--taps", 1, "--delta", 0]),
        (lambda: silo.discharge(small_deposit, 0), ["discharge", "--aperture", 0]),
        (lambda: silo.discharge(small_deposit, 10), ["discharge", "--aperture", 10]),
        (lambda: silo.discharge(small_deposit, 2, index="octree"), ["discharge", "--aperture", 2, "--index",
                                                                    "octree"]),
    ]
    for call, args in cases:
        expected = cli.error(*args, "--in", path, "--quiet", "--out", tmp_path / "never.packing")
        with pytest.raises(ValueError) as error:
            call()
        # The command line names its input file where the module says "packing".
        assert str(error.value) == as_keywords(expected).replace(str(path), "packing"), args


def test_tap_refuses_an_open_base_and_no_disks(small_deposit):
    after, _ = silo.discharge(small_deposit, 2.5)
    with pytest.raises(ValueError, match=r"^packing: has aperture 2.5; tapping needs a closed base$"):
        silo.tap(after, 1.5, 1)
    with pytest.raises(ValueError, match=r"^packing: has no disks$"):
        silo.tap(silo.Packing.from_arrays([], [], [], 3.0), 1.5, 1)


def test_commands_refuse_overlapping_input(tmp_path):
    path = tmp_path / "overlap.packing"
    path.write_text("# silo-packing 1\n# width=5 aperture=0 periodic=0\nid,x,y,r,s1,s2\n"
                    "0,1,0.5,0.5,base,\n1,1.5,0.5,0.5,base,\n")
    p = silo.read_packing(path)  # reading is structural only, as for `silo check`
    assert silo.check(p)["valid"] is False
    for call in [lambda: silo.tap(p, 1.5, 1), lambda: silo.discharge(p, 2.0)]:
        with pytest.raises(ValueError, match=r"^packing: disks 0 and 1 overlap by 0.5 \(tolerance 1e-09\)$"):
            call()


def test_files_raise_os_errors(tmp_path, cli, small_deposit):
    missing = tmp_path / "missing.packing"
    with pytest.raises(FileNotFoundError) as error:
        silo.read_packing(missing)
    assert str(error.value) == cli.error("check", "--in", missing)
    with pytest.raises(FileNotFoundError, match="cannot write"):
        small_deposit.write(tmp_path / "no" / "such" / "folder.packing")
    os.chmod(tmp_path, 0o500)
    try:
        if os.geteuid() != 0:  # root writes anywhere
            with pytest.raises(PermissionError):
                small_deposit.write(tmp_path / "read-only.packing")
    finally:
        os.chmod(tmp_path, 0o700)
    with pytest.raises(IsADirectoryError) as error:
        silo.read_packing(tmp_path)
    assert str(error.value) == cli.error("check", "--in", tmp_path) == f"{tmp_path}: is a folder, not a file"


def test_malformed_files_raise_value_errors_naming_the_line(tmp_path, cli):
    path = tmp_path / "bad.packing"
    path.write_text("# silo-packing 1\n# width=5\nid,x,y,r,s1,s2\n0,1,0.5,-0.5,,\n")
    with pytest.raises(ValueError) as error:
        silo.read_packing(path)
    assert str(error.value) == f"{path}:4: r '-0.5' must be positive"
    assert str(error.value) == cli.error("check", "--in", path)


def test_wrong_types_raise_type_errors_and_bad_integers_value_errors(small_deposit):
    with pytest.raises(TypeError):
        silo.deposit("ten", 10)
    with pytest.raises(TypeError):
        silo.tap(np.zeros(3), 1.5, 1)
    with pytest.raises(ValueError, match=r"^seed = -1 must be an integer in \[0, 2\*\*64\)$"):
        silo.deposit(10, 10, seed=-1)
    with pytest.raises(ValueError, match=r"^n = 100000000000000000000 is out of range$"):
        silo.deposit(10**20, 10)
    with pytest.raises(ValueError, match=r"^tolerance = 0.1 must be in \[0, 0.001\] \(diameters\)$"):
        silo.check(small_deposit, tolerance=0.1)


def test_density_errors(small_deposit, cli, tmp_path):
    path = tmp_path / "d.packing"
    small_deposit.write(path)
    cases = [
        (dict(family="hexagons"), ["--family", "hexagons"]),
        (dict(family="rings", rho=-1), ["--family", "rings", "--rho", -1]),
        (dict(family="sectors", dtheta=7), ["--family", "sectors", "--dtheta", 7]),
        (dict(family="rings", unit="mm"), ["--family", "rings", "--unit", "mm"]),
        (dict(family="rings", height=0), ["--family", "rings", "--height", 0]),
        (dict(family="column"), ["--family", "column"]),
    ]
    for kwargs, flags in cases:
        expected = cli.error("analyze", *flags, "--out", tmp_path / "never.csv", path)
        with pytest.raises(ValueError) as error:
            silo.density(small_deposit, **kwargs)
        assert str(error.value) == as_keywords(expected).replace(str(path), "packings"), flags
    with pytest.raises(ValueError, match=r"^no packings given$"):
        silo.density([], "rings")
    with pytest.raises(ValueError, match=r"^packings\[1\]: int is not a Packing$"):
        silo.density([small_deposit, 3], "rings")
    other = silo.deposit(50, 6.0)
    with pytest.raises(ValueError, match=r"^packings\[1\]: width 6 differs from 10 of packings\[0\]$"):
        silo.density([small_deposit, other], "rings")
    with pytest.raises(ValueError, match=r"^packings: expected a Packing or a sequence of Packings$"):
        silo.density("p.packing", "rings")


def test_packing_fraction_errors(small_deposit):
    with pytest.raises(ValueError, match=r"^window = 'top' must be 'bulk', 'global' or \(x0, x1, y0, y1\)$"):
        silo.packing_fraction(small_deposit, "top")
    with pytest.raises(ValueError, match=r"^window: expected \(x0, x1, y0, y1\), got 3 numbers$"):
        silo.packing_fraction(small_deposit, (0, 1, 2))
    with pytest.raises(ValueError, match=r"needs x0 < x1"):
        silo.packing_fraction(small_deposit, (1, 0, 0, 1))
    with pytest.raises(ValueError, match=r"^window = nan must be a finite number$"):
        silo.packing_fraction(small_deposit, (0, np.nan, 0, 1))
    with pytest.raises(ValueError, match=r"^margin = -1 must be >= 0$"):
        silo.packing_fraction(small_deposit, margin=-1)
