// The npm package (npm/; docs/embedding.md, "Use the package"), as
// `./build.sh package` assembles it: its files and package.json, what
// `npm pack` would ship, the README's Node example run as written, and real
// replies of the core checked against the field lists of npm/types.d.ts.
// Needs a built package: `./build.sh test` (step "npm package") assembles
// one from web/ and passes it as EPIKE_PACKAGE. Not named *.test.mjs, so
// that `node --test tests/web/` (the page's unit tests, no build) leaves it.

import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readFileSync, rmSync, mkdirSync, symlinkSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "../..");
const PKG = process.env.EPIKE_PACKAGE;
assert.ok(PKG && existsSync(join(PKG, "package.json")), `EPIKE_PACKAGE must name a package built by ./build.sh package (got ${PKG ?? "nothing"}); ./build.sh test sets it`);

const manifest = JSON.parse(readFileSync(join(PKG, "package.json"), "utf8"));
const cargoVersion = /^version\s*=\s*"([^"]+)"/m.exec(readFileSync(join(ROOT, "Cargo.toml"), "utf8"))[1];

const epike = await import(pathToFileURL(join(PKG, "pkg/epike.js")).href);
epike.initSync({ module: readFileSync(join(PKG, "pkg/epike_bg.wasm")) });

/** The fenced block of `lang` that follows `heading` in the package README. */
function readmeBlock(heading, lang) {
  const text = readFileSync(join(PKG, "README.md"), "utf8");
  const at = text.indexOf(`\n${heading}\n`);
  assert.ok(at >= 0, `README.md has no "${heading}"`);
  const m = new RegExp("```" + lang + "\\n([\\s\\S]*?)\\n```").exec(text.slice(at));
  assert.ok(m, `README.md has no ${lang} block under "${heading}"`);
  return m[1];
}

/** {Interface: {required: [...], optional: [...]}} from npm/types.d.ts. */
function interfaces() {
  const text = readFileSync(join(PKG, "types.d.ts"), "utf8");
  const out = {};
  for (const m of text.matchAll(/^export interface (\w+) \{\n([\s\S]*?)^\}/gm)) {
    const fields = { required: [], optional: [] };
    for (const f of m[2].matchAll(/^ {2}(\w+)(\??):/gm)) (f[2] ? fields.optional : fields.required).push(f[1]);
    out[m[1]] = fields;
  }
  return out;
}

const TYPES = interfaces();

/** Check that `value` has every required field of `name` and no field it does not declare. */
function conforms(value, name, where, extra = []) {
  const t = TYPES[name];
  assert.ok(t, `types.d.ts has no interface ${name}`);
  assert.equal(typeof value, "object", `${where}: not an object`);
  for (const f of t.required) assert.ok(f in value, `${where}: no field ${f} (required by ${name})`);
  const known = new Set([...t.required, ...t.optional, ...extra]);
  for (const k of Object.keys(value)) assert.ok(known.has(k), `${where}: field ${k} is not in ${name} (npm/types.d.ts)`);
}

const ok = (reply, where) => {
  assert.equal(reply.ok, true, `${where}: ${JSON.stringify(reply.error)}`);
  return reply;
};

test("package.json: the crate's version and licence; every listed file and export exists", () => {
  assert.equal(manifest.name, "epike");
  assert.equal(manifest.version, cargoVersion);
  const repository = /^repository\s*=\s*"([^"]+)"/m.exec(readFileSync(join(ROOT, "Cargo.toml"), "utf8"))?.[1];
  assert.deepEqual(manifest.repository, repository ? { type: "git", url: repository } : undefined, "package.json's repository is Cargo.toml's");
  assert.equal(manifest.license, "MIT OR Apache-2.0");
  for (const f of manifest.files) assert.ok(existsSync(join(PKG, f)), `files lists ${f}, which is missing`);
  for (const [key, target] of Object.entries(manifest.exports)) {
    const targets = typeof target === "string" ? [target] : Object.values(target);
    for (const t of targets) if (!t.includes("*")) assert.ok(existsSync(join(PKG, t)), `exports["${key}"] -> ${t}, which is missing`);
  }
  for (const f of ["README.md", "LICENSE-MIT", "LICENSE-APACHE"]) assert.ok(existsSync(join(PKG, f)), `no ${f}`);
  assert.match(readFileSync(join(PKG, "LICENSE-APACHE"), "utf8"), /Apache License\s+Version 2\.0/);
  assert.match(readFileSync(join(PKG, "LICENSE-MIT"), "utf8"), /Permission is hereby granted, free of charge/);
});

