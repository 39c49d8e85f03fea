#!/usr/bin/python3
"""Scaling model of `mpirun -n K silo run` on the reference scene (docs/cluster.md).

Simulates the coordinator's dynamic schedule (study/work_job.cpp: chains of the largest amplitude
first, then discharges, each ready once its chain finished, then the analysis of each amplitude,
ready once its chains and discharges finished, then the report's viewer and the figures in
2 x amplitudes parts, ready once every analysis finished; the first ready unit in list order goes
to the first free slot; then rank 0's final step) with the per-unit costs measured on one core,
and prints a Markdown table.
Usage: scripts/cluster-model.py [--final SECONDS] [--discharge SECONDS] [--analysis SECONDS]
                                [--viewer SECONDS] [--figures SECONDS] [RANKS...]
"""
import argparse
import heapq

TAP = {1.05: 0.0149, 1.1: 0.0155, 1.5: 0.0374, 2.0: 0.0333}  # s per tap, N = 1500, one core
E, P_TOTAL, SAVE, APERTURES = 1000, 5000, 10, 2


def simulate(K, R, o):
    prod = P_TOTAL // R
    amps = sorted(TAP)
    stored = prod // SAVE
    units = []  # (kind, amplitude, needs: indices, cost)
    chain_of = {}
    for a in sorted(amps, reverse=True):
        for r in range(R):
            chain_of[a, r] = len(units)
            units.append(("chain", a, [], TAP[a] * (E + prod)))
    needs_of_amp = {a: [chain_of[a, r] for r in range(R)] for a in amps}
    for a in amps:
        for _ in range(APERTURES):
            for r in range(R):
                for _ in range(stored):
                    needs_of_amp[a].append(len(units))
                    units.append(("discharge", a, [chain_of[a, r]], o.discharge))
    analyses = []
    for a in amps:  # the per-packing cost times the deposits and their discharged states
        analyses.append(len(units))
        units.append(("analysis", a, needs_of_amp[a], o.analysis * R * stored * (1 + APERTURES)))
    units.append(("viewer", 0, analyses, o.viewer))
    parts = 2 * len(amps)
    units += [("figures", 0, analyses, o.figures / parts)] * parts
    done = [False] * len(units)
    started = [False] * len(units)
    free = [(0.0, k) for k in range(K)]  # (time the slot is free, slot)
    heapq.heapify(free)
    running = []  # (end time, unit)
    t = 0.0
    first = 0
    remaining = len(units)
    ends = {}
    while remaining:
        # the first ready unit in list order
        pick = None
        for u in range(first, len(units)):
            if not started[u] and all(done[n] for n in units[u][2]):
                pick = u
                break
        if pick is not None and free and free[0][0] <= t:
            _, slot = heapq.heappop(free)
            started[pick] = True
            while first < len(units) and started[first]:
                first += 1
            heapq.heappush(running, (t + units[pick][3], pick, slot))
            continue
        # advance to the next end of a unit
        end, u, slot = heapq.heappop(running)
        t = max(t, end)
        done[u] = True
        ends[units[u][0]] = max(ends.get(units[u][0], 0.0), t)
        heapq.heappush(free, (t, slot))
        remaining -= 1
    work = sum(u[3] for u in units) + o.final
    longest = max(u[3] for u in units if u[0] == "chain")
    return dict(K=K, R=R, prod=prod, longest=longest, mean=work / K, chains_end=ends["chain"],
                analysis_end=ends["analysis"], units_end=t, wall=t + o.final, work=work)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--final", type=float, default=2.0, help="rank 0's final step, s")
    ap.add_argument("--discharge", type=float, default=0.039, help="one discharge unit, s")
    ap.add_argument("--analysis", type=float, default=0.0079,
                    help="analysis unit, s per packing (stored deposits and discharged states)")
    ap.add_argument("--viewer", type=float, default=1.4, help="the report's viewer unit, s")
    ap.add_argument("--figures", type=float, default=3.5, help="all figure parts together, s")
    ap.add_argument("ranks", type=int, nargs="*", default=[1, 4, 16, 64, 256])
    a = ap.parse_args()
    print("| ranks K | replicas R | production taps per chain | longest chain (s) | work / K (s) "
          "| chains done (s) | analyses done (s) | wall with final step (s) | total CPU (s) "
          "| speed-up vs K = 1, R = 1 |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    base = simulate(1, 1, a)["wall"]
    for K in a.ranks:
        R = max(1, K // 4)
        s = simulate(K, R, a)
        print(f"| {K} | {R} | {s['prod']} | {s['longest']:.0f} | {s['mean']:.0f} | {s['chains_end']:.0f} "
              f"| {s['analysis_end']:.0f} | {s['wall']:.0f} | {s['work']:.0f} | {base / s['wall']:.1f} |")


if __name__ == "__main__":
    main()
