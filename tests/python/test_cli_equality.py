"""Every call gives what the command line gives: the same packing files byte for
byte, the same JSON objects, the same density CSV columns."""

import csv
import math

import numpy as np
import pytest

import silo

# (keyword arguments of silo.deposit, flags of `silo deposit`), both on top of n = 250, width = 9.
DEPOSITS = [
    ({}, []),
    (dict(delta=0.01, seed=5), ["--delta", 0.01, "--seed", 5]),
    (dict(radius2=0.7, fraction2=0.3, seed=2), ["--radius2", 0.7, "--fraction2", 0.3, "--seed", 2]),
    (dict(distribution="uniform", radius_min=0.4, radius_max=0.6),
     ["--distribution", "uniform", "--radius-min", 0.4, "--radius-max", 0.6]),
    (dict(distribution="gaussian", radius=0.5, sigma=0.05, radius_min=0.4, radius_max=0.6),
     ["--distribution", "gaussian", "--radius", 0.5, "--sigma", 0.05, "--radius-min", 0.4, "--radius-max", 0.6]),
    (dict(periodic=True, seed=3), ["--periodic", "--seed", 3]),
    (dict(index="delaunay"), ["--index", "delaunay"]),
    (dict(numeric="double"), ["--numeric", "double"]),
    (dict(numeric="extended", eager=True), ["--numeric", "extended", "--eager"]),
    (dict(fill_fraction=0.2, seed=9), ["--fill-fraction", 0.2, "--seed", 9]),
    (dict(wall_angle=30, hopper_outlet=3, obstacles=[(4.5, 2.5, 0.5)], seed=2),
     ["--wall-angle", 30, "--hopper-outlet", 3, "--obstacle", "4.5,2.5,0.5", "--seed", 2]),
    (dict(aperture_x=3.0), ["--aperture-x", 3.0]),
]


@pytest.mark.parametrize("kwargs, flags", DEPOSITS)
def test_deposit_writes_the_bytes_of_the_cli(tmp_path, cli, kwargs, flags):
    cli.run("deposit", "--n", 250, "--width", 9, *flags, "--quiet", "--out", tmp_path / "cli.packing")
    silo.deposit(250, 9.0, **kwargs).write(tmp_path / "py.packing")
    assert (tmp_path / "py.packing").read_bytes() == (tmp_path / "cli.packing").read_bytes()


@pytest.fixture(scope="module")
def deposit_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("deposit") / "deposit.packing"
    silo.deposit(300, 10.0, seed=4).write(path)
    return path


def test_tap_writes_the_bytes_of_the_cli(tmp_path, cli, deposit_file):
    report = cli.json("tap", "--in", deposit_file, "--amplitude", 1.5, "--taps", 3, "--mc-sweeps", 5, "--seed", 3,
                      "--quiet", "--out", tmp_path / "cli.packing")
    p = silo.read_packing(deposit_file)
    q = silo.tap(p, 1.5, 3, mc_sweeps=5, seed=3)
    q.write(tmp_path / "py.packing")
    assert (tmp_path / "py.packing").read_bytes() == (tmp_path / "cli.packing").read_bytes()
    assert q.metadata["taps"] == "3" and q.metadata["amplitude"] == "1.5"
    # Tapping the result again adds to its tap count, as the command line does.
    assert silo.tap(q, 1.5, 2, seed=3).metadata["taps"] == "5"
    # The packing fractions `silo tap` prints.
    assert silo.packing_fraction(q) == report["phi_bulk"]
    assert silo.packing_fraction(q, "global") == report["phi_global"]
    assert report["n"] == q.n


def test_tap_with_engine_settings_matches_the_cli(tmp_path, cli, deposit_file):
    cli.run("tap", "--in", deposit_file, "--amplitude", 1.2, "--taps", 2, "--delta", 0.02, "--index", "delaunay",
            "--quiet", "--out", tmp_path / "cli.packing")
    silo.tap(silo.read_packing(deposit_file), 1.2, 2, delta=0.02, index="delaunay").write(tmp_path / "py.packing")
    assert (tmp_path / "py.packing").read_bytes() == (tmp_path / "cli.packing").read_bytes()


def test_tap_leaves_its_input_unchanged(deposit_file):
    p = silo.read_packing(deposit_file)
    x, y, s1 = p.x.copy(), p.y.copy(), p.s1.copy()
    q = silo.tap(p, 2.0, 2)
    assert np.array_equal(p.x, x) and np.array_equal(p.y, y) and np.array_equal(p.s1, s1)
    assert not np.array_equal(q.y, y)
    assert "taps" not in p.metadata


