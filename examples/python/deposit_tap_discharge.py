#!/usr/bin/env python3
"""Deposit, tap and discharge a 2D silo from Python, then plot a snapshot and
the density of disk centers against the ring radius (docs/protocol.md sections 2-7).

After the README's build:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/deposit_tap_discharge.py --out out/python-example

writes snapshot.png (before and after the discharge of the first clogged run:
disks, thin blue lines for contacts, thick red lines for arches),
density_rings.png (density against ring radius, before and after, over the
clogged runs) and summary.json.
"""

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import silo  # noqa: E402


def draw_packing(ax, p, title):
    """Disks, contacts (thin blue) and arches (thick red) of one packing."""
    ax.add_collection(PatchCollection([Circle((x, y), r) for x, y, r in zip(p.x, p.y, p.r)],
                                      facecolor="0.85", edgecolor="0.3", linewidth=0.3))
    contacts = [((p.x[i], p.y[i]), (p.x[j], p.y[j]))
                for i in range(p.n) for j in (p.s1[i], p.s2[i]) if j >= 0]
    ax.add_collection(LineCollection(contacts, colors="tab:blue", linewidths=0.5))
    arches = silo.arches(p)
    pairs = [((p.x[a], p.y[a]), (p.x[b], p.y[b])) for arch in arches["arches"] for a, b in zip(arch, arch[1:])]
    ax.add_collection(LineCollection(pairs, colors="tab:red", linewidths=2.0))
    if p.aperture > 0:
        lo, hi = (p.width - p.aperture) / 2, (p.width + p.aperture) / 2
        ax.plot([0, lo], [0, 0], "k-", [hi, p.width], [0, 0], "k-", linewidth=2)
    else:
        ax.plot([0, p.width], [0, 0], "k-", linewidth=2)
    ax.plot([0, 0], [0, np.max(p.y) + 1], "k-", [p.width, p.width], [0, np.max(p.y) + 1], "k-", linewidth=2)
    ax.set_xlim(-0.5, p.width + 0.5)
    ax.set_ylim(-0.5, np.max(p.y + p.r) + 0.5)
    ax.set_aspect("equal")
    ax.set_title(f"{title}: {p.n} disks, {arches['n_arches']} arches")
    ax.set_xlabel("x (d)")
    ax.set_ylabel("y (d)")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=1500, help="disks per deposit")
    parser.add_argument("--width", type=float, default=24.78, help="container width (diameters)")
    parser.add_argument("--amplitude", type=float, default=1.5, help="tap amplitude A")
    parser.add_argument("--taps", type=int, default=20, help="taps before each discharge")
    parser.add_argument("--aperture", type=float, default=2.5, help="aperture D (diameters)")
    parser.add_argument("--runs", type=int, default=4, help="independent deposit-tap-discharge runs")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    runs = []
    for k in range(args.runs):
        seed = args.seed + k
        deposit = silo.deposit(args.n, args.width, seed=seed)
        tapped = silo.tap(deposit, args.amplitude, args.taps, seed=seed)
        after, report = silo.discharge(tapped, args.aperture, seed=seed)
        runs.append((tapped, after, report))
        print(f"run {k}: phi_bulk {silo.packing_fraction(tapped):.4f}, removed {report['removed']}, "
              f"clogged {report['clogged']}")

    clogged = [run for run in runs if run[2]["clogged"]]
    # docs/protocol.md section 6 averages over the clogged runs; with none, over all runs.
    sample = clogged or runs
    before_maps = silo.density([run[0] for run in sample], "rings")
    after_maps = silo.density([run[1] for run in sample], "rings")

    fig, axes = plt.subplots(1, 2, figsize=(10, 6))
    draw_packing(axes[0], sample[0][0], "before")
    draw_packing(axes[1], sample[0][1], "after the discharge")
    fig.tight_layout()
    fig.savefig(args.out / "snapshot.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for maps, label in [(before_maps, "before"), (after_maps, "after the discharge")]:
        radius = 0.5 * (maps["r_in"] + maps["r_out"])
        keep = maps["area"] > 0
        sem = np.nan_to_num(maps["density_sem"][keep])
        ax.errorbar(radius[keep], maps["density"][keep], yerr=sem, marker="o", markersize=3, capsize=2, label=label)
    ax.set_xlabel("ring radius |p - O| (d)")
    ax.set_ylabel("centers per unit area (1/d²)")
    ax.set_title(f"Density vs ring, A = {args.amplitude}, D = {args.aperture}, {len(sample)} runs")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out / "density_rings.png", dpi=120)
    plt.close(fig)

    summary = {
        "runs": len(runs),
        "clogged": len(clogged),
        "mean_avalanche": float(np.mean([run[2]["removed"] for run in runs])),
        "phi_bulk": [silo.packing_fraction(run[0]) for run in runs],
        "files": ["snapshot.png", "density_rings.png"],
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
