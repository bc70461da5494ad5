// Runs are deterministic across builds: the wasm bundle the page uses
// (web/pkg, called here directly in Node, no browser) gives exactly the same
// run record JSON as the native build, for the same case, team and seed:
//  - against the records a native test writes (tests/wasm_api.rs,
//    `native::reference_run_records` → target/determinism/records.json);
//  - against the command line, `epike run CASE --team … --seed S --json`,
//    when its binary has been built (target/{debug,release}/epike).
// The page's way of running (one step at a time) is compared too.

import { test } from "node:test";
import assert from "node:assert/strict";
import { existsSync } from "node:fs";
import { readFile } from "node:fs/promises";
import { execFileSync, spawnSync } from "node:child_process";
import { join } from "node:path";
import { ROOT, WEB } from "./harness.mjs";

const TARGET = process.env.CARGO_TARGET_DIR || join(ROOT, "target");
const RECORDS = join(TARGET, "determinism", "records.json");
const PKG = join(WEB, "pkg", "epike.js");

let epike = null;
async function wasm() {
  if (!epike) {
    epike = await import(PKG);
    epike.initSync({ module: await readFile(join(WEB, "pkg", "epike_bg.wasm")) });
  }
  return epike;
}

/** The record JSON of a wasm run: to the end in one call, or one step at a time. */
function wasmRun(e, text, file, id, team, iterations, seed, stepwise = false) {
  const r = e.open_run(text, file, id, { team, iterations, seed: String(seed) }, undefined, undefined);
  assert.equal(r.ok, true, `${id}: ${JSON.stringify(r.error)}`);
  let last = r;
  do {
    last = e.run_advance(r.handle, !stepwise, undefined);
    assert.equal(last.ok, true, `${id}: ${JSON.stringify(last.error)}`);
  } while (!last.done);
  e.close_run(r.handle);
  return last.record_json;
}

const noPkg = existsSync(PKG) ? false : "web/pkg not built: run ./build.sh web";

test(
  "the wasm build gives the native build's run records, byte for byte",
  { skip: noPkg || (existsSync(RECORDS) ? false : `${RECORDS} missing: run cargo test --test wasm_api`) },
  async () => {
    const e = await wasm();
    const records = JSON.parse(await readFile(RECORDS, "utf8"));
    assert.ok(records.length >= 4, "reference records");
    const texts = new Map();
    let stepwise = 0;
    for (const [i, r] of records.entries()) {
      if (!texts.has(r.file)) texts.set(r.file, await readFile(join(ROOT, "domains", r.file), "utf8"));
      const got = wasmRun(e, texts.get(r.file), r.file, r.case, r.team, r.iterations, r.seed);
      assert.equal(got, r.record_json, `${r.case} ${r.team.join(",")} seed ${r.seed}: the wasm record differs`);
      // Every fifth one also one step at a time, as the page's Step button does.
      if (i % 5 === 0) {
        assert.equal(wasmRun(e, texts.get(r.file), r.file, r.case, r.team, r.iterations, r.seed, true), r.record_json);
        stepwise++;
      }
    }
    assert.ok(stepwise >= 1);
  },
);

/** The epike binary, if built and it has `run --json`. */
function cli() {
  for (const p of [join(TARGET, "release", "epike"), join(TARGET, "debug", "epike")]) {
    if (!existsSync(p)) continue;
    try {
      const help = execFileSync(p, ["run", "--help"], { encoding: "utf8", cwd: ROOT });
      if (help.includes("--json")) return p;
    } catch {
      /* an old binary without `run` */
    }
  }
  return null;
}

const bin = cli();

test(
  "the wasm build gives what `epike run CASE --json` prints",
  { skip: noPkg || (bin ? false : "no epike binary with `run --json` in target/ (cargo build)") },
  async () => {
    const e = await wasm();
    const runs = [
      ["breakfast/case1", "breakfast/case1.json", ["epike", "epike"], 0],
      ["breakfast/case1", "breakfast/case1.json", ["pike", "pike"], 0],
      ["breakfast/case1_container_first", "breakfast/case1_container_first.json", ["epike", "epike"], 7],
      ["breakfast/case2", "breakfast/case2.json", ["epike", "pike"], 3],
    ];
    for (const [id, file, team, seed] of runs) {
      const args = ["run", id, "--team", team.join(","), "--seed", String(seed), "--iterations", "500", "--json"];
      const p = spawnSync(bin, args, { encoding: "utf8", cwd: ROOT });
      // Exit code 1 is a run that failed or hung: still a record.
      assert.ok(p.status === 0 || p.status === 1, `epike ${args.join(" ")}: exit ${p.status}: ${p.stderr}`);
      const out = p.stdout;
      const text = await readFile(join(ROOT, "domains", file), "utf8");
      assert.equal(wasmRun(e, text, file, id, team, 500, seed) + "\n", out, `${id} ${team} seed ${seed}`);
    }
  },
);
