// domains/models/index.json — the page's list of example files — stays in
// sync with the folder: every other .json file there is listed exactly once,
// models as models and action files as actions. When the page bundle is
// built (web/pkg), every listed model also loads in the wasm core (in Node)
// and meets the expectations its file states. No browser needed.

import { test } from "node:test";
import assert from "node:assert/strict";
import { existsSync } from "node:fs";
import { readFile, readdir } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, WEB } from "./harness.mjs";

const DIR = join(ROOT, "domains", "models");

async function readJson(path) {
  return JSON.parse(await readFile(path, "utf8"));
}

test("domains/models/index.json lists every example file of the folder once", async () => {
  const index = await readJson(join(DIR, "index.json"));
  assert.ok(Array.isArray(index.models) && index.models.length > 0, "a non-empty models list");
  assert.ok(Array.isArray(index.actions), "an actions list");
  const listed = [...index.models, ...index.actions].map((e) => e.file);
  const files = (await readdir(DIR)).filter((f) => f.endsWith(".json") && f !== "index.json").sort();
  assert.deepEqual([...listed].sort(), files, "the index and the folder list the same files");
  assert.equal(new Set(listed).size, listed.length, "no file is listed twice");
  for (const e of [...index.models, ...index.actions]) {
    assert.ok(typeof e.title === "string" && e.title.trim().length > 0, `${e.file} has a title`);
    assert.ok(!e.file.includes("/") && !e.file.includes(".."), `${e.file} is a file of this folder`);
  }
  for (const e of index.models) {
    const doc = await readJson(join(DIR, e.file));
    assert.ok(doc && !Array.isArray(doc) && Array.isArray(doc.worlds), `${e.file} is a model file (it has worlds)`);
  }
  for (const e of index.actions) {
    const doc = await readJson(join(DIR, e.file));
    assert.ok(Array.isArray(doc) || !("worlds" in doc), `${e.file} is an action file, not a model`);
  }
});

const pkg = join(WEB, "pkg", "epike.js");
test(
  "every listed model loads in the wasm core and meets its file's expectations",
  { skip: existsSync(pkg) ? false : "web/pkg not built: run ./build.sh web" },
  async () => {
    const epike = await import(pkg);
    epike.initSync({ module: await readFile(join(WEB, "pkg", "epike_bg.wasm")) });
    const index = await readJson(join(DIR, "index.json"));
    for (const e of index.models) {
      const r = epike.load_model(await readFile(join(DIR, e.file), "utf8"), e.file);
      assert.equal(r.ok, true, `${e.file}: ${JSON.stringify(r.error)}`);
      for (const f of r.formulas) {
        if (typeof f.expect === "boolean") assert.equal(f.holds, f.expect, `${e.file}: ${f.text}`);
      }
      assert.equal(epike.drop_model(r.handle), true);
    }
  },
);
