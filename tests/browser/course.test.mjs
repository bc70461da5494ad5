// The page as course material, in a real browser: the welcome note and the
// tour (every step, by keyboard, remembered, started again), every lesson of
// web/lessons/lessons.json walked end to end — at each step the page must
// show what the step says (the action taken, the decision, the beliefs that
// changed, the outcome), read here from the page itself, not from the
// lesson's own check — a lesson's link and its embed, and the glossary's
// tooltips and panel. Screenshots: target/screenshots/course-*.png.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";
import { readLessons } from "../../web/lib/lessons.js";
import { TERMS } from "../../web/lib/glossary.js";
import { TOUR } from "../../web/lib/tour-steps.js";

const t = testPage();
const { skip } = t;
let page;
before(async () => {
  page = await t.ready;
});

const { takeProblems, idle: settled } = t;

async function openPage(query = "") {
  await page.goto(t.server.url + query);
  await page.waitForSelector("body[data-ready='true']", { timeout: 60000 });
}

/** Wait until the lesson's step `k` is shown and checked; returns its check ("ok" or "stale"). */
async function lessonStepShown(id, k) {
  await page.waitForFunction(
    ([i, s]) => document.body.dataset.lesson === i && document.body.dataset.lessonStep === String(s) && ["ok", "stale"].includes(document.body.dataset.lessonCheck),
    [id, k],
    { timeout: 120000 },
  );
  await settled();
  return page.evaluate(() => document.body.dataset.lessonCheck);
}

const lessonsFile = async () => readLessons(JSON.parse(await readFile(join(ROOT, "web/lessons/lessons.json"), "utf8")));

test("a first visit: the welcome note, the tour over the page's parts by keyboard, remembered, and started again", { skip }, async () => {
  await openPage();
  assert.equal(await page.isVisible("#welcome"), true, "a first visit shows the welcome note");
  await screenshot(page, "course-01-welcome");
  await page.click("#welcome-tour");
  for (let k = 0; k < TOUR.length; k++) {
    await page.waitForFunction((s) => document.querySelector("#tour").dataset.step === String(s) && !document.querySelector("#tour-next").disabled, k, { timeout: 60000 });
    await settled();
    assert.equal(await page.textContent("#tour-title"), TOUR[k].title);
    assert.equal(await page.textContent("#tour-count"), `Tour ${k + 1} of ${TOUR.length}`);
    // The card points at a part that is on the page and shown.
    assert.equal(await page.$eval(TOUR[k].target, (e) => e.classList.contains("tour-target") && e.getClientRects().length > 0), true, TOUR[k].target);
    assert.equal(await page.$$eval(".tour-target", (l) => l.length), 1, "one part at a time");
    // The keyboard focus is on Next: Enter moves on.
    assert.equal(await page.evaluate(() => document.activeElement.id), "tour-next");
    if (k === 1) assert.match(await page.textContent("#case-title"), /Breakfast, Case 1/, "the tour opened a case to show the run bar");
    if (k === 0 || k === 3) await screenshot(page, `course-02-tour-${k + 1}`);
    await page.keyboard.press("Enter");
  }
  assert.equal(await page.isHidden("#tour"), true, "Done ends the tour");
  assert.equal(await page.$$eval(".tour-target", (l) => l.length), 0);
  // Remembered: no welcome note on the next visit; the Tour button starts it again; Escape ends it.
  await openPage();
  assert.equal(await page.isHidden("#welcome"), true);
  await page.click("#tour-start");
  await page.waitForSelector("#tour:not([hidden])");
  assert.equal(await page.textContent("#tour-title"), TOUR[0].title);
  await page.keyboard.press("Escape");
  assert.equal(await page.isHidden("#tour"), true);
  assert.deepEqual(takeProblems(), []);
});

/** The model's world cards: {label, designated, nothing (marked "nothing happened"), line}. */
const worldCards = () =>
  page.$$eval("#worlds .world", (cs) =>
    cs.map((c) => ({ label: c.querySelector("h4").firstChild.textContent.trim(), designated: Boolean(c.querySelector(".tag.designated")), nothing: c.classList.contains("nothing-happened"), line: c.querySelector(".nothing-happened-line")?.textContent ?? null })),
  );

