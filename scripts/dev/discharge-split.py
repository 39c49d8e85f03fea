#!/usr/bin/python3
"""Where a discharge's instructions go: the model's rule tests against the rest.

    /usr/bin/python3 scripts/dev/discharge-split.py CALLGRIND_OUT MOVES
    /usr/bin/python3 scripts/dev/discharge-split.py --perf SRCLINES core/deposition.cpp

CALLGRIND_OUT: `valgrind --tool=callgrind --dump-instr=no` of a `silo discharge` built with
`-g` (the same code: `-g` does not change an instruction), annotated while the source tree is
still the one built (callgrind_annotate reads the files as they are now, by line). MOVES: the
run's "moves" (its JSON).
Prints instructions per move by part (docs/performance.md, "Why the discharge targets are out of
reach"). The rule tests are counted low: only code that is nothing but the model's tests (the
roll rule's headers, the geometry's predicates and constructions, and the fall's own search in
core/deposition.cpp) counts as rule; reading positions through std::vector and everything the
compiler folded into the engine's own lines count as the rest.

--perf: the same split of time. SRCLINES: `perf report --no-children --sort srcline --stdio -q`
of `perf record -e cpu-clock` over repeated discharges of the `-g` build; the rule tests' share of
the samples in the engine's files (by file name, and core/deposition.cpp's fall search by line).
"""
import re
import subprocess
import sys

RULE_FILES = ("core/engine/roll.h", "core/engine/turn.h", "core/engine/walls.h", "core/container.h",
              "geometry/predicates.h", "geometry/equilibrium.h", "geometry/motion.h", "bits/std_abs.h")
ENGINE_FILES = ("deposition.cpp", "near_lists.h", "cell_grid.h", "types.h", "slot_pool.h", "certificates.h",
                "member_test.h", "free_fall_group.h", "wake_queue.h", "packing.h", "index_view.h", "policies.h",
                "stl_vector.h", "stl_algo.h", "stl_algobase.h", "stl_iterator.h", "span", "move.h")
# The fall's own search in core/deposition.cpp: from its first line to its displacement.
FALL_FIRST, FALL_END = "bool fall_step(int i)", "displace(i, xi, y_new"


def annotate(path):
    return subprocess.run(["callgrind_annotate", "--auto=yes", "--show-percs=no", "--context=1000000",
                           "--threshold=100", path], check=True, capture_output=True, text=True).stdout


def count(field):
    field = field.strip().replace(",", "")
    return int(field) if field.isdigit() else 0


