// The page on a phone and from the keyboard, in a real browser: at 390 px
// wide nothing is cut off horizontally and the header stays in view after a
// case is opened (the transcript, the tree and the model fit); the keyboard
// shortcuts step, go back and run to the end, but not while typing, and "?"
// lists them; the tabs follow the arrow keys (WAI-ARIA tabs); Step and Run
// are disabled while a search runs; a person need not click Wait after
// success; and EPike vs Pike names a seed where the two teams differ.
// Screenshots: target/screenshots/phone-*.png.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const t = testPage();
const { skip } = t;
let page;
before(async () => {
  page = await t.ready;
});

const { takeProblems, idle: settled } = t;
const openPage = (query = "") => t.open(query);

const CASE1 = "?case=breakfast/case1&team=epike,epike&it=1000&seed=0&step=0";

/** The elements (by a short description) that reach past the viewport's right edge. */
function overflow() {
  return page.evaluate(() => {
    const width = document.documentElement.clientWidth;
    const out = [];
    for (const el of document.querySelectorAll("body *")) {
      if (!el.getClientRects().length || el.closest("svg, .tree-frame, .picture, .why-table, dialog:not([open])")) continue;
      const r = el.getBoundingClientRect();
      if (r.right > width + 1) out.push(`${el.tagName.toLowerCase()}${el.id ? "#" + el.id : ""}.${el.className && el.className.baseVal === undefined ? el.className : ""} right ${Math.round(r.right)}`);
    }
    return { width, scroll: document.documentElement.scrollWidth, out: out.slice(0, 8) };
  });
}

async function assertFits(where) {
  const o = await overflow();
  assert.ok(o.scroll <= o.width, `${where}: the page is ${o.scroll} px wide in a ${o.width} px window: ${o.out.join("; ")}`);
  assert.deepEqual(o.out, [], where);
}

/** Is the header in the window (its top at 0 or below, its bottom above the window's bottom)? */
const headerInView = () => page.$eval("header.top", (e) => {
  const r = e.getBoundingClientRect();
  return r.top >= -1 && r.bottom <= window.innerHeight && r.height > 0;
});

test("390 px wide: nothing cut off, the header stays in view, the tree and the model fit", { skip }, async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await openPage();
  await assertFits("the chooser");
  await screenshot(page, "phone-01-chooser");
  await page.click(".case-choice[data-case='breakfast/case1_container_first']");
  await page.waitForFunction(() => new URL(location.href).searchParams.get("case") === "breakfast/case1_container_first");
  await settled();
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success", { timeout: 60000 });
  await settled();
  // Opening a case and running it scrolls the page: the header (and its buttons) stay in view.
  await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight / 2));
  assert.equal(await headerInView(), true, "the header is in view halfway down the page");
  assert.equal(await page.isVisible("#glossary-open"), true);
  await assertFits("a run");
  await page.evaluate(() => window.scrollTo(0, 0));
  await screenshot(page, "phone-02-run");
  // The search tree (of the robot's first decision) fits the width.
  await page.click("#transcript .line[data-step='0'] .goto");
  await settled();
  await page.click("#decisions .open-tree");
  await page.waitForSelector("#tree .tree-node, #tree-canvas", { timeout: 60000 });
  await settled();
  await assertFits("the search tree");
  const frame = await page.$eval("#tree-frame", (e) => e.getBoundingClientRect().right);
  assert.ok(frame <= 390, `the tree's frame ends at ${frame}`);
  await screenshot(page, "phone-03-tree");
  // The model's picture scrolls inside its frame, never the page.
  const picture = await page.$eval(".picture-frame", (e) => e.getBoundingClientRect().right);
  assert.ok(picture <= 390, `the model's frame ends at ${picture}`);
  // A lesson on the phone: its card at the bottom, the page above it.
  await openPage("?lesson=case1&lstep=1");
  await page.waitForFunction(() => document.body.dataset.lessonCheck === "ok", null, { timeout: 60000 });
  await settled();
  await assertFits("a lesson");
  assert.equal(await headerInView(), true);
  const card = await page.$eval("#lesson", (e) => e.getBoundingClientRect());
  assert.ok(card.bottom <= 844 + 1 && card.height <= 844 * 0.45, `the lesson card: ${JSON.stringify(card)}`);
  await page.screenshot({ path: (await screenshot(page, "phone-04-lesson")).replace(/\.png$/, "-window.png") });
  // The tour docks at the bottom.
  await page.click("#tour-start");
  await page.waitForSelector("#tour.docked:not([hidden])");
  await assertFits("the tour");
  await page.screenshot({ path: (await screenshot(page, "phone-05-tour")).replace(/\.png$/, "-window.png") });
  await page.keyboard.press("Escape");
  await page.setViewportSize({ width: 1400, height: 900 });
  assert.deepEqual(takeProblems(), []);
});