/**
 * What the unobserved-action lesson says at its step `k`, read from the
 * page: the human's (and the robot-thinks-human) bold world after the unseen
 * fetch is the dashed "nothing happened" one; after the robot tells, it is gone.
 */
async function unseenLessonShows(k, where) {
  const cards = await worldCards();
  if (k === 2) {
    const line = await page.$eval("#transcript .line[data-step='1']", (l) => ({ unseen: l.classList.contains("unseen"), seenBy: l.querySelector(".seen-by")?.textContent.trim() }));
    assert.deepEqual(line, { unseen: true, seenBy: "seen by Robot only" }, where);
  }
  if (k === 3 || k === 4) {
    const bold = cards.filter((c) => c.designated);
    assert.ok(bold.length === 1 && bold[0].nothing, `${where}: the bold world is the "nothing happened" one: ${JSON.stringify(cards)}`);
    assert.match(bold[0].label, /if nothing happened/, where);
    assert.equal(bold[0].line, "as if ‘pick up the glass’ had not happened", where);
    assert.ok(cards.some((c) => !c.nothing), `${where}: beside the world where the glass was fetched`);
    assert.equal(await page.locator("#picture svg g.node").count() >= 2, true, where);
  }
  if (k === 6) assert.ok(cards.length === 1 && !cards[0].nothing, `${where}: one world left, not a "nothing happened" one: ${JSON.stringify(cards)}`);
}

