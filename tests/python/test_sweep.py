"""silo.run on a scene file with [[sweep]] tables: the files of `silo run`, byte for byte,
and a silo.Sweep that lists the points, each with its key values and its Study."""

import json
import os
import subprocess

import pytest

import silo
from conftest import SOURCE_DIR
from test_study import assert_same_files

TINY = SOURCE_DIR / "data" / "scenes" / "tiny.toml"

POINTS = """
[[sweep]]
points = [{"particles.count" = 36, label = "small"},
          {particles = {distribution = "bidisperse", radius = 0.45, radius2 = 0.55, fraction2 = 0.5}}]
"""


@pytest.fixture(scope="module")
def sweep_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("sweep")
    scene = base / "points.toml"
    scene.write_text(TINY.read_text() + POINTS)
    cli_out, py_out = base / "cli", base / "py"
    subprocess.run([os.environ["SILO_BINARY"], "run", str(scene), "--out", str(cli_out), "--threads", "1", "--quiet"],
                   check=True, capture_output=True)
    events = []
    sweep = silo.run(scene, py_out, progress=events.append, threads=2)
    return scene, cli_out, py_out, sweep, events


def test_a_sweep_writes_the_bytes_of_the_command_line(sweep_runs):
    _, cli_out, py_out, sweep, events = sweep_runs
    assert isinstance(sweep, silo.Sweep)
    assert (py_out / "sweep.json").exists()
    assert_same_files(cli_out, py_out)
    assert any(e["kind"] == "finish" for e in events)


def test_the_sweep_lists_its_points_with_their_values_and_studies(sweep_runs):
    _, _, py_out, sweep, _ = sweep_runs
    assert len(sweep) == 2 and sweep.name == "tiny" and sweep.out == py_out
    assert sweep.summary == json.loads((py_out / "sweep.json").read_text())
    (axis,) = sweep.axes
    assert axis["keys"] == ["particles.count", "particles.distribution", "particles.radius", "particles.radius2",
                            "particles.fraction2"]
    small, bi = sweep.points
    assert small["label"] == "small" and small["values"] == {"particles.count": 36}
    assert bi["label"] == "distribution=bidisperse_radius=0.45_radius2=0.55_fraction2=0.5"
    assert bi["values"] == {"particles.distribution": "bidisperse", "particles.radius": 0.45,
                            "particles.radius2": 0.55, "particles.fraction2": 0.5}
    for p in sweep.points:
        study = p["study"]
        assert isinstance(study, silo.Study)
        assert p["folder"] == py_out / "points" / p["label"] == study.out
        assert study.scene.name == p["label"]
        # The comparison values are the point's own summary's.
        (a,) = study.summary["amplitudes"]
        (r,) = p["results"]
        assert r["phi_bulk"]["mean"] == a["statistics"]["phi_bulk"]["mean"]
        assert r["mean_avalanche"]["mean"] == a["apertures"][0]["mean_avalanche"]
        assert len(study.deposits(0)) == len(study.results[0]["phi_bulk"]) > 0
    assert small["study"].scene.to_dict()["particles"]["count"] == 36
    radii = {round(r, 9) for r in bi["study"].deposits(0)[0].r}
    assert radii == {0.45, 0.55}
    names = sorted(f.name for f in sweep.figures)
    assert names == sorted(f"sweep_{q}.png" for q in ("phi_bulk", "mean_avalanche", "fraction_in_arches",
                                                      "rarefied_depth", "rarefied_extent"))


def test_a_bad_point_is_refused_before_any_output(tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text(TINY.read_text() + '[[sweep]]\npoints = [{"particles.count" = 0}]\n')
    with pytest.raises(ValueError, match=r"bad.toml \(sweep point particles.count = 0\): particles.count = 0"):
        silo.run(scene, tmp_path / "out")
    assert not (tmp_path / "out").exists()
    with pytest.raises(TypeError):
        silo.Sweep()
