// The case chooser (web/page/chooser.js): a family's cases under the
// subheadings the registry gives them (`group` in domains/index.json, read
// by the core's case index), in the registry's order of each group's first
// case; and a first visit's pointer to the lessons, at the top.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const t = testPage();
const { skip, problems } = t;
let page;
before(async () => {
  page = await t.ready;
});

test("the chooser lists each family's cases under the registry's subheadings, and points a newcomer to the lessons", { skip, timeout: 120000 }, async () => {
  const index = JSON.parse(await readFile(join(ROOT, "domains/index.json"), "utf8"));
  await page.goto(t.server.url);
  await page.waitForSelector("body[data-ready='true']", { timeout: 60000 });
  await page.waitForSelector("#families .case-choice");
  for (const f of index.families) {
    const cases = index.cases.filter((c) => c.family === f.id);
    if (!cases.length) continue;
    // The groups in the order of their first case, each with its cases in the registry's order.
    const expected = [];
    for (const c of cases) {
      const name = c.group || "";
      let g = expected.find((x) => x.name === name);
      if (!g) expected.push((g = { name, cases: [] }));
      g.cases.push(c.id);
    }
    const shown = await page.$$eval(`#families .family[data-family='${f.id}'] .case-group`, (gs) =>
      gs.map((g) => ({ name: g.dataset.group, title: g.querySelector(".case-group-title")?.textContent ?? "", cases: [...g.querySelectorAll(".case-choice")].map((b) => b.dataset.case) })),
    );
    assert.deepEqual(shown.map(({ name, cases }) => ({ name, cases })), expected, f.id);
    for (const g of shown) assert.equal(g.title, g.name, `${f.id}: a named group has its subheading`);
  }
  const breakfast = await page.$$eval("#families .family[data-family='breakfast'] .case-group-title", (ts) => ts.map((t) => t.textContent));
  assert.deepEqual(breakfast, ["The paper's cases", "Variations", "Unobserved actions (beyond the paper)"]);
  // The pointer is the chooser's first line, and opens the lessons; it is not
  // shown beside the first visit's welcome note, which offers the lessons itself.
  if (await page.isVisible("#welcome")) {
    assert.equal(await page.isVisible("#new-here"), false, "said once");
    await page.click("#welcome-dismiss");
  }
  assert.equal(await page.isVisible("#new-here"), true);
  const first = await page.$eval("#families", (f) => f.firstElementChild.id);
  assert.equal(first, "new-here");
  assert.match(await page.textContent("#new-here"), /^New here\? Start with the lessons/);
  await screenshot(page, "chooser");
  await page.click("#new-here-lessons");
  await page.waitForSelector("#lessons-dialog[open]");
  assert.ok((await page.locator("#lessons-list li").count()) >= 7, "the lessons are listed");
  assert.deepEqual(problems.splice(0), []);
});
