// The page as course material (src/agents/words.rs, web/page/run-panel.js,
// web/views/model-view.js): every decision in the transcript, waits
// included; the Why panel explains the step shown; decision cards in words
// with the machine form only on demand; a big model opens fitted with the
// constraints every world shares folded. Screenshots: target/screenshots/words-*.png.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

// A taller window than Chromium's default; a model too big to draw counts as drawn.
const t = testPage({ viewport: { width: 1400, height: 1000 }, timeout: 120000, picture: "#picture svg, #picture .no-picture" });
const { skip, settled } = t;
let page;
before(async () => (page = await t.ready));

async function openPage(query) {
  await t.open(query);
  await settled();
}

async function step() {
  const before = Number(await page.getAttribute("body", "data-position"));
  await page.click("#step");
  await page.waitForFunction((b) => Number(document.body.dataset.position) > b, before, { timeout: 60000 });
  await settled();
}

test("Case 1: a wait has its line in the transcript, and the Why panel explains the step shown", { skip }, async () => {
  await openPage("?case=breakfast/case1&team=epike,epike&seed=0&it=300");
  await step();
  const waits = await page.$$eval("#transcript .decision-line .words", (ws) => ws.map((w) => w.textContent.trim()));
  assert.ok(waits.some((w) => /^Robot waits — /.test(w)), `a wait line: ${JSON.stringify(waits)}`);
  const why = await page.textContent("#decisions");
  assert.match(why, /Why step 1/);
  assert.match(why, /Human: brew the coffee/);
  assert.match(why, /Robot: wait/, "the robot's wait that let the human act is a decision of step 1");
  const first = await page.textContent("#decisions .decision");
  assert.match(first, /^Robot: wait — SearchAction: looking for the best next action/, "the first card is the step's first decision");
  // Decision cards: words, no machine syntax unless asked.
  const visible = await page.$$eval("#decisions .decision", (cards) =>
    cards.map((c) => [...c.querySelectorAll("h4, .reason, td")].map((e) => e.textContent).join(" ")),
  );
  for (const v of visible) assert.doesNotMatch(v, /execute e_|\bnoop\b|ask [A-Z] in\(|in\(/, v);
  assert.equal(await page.isVisible("#decisions details.machine code"), false, "machine form folded");
  await page.click("#decisions details.machine summary");
  assert.match(await page.textContent("#decisions details.machine code"), /noop|execute e_/);
  await screenshot(page, "words-case1-step1");
  // The end: the Why panel says nothing was left to decide, and why.
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success, #outcome.failure, #outcome.hang", { timeout: 60000 });
  await settled();
  const end = await page.textContent("#decisions");
  assert.match(end, /nobody acted/i);
  assert.match(end, /nothing to decide/);
  assert.match(end, /Algorithm 1 calls no subroutine/);
  await screenshot(page, "words-case1-end");
});

test("Plain English: questions, belief changes and a typed formula in words", { skip }, async () => {
  await openPage("?case=breakfast/case2&team=epike,epike&seed=0&it=300");
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success, #outcome.failure, #outcome.hang", { timeout: 60000 });
  await settled();
  const lines = await page.$$eval("#transcript .line", (ls) => ls.map((l) => l.textContent));
  for (const l of lines) assert.doesNotMatch(l, /Is it so that|it is not settled|it is not the case/, l);
  await page.fill("[data-part='formula']", "B[R] !in(drink=juice)");
  await page.click("#evaluate");
  await page.waitForSelector("[data-part='formula-result'] .sentence", { timeout: 30000 });
  const said = await page.textContent("[data-part='formula-result'] .sentence");
  assert.match(said, /believes that (orange )?juice has not been chosen for the drink/, said);
  assert.doesNotMatch(said, /B\[|in\(|!/, said);
  await screenshot(page, "words-case2-formula");
});

test("A big model opens fitted, with the constraints every world shares folded", { skip }, async () => {
  await openPage("?case=random/v8-d3-o14-c8-diff3-s0&team=epike,epike&seed=0&it=100");
  const fit = await page.evaluate(() => {
    const frame = document.querySelector("#picture");
    const svg = frame.querySelector("svg");
    if (!svg) return null;
    const f = frame.getBoundingClientRect();
    const s = svg.getBoundingClientRect();
    return { frameW: f.width, frameH: f.height, svgW: s.width, svgH: s.height, left: s.left - f.left };
  });
  assert.ok(fit, "a picture");
  assert.ok(fit.svgW <= fit.frameW + 1 && fit.svgH <= fit.frameH + 1, `the whole picture in the frame: ${JSON.stringify(fit)}`);
  assert.ok(fit.left >= 0, "nothing cut off on the left");
  const worlds = await page.$$eval("[data-part='worlds'] .world", (ws) => ws.length);
  const common = await page.$("[data-part='worlds'] .common-constraints");
  if (worlds > 1) {
    assert.ok(common, "an 'In every world' card");
    const folded = await page.$$eval("[data-part='worlds'] .world .shared-count", (xs) => xs.length);
    assert.equal(folded, worlds, "each world counts the shared constraints instead of listing them");
    await page.click("[data-part='worlds'] .unfold-common");
    await settled();
    assert.equal(await page.$$eval("[data-part='worlds'] .world .shared-count", (xs) => xs.length), 0);
    await page.click("[data-part='worlds'] .unfold-common");
    await settled();
  }
  await screenshot(page, "words-big-model");
  assert.deepEqual(t.problems, []);
});
