#!/usr/bin/env python3
"""The tables of docs/polydispersity.md from a finished sweep folder of
data/scenes/polydispersity.toml (silo run ... --out OUT):

    python3 scripts/polydispersity-tables.py OUT

Per point (size distribution) and amplitude, from OUT/sweep.json, each point's
summary.json, density CSVs and one stored deposit:
  - the radii actually drawn (mean and standard deviation over a deposit's disks);
  - phi_bulk of the deposits, the mean avalanche and the clogging fraction;
  - the vault: phi_coverage of the rings [0,1), [1,2), [2,3) d about the outlet
    after the discharge, and the rarefied extent (sweep.json);
  - the 60-120 degree depression: the mean phi_coverage of the semicircle sectors
    (r < W/2, 10 degrees) inside 60..120 degrees minus that of the sectors outside,
    before and after the discharge;
  - the column profile above the outlet after the discharge: phi_coverage of its
    lowest cells, and the height where it is back within 2 errors of phi_bulk;
  - Lacey's segregation index of the radii on the rings (before, after), and the
    mean radius of the disks centred within 3 d of the outlet before the discharge.
Errors are standard errors of the mean over the configurations (the clogged
discharges), corrected for the chains' correlation where summary.json gives it;
a mean over several cells takes its error as if the cells were independent.
"""
import csv
import json
import math
import sys
from pathlib import Path


def rows(csv_path, stage):
    with open(csv_path) as f:
        return [r for r in csv.DictReader(f) if r.get("stage", stage) == stage]


def f(r, key):
    return float(r[key])


def pm(mean, sem, digits=3):
    if mean is None or not math.isfinite(mean):
        return "n/a"
    return f"{mean:.{digits}f} ± {sem:.{digits}f}" if sem is not None and math.isfinite(sem) else f"{mean:.{digits}f}"


def cell_mean(cells):
    """Mean phi_coverage of cells and its error (cells taken as independent)."""
    cells = [c for c in cells if math.isfinite(f(c, "phi_coverage"))]
    n = len(cells)
    mean = sum(f(c, "phi_coverage") for c in cells) / n
    sem = math.sqrt(sum(f(c, "phi_coverage_sem") ** 2 for c in cells)) / n
    return mean, sem


def depression(csv_path, stage):
    cells = rows(csv_path, stage)
    inside = [c for c in cells if f(c, "theta_lo") >= 60 and f(c, "theta_hi") <= 120]
    outside = [c for c in cells if f(c, "theta_hi") <= 60 or f(c, "theta_lo") >= 120]
    (mi, si), (mo, so) = cell_mean(inside), cell_mean(outside)
    return mo - mi, math.hypot(si, so)


def outlet_radius(csv_path, r_max=3.0):
    """Mean radius of the disks centred within r_max of the outlet's centre before the
    discharge (the rings' r_mean, pooled with their centre counts)."""
    num = den = 0.0
    for r in rows(csv_path, "before"):
        if f(r, "r_out") <= r_max and math.isfinite(f(r, "r_mean")):
            w = f(r, "density") * f(r, "area")
            num += w * f(r, "r_mean")
            den += w
    return num / den if den else float("nan")


def radii_of(packing_file):
    r = []
    with open(packing_file) as fh:
        lines = [l for l in fh if l.strip() and not l.startswith("#")]
    header = None
    for line in lines:
        fields = line.strip().split(",")
        if header is None and "r" in fields:
            header = fields
            continue
        if header is not None and len(fields) == len(header):
            try:
                r.append(float(fields[header.index("r")]))
            except ValueError:
                pass
    return r


def main(out):
    out = Path(out)
    sweep = json.loads((out / "sweep.json").read_text())
    print("| point | radii (mean ± sd) | A | phi_bulk | mean avalanche | clogging fraction | segregation before | after | r_mean, r < 3 d |")
    print("|---|---|---|---|---|---|---|---|---|")
    detail = []
    for p in sweep["points"]:
        folder = out / p["folder"]
        summary = json.loads((folder / "summary.json").read_text())
        deposits = sorted((folder / "ensembles").glob("A*_r0/deposit_*.csv"))
        radii = radii_of(deposits[0]) if deposits else []
        if radii:
            m = sum(radii) / len(radii)
            sd = math.sqrt(sum((x - m) ** 2 for x in radii) / (len(radii) - 1))
            rtext = f"{m:.3f} ± {sd:.3f}"
        else:
            rtext = "n/a"
        for a, res in zip(summary["amplitudes"], p["results"]):
            d = a["apertures"][0]
            seg = d.get("segregation") or {}
            stem = folder / "density" / f"A{a['amplitude']:g}_D{d['aperture']:g}"
            print(f"| {p['label']} | {rtext} | {a['amplitude']:g} | {pm(res['phi_bulk']['mean'], res['phi_bulk']['sem'], 4)} | "
                  f"{pm(res['mean_avalanche']['mean'], res['mean_avalanche']['sem'], 1)} | {d['clogging_fraction']:.2f} | "
                  f"{pm(seg.get('before'), seg.get('before_sem'))} | {pm(seg.get('after'), seg.get('after_sem'))} | "
                  f"{outlet_radius(f'{stem}_rings.csv'):.3f} |")
            detail.append((p["label"], a["amplitude"], res, stem))
    print()
    print("| point | A | rings [0,1) | [1,2) | [2,3) | extent (d) | depression before | after | column [0,1.24) | [1.24,2.48) | column back at y (d) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for label, amplitude, res, stem in detail:
        bulk, bulk_sem = res["phi_bulk"]["mean"], res["phi_bulk"]["sem"]
        rings = rows(f"{stem}_rings.csv", "after")
        ring = [pm(f(r, "phi_coverage"), f(r, "phi_coverage_sem")) for r in rings[:3]]
        ext = res["rarefied_extent"]["mean"]
        before = depression(f"{stem}_semicircle-sectors_dtheta10.csv", "before")
        after = depression(f"{stem}_semicircle-sectors_dtheta10.csv", "after")
        column = rows(f"{stem}_column.csv", "after")
        back = None
        for c in column:
            if f(c, "phi_coverage") >= bulk - 2 * math.hypot(f(c, "phi_coverage_sem"), bulk_sem):
                back = f(c, "y_hi")
                break
        col = [pm(f(c, "phi_coverage"), f(c, "phi_coverage_sem")) for c in column[:2]]
        print(f"| {label} | {amplitude:g} | {' | '.join(ring)} | {ext if ext is not None else 'n/a'} | {pm(*before)} | "
              f"{pm(*after)} | {' | '.join(col)} | {f'{back:.2f}' if back is not None else 'n/a'} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: polydispersity-tables.py OUT (a finished run of data/scenes/polydispersity.toml)")
    main(sys.argv[1])
