// Playing without seeing the truth (web/page/hidden.js, &hidden=1): a
// person plays the human of Breakfast Case 1 as in a user study. At every
// turn nothing of the truth shows — no true world, no tree tab, no choice
// of the real situation, no other perspective, none of the robot's
// decisions — and the downloaded session (web/lib/session-export.js) holds
// the moves made, their times, what was on screen, and the outcome.
// Turning the mode off shows the truth again (the checks can fail).
// Screenshots: target/screenshots/hidden-mode-turn.png (the person's first
// turn) and hidden-mode.png (the end).

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { screenshot } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const t = testPage();
const { skip, problems } = t;
let page;
before(async () => {
  page = await t.ready;
});

const { settled } = t;

/** What of the truth the page shows now (each entry a leak), given the character's name and label. */
async function leaks(who) {
  return page.evaluate(({ name, label }) => {
    const found = [];
    const visible = (el) => el && el.getClientRects().length > 0 && getComputedStyle(el).visibility !== "hidden";
    const text = document.body.innerText;
    if (/the true world/i.test(text)) found.push("the words 'the true world'");
    for (const el of document.querySelectorAll(".tag.true-world, #picture g.true-world")) if (visible(el) || el.closest("#picture")) found.push("a true-world mark");
    if (visible(document.getElementById("tab-tree"))) found.push("the tree tab");
    if (visible(document.getElementById("tab-compare"))) found.push("the comparison tab");
    if (visible(document.getElementById("tab-editor"))) found.push("the editor tab (the case's file)");
    if (document.querySelector(".state-choice[data-of='truth']")) found.push("the real-situation choice");
    if ([...document.querySelectorAll("#perspective-buttons button, #perspective-chain button")].some(visible)) found.push("perspective switches");
    if (document.querySelector("#decisions .decision")) found.push("decision cards");
    if (document.querySelector("#transcript .decision-line")) found.push("the robot's waits in the transcript");
    for (const id of ["case-description", "case-title", "chosen-case", "file-formulas-box"]) {
      const el = document.getElementById(id);
      if (visible(el) && el.textContent.trim()) found.push(`#${id} (the case's own words tell the truth)`);
    }
    if (/success|failure|everybody knows/i.test(document.getElementById("outcome").textContent)) found.push("the outcome");
    const app = window.epikePage.app;
    const rec = app.run.record;
    (app.run.decisionWords || []).forEach((w, i) => {
      const d = rec.decisions[i];
      if (!w || !d || d.agent === name) return;
      for (const words of [w.line, w.reason]) if (words && text.includes(words)) found.push(`decision #${i}'s words: ${words}`);
    });
    for (const li of document.querySelectorAll("#transcript .changes li")) {
      if (!li.textContent.startsWith(label) && !li.textContent.startsWith(name)) found.push(`another agent's belief change: ${li.textContent}`);
    }
    const target = app.target;
    if (target.of !== "agent" || target.agent !== name) found.push(`the model shows ${JSON.stringify(target)}`);
    if (window.epikePage.modelView.view && window.epikePage.modelView.view.true_world !== null) found.push("the model view knows the true world");
    // The core's reply itself (asked for without the truth), not only what the page drew.
    const reply = window.epikePage.modelView.current && window.epikePage.modelView.current.data.view;
    if (reply && reply.true_world !== null) found.push("the core's reply names the true world");
    if (reply && [reply.dot, reply.picture_dot, reply.picture_dot_unfolded].some((d) => typeof d === "string" && /the true world/.test(d))) found.push("the core's pictures name the true world");
    return found;
  }, who);
}

