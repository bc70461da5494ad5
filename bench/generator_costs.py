#!/usr/bin/env python3
"""What a random task costs before any decision: the figures of docs/generator.md, "What each costs".

For each random task id: the case file's size, the initial model's worlds, the
time points, the encoding constraints added to every world (`epike show
--json`), and the wall time to generate (`epike generate ID`) and to generate
and load (`epike eval ID true`: generation, parsing, the KB encoding, the
initial model, one trivial formula), each the fastest of --runs runs minus the
fastest `epike --version` (the process's start-up).

Usage: python3 bench/generator_costs.py [--binary PATH] [--runs N] [--markdown] ID...
Run from the project directory. bench/README.md.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time


def wall(cmd: list[str], runs: int) -> float:
    """Fastest wall time of a command over `runs` runs, seconds (the least disturbed by other processes)."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return min(times)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ids", nargs="+", help="random task ids, e.g. random/v8-d3-o14-c8-diff3-s0")
    ap.add_argument("--binary", default="target/release/epike")
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    a = ap.parse_args(argv)
    start = wall([a.binary, "--version"], a.runs)
    rows = []
    for id_ in a.ids:
        gen = subprocess.run([a.binary, "generate", id_], capture_output=True, text=True)
        if gen.returncode != 0:
            print(gen.stderr, file=sys.stderr, end="")
            return 2
        show = json.loads(subprocess.run([a.binary, "show", id_, "--json"], capture_output=True, check=True).stdout)
        rows.append(
            {
                "id": id_,
                "bytes": len(gen.stdout.encode()),
                "worlds": len(show["model"]["worlds"]),
                "time_points": len(show["time_points"]),
                "encoding": len(show["encoding"]["constraints"]),
                "generate_ms": 1000 * max(wall([a.binary, "generate", id_], a.runs) - start, 0.0),
                "load_ms": 1000 * max(wall([a.binary, "eval", id_, "true"], a.runs) - start, 0.0),
            }
        )
    if a.markdown:
        print("| task | case file | worlds | time points | encoding constraints | generate | generate + load |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            print(
                f"| `{r['id']}` | {r['bytes'] / 1024:.1f} KiB | {r['worlds']} | {r['time_points']} | {r['encoding']} "
                f"| {r['generate_ms']:.1f} ms | {r['load_ms']:.1f} ms |"
            )
    else:
        print(json.dumps({"startup_ms": 1000 * start, "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