@pytest.mark.parametrize("aperture, seed", [(2.5, 1), (3.0, 2), (8.0, 1)])
def test_discharge_gives_the_file_and_the_json_of_the_cli(tmp_path, cli, deposit_file, aperture, seed):
    expected = cli.json("discharge", "--in", deposit_file, "--aperture", aperture, "--seed", seed, "--quiet",
                        "--out", tmp_path / "cli.packing")
    p = silo.read_packing(deposit_file)
    after, report = silo.discharge(p, aperture, seed)
    after.write(tmp_path / "py.packing")
    assert (tmp_path / "py.packing").read_bytes() == (tmp_path / "cli.packing").read_bytes()
    for key in ["in", "out", "seconds"]:
        expected.pop(key)
    assert report.pop("seconds") >= 0
    assert report == expected
    assert report["removed"] + report["remaining"] == report["initial"] == p.n == 300
    assert after.n == report["remaining"] and after.aperture == aperture
    assert after.metadata["removed"] == str(report["removed"])
    assert p.aperture == 0  # the input is not changed


def test_check_gives_the_json_of_the_cli(cli, deposit_file):
    expected = cli.json("check", "--in", deposit_file)
    expected.pop("file")
    report = silo.check(silo.read_packing(deposit_file))
    assert report == expected
    assert report["valid"] is True and report["unstable"] == 0 and report["disks"] == 300


def test_check_reports_an_invalid_packing_like_the_cli(tmp_path, cli):
    # Three disks on the base, the middle one pushed into its right neighbour; no supports at all.
    path = tmp_path / "bad.packing"
    path.write_text("# silo-packing 1\n# width=5 aperture=0 periodic=0 n=3\nid,x,y,r,s1,s2\n"
                    "0,0.5,0.5,0.5,base,\n1,1.5,0.5,0.5,,\n2,2.4,0.5,0.5,base,\n")
    expected = cli.json("check", "--in", path, "--tolerance", 1e-6, check=False)
    expected.pop("file")
    report = silo.check(silo.read_packing(path), tolerance=1e-6)
    assert report == expected
    assert report["valid"] is False and report["worst_overlap"] == [1, 2] and report["unstable"] == 1
    assert math.isclose(report["max_overlap"], 0.1)


def test_arches_give_the_json_of_the_cli_and_labels(tmp_path, cli, deposit_file):
    # Discharges through narrow apertures clog: their arches include a blocking one.
    clogged = None
    for seed in range(1, 20):
        after, report = silo.discharge(silo.read_packing(deposit_file), 1.8, seed)
        if report["clogged"]:
            clogged = after
            break
    assert clogged is not None
    clogged.write(tmp_path / "clogged.packing")
    expected = cli.json("arches", "--in", tmp_path / "clogged.packing")
    result = silo.arches(clogged)
    labels = result.pop("labels")
    assert result == expected
    assert result["n_arches"] > 0 and result["blocking_arch"] is not None
    assert labels.shape == (clogged.n,) and labels.dtype == np.int32
    for k, arch in enumerate(result["arches"]):
        assert np.all(labels[arch] == k)
    assert np.count_nonzero(labels >= 0) == sum(result["sizes"])
    assert np.mean(labels >= 0) == pytest.approx(result["fraction_in_arches"])
    assert np.all(labels >= -1)


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [row[key] for row in rows] for key in rows[0]}


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(family="rings"), ["--family", "rings"]),
        (dict(family="sectors", dtheta=1), ["--family", "sectors", "--dtheta", 1]),
        (dict(family="cone-rings", rho=2, unit="au"), ["--family", "cone-rings", "--rho", 2, "--unit", "au"]),
        (dict(family="semicircle-sectors", dtheta=10, height=6), ["--family", "semicircle-sectors", "--dtheta", 10,
                                                                  "--height", 6]),
        (dict(family="column", aperture=2.5, rho=0.5), ["--family", "column", "--aperture", 2.5, "--rho", 0.5]),
    ],
)
def test_density_gives_the_columns_of_the_cli_csv(tmp_path, cli, deposit_file, kwargs, flags):
    other = tmp_path / "other.packing"
    silo.deposit(300, 10.0, seed=5).write(other)
    cli.run("analyze", *flags, "--out", tmp_path / "cli.csv", deposit_file, other)
    expected = read_csv_columns(tmp_path / "cli.csv")
    result = silo.density([silo.read_packing(deposit_file), silo.read_packing(other)], **kwargs)
    assert list(result) == list(expected)
    assert list(result["family"]) == expected["family"]
    assert result["index"].dtype.kind == "i" and result["n_configs"].dtype.kind == "i"
    for key, column in expected.items():
        if key == "family":
            continue
        values = np.array([float(v) for v in column])
        # The CSV holds shortest round-trip decimals: parsing gives the same doubles.
        assert np.array_equal(result[key], values, equal_nan=True), key
    assert np.all(result["n_configs"] == 2)


def test_density_of_one_packing_has_no_standard_error(deposit_file):
    p = silo.read_packing(deposit_file)
    one = silo.density(p, "rings")
    assert np.all(np.isnan(one["density_sem"]))
    # Rings beyond the top of the packing have no area: NaN density.
    assert np.array_equal(one["density"], silo.density([p], "rings")["density"], equal_nan=True)
    assert np.all(np.isnan(one["density"]) == (one["area"] == 0))