test("a person plays Case 1 without seeing the truth, and downloads the session", { skip, timeout: 300000 }, async () => {
  await page.goto(`${t.server.url}?case=breakfast/case1&team=epike,me&it=1000&seed=0&step=0&hidden=1`);
  await page.waitForSelector("body[data-ready='true']", { timeout: 60000 });
  await settled();
  assert.equal(await page.getAttribute("body", "data-hidden"), "true", "the link turns the mode on");
  assert.equal(await page.isChecked("#hidden-mode"), true, "the setting shows it");
  const info = await page.evaluate(() => {
    const app = window.epikePage.app;
    const i = app.run.team.indexOf("human");
    const a = app.cases.get(app.caseId).info.agents[i];
    return { name: a.name, label: a.label };
  });
  assert.ok(info.name, "the person plays an agent");
  assert.deepEqual(await leaks(info), [], "at the start");
  assert.match(await page.textContent("#hidden-note"), new RegExp(`You play ${info.label}`));

  // Play: Step until the person's turn, then the first action offered (or wait when none), until the end.
  const done = [];
  for (let guard = 0; guard < 30; guard++) {
    const status = await page.getAttribute("body", "data-status");
    if (await page.isVisible("#outcome-line, .outcome-line")) break;
    if (status === "human_turn") {
      const option = (await page.$("#turn button.option:not(.wait)")) || (await page.$("#turn button.option.wait"));
      const words = (await option.textContent()).trim();
      const action = await option.getAttribute("data-action");
      const position = Number(await page.getAttribute("body", "data-position"));
      if (!done.length) await screenshot(page, "hidden-mode-turn");
      await page.waitForTimeout(120); // the person thinks
      await option.click();
      done.push({ kind: action ? "act" : "wait", action, words: action ? words : "Wait", position });
    } else if (status === "needs_answer") {
      const position = Number(await page.getAttribute("body", "data-position"));
      await page.click("#turn button[data-answer='0']");
      done.push({ kind: "answer", action: null, words: "Yes", position });
    } else if (await page.isDisabled("#step")) {
      break;
    } else {
      await page.click("#step");
    }
    await page.waitForFunction(() => !document.body.dataset.searching, null, { timeout: 60000 });
    await settled();
    assert.deepEqual(await leaks(info), [], `after ${done.length} moves`);
  }
  assert.ok(done.length >= 1, "the person moved");
  const run = await page.evaluate(() => {
    const r = window.epikePage.app.run;
    return { done: r.done, outcome: r.record.outcome, steps: r.steps, events: r.events, team: r.team, seed: r.seed };
  });
  assert.ok(run.done, "the run ended");
  assert.equal(await page.textContent("#outcome"), "The run has ended", "the outcome is not told");
  assert.ok(new URL(page.url()).searchParams.get("hidden") === "1", "the link keeps the mode");
  await screenshot(page, "hidden-mode");

  // The session file.
  const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download-session")]);
  const session = JSON.parse(await readFile(await download.path(), "utf8"));
  assert.equal(session.format, "epike-session/1");
  assert.equal(session.hidden, true);
  assert.equal(session.case.id, "breakfast/case1");
  assert.deepEqual(session.team, run.team);
  assert.equal(session.seed, run.seed);
  assert.deepEqual(session.character, info);
  assert.equal(session.moves.length, done.length, "one move per click");
  let last = -1;
  session.moves.forEach((m, i) => {
    const want = done[i];
    assert.equal(m.n, i + 1);
    assert.equal(m.kind, want.kind, `move ${i + 1}'s kind`);
    assert.equal(m.action, want.action, `move ${i + 1}'s action`);
    assert.equal(m.words, want.words, `move ${i + 1}'s words`);
    assert.equal(m.agent, info.name);
    assert.ok(m.at_ms > last, "moves in time order");
    last = m.at_ms;
    assert.ok(m.think_ms >= 100 && m.think_ms <= m.at_ms, `move ${i + 1} thought ${m.think_ms} ms`);
    assert.equal(m.shown.step, want.position, "the step shown at the move");
    assert.equal(m.shown.of, "agent");
    assert.equal(m.shown.agent, info.name);
    assert.deepEqual(m.shown.perspective, [info.name], "the character's own perspective");
    assert.match(m.shown.screen.model_title, new RegExp(`as ${info.label}`));
    assert.ok(m.shown.screen.transcript.length >= 1 && m.shown.screen.turn.length > 0, "the words on screen");
    assert.ok(!m.shown.screen.transcript.some((l) => /the true world/i.test(l)));
  });
  assert.deepEqual(session.outcome.done, true);
  assert.equal(session.outcome.outcome, run.outcome);
  assert.equal(session.outcome.steps, run.steps);
  assert.deepEqual(session.events, run.events);
  assert.ok(session.duration_ms >= last);

  // Off again: the truth is back (so the checks above can fail).
  await page.uncheck("#hidden-mode");
  await settled();
  const shown = await leaks(info);
  for (const leak of ["the tree tab", "the real-situation choice", "#case-description (the case's own words tell the truth)"]) assert.ok(shown.includes(leak), `the truth shows again (${leak}): ${shown.join("; ")}`);
  assert.equal(new URL(page.url()).searchParams.get("hidden"), null, "the link drops the mode");
  assert.deepEqual(problems, [], "no console or page errors");
});