test("the package's API has no start(): the module's start-up runs inside init", () => {
  assert.equal("start" in epike, false, "pkg/epike.js exports start");
  const dts = readFileSync(join(PKG, "pkg/epike.d.ts"), "utf8");
  assert.doesNotMatch(dts, /^export function start\b/m, "pkg/epike.d.ts declares start()");
  // The start-up still runs: init calls it (wasm-bindgen's __wbindgen_start).
  assert.match(readFileSync(join(PKG, "pkg/epike.js"), "utf8"), /wasm\.__wbindgen_start\(\)/);
  assert.match(readFileSync(join(PKG, "README.md"), "utf8"), /\n## Source\n[\s\S]*built from the Epistemic Pike repository/);
});

test("npm pack ships the bindings, the types, the worker wrapper, every case file and the licences", () => {
  const out = execFileSync("npm", ["pack", "--dry-run", "--json", "--ignore-scripts"], { cwd: PKG, encoding: "utf8" });
  const shipped = new Set(JSON.parse(out)[0].files.map((f) => f.path));
  const index = ok(epike.case_index(readFileSync(join(PKG, "domains/index.json"), "utf8"), "index.json"), "case_index");
  const want = ["package.json", "README.md", "LICENSE-MIT", "LICENSE-APACHE", "types.d.ts", "pkg/epike.js", "pkg/epike_bg.wasm", "pkg/epike.d.ts", "worker.js", "worker-client.js", "protocol.js", "domains/index.json", "domains/models/index.json"];
  for (const c of index.cases) want.push(`domains/${c.file}`);
  for (const f of want) assert.ok(shipped.has(f), `npm pack leaves out ${f}`);
  for (const f of shipped) assert.ok(!f.startsWith(".") && !f.includes("node_modules"), `npm pack ships ${f}`);
});

test("the README's Node example runs as written against the package", () => {
  const dir = mkdtempSync(join(tmpdir(), "epike-node-example-"));
  try {
    mkdirSync(join(dir, "node_modules"));
    symlinkSync(PKG, join(dir, "node_modules", "epike"));
    writeFileSync(join(dir, "example.mjs"), readmeBlock("## In Node", "js"));
    const out = execFileSync(process.execPath, ["example.mjs"], { cwd: dir, encoding: "utf8" });
    const lines = out.trim().split("\n");
    // EPike on Breakfast Case 1 succeeds (the paper's motivating example).
    assert.equal(lines.at(-1), `epike ${cargoVersion}: success`);
    assert.ok(lines.length >= 2 && lines.slice(0, -1).every((l) => /^(Robot|Human): /.test(l)), `steps: ${out}`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test("real replies have exactly the fields of npm/types.d.ts", () => {
  const indexText = readFileSync(join(PKG, "domains/index.json"), "utf8");
  const index = ok(epike.case_index(indexText, "index.json"), "case_index");
  conforms(index, "CaseIndex", "case_index", ["ok"]);
  index.families.forEach((f, i) => conforms(f, "Family", `families[${i}]`));
  index.cases.forEach((c, i) => conforms(c, "CaseEntry", `cases[${i}]`));
  for (const c of index.cases) {
    const info = ok(epike.case_info(readFileSync(join(PKG, "domains", c.file), "utf8"), c.file, c.id), c.id);
    conforms(info, "CaseSummary", `case_info(${c.id})`, ["ok"]);
    info.agents.forEach((a, i) => conforms(a, "AgentInfo", `${c.id} agents[${i}]`));
    info.constraints.forEach((k, i) => conforms(k, "ConstraintInfo", `${c.id} constraints[${i}]`));
    info.checks.forEach((k, i) => conforms(k, "CaseCheck", `${c.id} checks[${i}]`));
  }
  const text = readFileSync(join(PKG, "domains/breakfast/case1.json"), "utf8");
  const replies = [];
  for (const team of [["epike", "epike"], ["pike", "pike"]]) {
    const run = ok(epike.open_run(text, "case1.json", "breakfast/case1", { team, iterations: 200, seed: 3 }, [], null), `open_run ${team}`);
    replies.push(run, ok(epike.run_advance(run.handle, false, null), "run_advance"), ok(epike.run_advance(run.handle, true, null), "run_advance to end"));
    replies.push(ok(epike.run_data_of(run.handle), "run_data_of"));
    epike.close_run(run.handle);
  }
  // The human played by a person, who moves first in this case.
  const mine = ok(epike.open_run(text, "case1.json", "breakfast/case1", { team: ["epike", "me"], iterations: 200, seed: 3 }, [], null), "open_run with me");
  const turn = ok(epike.run_advance(mine.handle, true, null), "run_advance to a person's turn");
  assert.equal(turn.status, "human_turn");
  const [person] = turn.people;
  replies.push(mine, turn, ok(epike.run_act(mine.handle, person.agent, person.options[0].action), "run_act"));
  epike.close_run(mine.handle);
  let steps = 0;
  let people = 0;
  for (const [i, r] of replies.entries()) {
    conforms(r, "RunData", `run reply ${i}`, ["ok"]);
    conforms(r.case, "CaseSummary", `run reply ${i}.case`);
    conforms(r.change, "RunChange", `run reply ${i}.change`);
    for (const s of r.change.steps) {
      conforms(s, "Step", `run reply ${i} step ${s.step}`);
      s.changes.forEach((c) => conforms(c, "BeliefChange", `step ${s.step} change`));
      steps++;
    }
    for (const p of r.people) {
      conforms(p, "Person", `run reply ${i} person`);
      p.options.forEach((o) => conforms(o, "PersonOption", `person ${p.agent} option`));
      people++;
    }
  }
  assert.ok(steps > 0 && people > 0, `the replies held ${steps} steps and ${people} people: nothing was checked`);
  const bad = epike.open_run("{", "x.json", "x", { team: ["epike"] }, [], null);
  assert.equal(bad.ok, false);
  conforms(bad, "Failure", "a failed open_run");
  conforms(bad.error, "CoreError", "a failed open_run's error");
});

test("types.d.ts compiles under tsc --strict and types the replies: narrowing on ok, team kinds, fields", () => {
  const tsc = join(ROOT, "web", "node_modules", "typescript", "bin", "tsc");
  assert.ok(existsSync(tsc), `no ${tsc}: run ./build.sh setup (npm ci in web/)`);
  const dir = mkdtempSync(join(tmpdir(), "epike-types-"));
  try {
    mkdirSync(join(dir, "node_modules"));
    symlinkSync(PKG, join(dir, "node_modules", "epike"));
    writeFileSync(
      join(dir, "tsconfig.json"),
      JSON.stringify({ compilerOptions: { strict: true, noEmit: true, module: "nodenext", moduleResolution: "nodenext", target: "es2022", lib: ["es2022", "dom"], types: [] }, files: ["check.ts"] }),
    );
    writeFileSync(
      join(dir, "check.ts"),
      `import init, { initSync, version, case_info, case_index, open_run, run_advance, type RunData, type CaseSummary } from "epike";
void init;
void initSync;
const v: string = version();
const run = open_run("{}", "case.json", "x/y", { team: ["epike", "me"], iterations: 10, seed: "18446744073709551615" }, [], null);
if (run.ok) {
  const data: RunData = run;
  const words: string = data.change.steps[0].words;
  const next = run_advance(data.handle, true, null);
  if (next.ok && next.status === "human_turn") console.log(next.people[0].options[0].action, words);
} else {
  const where: string = run.error.location;
  console.log(where, v);
}
const info = case_info("{}");
if (info.ok) {
  const s: CaseSummary = info;
  console.log(s.agents.map((a) => a.label), s.checks.every((c) => c.actual === c.expect));
}
const index = case_index("{}");
if (index.ok) console.log(index.cases.map((c) => c.file));
// @ts-expect-error a reply must be narrowed on ok before its data is read
console.log(open_run("{}", null, null, { team: ["epike"] }, [], null).handle);
// @ts-expect-error the team's kinds are checked
open_run("{}", null, null, { team: ["robot"] }, [], null);
// @ts-expect-error RunData has no such field
console.log((run.ok && run.no_such_field) || 0);
`,
    );
    const out = (() => {
      try {
        execFileSync(process.execPath, [tsc, "-p", dir], { encoding: "utf8" });
        return "";
      } catch (e) {
        return `${e.stdout}${e.stderr}`;
      }
    })();
    assert.equal(out, "", `tsc reported:\n${out}`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
