#!/usr/bin/env python3
"""Two epike binaries on the same decisions, side by side, in one run.

Runs `epike bench --only decisions --cases CASE --iterations N --seeds S --json`
with each binary in turn, alternating, R times per case, and reports per case
the median CPU time per decision of each binary (the children's user + system
time from getrusage, so that a shared, noisy machine disturbs it less than wall
time), their ratio, and the SAT calls per decision. On a shared machine whose
speed changes from second to second, two more ratios of decision times are
less disturbed: the median of the paired ratios (each run of the baseline
against the run of the new binary right after it) and best against best (the
fastest run of each). Random task ids are
generated into case files first with the new binary (`epike generate`), so that
a baseline built before random ids existed reads the same cases.

    python3 bench/side_by_side.py --baseline /path/to/old/epike \
        random/v8-d3-o14-c8-diff3-s0 random/v8-d2-o14-c8-diff1-s0

Build a baseline from a tag with:

    git worktree add /tmp/epike-baseline 1687e1c
    (cd /tmp/epike-baseline && cargo build --release)
    python3 bench/side_by_side.py --baseline /tmp/epike-baseline/target/release/epike CASES...
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile


def cpu_of_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run(binary, case, iterations, seeds):
    """One bench run: (CPU seconds per decision of the whole process, SAT calls
    per decision, the bench's own median wall ms of a decision)."""
    before = cpu_of_children()
    out = subprocess.run(
        [binary, "bench", "--only", "decisions", "--cases", case, "--iterations", str(iterations),
         "--seeds", str(seeds), "--json"],
        check=True, capture_output=True, text=True).stdout
    cpu = cpu_of_children() - before
    row = json.loads(out)["decisions"]["rows"][0]
    return cpu / seeds, row["totals"]["sat_calls"] / seeds, row["median_ms"]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("cases", nargs="+", help="registry ids, random task ids or case files")
    p.add_argument("--baseline", required=True, help="the old binary")
    p.add_argument("--binary", default="target/release/epike", help="the new binary (default %(default)s)")
    p.add_argument("--iterations", type=int, default=500)
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--repeats", type=int, default=3, help="alternating runs per case and binary")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    work = tempfile.mkdtemp(prefix="epike-side-")
    rows = []
    for case in a.cases:
        path = case
        if case.startswith("random/"):
            path = os.path.join(work, case.replace("/", "_") + ".json")
            # The message of `generate` goes to stderr: stdout is the report (`--json`).
            subprocess.run([a.binary, "generate", case, "-o", path], check=True, stdout=sys.stderr)
        old, new = [], []
        for _ in range(a.repeats):
            old.append(run(a.baseline, path, a.iterations, a.seeds))
            new.append(run(a.binary, path, a.iterations, a.seeds))
        o = statistics.median(x[0] for x in old)
        n = statistics.median(x[0] for x in new)
        ow = statistics.median(x[2] for x in old)
        nw = statistics.median(x[2] for x in new)
        paired = statistics.median(o_[2] / n_[2] for o_, n_ in zip(old, new) if n_[2] > 0)
        best = min(x[2] for x in old) / min(x[2] for x in new) if min(x[2] for x in new) > 0 else float("inf")
        rows.append({
            "case": case,
            "baseline_cpu_ms": 1000 * o,
            "new_cpu_ms": 1000 * n,
            "speedup": o / n if n > 0 else float("inf"),
            "baseline_decision_ms": ow,
            "new_decision_ms": nw,
            "decision_speedup": ow / nw if nw > 0 else float("inf"),
            "paired_decision_speedup": paired,
            "best_decision_speedup": best,
            "baseline_sat_calls": old[0][1],
            "new_sat_calls": new[0][1],
            "fewer_sat_calls": old[0][1] / new[0][1] if new[0][1] else float("inf"),
        })
        print(f"{case}: {1000 * o:.1f} ms → {1000 * n:.1f} ms ({rows[-1]['speedup']:.1f}×), "
              f"SAT calls {old[0][1]:.0f} → {new[0][1]:.0f}", file=sys.stderr)
    if a.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"Per decision ({a.iterations} iterations; {a.repeats} alternating runs × {a.seeds} seeds): "
          "the bench's median decision (wall) and the process's CPU time per decision (load included); SAT calls")
    print(f"{'case':40} {'old ms':>9} {'new ms':>8} {'×':>6} {'paired':>7} {'best':>6}  {'old cpu':>8} {'new cpu':>8} "
          f"{'×':>6}  {'SAT old':>8} {'SAT new':>8} {'fewer':>7}")
    for r in rows:
        print(f"{r['case']:40} {r['baseline_decision_ms']:9.1f} {r['new_decision_ms']:8.1f} {r['decision_speedup']:5.1f}× "
              f"{r['paired_decision_speedup']:6.1f}× {r['best_decision_speedup']:5.1f}×  "
              f"{r['baseline_cpu_ms']:8.1f} {r['new_cpu_ms']:8.1f} {r['speedup']:5.1f}×  "
              f"{r['baseline_sat_calls']:8.0f} {r['new_sat_calls']:8.0f} {r['fewer_sat_calls']:6.1f}×")
    for key, what in (("decision_speedup", "decision"), ("paired_decision_speedup", "decision, paired"),
                      ("best_decision_speedup", "decision, best against best"), ("speedup", "CPU")):
        sp = [r[key] for r in rows]
        print(f"{what} speed-up: median {statistics.median(sp):.1f}×, min {min(sp):.1f}×, "
              f"geometric mean {statistics.geometric_mean(sp):.1f}×")


if __name__ == "__main__":
    main()
