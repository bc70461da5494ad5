#!/usr/bin/env node
// The ego's first decision in wasm under Node, as `epike bench --only
// decisions` times it natively: an EPike team, a freshly loaded case, the
// search seeded with the seed itself. The decisions are timed with
// `performance.now()` around the search alone (the `ms` that the binding
// `decide` returns; loading the case is not in it), after warm-up decisions
// that let V8 compile the hot code with its optimising tier. Usage and
// output: bench/README.md ("wasm in Node").
//
//   node bench/wasm_decisions.mjs [--pkg DIR] [--cases IDS] [--iterations N]
//        [--seeds N] [--warmup N] [--warmup-ms MS] [--rounds N] [--native BIN]
//        [--json]
//
// With --native BIN (a release build of epike) it also runs
//   BIN bench --only decisions --cases C --iterations N --seeds S --json
// and checks that the decisions are the same ones: the choices and the
// counters that depend only on the decisions (iterations, tree nodes, KB
// queries, cache hits, SAT calls, states, updates), summed over the seeds.
// And, for every seed, it runs one step of a run in wasm (open_run and
// run_advance, the page's way) and natively
//   BIN run C --max-steps 1 --iterations N --seed S --json
// and compares their decisions (choice, root scores as f64, visits).

import { readFileSync, existsSync } from "node:fs";
import { spawnSync } from "node:child_process";
import os from "node:os";
import { createRequire } from "node:module";
import { basename, dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..");

function usage(message) {
  if (message) console.error(`wasm_decisions.mjs: ${message}`);
  console.error(
    "usage: node bench/wasm_decisions.mjs [--pkg DIR] [--cases IDS] [--iterations N] [--seeds N] [--warmup N] [--warmup-ms MS] [--rounds N] [--native BIN] [--json]\n" +
      "  IDS: comma-separated registry ids (breakfast/case1) or case files, optionally labelled: LABEL=FILE",
  );
  process.exit(2);
}

function parseArgs(argv) {
  const o = {
    pkg: join(ROOT, "target", "wasm-node"),
    cases: ["breakfast/case1"],
    iterations: 500,
    seeds: 5,
    warmup: 1,
    warmupMs: 3000,
    rounds: 1,
    native: null,
    json: false,
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) usage(`${a} needs a value`);
      return argv[++i];
    };
    const whole = (min) => {
      const v = value();
      const n = Number(v);
      if (!Number.isInteger(n) || n < min) usage(`${a}: a whole number ≥ ${min}, not ${JSON.stringify(v)}`);
      return n;
    };
    if (a === "--pkg") o.pkg = resolve(value());
    else if (a === "--cases") o.cases = value().split(",").map((s) => s.trim()).filter(Boolean);
    else if (a === "--iterations") o.iterations = whole(1);
    else if (a === "--seeds") o.seeds = whole(1);
    else if (a === "--warmup") o.warmup = whole(0);
    else if (a === "--warmup-ms") o.warmupMs = whole(0);
    else if (a === "--rounds") o.rounds = whole(1);
    else if (a === "--native") o.native = resolve(value());
    else if (a === "--json") o.json = true;
    else if (a === "-h" || a === "--help") usage();
    else usage(`unknown argument ${JSON.stringify(a)}`);
  }
  return o;
}

/** The bindings: a `--target nodejs` build (CommonJS) or a `--target web` one (ES module + initSync). */
async function loadBindings(dir) {
  const js = join(dir, "epike.js");
  if (!existsSync(js)) usage(`${js} missing: build it first (bench/README.md, "wasm in Node")`);
  const source = readFileSync(js, "utf8");
  if (/\binitSync\b/.test(source)) {
    const e = await import(pathToFileURL(js).href);
    e.initSync({ module: readFileSync(join(dir, "epike_bg.wasm")) });
    return { e, target: "web" };
  }
  return { e: createRequire(import.meta.url)(js), target: "nodejs" };
}

/** A case as the bindings take it: text, file name, id; `arg` is what the native binary is given. */
function resolveCase(spec) {
  const eq = spec.indexOf("=");
  if (eq > 0) {
    const file = resolve(spec.slice(eq + 1));
    return { label: spec.slice(0, eq), text: readFileSync(file, "utf8"), file: basename(file), id: spec.slice(0, eq), arg: file };
  }
  if (existsSync(spec) && spec.endsWith(".json")) {
    const file = resolve(spec);
    const id = basename(file, ".json");
    return { label: spec, text: readFileSync(file, "utf8"), file: basename(file), id, arg: file };
  }
  const indexPath = join(ROOT, "domains", "index.json");
  const index = JSON.parse(readFileSync(indexPath, "utf8"));
  const entry = index.cases.find((c) => c.id === spec);
  if (!entry) usage(`${spec}: not a case of domains/index.json nor a case file (a random task: generate it, LABEL=FILE)`);
  const file = join(ROOT, "domains", entry.file);
  return { label: spec, text: readFileSync(file, "utf8"), file: entry.file, id: spec, arg: spec };
}

