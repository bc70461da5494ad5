// Hostile inputs in the page: the files and texts an adversarial user would
// paste into the case editor or load from disk, generated here (no large
// committed files). Each must come back with a message that says what is
// wrong and where, while the page stays responsive — the core runs in a
// worker, so the page answers while it works, and the loaders check their
// limits before any work that grows faster than the input.
// Screenshots: target/screenshots/h*.png.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const t = testPage();
const { skip, problems } = t;
let page;
let case1;

before(async () => {
  if (skip) return;
  page = await t.ready;
  case1 = await readFile(join(ROOT, "domains/breakfast/case1.json"), "utf8");
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await page.click(".tab[data-tab='editor']");
});

/** Case 1 as an object, to be made hostile. */
const base = () => JSON.parse(case1);

/**
 * Put `text` in the editor (pasted, or loaded as the file `file`), validate,
 * and wait for the verdict; the page must answer a script while the core
 * works. Returns the result panel's text.
 */
async function verdict(text, file = null) {
  // Forget the last verdict, so that the same message twice is seen twice.
  await page.$eval("#editor-result", (e) => {
    e.textContent = "";
    delete e.dataset.state;
  });
  if (file) {
    await page.setInputFiles("#editor-file", { name: file, mimeType: "application/json", buffer: Buffer.from(text) });
  } else {
    // fill() on 3 MB types nothing by hand: set the value as a paste would.
    await page.$eval("#editor", (e, t) => (e.value = t), text);
    await page.click("#editor-validate");
  }
  // Responsive: the main thread runs a script while the worker checks.
  assert.equal(await page.evaluate(() => 6 * 7), 42);
  await page.waitForFunction(() => document.querySelector("#editor-result").dataset.state === "error", null, { timeout: 60000 });
  return page.$eval("#editor-result", (e) => e.textContent);
}

/** A message is shown whole, bounded, without placeholders. */
function readable(text) {
  assert.ok(text.length < 2000, `a message of ${text.length} characters`);
  assert.doesNotMatch(text, /\bnull\b|\bundefined\b|: \?$/m, text);
}

test("one variable with 250 000 values, pasted and as a file: the limit, at once", { skip }, async () => {
  const c = base();
  for (let i = 0; i < 250000; i++) c.variables.container.values[`v${i}`] = "x";
  const text = JSON.stringify(c);
  assert.ok(text.length > 3_000_000 && text.length < 4 << 20, `${text.length} bytes`);
  let shown = await verdict(text);
  assert.match(shown, /variables\.container\.values/);
  assert.match(shown, /limit exceeded: 250002 values \(at most 64\)/);
  readable(shown);
  shown = await verdict(text, "values.json");
  assert.match(shown, /limit exceeded: 250002 values/);
  await screenshot(page, "h1-many-values");
});

test("JSON that does not parse: a trailing comma, and arrays nested 100 000 deep", { skip }, async () => {
  const trailing = case1.replace(/"ego": "R",/, '"ego": "R",,');
  let shown = await verdict(trailing);
  assert.match(shown, /line \d+ column \d+/);
  assert.doesNotMatch(shown, /unknown field/);
  readable(shown);
  const deep = "[".repeat(100000) + "]".repeat(100000);
  shown = await verdict(deep, "deep.json");
  assert.match(shown, /nested deeper than 64 levels/);
  readable(shown);
  await screenshot(page, "h2-syntax");
});

test("a 20 000-character formula is echoed around its error, not whole", { skip }, async () => {
  const c = base();
  c.checks = [{ formula: "in(C1) & ".repeat(2000) + "in(C9)", expect: true }];
  const shown = await verdict(JSON.stringify(c));
  assert.match(shown, /checks\[0\]\.formula/);
  assert.match(shown, /C9/);
  assert.match(shown, /constraint/);
  readable(shown);
});

test("an agent named like a constraint says what it clashes with", { skip }, async () => {
  const c = base();
  c.agents = { C1: "Robot", H: "Human" };
  c.ego = "C1";
  const shown = await verdict(JSON.stringify(c));
  assert.match(shown, /agent 'C1' clashes with constraint 'C1'/);
  readable(shown);
  assert.deepEqual(problems.splice(0), []);
});

test("a legal case with 1024 worlds: listed, not drawn, and a step with a time limit comes back", { skip }, async () => {
  const c = base();
  const texts = ["(mug & coffee) | (glass & juice)", "mug | juice", "glass | coffee", "mug -> coffee", "glass -> juice", "coffee -> mug", "juice -> glass", "mug | coffee", "glass | juice", "!(mug & juice)"];
  c.constraints = {};
  c.beliefs = [];
  texts.forEach((t, i) => {
    c.constraints[`P${i}`] = { constraint: t, label: `p${i}` };
    c.beliefs.push({ private: { constraint: `P${i}`, holds: i % 2 === 0, knowers: ["R"], others_believe: "absent" } });
  });
  c.checks = [];
  await page.$eval("#editor", (e, t) => (e.value = t), JSON.stringify(c));
  await page.click("#editor-load");
  await page.waitForSelector("#picture .no-picture", { timeout: 60000 });
  assert.match(await page.textContent("#picture"), /1024 worlds: too many to draw \(pictures have at most 64\)/);
  assert.equal(await page.$$eval("#worlds .world", (ws) => ws.length), 1024);
  assert.equal(await page.evaluate(() => 6 * 7), 42);
  await page.fill("#time-limit", "200");
  await page.click("#step");
  await page.waitForFunction(() => document.querySelectorAll("#transcript .line").length > 1, null, { timeout: 60000 });
  await page.waitForSelector("#picture .no-picture", { timeout: 60000 });
  await screenshot(page, "h3-many-worlds");
  assert.deepEqual(problems.splice(0), []);
});
