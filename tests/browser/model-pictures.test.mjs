// A model file's picture (domains/models/, opened from the chooser or by a
// link) folds the constraints every world shares into one "In every world"
// box, as a run's pictures do (src/view/dot.rs): a world's box does not
// repeat them; the toggle lists them in every box again.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const t = testPage();
const { skip, problems } = t;
let page;
before(async () => {
  page = await t.ready;
});

const { idle } = t;

/** The picture's boxes: {id (the Graphviz node's title), text}. */
const boxes = () =>
  page.$$eval("#picture svg g.node", (gs) => gs.map((g) => ({ id: g.querySelector("title")?.textContent.trim() ?? "", text: g.textContent })));

test("a model file's picture lists the shared constraints once, in an 'In every world' box", { skip, timeout: 120000 }, async () => {
  await page.goto(t.server.url + "?model=breakfast_case2.json");
  await page.waitForSelector("body[data-ready='true']", { timeout: 60000 });
  await page.waitForSelector("#picture svg", { timeout: 60000 });
  await idle();
  const common = await page.evaluate(() => window.epikePage.modelView.view.common);
  assert.ok(common.length > 0, "the model has constraints every world shares");
  const drawn = await boxes();
  const shared = drawn.find((b) => b.id === "common");
  assert.ok(shared, `an 'In every world' box: ${JSON.stringify(drawn)}`);
  assert.match(shared.text, /In every world/);
  assert.match(shared.text, /C1 = /);
  const worlds = drawn.filter((b) => /^w\d+$/.test(b.id));
  assert.ok(worlds.length >= 2, JSON.stringify(drawn));
  for (const w of worlds) {
    assert.doesNotMatch(w.text, /C1 = /, `${w.id} does not repeat the shared constraint`);
    assert.match(w.text, /\+ 1 constraint of every world/, w.id);
  }
  await screenshot(page, "model-file-folded");
  // Unfolded: every box lists it, no shared box.
  await page.click("#worlds .unfold-common");
  await idle();
  await page.waitForFunction(() => ![...document.querySelectorAll("#picture svg g.node title")].some((t) => t.textContent.trim() === "common"), null, { timeout: 30000 });
  for (const w of (await boxes()).filter((b) => /^w\d+$/.test(b.id))) assert.match(w.text, /C1 = /, w.id);
  assert.deepEqual(problems.splice(0), []);
});