function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  if (n === 0) return 0;
  return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
}

/** The part of a decision that must not depend on the build. */
function fingerprint(d) {
  return JSON.stringify({
    subroutine: d.subroutine,
    action: d.action,
    iterations: d.iterations,
    stop: d.stop,
    root: d.root.map((r) => [r.action, r.score, r.visits]),
  });
}

function decideOnce(e, c, iterations, seed) {
  const cpu0 = process.cpuUsage();
  const t0 = performance.now();
  const d = e.decide(c.text, c.file, c.id, { iterations, seed: String(seed) });
  const callMs = performance.now() - t0;
  const cpu = process.cpuUsage(cpu0);
  if (!d.ok) throw new Error(`${c.label} seed ${seed}: ${JSON.stringify(d.error)}`);
  return { ...d, call_ms: callMs, call_cpu_ms: (cpu.user + cpu.system) / 1000 };
}

/** A seed's decision `rounds` times (each from a freshly loaded case): the fastest of them, which must all agree. */
function decide(e, c, iterations, seed, rounds = 1) {
  let best = null;
  for (let k = 0; k < rounds; k++) {
    const d = decideOnce(e, c, iterations, seed);
    if (best && fingerprint(best) !== fingerprint(d)) throw new Error(`${c.label} seed ${seed}: round ${k} made another decision`);
    if (!best || d.ms < best.ms) best = d;
  }
  return best;
}

/** The decisions of a run's first step in wasm (the page's way: open_run, run_advance). */
function wasmFirstStep(e, c, team, iterations, seed) {
  const r = e.open_run(c.text, c.file, c.id, { team, iterations, seed: String(seed), max_steps: 1 }, undefined, undefined);
  if (!r.ok) throw new Error(`${c.label}: ${JSON.stringify(r.error)}`);
  const a = e.run_advance(r.handle, false, undefined);
  // The record is read from the open run (the reply carries the run's data, not its record).
  const record = a.ok ? e.run_record_json(r.handle) : "";
  e.close_run(r.handle);
  if (!a.ok) throw new Error(`${c.label}: ${JSON.stringify(a.error)}`);
  return JSON.parse(record).decisions;
}

/** A native command's JSON output (`epike run` exits 1 when the run does not succeed, e.g. at --max-steps). */
function nativeJson(bin, args) {
  const r = spawnSync(bin, args, { cwd: ROOT, encoding: "utf8", maxBuffer: 1 << 28 });
  try {
    return JSON.parse(r.stdout);
  } catch {
    throw new Error(`${bin} ${args.join(" ")}: exit ${r.status}, no JSON\n${r.stderr}`);
  }
}