test("every lesson, walked end to end: each step shows what it says", { skip }, async () => {
  const lessons = await lessonsFile();
  assert.ok(lessons.length >= 6, "at least the six lessons of the course");
  for (const id of ["case1", "container_first", "distrust", "case2_ask", "case3", "pike_fails", "unseen_fetch"]) assert.ok(lessons.some((l) => l.id === id), id);
  await openPage();
  for (const lesson of lessons) {
    // From the lesson list, as a person starts one.
    await page.click("#lessons-open");
    await page.click(`.lesson-start[data-lesson='${lesson.id}']`);
    for (const step of lesson.steps) {
      const k = step.index;
      const check = await lessonStepShown(lesson.id, k);
      const where = `${lesson.id} step ${k + 1}`;
      assert.equal(check, "ok", `${where}: ${await page.textContent("#lesson-check")}`);
      assert.equal(await page.textContent("#lesson-text"), step.text, where);
      assert.equal(await page.textContent("#lesson-count"), `Step ${k + 1} of ${lesson.steps.length}`);
      // The page runs the lesson's case with its team and seed.
      const url = new URL(page.url());
      assert.equal(url.searchParams.get("case"), lesson.caseId, where);
      assert.equal(url.searchParams.get("team"), lesson.team.join(","), where);
      assert.equal(url.searchParams.get("seed"), lesson.seed, where);
      assert.equal(url.searchParams.get("lesson"), lesson.id, where);
      // Read from the page: where the run is, and what it shows there.
      const steps = Number(await page.getAttribute("body", "data-steps"));
      const position = Number(await page.getAttribute("body", "data-position"));
      assert.equal(position, step.position === "end" ? steps : step.position, `${where}: the position`);
      if (step.position === "end") assert.match(await page.getAttribute("#outcome", "class"), /success|failure|hang/, `${where}: the run ended`);
      const e = step.expect;
      if (e.step) {
        const words = await page.textContent(`#transcript .line[data-step='${position}'] .words`);
        assert.ok(words.trim().startsWith(`${e.step.agent}:`) || words.trim().startsWith(`${e.step.agent} (`), `${where}: ${words}`);
        assert.match(words, e.step.words, where);
      }
      if (e.changed) {
        const changes = await page.$$eval(`#transcript .line[data-step='${position}'] .changes li`, (l) => l.map((x) => x.textContent));
        assert.ok(changes.some((c) => e.changed.test(c)), `${where}: ${changes.join(" | ")}`);
      }
      if (e.decision) {
        // Why: the decision card of that agent, its subroutine, and the action it took.
        // The card says the choice in words; its machine form (`data-action`) is what the lesson names.
        // The decisions asked for at the position shown (after the cards of the step that led there), as the lesson's check reads them.
        const asked = await page.evaluate((p) => window.epikePage.app.run.positions[p] || [], position);
        const cards = await page.$$eval("#decisions .decision", (ds) => ds.map((d) => ({ decision: Number(d.dataset.decision), agent: d.dataset.agent, head: d.querySelector("h4").textContent, choice: d.querySelector("h4 strong").textContent, action: d.dataset.action })));
        const card = cards.find((c) => asked.includes(c.decision) && c.agent === e.decision.agent && c.head.startsWith(`${e.decision.agent}: `));
        assert.ok(card, `${where}: no decision of ${e.decision.agent} in ${JSON.stringify(cards)}`);
        if (e.decision.action === null) assert.deepEqual([card.action, card.choice], ["noop", "wait"], where);
        else assert.match(card.action, e.decision.action, where);
        assert.doesNotMatch(card.choice, /^(execute|noop)\b|\bin\(|=/, `${where}: the choice in words, not ${card.action}`);
      }
      if (e.outcome) assert.match(await page.getAttribute("#outcome", "class"), new RegExp(`\\b${e.outcome}\\b`), where);
      if (e.everybodyKnows) assert.match(await page.textContent("#outcome"), /everybody knows/, where);
      if (e.compare) {
        const got = await page.$$eval("#compare .column", (cs) => cs.map((c) => c.dataset.outcome));
        assert.deepEqual(got, e.compare, where);
      }
      // The panel the step is about is shown and marked.
      const focus = await page.$$eval(".lesson-focus", (l) => l.map((x) => x.id));
      assert.deepEqual(focus, [{ model: "model-view", transcript: "transcript", why: "decisions", tree: "tree-view", compare: "compare" }[step.panel]], where);
      assert.equal(await page.isVisible(".lesson-focus"), true, where);
      // It is in the window, and not under the lesson's card (which stays at the top).
      const seen = await page.evaluate(() => {
        const r = document.querySelector(".lesson-focus").getBoundingClientRect();
        const card = document.querySelector("#lesson").getBoundingClientRect();
        const room = window.innerHeight - card.bottom;
        return { top: r.top, bottom: r.bottom, cardBottom: card.bottom, fits: r.height <= room, inner: window.innerHeight };
      });
      assert.ok(seen.bottom > seen.cardBottom + 20 && seen.top < seen.inner, `${where}: ${JSON.stringify(seen)}`);
      if (seen.fits) assert.ok(seen.top >= seen.cardBottom - 1, `${where}: the panel's top is under the card: ${JSON.stringify(seen)}`);
      if (step.panel === "tree") assert.equal(await page.getAttribute("#tab-tree", "aria-selected"), "true");
      if (step.panel === "model") {
        // Whose state and which perspective the step names (the real situation, outside, by default).
        const shown = await page.evaluate(() => ({ target: window.epikePage.app.target, perspective: window.epikePage.modelView.perspective }));
        assert.deepEqual(shown.target.of === "agent" ? shown.target.agent : null, step.state, `${where}: the state shown`);
        assert.deepEqual(shown.perspective, step.view || (step.state ? [step.state] : []), `${where}: the perspective`);
      }
      if (lesson.id === "unseen_fetch") await unseenLessonShows(k, where);
      if (k === 1 || k === lesson.steps.length - 1 || lesson.id === "unseen_fetch") await screenshot(page, `course-03-lesson-${lesson.id}-${k + 1}`);
      // Next (the last step's is Finish); by key for every other step.
      if (k % 2) await page.keyboard.press("]");
      else await page.click("#lesson-next");
    }
    await page.waitForSelector("#lesson", { state: "hidden" });
    assert.equal(await page.evaluate(() => document.body.dataset.lesson), undefined);
  }
  assert.deepEqual(takeProblems(), []);
});

test("a lesson's own link opens it at its step, and embeds on its own", { skip }, async () => {
  const lessons = await lessonsFile();
  const distrust = lessons.find((l) => l.id === "distrust");
  await openPage("?lesson=distrust&lstep=2");
  assert.equal(await lessonStepShown("distrust", 2), "ok");
  assert.equal(await page.textContent("#lesson-text"), distrust.steps[2].text);
  assert.equal(new URL(page.url()).searchParams.get("lstep"), "2", "the URL keeps the lesson's step");
  assert.match(await page.getAttribute("#lesson-link", "href"), /\?lesson=distrust&lstep=2$/);
  // Back goes to the lesson's previous step.
  await page.click("#lesson-back");
  assert.equal(await lessonStepShown("distrust", 1), "ok");
  // Embedded: the lesson card, the stepper, the transcript and the model; no chooser, no course buttons.
  for (const lesson of lessons) {
    await openPage(`?lesson=${lesson.id}&embed=1`);
    assert.equal(await lessonStepShown(lesson.id, 0), "ok", lesson.id);
    assert.equal(await page.evaluate(() => document.body.classList.contains("embed")), true);
    for (const sel of ["#lesson", "#runbar .stepper", "#transcript", "#picture svg"]) assert.equal(await page.isVisible(sel), true, `${lesson.id}: ${sel}`);
    for (const sel of ["#chooser", "#course-bar", "#welcome"]) assert.equal(await page.isVisible(sel), false, `${lesson.id}: ${sel}`);
    if (lesson.id === "case1") {
      await page.click("#lesson-next");
      assert.equal(await lessonStepShown("case1", 1), "ok");
      await screenshot(page, "course-04-embed-case1");
    }
  }
  // A lesson that does not exist: an error, and the page still works.
  await openPage("?lesson=nope");
  assert.match(await page.textContent("#errors"), /No such lesson/);
  takeProblems();
});

test("the glossary: its terms as tooltips where they appear, and a panel listing them all", { skip }, async () => {
  await openPage("?case=breakfast/case1&team=epike,epike&it=1000&seed=0&step=0");
  await settled();
  await page.click("#step");
  await settled();
  await page.click("#transcript .line[data-step='0'] .goto");
  await settled();
  await page.waitForSelector("#decisions th");
  await page.waitForSelector("#decisions .term");
  // Hover shows the definition: the title of the marked term.
  const tip = async (sel) => {
    await page.hover(sel);
    return page.getAttribute(sel, "title");
  };
  assert.match(await tip("#decisions th.term[data-term='score']"), /^score: /);
  assert.match(await tip("#decisions th.term[data-term='visits']"), /^visits: /);
  assert.match(await tip("#decisions .decision h4.term[data-term='search-action']"), /^SearchAction: /);
  assert.match(await tip("label[data-term='seed']"), /^seed: /);
  assert.match(await tip("label[data-term='iterations']"), /iterations/);
  assert.match(await page.getAttribute("#team option[value='pike']", "title"), /^Pike: /);
  // The model: designated worlds, plausibility in the legend.
  await page.waitForSelector("#worlds .tag.designated.term");
  assert.match(await tip("#worlds .tag.designated.term"), /^designated world: /);
  assert.ok(await page.$("#legend .term[data-term='plausibility']"), "plausibility in the model's legend");
  // The search tree's legend: split, predict, subjective, objective.
  await page.click("#decisions .open-tree");
  await page.waitForSelector("#tree-legend .term[data-term='objective']", { timeout: 60000 });
  for (const id of ["split", "predict", "subjective", "objective"]) assert.ok(await page.$(`#tree-legend .term[data-term='${id}']`), id);
  // The panel lists every term; the filter finds one; Escape closes it.
  await page.click("#glossary-open");
  await page.waitForSelector("#glossary-dialog[open]");
  assert.deepEqual(await page.$$eval("#glossary-list dt", (l) => l.map((d) => d.textContent)), TERMS.map((t) => t.term));
  await screenshot(page, "course-05-glossary");
  await page.fill("#glossary-filter", "plausib");
  const found = await page.$$eval("#glossary-list dt", (l) => l.map((d) => d.dataset.term));
  assert.ok(found.includes("plausibility") && found.length < TERMS.length, found.join(","));
  await page.click("#glossary-dialog [data-close]");
  assert.equal(await page.isVisible("#glossary-dialog"), false);
  // The key "g" opens it too (not while typing in a field).
  await page.focus("#formula");
  await page.keyboard.press("g");
  assert.equal(await page.isVisible("#glossary-dialog"), false);
  await page.click("#case-title");
  await page.keyboard.press("g");
  await page.waitForSelector("#glossary-dialog[open]");
  await page.keyboard.press("Escape");
  assert.deepEqual(takeProblems(), []);
});
