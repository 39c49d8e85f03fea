#!/usr/bin/python3
"""Scaling model of `mpirun -n K silo run` on the reference scene (docs/cluster.md).

Simulates the coordinator's dynamic schedule (study/work_job.cpp: chains of the largest amplitude
first, then discharges, each ready once its chain finished; the first ready unit in list order goes
to the first free slot) with the per-unit costs measured on one core, and prints a Markdown table.
Usage: scripts/cluster-model.py [--final SECONDS] [--discharge SECONDS] [RANKS...]
"""
import argparse
import heapq

TAP = {1.05: 0.0149, 1.1: 0.0155, 1.5: 0.0374, 2.0: 0.0333}  # s per tap, N = 1500, one core
E, P_TOTAL, SAVE, APERTURES = 1000, 5000, 10, 2


def simulate(K, R, discharge, final):
    prod = P_TOTAL // R
    amps = sorted(TAP)
    chains = [(a, r) for a in sorted(amps, reverse=True) for r in range(R)]
    units = [("chain", a, r, TAP[a] * (E + prod)) for a, r in chains]
    stored = prod // SAVE
    for a in amps:
        for _ in range(APERTURES):
            for r in range(R):
                units += [("discharge", a, r, discharge)] * stored
    done = set()
    started = [False] * len(units)
    free = [(0.0, k) for k in range(K)]  # (time the slot is free, slot)
    heapq.heapify(free)
    running = []  # (end time, unit)
    t = 0.0
    first = 0
    remaining = len(units)
    end_of_chains = 0.0
    while remaining:
        # the first ready unit in list order
        pick = None
        for u in range(first, len(units)):
            if started[u]:
                continue
            kind, a, r, _ = units[u]
            if kind == "chain" or (a, r) in done:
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
        kind, a, r, _ = units[u]
        if kind == "chain":
            done.add((a, r))
            end_of_chains = max(end_of_chains, t)
        heapq.heappush(free, (t, slot))
        remaining -= 1
    work = sum(u[3] for u in units)
    longest = max(u[3] for u in units)
    return dict(K=K, R=R, prod=prod, longest=longest, mean=work / K, chains_end=end_of_chains, units_end=t,
                wall=t + final, work=work)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--final", type=float, default=120.0, help="rank 0's final stage, s")
    ap.add_argument("--discharge", type=float, default=0.02, help="one discharge unit, s")
    ap.add_argument("ranks", type=int, nargs="*", default=[1, 4, 16, 64, 256])
    a = ap.parse_args()
    print("| ranks K | replicas R | production taps per chain | longest chain (s) | work / K (s) "
          "| all units done (s) | wall with final stage (s) | total CPU (s) | speed-up vs K = 1, R = 1 |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    base = simulate(1, 1, a.discharge, a.final)["wall"]
    for K in a.ranks:
        R = max(1, K // 4)
        s = simulate(K, R, a.discharge, a.final)
        print(f"| {K} | {R} | {s['prod']} | {s['longest']:.0f} | {s['mean']:.0f} | {s['units_end']:.0f} "
              f"| {s['wall']:.0f} | {s['work']:.0f} | {base / s['wall']:.1f} |")


if __name__ == "__main__":
    main()