const COUNTERS = ["iterations", "tree_nodes", "queries", "cache_hits", "sat_calls", "states", "updates"];

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const { e, target } = await loadBindings(o.pkg);
  if (typeof e.decide !== "function") usage(`${o.pkg}: these bindings have no decide(); rebuild them`);
  const cases = o.cases.map(resolveCase);
  const out = { node: process.version, bindings: target, version: e.version(), iterations: o.iterations, seeds: o.seeds, warmup: o.warmup, warmup_ms: o.warmupMs, rounds: o.rounds, loadavg: os.loadavg(), rows: [] };

  // V8 runs a function first as Liftoff (baseline) code and compiles it with
  // TurboFan in the background once it is hot; until that is done for the
  // hot functions of a decision, decisions are many times slower (and on a
  // busy machine that takes hundreds of decisions of a small case). So before
  // any case is timed, every case is decided in turn (seeds 0, 1, …) until
  // --warmup-ms of wall time have passed.
  const warmStart = performance.now();
  out.warmup_decisions = 0;
  for (let w = 0; performance.now() - warmStart < o.warmupMs; w++) {
    for (const c of cases) decide(e, c, o.iterations, w % Math.max(o.seeds, 1));
    out.warmup_decisions += cases.length;
  }
  o.warmupDone = out.warmup_decisions;

  for (const c of cases) {
    for (let w = 0; w < o.warmup; w++) decide(e, c, o.iterations, w);
    const runs = [];
    for (let seed = 0; seed < o.seeds; seed++) runs.push({ seed, ...decide(e, c, o.iterations, seed, o.rounds) });
    const totals = Object.fromEntries(COUNTERS.map((k) => [k, runs.reduce((s, r) => s + r[k], 0)]));
    const choices = {};
    for (const r of runs) choices[r.action ?? "wait"] = (choices[r.action ?? "wait"] ?? 0) + 1;
    const ms = runs.map((r) => r.ms);
    const row = {
      case: c.label,
      median_ms: median(ms),
      min_ms: Math.min(...ms),
      max_ms: Math.max(...ms),
      median_call_ms: median(runs.map((r) => r.call_ms)),
      median_call_cpu_ms: median(runs.map((r) => r.call_cpu_ms)),
      choices,
      totals,
      decisions: runs.map((r) => ({ seed: r.seed, ms: r.ms, call_ms: r.call_ms, call_cpu_ms: r.call_cpu_ms, fingerprint: JSON.parse(fingerprint(r)) })),
    };
    if (o.native) {
      const bench = nativeJson(o.native, ["bench", "--only", "decisions", "--cases", c.arg, "--iterations", String(o.iterations), "--seeds", String(o.seeds), "--json"]);
      const n = bench.decisions.rows[0];
      const nativeChoices = Object.fromEntries(n.choices);
      const same = COUNTERS.filter((k) => n.totals[k] !== totals[k]);
      row.native = {
        median_ms: n.median_ms,
        median_cpu_ms: n.median_cpu_ms,
        min_ms: n.min_ms,
        max_ms: n.max_ms,
        ratio: row.median_ms / n.median_ms,
        same_choices: JSON.stringify(Object.entries(nativeChoices).sort()) === JSON.stringify(Object.entries(choices).sort()),
        differing_counters: same.map((k) => ({ counter: k, wasm: totals[k], native: n.totals[k] })),
      };
      // The run path (the page's), seed by seed, against `epike run`.
      const info = e.case_info(c.text, c.file, c.id);
      if (!info.ok) throw new Error(`${c.label}: ${JSON.stringify(info.error)}`);
      const team = info.agents.map(() => "epike");
      const runDiffs = [];
      for (let seed = 0; seed < o.seeds; seed++) {
        const w = wasmFirstStep(e, c, team, o.iterations, seed);
        const nat = nativeJson(o.native, ["run", c.arg, "--max-steps", "1", "--iterations", String(o.iterations), "--seed", String(seed), "--json"]);
        if (!Array.isArray(w) || !w.length || !Array.isArray(nat.decisions)) throw new Error(`${c.label} seed ${seed}: no decisions to compare`);
        if (JSON.stringify(w) !== JSON.stringify(nat.decisions)) runDiffs.push(seed);
      }
      row.native.run_decisions_equal = runDiffs.length === 0;
      row.native.run_seeds_differing = runDiffs;
    }
    out.rows.push(row);
    if (!o.json) printRow(row, o);
  }
  if (o.json) console.log(JSON.stringify(out, null, 2));
}

let header = false;
function printRow(r, o) {
  if (!header) {
    header = true;
    const rounds = o.rounds > 1 ? `, fastest of ${o.rounds} rounds per seed` : "";
    console.log(`ego's first decision, ${o.iterations} iterations, seeds 0–${o.seeds - 1}${rounds}, after ${o.warmupMs} ms of warm-up decisions of every case (${o.warmupDone}) and ${o.warmup} more per case (Node ${process.version}; load average ${os.loadavg()[0].toFixed(2)})`);
    console.log(
      `  ${"case".padEnd(34)} ${"wasm ms".padStart(9)} ${"min".padStart(8)} ${"max".padStart(8)} ${"call".padStart(8)}` +
        (o.native ? ` ${"native".padStart(8)} ${"cpu".padStart(8)} ${"ratio".padStart(6)}  same decisions` : "  choices"),
    );
  }
  const f = (x) => x.toFixed(2).padStart(8);
  let line = `  ${r.case.padEnd(34)} ${r.median_ms.toFixed(2).padStart(9)} ${f(r.min_ms)} ${f(r.max_ms)} ${f(r.median_call_ms)}`;
  if (r.native) {
    const n = r.native;
    const same = n.same_choices && n.differing_counters.length === 0 && n.run_decisions_equal;
    line += ` ${f(n.median_ms)} ${f(n.median_cpu_ms)} ${n.ratio.toFixed(2).padStart(5)}×  ${same ? "yes" : "NO: " + JSON.stringify({ choices: n.same_choices, counters: n.differing_counters, run_seeds: n.run_seeds_differing })}`;
  } else {
    line += "  " + Object.entries(r.choices).map(([a, k]) => `${a} ×${k}`).join(", ");
  }
  console.log(line);
}

main().catch((err) => {
  console.error(err.stack || String(err));
  process.exit(1);
});