test("shortcuts: step, back, run to the end and back to the start; not while typing; ? lists them", { skip }, async () => {
  await openPage(CASE1);
  await page.click("#case-title");
  await page.keyboard.press("n");
  await page.waitForFunction(() => document.body.dataset.steps === "1" && document.body.dataset.position === "1");
  await settled();
  await page.keyboard.press("b");
  await page.waitForFunction(() => document.body.dataset.position === "0");
  await page.keyboard.press(".");
  await page.waitForFunction(() => document.body.dataset.position === "1");
  await settled();
  // Typing in a field is typing: no step.
  await page.focus("#formula");
  await page.keyboard.type("n.e");
  assert.equal(await page.inputValue("#formula"), "n.e");
  await page.waitForTimeout(200);
  assert.equal(await page.getAttribute("body", "data-position"), "1");
  // Nor with Ctrl held.
  await page.click("#case-title");
  await page.keyboard.press("Control+e");
  assert.equal(await page.getAttribute("body", "data-position"), "1");
  await page.keyboard.press("e");
  await page.waitForSelector("#outcome.success", { timeout: 60000 });
  await settled();
  assert.equal(await page.getAttribute("body", "data-position"), await page.getAttribute("body", "data-steps"));
  await page.keyboard.press("s");
  await page.waitForFunction(() => document.body.dataset.position === "0");
  await settled();
  // "?" lists every shortcut; Escape closes the list.
  await page.keyboard.press("?");
  await page.waitForSelector("#keys-dialog[open]");
  const keys = await page.$$eval("#keys-list kbd", (k) => k.map((x) => x.textContent));
  for (const k of ["n", "b", "e", "s", "?"]) assert.ok(keys.includes(k), k);
  await screenshot(page, "phone-06-keys");
  await page.keyboard.press("Escape");
  assert.equal(await page.isVisible("#keys-dialog"), false);
  assert.deepEqual(takeProblems(), []);
});

test("the tabs follow the arrow keys, Home and End (WAI-ARIA tabs); one tab in the Tab order", { skip }, async () => {
  await openPage(CASE1);
  await page.focus("#tab-run");
  const state = () =>
    page.evaluate(() => ({
      focus: document.activeElement.id,
      selected: [...document.querySelectorAll(".tab")].filter((t) => t.getAttribute("aria-selected") === "true").map((t) => t.id),
      tabbable: [...document.querySelectorAll(".tab")].filter((t) => t.tabIndex === 0).map((t) => t.id),
      shown: [...document.querySelectorAll(".tab-panel")].filter((p) => !p.hidden).map((p) => p.id),
    }));
  await page.keyboard.press("ArrowRight");
  assert.deepEqual(await state(), { focus: "tab-tree", selected: ["tab-tree"], tabbable: ["tab-tree"], shown: ["tree-view"] });
  await page.keyboard.press("End");
  assert.deepEqual(await state(), { focus: "tab-editor", selected: ["tab-editor"], tabbable: ["tab-editor"], shown: ["panel-editor"] });
  await page.keyboard.press("ArrowRight");
  assert.equal((await state()).focus, "tab-run", "ArrowRight on the last tab wraps to the first");
  await page.keyboard.press("ArrowLeft");
  assert.equal((await state()).focus, "tab-editor");
  await page.keyboard.press("Home");
  assert.deepEqual(await state(), { focus: "tab-run", selected: ["tab-run"], tabbable: ["tab-run"], shown: ["panel-run"] });
  // Each tab names its panel, and each panel its tab.
  for (const id of ["tab-run", "tab-tree", "tab-compare", "tab-editor"]) {
    const panel = await page.getAttribute(`#${id}`, "aria-controls");
    assert.equal(await page.getAttribute(`#${panel}`, "aria-labelledby"), id);
    assert.equal(await page.getAttribute(`#${panel}`, "role"), "tabpanel");
  }
  assert.deepEqual(takeProblems(), []);
});

