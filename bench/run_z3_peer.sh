#!/usr/bin/env bash
# Time the same decisions on the project's reasoner and on z3 (bench/README.md).
#
#   bench/run_z3_peer.sh [-b BINARY] [-i ITERATIONS] [-s SEEDS] [-z SOLVER] [-k] CASE[,CASE...]
#
# 1. `epike bench --only decisions --cases CASES --iterations N --seeds S --json`
#    times the decisions without a trace (the project's figure: per row the
#    median ms of a decision, and `decisions.decision_seconds`, the wall time
#    of every timed decision; SAT calls from `totals.sat_calls`);
# 2. the same command with `--trace FILE` records every KB query the
#    reasoner answered itself (the decisions are the same: they depend only on
#    the seeds), and replays each decision's queries on the project's query
#    engine alone, timed (CPU): `rows[i].median_replay_ms`,
#    `decisions.replay.seconds`;
# 3. bench/z3_replay.py replays the trace on z3, checks every answer, and
#    reports the time z3 spent in `check` (process time);
# 4. prints them side by side: z3 over the project's engine on the same
#    queries (like with like), and z3 over the whole decision.
#
# -z SOLVER is z3_replay.py's --solver (smt, the default, or e.g. QF_FD);
# -k keeps the work directory (the trace and the JSON reports).
#
# The whole decision (search, updates, KB queries) against z3's KB queries
# alone understates z3's cost; the engine column compares the same queries.
# Exit codes: 0 ok; 1 z3 disagreed with an answer of the trace; 2 bad usage
# or a failed step.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
binary="$root/target/release/epike"
iterations=500
seeds=3
keep=0
solver=smt

usage() {
  sed -n '2,23p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
  exit 2
}

while getopts "b:i:s:z:kh" opt; do
  case "$opt" in
    b) binary="$OPTARG" ;;
    i) iterations="$OPTARG" ;;
    s) seeds="$OPTARG" ;;
    z) solver="$OPTARG" ;;
    k) keep=1 ;;
    *) usage ;;
  esac
done
shift $((OPTIND - 1))
[ $# -eq 1 ] || usage
cases="$1"

if [ ! -x "$binary" ]; then
  echo "run_z3_peer.sh: no binary at $binary (cargo build --release, or -b BINARY)" >&2
  exit 2
fi
python3 -c "import z3" 2>/dev/null || { echo "run_z3_peer.sh: pip install z3-solver" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/epike-z3-peer.XXXXXX")"
if [ "$keep" -eq 0 ]; then trap 'rm -rf "$work"' EXIT; else echo "keeping $work" >&2; fi

# Registry ids resolve relative to the project directory.
cd "$root"
args=(bench --only decisions --cases "$cases" --iterations "$iterations" --seeds "$seeds")
"$binary" "${args[@]}" --json >"$work/project.json"
"$binary" "${args[@]}" --trace "$work/trace.txt" --json >"$work/traced.json"
set +e
python3 "$here/z3_replay.py" "$work/trace.txt" --json --solver "$solver" >"$work/z3.json"
replay=$?
set -e
if [ "$replay" -eq 2 ]; then
  echo "run_z3_peer.sh: the replay failed" >&2
  exit 2
fi

python3 - "$work/project.json" "$work/z3.json" "$binary" "$work/traced.json" <<'EOF'
import json, re, sys
project = json.load(open(sys.argv[1]))
z3 = json.load(open(sys.argv[2]))
traced = json.load(open(sys.argv[4]))["decisions"]
replay_ms = {(r["case"], r["iterations"]): r.get("median_replay_ms") for r in traced["rows"]}
d = project["decisions"]
rows = {}
for s in z3["sections"]:
    m = re.match(r"decision (\S+) iterations=(\d+) seed=(\d+)$", s["title"])
    if m:
        r = rows.setdefault((m.group(1), int(m.group(2))), {"z3": 0.0, "checks": 0, "queries": 0, "n": 0})
        r["z3"] += s["z3_seconds"]; r["checks"] += s["checks"]; r["queries"] += s["queries"]; r["n"] += 1
print(f"project: {sys.argv[3]} · {project['machine']}")
print(f"z3 {z3['z3_version']} ({z3['solver']})")
print(f"{'case':<34} {'iters':>6} {'seeds':>5} {'decision':>9} {'engine':>9} {'z3 ms':>10} {'z3/engine':>10} {'z3/decision':>12} {'SAT calls':>10} {'z3 checks':>10} {'z3 µs/q':>8}")
print(f"{'':<34} {'':>6} {'':>5} {'ms, med.':>9} {'ms, med.':>9} {'(mean)':>10}")
for row in d["rows"]:
    r = rows.get((row["case"], row["iterations"]))
    if r is None:
        continue
    z3_ms = 1000 * r["z3"] / max(r["n"], 1)
    ratio = z3_ms / row["median_ms"] if row["median_ms"] else float("nan")
    engine = replay_ms.get((row["case"], row["iterations"]))
    engine_ratio = z3_ms / engine if engine else float("nan")
    us = 1e6 * r["z3"] / r["queries"] if r["queries"] else 0.0
    print(f"{row['case'][:34]:<34} {row['iterations']:>6} {row['seeds']:>5} {row['median_ms']:>9.2f} {engine or float('nan'):>9.3f} {z3_ms:>10.2f} "
          f"{engine_ratio:>9.1f}× {ratio:>11.1f}× {row['totals']['sat_calls']:>10} {r['checks']:>10} {us:>8.1f}")
t = z3["total"]
ps = d["decision_seconds"]
rp = traced.get("replay") or {}
es = rp.get("seconds", 0.0)
print(f"total: project {ps:.3f} s for {d['totals']['decisions']} decisions (whole decisions, no trace); "
      f"the project's query engine {es * 1000:.3f} ms on their {rp.get('queries', 0)} traced queries "
      f"({1e6 * es / rp['queries'] if rp.get('queries') else 0.0:.2f} µs per query); "
      f"z3 {t['z3_seconds']:.3f} s in check on the same queries "
      f"({t['checks']} checks, {t['us_per_query']:.1f} µs per query); "
      f"z3 / engine {t['z3_seconds'] / es if es else float('nan'):.1f}×, "
      f"z3 / whole decisions {t['z3_seconds'] / ps if ps else float('nan'):.1f}×")
if rp.get("disagreements"):
    print(f"note: the project's replay of the trace gave {rp['disagreements']} other answers")
if d["totals"]["sat_calls"] != t["checks"]:
    print(f"note: the project made {d['totals']['sat_calls']} SAT calls and z3 {t['checks']} checks")
print("answers: " + ("every answer agrees" if z3["agree"] else f"{t['disagreements']} DISAGREE (z3_replay.py for the lines)"))
EOF
exit "$replay"
