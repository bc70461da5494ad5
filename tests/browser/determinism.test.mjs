// Runs are deterministic across builds: the wasm bundle the page uses
// (web/pkg, called here directly in Node, no browser) gives exactly the same
// run record JSON as the command line, `epike run CASE --team … --seed S
// --iterations N --json`, for every case of domains/index.json, both teams
// and two seeds, and a few other settings; the page's way of running (one
// step at a time, keeping only what each reply changed) is compared too.
//
// The test makes its own inputs: it runs the native binary (target/release
// or target/debug; built with `cargo build --bin epike` when neither is
// there). A missing web/pkg or a binary that cannot be built is a failure,
// never a skip.

import { test } from "node:test";
import assert from "node:assert/strict";
import { existsSync } from "node:fs";
import { readFile } from "node:fs/promises";
import { execFileSync, spawnSync } from "node:child_process";
import { join } from "node:path";
import { ROOT, WEB } from "./harness.mjs";
import { follow } from "../../web/lib/run-record.js";

const TARGET = process.env.CARGO_TARGET_DIR || join(ROOT, "target");
const PKG = join(WEB, "pkg", "epike.js");
/** Iterations per decision of the registry runs. */
const ITERATIONS = 300;
/** Seeds of the registry runs. */
const SEEDS = [0, 1];

let epike = null;
async function wasm() {
  assert.ok(existsSync(PKG), "web/pkg is not built: run ./build.sh web");
  if (!epike) {
    epike = await import(PKG);
    epike.initSync({ module: await readFile(join(WEB, "pkg", "epike_bg.wasm")) });
  }
  return epike;
}

/** The native binary: a built one with `run --json`, else built now. */
function cli() {
  const usable = (p) => {
    if (!existsSync(p)) return false;
    try {
      return execFileSync(p, ["run", "--help"], { encoding: "utf8", cwd: ROOT }).includes("--json");
    } catch {
      return false;
    }
  };
  for (const p of [join(TARGET, "release", "epike"), join(TARGET, "debug", "epike")]) if (usable(p)) return p;
  const built = spawnSync("cargo", ["build", "--bin", "epike"], { cwd: ROOT, encoding: "utf8", stdio: ["ignore", "ignore", "pipe"] });
  assert.equal(built.status, 0, `cargo build --bin epike failed: ${built.stderr}`);
  const p = join(TARGET, "debug", "epike");
  assert.ok(usable(p), `${p} has no run --json`);
  return p;
}

/** What `epike run … --json` prints. */
function cliRecord(bin, id, team, seed, iterations) {
  const args = ["run", id, "--team", team.join(","), "--seed", String(seed), "--iterations", String(iterations), "--json"];
  const p = spawnSync(bin, args, { encoding: "utf8", cwd: ROOT, maxBuffer: 64 << 20 });
  // Exit code 1 is a run that failed or hung: still a record.
  assert.ok(p.status === 0 || p.status === 1, `epike ${args.join(" ")}: exit ${p.status}: ${p.stderr}`);
  return p.stdout;
}

/**
 * A wasm run to the end in one call, or one step at a time as the page's
 * Step button does: its record JSON (the core's whole record), and the
 * page's copy rebuilt from each reply's change.
 */
function wasmRun(e, text, file, id, team, iterations, seed, stepwise = false) {
  const r = e.open_run(text, file, id, { team, iterations, seed: String(seed) }, undefined, undefined);
  assert.equal(r.ok, true, `${id}: ${JSON.stringify(r.error)}`);
  let page = follow(null, r);
  while (!page.done) {
    const next = e.run_advance(r.handle, !stepwise, undefined);
    assert.equal(next.ok, true, `${id}: ${JSON.stringify(next.error)}`);
    page = follow(page, next);
  }
  const json = e.run_record_json(r.handle);
  e.close_run(r.handle);
  const whole = JSON.parse(json);
  for (const key of ["steps", "decisions", "transcript", "outcome"]) assert.deepEqual(page.record[key], whole[key], `${id}: the page's ${key}`);
  return json;
}

test("the wasm build gives `epike run --json`'s records, byte for byte, for every registry case", async () => {
  const e = await wasm();
  const bin = cli();
  const index = JSON.parse(await readFile(join(ROOT, "domains", "index.json"), "utf8"));
  assert.ok(index.cases.length >= 4, "the registry's cases");
  let runs = 0;
  for (const [i, c] of index.cases.entries()) {
    const text = await readFile(join(ROOT, "domains", c.file), "utf8");
    const info = e.case_info(text, c.file, c.id);
    assert.equal(info.ok, true, `${c.id}: ${JSON.stringify(info.error)}`);
    for (const kind of ["epike", "pike"]) {
      const team = info.agents.map(() => kind);
      for (const seed of SEEDS) {
        const expected = cliRecord(bin, c.id, team, seed, ITERATIONS);
        const got = wasmRun(e, text, c.file, c.id, team, ITERATIONS, seed);
        assert.equal(got + "\n", expected, `${c.id} ${team.join(",")} seed ${seed}: the wasm record differs`);
        // Every fifth case also one step at a time.
        if (i % 5 === 0 && seed === 0) assert.equal(wasmRun(e, text, c.file, c.id, team, ITERATIONS, seed, true) + "\n", expected);
        runs++;
      }
    }
  }
  assert.equal(runs, 4 * index.cases.length);
});

test("the wasm build gives `epike run --json`'s records for mixed teams and other budgets", async () => {
  const e = await wasm();
  const bin = cli();
  const runs = [
    ["breakfast/case1", "breakfast/case1.json", ["epike", "epike"], 0],
    ["breakfast/case1", "breakfast/case1.json", ["pike", "pike"], 0],
    ["breakfast/case1_container_first", "breakfast/case1_container_first.json", ["epike", "epike"], 7],
    ["breakfast/case2", "breakfast/case2.json", ["epike", "pike"], 3],
  ];
  for (const [id, file, team, seed] of runs) {
    const text = await readFile(join(ROOT, "domains", file), "utf8");
    assert.equal(wasmRun(e, text, file, id, team, 500, seed) + "\n", cliRecord(bin, id, team, seed, 500), `${id} ${team} seed ${seed}`);
  }
});