test("Step, Run to end and Reset are disabled while a search runs, and back after it", { skip }, async () => {
  // A large budget: the first decision searches long enough to look at the buttons.
  await openPage("?case=breakfast/case1&team=epike,epike&it=200000&seed=0&step=0");
  await page.click("#step");
  await page.waitForSelector("body[data-searching='true']", { timeout: 10000 });
  const during = await page.evaluate(() => ["step", "to-end", "reset"].map((id) => document.getElementById(id).disabled));
  assert.deepEqual(during, [true, true, true]);
  // The shortcut does nothing meanwhile (its button is disabled).
  await page.click("#case-title");
  await page.keyboard.press("e");
  await page.waitForFunction(() => document.body.dataset.steps === "1", null, { timeout: 120000 });
  await settled();
  assert.equal(await page.getAttribute("body", "data-searching"), null);
  assert.equal(await page.getAttribute("body", "data-position"), "1", "one step, not the run to the end");
  assert.deepEqual(await page.evaluate(() => ["step", "to-end", "reset"].map((id) => document.getElementById(id).disabled)), [false, false, false]);
  assert.deepEqual(takeProblems(), []);
});

test("after success a person need not click Wait: the run ends", { skip }, async () => {
  // The robot (EPike) waits; you play the human and brew the coffee; the robot fetches the mug.
  await openPage("?case=breakfast/case1&team=epike,me&it=1000&seed=0&step=0");
  await page.click("#to-end");
  await page.waitForSelector("body[data-status='human_turn']", { timeout: 60000 });
  await settled();
  await page.click("#turn .option[data-action='execute e_coffee']");
  await page.waitForSelector("#outcome.success", { timeout: 60000 });
  await settled();
  assert.match(await page.textContent("#outcome"), /Success/);
  assert.equal(await page.getAttribute("body", "data-status"), "done", "the run is over, not waiting for the person");
  assert.equal(await page.isVisible("#turn"), false, "no turn left to take");
  const lines = await page.$$eval("#transcript .line .words", (w) => w.map((x) => x.textContent.trim()));
  assert.ok(lines.some((l) => /Human: Brew the coffee/.test(l)) && lines.some((l) => /Robot: Pick up the mug/.test(l)), lines.join(" | "));
  // Still no automatic move before success: at a person's turn with the task open, the page waits for the person.
  await openPage("?case=breakfast/case1&team=epike,me&it=1000&seed=0&step=0");
  await page.click("#to-end");
  await page.waitForSelector("body[data-status='human_turn']", { timeout: 60000 });
  await settled();
  await page.waitForTimeout(300);
  assert.equal(await page.getAttribute("body", "data-status"), "human_turn");
  assert.deepEqual(takeProblems(), []);
});

test("EPike vs Pike: a seed where both teams end the same way names one where they differ", { skip }, async () => {
  // Breakfast Case 1 at seed 2: the Pike robot guesses the container the human's drink matches.
  for (const seed of ["0", "1", "2", "3"]) {
    await openPage(`?case=breakfast/case1&team=epike,epike&it=1000&seed=${seed}&step=0&tab=compare`);
    await page.click("#compare-run");
    await page.waitForSelector("#compare-differ[data-state='differ'], #compare-differ[data-state='found'], #compare-differ[data-state='none']", { timeout: 120000 });
    await settled();
    const outcomes = await page.$$eval("#compare .column", (c) => c.map((x) => x.dataset.outcome));
    const state = await page.getAttribute("#compare-differ", "data-state");
    assert.equal(state === "differ", outcomes[0] !== outcomes[1], `seed ${seed}: ${outcomes} ${state}`);
    if (state !== "found") continue;
    // The named seed: both teams there, and they do differ.
    const named = await page.getAttribute("#compare-differ", "data-seed");
    assert.ok(BigInt(named) > BigInt(seed));
    await screenshot(page, "phone-07-compare-found");
    await page.click("#compare-at-seed");
    await page.waitForFunction((s) => new URL(location.href).searchParams.get("seed") === s, named);
    await page.waitForSelector("#compare-differ[data-state='differ']", { timeout: 120000 });
    const there = await page.$$eval("#compare .column", (c) => c.map((x) => x.dataset.outcome));
    assert.notEqual(there[0], there[1], `seed ${named}: ${there}`);
    assert.deepEqual(takeProblems(), []);
    return;
  }
  assert.fail("no seed of 0 to 3 had both teams end the same way: choose a case where Pike sometimes guesses right");
});