def test_packing_fraction_windows(deposit_file):
    p = silo.read_packing(deposit_file)
    x0, x1, y0, y1 = silo.bulk_window(p)
    assert x0 == 2.0 and x1 == 8.0 and y0 == 2.0 and y1 > y0
    assert silo.packing_fraction(p, (x0, x1, y0, y1)) == silo.packing_fraction(p)
    assert 0.7 < silo.packing_fraction(p) < 0.91
    # The whole box up to the highest top: the global packing fraction.
    top = float(np.max(p.y + p.r))
    assert silo.packing_fraction(p, (0, p.width, 0, top)) == pytest.approx(silo.packing_fraction(p, "global"))
    # A margin that leaves no window is refused (the command line writes NaN for its phi_bulk).
    with pytest.raises(ValueError, match=r"margin = 50 leaves no bulk window"):
        silo.packing_fraction(p, margin=50)
    with pytest.raises(ValueError, match=r"margin = 100 leaves no bulk window"):
        silo.bulk_window(p, margin=100)


def without_nan(value):
    """The JSON text's view of a value: NaN is null there."""
    if isinstance(value, dict):
        return {k: without_nan(v) for k, v in value.items()}
    if isinstance(value, list):
        return [without_nan(v) for v in value]
    return None if isinstance(value, float) and math.isnan(value) else value


def test_avalanches_give_the_files_and_summary_of_the_cli(tmp_path, cli):
    deposit = tmp_path / "deposit.packing"
    silo.deposit(200, 8.0, seed=6).write(deposit)
    flags = ["--aperture", 2.0, "--unclog", "local", "--unclog-amplitude", 1.4, "--unclog-radius", 3.5,
             "--max-avalanches", 6, "--seed", 3, "--save-states", "--quiet"]
    report = cli.json("avalanches", "--in", deposit, *flags, "--out", tmp_path / "cli")
    p = silo.read_packing(deposit)
    kwargs = dict(unclog_radius=3.5, max_avalanches=6, seed=3, save_states=True)
    folder = silo.avalanches(p, 2.0, "local", 1.4, out=tmp_path / "py", **kwargs)
    memory = silo.avalanches(p, 2.0, "local", 1.4, **kwargs)
    for name in ["avalanches.csv"] + [f.name for f in (tmp_path / "cli").glob("state_*.packing")]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    for result in (folder, memory):
        summary = dict(result["summary"])
        assert summary.pop("in") == "packing"
        expected = {k: v for k, v in report.items() if k not in ("in", "out", "seconds")}
        assert without_nan(summary) == expected
        table = result["avalanches"]
        assert list(table) == ["avalanche", "size", "clogged", "arch_disks", "arch_span", "arch_max_angle",
                               "arch_height", "unclog_attempts", "unclog_removed", "remaining", "bed_height",
                               "sweeps", "moves", "mc_trials", "mc_accepted"]
        # Disks are conserved: the deposit's 200 minus the sizes so far.
        assert list(table["remaining"]) == list(200 - np.cumsum(table["size"]))
        assert len(result["states"]) == int(table["clogged"].sum()) == report["clogs"]
        for state, left in zip(result["states"], table["remaining"][table["clogged"] == 1]):
            assert state.n == left and silo.check(state)["valid"]
        assert result["packing"].n == report["remaining"]
    assert memory["states"][0].n == folder["states"][0].n
    with pytest.raises(ValueError, match="unclog_radius"):
        silo.avalanches(p, 2.0, "tap", 1.4, unclog_radius=2.0)
    with pytest.raises(ValueError, match="unclog_amplitude"):
        silo.avalanches(p, 2.0, "tap", 0.5)


def test_the_container_of_a_hopper_deposit_and_an_off_centre_discharge(tmp_path, cli, deposit_file):
    p = silo.deposit(120, 9.0, seed=2, wall_angle=30, hopper_outlet=3, obstacles=[(4.5, 2.5, 0.5)])
    assert (p.wall_angle, p.hopper_outlet, p.aperture_x) == (30.0, 3.0, 4.5)
    assert p.obstacles == [(4.5, 2.5, 0.5)]
    assert silo.check(p)["valid"]
    box = silo.read_packing(deposit_file)
    assert (box.wall_angle, box.obstacles, box.aperture_x) == (0.0, [], 5.0)
    cli.run("discharge", "--in", deposit_file, "--aperture", 2, "--aperture-x", 3.5, "--seed", 1, "--quiet",
            "--out", tmp_path / "cli.packing")
    after, _ = silo.discharge(box, 2.0, 1, aperture_x=3.5)
    after.write(tmp_path / "py.packing")
    assert (tmp_path / "py.packing").read_bytes() == (tmp_path / "cli.packing").read_bytes()
    assert after.aperture_x == 3.5
    with pytest.raises(ValueError, match="wall_angle"):
        silo.deposit(10, 9.0, wall_angle=95, hopper_outlet=3)
    with pytest.raises(ValueError, match="obstacles"):
        silo.deposit(10, 9.0, obstacles=[(1.0, 2.0)])
