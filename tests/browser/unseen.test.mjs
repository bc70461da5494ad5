// Executions some agent does not see (docs/algorithm.md, "Partially
// observable execution (beyond the paper)") on the page: the transcript marks
// such a step and says who saw it; in hidden mode a character who did not see
// it is not shown it; the worlds where such a step did not take place (what
// the one who did not see it believes: nothing happened) are drawn dashed in
// the picture and marked on the cards.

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

const { open, idle } = t;

/** The transcript's step lines: {unseen, words, seenBy}. */
const lines = () =>
  page.$$eval("#transcript .line[data-step]:not([data-step='0'])", (ls) =>
    ls.map((l) => ({ unseen: l.classList.contains("unseen"), words: l.querySelector(".words").textContent.trim(), seenBy: l.querySelector(".seen-by")?.textContent.trim() ?? null })),
  );

test("the robot fetches unseen: the transcript marks the step and names who saw it", { skip, timeout: 180000 }, async () => {
  await open("?case=breakfast/unseen_mug&team=epike,epike&seed=0");
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success, #outcome.failure, #outcome.hang", { timeout: 120000 });
  const ls = await lines();
  const record = await page.evaluate(() => window.epikePage.app.run.record.steps.map((s) => s.observed_by || null));
  assert.equal(ls.length, record.length, "one line per step");
  assert.ok(record.some((o) => o), "the run has an unseen step");
  record.forEach((o, k) => {
    assert.equal(ls[k].unseen, o !== null, `step ${k + 1}: marked as unseen exactly when not everybody saw it`);
    assert.equal(ls[k].seenBy, o ? `seen by ${o.join(", ")} only` : null, `step ${k + 1}`);
    if (o) assert.match(ls[k].words, /Human did not see it/);
  });
  // The view's caption names the designated worlds as the cards do, not by their internal names (w1.exec.exec.before_e_mug).
  const caption = await page.textContent("#view-caption");
  assert.doesNotMatch(caption, /\.exec\./, caption);
  const designated = await page.evaluate(() => {
    const v = window.epikePage.modelView.view;
    return v.designated.map((w) => v.graph.worlds[w].label || v.graph.worlds[w].name);
  });
  for (const label of designated) assert.ok(caption.includes(label), `${caption} names ${label}`);
  await screenshot(page, "unseen-transcript");
  assert.deepEqual(problems.splice(0), []);
});

test("in hidden mode the human is not shown the robot's unseen fetch, only what the robot then says", { skip, timeout: 180000 }, async () => {
  await open("?case=breakfast/unseen_mug&team=epike,me&seed=0&hidden=1");
  // Step until the person's turn.
  for (let guard = 0; guard < 10; guard++) {
    if ((await page.getAttribute("body", "data-status")) === "human_turn") break;
    await page.click("#step");
    await page.waitForFunction(() => window.epikePage && !window.epikePage.core.busy && !window.epikePage.layout.busy, null, { timeout: 60000 });
  }
  assert.equal(await page.getAttribute("body", "data-status"), "human_turn");
  const steps = await page.evaluate(() => window.epikePage.app.run.record.steps.map((s) => ({ agent: s.agent, action: s.action, observed_by: s.observed_by || null })));
  const unseen = steps.filter((s) => s.observed_by && !s.observed_by.includes("Human"));
  assert.ok(unseen.length > 0, `the robot acted unseen before the human's turn: ${JSON.stringify(steps)}`);
  const ls = await lines();
  assert.equal(ls.length, steps.length - unseen.length, "the unseen steps are left out");
  assert.ok(ls.every((l) => !l.unseen && !/did not see it/.test(l.words)), JSON.stringify(ls));
  await screenshot(page, "unseen-hidden-turn");
  assert.deepEqual(problems.splice(0), []);
});

test("after the robot's unseen fetch, the human's 'nothing happened' world is dashed in the picture and marked on its card", { skip, timeout: 180000 }, async () => {
  await open("?case=breakfast/unseen_mug&team=epike,epike&seed=0");
  // At the start nothing is unseen: no world is marked, the legend says nothing about it.
  assert.equal(await page.locator("#worlds .world.nothing-happened").count(), 0);
  assert.equal(await page.locator(".legend-nothing-happened").count(), 0);
  await page.click("#step");
  await idle();
  await page.click("#state-buttons .state-choice[data-agent='H']");
  await idle();
  const view = await page.evaluate(() => window.epikePage.modelView.view.graph.worlds.map((w) => ({ index: w.index, name: w.name, label: w.label, line: w.nothing_happened })));
  const marked = view.filter((w) => w.line);
  assert.ok(marked.length > 0, JSON.stringify(view));
  for (const w of view) assert.equal(Boolean(w.line), w.name.split(".").includes("skip"), `${w.name}: marked exactly when it came from skip`);
  // The cards: marked, with the core's line, labelled readably.
  for (const w of marked) {
    const card = page.locator(`#worlds .world[data-world='${w.index}']`);
    assert.match((await card.getAttribute("class")) || "", /nothing-happened/);
    assert.equal((await card.locator(".nothing-happened-line").textContent()).trim(), w.line);
    assert.match(w.line, /as if ‘pick up the glass’ had not happened/);
    assert.match(await card.locator("h4").textContent(), /if nothing happened/);
    assert.doesNotMatch(await card.locator("h4").textContent(), /skip/);
  }
  assert.equal(await page.locator("#worlds .world.nothing-happened").count(), marked.length, "only those cards");
  // The picture: those worlds' boxes are dashed (and only those), with the line.
  const dashed = await page.evaluate(() => {
    const out = {};
    for (const g of document.querySelectorAll("#picture svg g.node")) {
      if (!g.dataset.world) continue;
      const shapes = [...g.querySelectorAll("polygon, path")];
      out[g.dataset.world] = { dashed: shapes.some((s) => (s.getAttribute("stroke-dasharray") || "").length > 0), text: g.textContent };
    }
    return out;
  });
  for (const w of view) {
    assert.ok(dashed[w.index], `world ${w.index} is drawn`);
    assert.equal(dashed[w.index].dashed, Boolean(w.line), `${w.name}: dashed exactly when nothing happened there`);
    if (w.line) assert.match(dashed[w.index].text, /as if ‘pick up the glass’ had not/);
  }
  assert.equal(await page.locator(".legend-nothing-happened").count(), 1, "the legend explains dashed boxes when one is drawn");
  const said = await page.evaluate(() => window.epikePage.modelView.view.nothing_happened_legend);
  assert.ok(said, "the core's legend line");
  assert.equal((await page.textContent(".legend-nothing-happened")).trim(), said, "the page says the core's line");
  await screenshot(page, "unseen-nothing-happened");
  assert.deepEqual(problems.splice(0), []);
});