def perf_split(srclines, source):
    code = open(source).read().splitlines()
    first = next(n for n, c in enumerate(code, 1) if FALL_FIRST in c)
    last = next(n for n, c in enumerate(code, 1) if n > first and FALL_END in c)
    rule = rest = other = 0.0
    for line in open(srclines):
        fields = line.split(None, 1)
        if len(fields) != 2 or not fields[0].endswith("%"):
            continue
        pct = float(fields[0].rstrip("%"))
        file, _, num = fields[1].strip().partition(":")
        if any(file == f.rsplit("/", 1)[-1] for f in RULE_FILES) or (
                file == "deposition.cpp" and num.isdigit() and first < int(num) < last):
            rule += pct
        elif file in ENGINE_FILES:
            rest += pct
        else:
            other += pct
    print(f"samples: rule tests {rule:.1f} %, the engine's other parts {rest:.1f} %, outside the engine "
          f"{other:.1f} %; the rule tests' share of the engine's time {100 * rule / (rule + rest):.1f} %")


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--perf":
        return perf_split(sys.argv[2], sys.argv[3])
    if len(sys.argv) != 3:
        sys.exit("usage: discharge-split.py CALLGRIND_OUT MOVES | --perf SRCLINES core/deposition.cpp")
    moves = int(sys.argv[2])
    text = annotate(sys.argv[1])
    # The file:function table (self counts).
    table = text.split("file:function", 1)[1].split("-- Auto-annotated source", 1)[0]
    parts = {"rule": 0, "candidates": 0, "moves and releases": 0, "sweep order": 0, "certificates": 0,
             "engine lines": 0}
    engine_total = 0
    for line in table.splitlines():
        m = re.match(r"\s*([\d,]+)\s+(\S[^:]*):(.*)$", line)
        if not m:
            continue
        ir, file, fn = count(m.group(1)), m.group(2), m.group(3)
        in_engine = "Engine<" in fn or "Near_lists::" in fn or "Cell_grid::" in fn or "merge_sorted_parts" in fn \
            or "Sweep_key" in fn or "watched_pass" in fn or "circle_intersections" in fn or "is_held_by" in fn \
            or "precedes" in fn
        if not in_engine:
            continue
        engine_total += ir
        if file.endswith("core/deposition.cpp"):
            continue  # by line, below
        if file.endswith(RULE_FILES) and "certif" not in fn and "watched" not in fn:
            parts["rule"] += ir
        elif "certif" in fn or "watched" in fn or file.endswith("certificates.h"):
            parts["certificates"] += ir
        elif "rebuild" in fn or file.endswith(("near_lists.h", "slot_pool.h")):
            parts["candidates"] += ir
        elif "displace" in fn or "Cell_grid::move" in fn or "Cell_grid::insert" in fn:
            parts["moves and releases"] += ir
        elif "run()" in fn or "merge_sorted_parts" in fn or "introsort" in fn or "Sweep_key" in fn:
            parts["sweep order"] += ir
        else:
            parts["engine lines"] += ir
    # core/deposition.cpp by line, by the member function the line is in; the fall's search
    # (fall_step up to its displacement) is rule.
    dep = [s for s in text.split("-- Auto-annotated source: ")[1:] if s.split("\n", 1)[0].endswith("core/deposition.cpp")]
    if len(dep) != 1:
        sys.exit("discharge-split.py: no annotated core/deposition.cpp (built without -g?)")
    where = {"candidates": ("gather", "query_within", "verify_candidates", "on_insert"),
             "certificates": ("certify", "outside_clearance", "certified_roll", "release_watched"),
             "moves and releases": ("displace", "move_to", "release_dependents", "release", "exit_through_aperture",
                                    "forget_removed", "activate", "start_fall", "on_deviation", "wake"),
             "sweep order": ("run", "collect_active", "operator", "wake_dormant", "examine_due_members",
                             "skip_to_next_examination", "member_y", "gap_between", "key", "ord", "is_stable")}
    part_of = {name: part for part, names in where.items() for name in names}
    head = re.compile(r"^  (?=\S)(?:\[\[[^]]*\]\] )?(?:template <[^>]*> )?(?:static )?[A-Za-z_:<>,&* ]+? ([a-z_]+)\(")
    fn = None
    for line in dep[0].splitlines()[3:]:
        m = re.match(r"\s*([\d,]+|\.)\s\s(.*)$", line)
        if not m:
            continue
        ir, code = count(m.group(1)), m.group(2)
        h = head.match(code)
        if h:
            fn = h.group(1)
        if fn == "fall_step" and FALL_END in code:
            fn = "fall_step_end"
        if code.lstrip().startswith("=>"):
            continue  # a call's inclusive count: the callee's lines are counted where they are
        if fn == "fall_step":
            parts["rule"] += ir
        else:
            parts[part_of.get(fn, "engine lines")] += ir
    total = sum(parts.values())
    print(f"engine instructions {total / 1e6:.1f} M ({engine_total / 1e6:.1f} M in the table), "
          f"{moves} moves: {total / moves:.0f} per move")
    for name, ir in parts.items():
        print(f"  {name:<20} {ir / 1e6:8.1f} M  {ir / moves:6.0f} per move  {100 * ir / total:5.1f} %")


if __name__ == "__main__":
    main()
