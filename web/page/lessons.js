// Lessons (web/lessons/lessons.json, read and checked by web/lib/lessons.js):
// a card that walks through one case's run one step at a time. "Next" moves
// the run to the step's position (computing what is needed), shows the
// panel the step is about and checks that the run shows what the step
// says; when it no longer does (the behaviour changed), the card says so.
// Every lesson has a link (?lesson=ID, &lstep=K for its step K) and embeds
// on its own (&embed=1).

import { $, h } from "../lib/dom.js";
import { readLessons, checkStep } from "../lib/lessons.js";
import { settingsFrom } from "../lib/store.js";
import { store, views, fetchText } from "./app.js";
import { showError } from "./errors.js";
import { chooseCase } from "./open.js";
import { advance, goTo, openTree, isPersonTurn, setTarget } from "./run.js";
import { setTab } from "./tabs.js";
import { compareTeams } from "./compare.js";
import { allOf } from "./settings.js";
import { searching } from "./run-lock.js";

export const LESSONS_FILE = "lessons/lessons.json";
const app = store.state;

/** The lessons, once read: [{id, title, summary, caseId, team, seed, iterations, steps}]. */
let lessons = [];
let current = null; // {lesson, step, compare, working}

/** Where each panel is on the page (the element a step highlights). */
const PANEL_PARTS = {
  model: { id: "model-view", tab: "run", words: "Look at the belief model (right)." },
  transcript: { id: "transcript", tab: "run", words: "Look at the transcript." },
  why: { id: "decisions", tab: "run", words: "Look at Why: the decisions at this point." },
  tree: { id: "tree-view", tab: "tree", words: "Look at the search tree." },
  compare: { id: "compare", tab: "compare", words: "Look at EPike vs Pike." },
};

/** Read the lessons file (an error is shown, and there are no lessons). */
export async function loadLessons() {
  try {
    lessons = readLessons(JSON.parse(await fetchText(LESSONS_FILE)));
  } catch (e) {
    lessons = [];
    showError(`Cannot read ${LESSONS_FILE}`, e);
  }
  renderLessonList();
  return lessons;
}

export function lessonById(id) {
  return lessons.find((l) => l.id === id) || null;
}

/** A lesson's link (from the page's own address; `embed` to embed it). */
export function lessonLink(id, step = 0, embed = false) {
  const u = new URL(location.pathname, location.href);
  u.searchParams.set("lesson", id);
  if (step) u.searchParams.set("lstep", String(step));
  if (embed) u.searchParams.set("embed", "1");
  return u.pathname + u.search;
}

function renderLessonList() {
  $("lessons-list").replaceChildren(
    ...lessons.map((l) =>
      h(
        "li",
        { dataset: { lesson: l.id } },
        h("h3", {}, l.title),
        h("p", {}, l.summary),
        h(
          "p",
          { class: "row" },
          h("button", { type: "button", class: "primary lesson-start", dataset: { lesson: l.id }, onclick: () => startLesson(l.id) }, `Start (${l.steps.length} steps)`),
          h("a", { href: lessonLink(l.id), class: "lesson-own-link" }, "Its link"),
          h("a", { href: lessonLink(l.id, 0, true), class: "lesson-embed-link" }, "Embedded"),
        ),
      ),
    ),
  );
}

export function openLessons() {
  const d = $("lessons-dialog");
  if (!d.open) d.showModal();
}

/** Start lesson `id` at step `step` (0 first). False if there is no such lesson. */
export async function startLesson(id, step = 0) {
  const lesson = lessonById(id);
  if (!lesson) {
    showError("No such lesson", new Error(`${id} (the lessons are: ${lessons.map((l) => l.id).join(", ")})`));
    return false;
  }
  if ($("lessons-dialog").open) $("lessons-dialog").close();
  $("welcome").hidden = true;
  // One guide at a time: a running tour ends (as its End button does).
  if (!$("tour").hidden) $("tour-close").click();
  current = { lesson, step: -1, compare: null, working: false };
  document.body.classList.add("lesson-mode");
  $("lesson").hidden = false;
  await showStep(Math.max(0, Math.min(step, lesson.steps.length - 1)));
  return true;
}

export function closeLesson() {
  current = null;
  document.body.classList.remove("lesson-mode");
  delete document.body.dataset.lesson;
  delete document.body.dataset.lessonStep;
  delete document.body.dataset.lessonCheck;
  $("lesson").hidden = true;
  for (const el of document.querySelectorAll(".lesson-focus")) el.classList.remove("lesson-focus");
  store.update({ lesson: null });
}

/** Do the run's settings still say what the lesson asks? */
function lessonRunOpen(lesson) {
  const s = app.settings;
  const d = app.limits.run.defaults;
  return app.mode === "case" && app.caseId === lesson.caseId && app.run && s.team.join(",") === lesson.team.join(",") && s.seed === lesson.seed && s.iterations === lesson.iterations && s.max_steps === d.max_steps && !s.patience && !s.timeLimit;
}

/** Open the lesson's case with its team, seed and budget (and the defaults for the rest). */
async function openLessonRun(lesson) {
  const c = app.cases.get(lesson.caseId);
  if (!c || !c.info) throw new Error(`the lesson's case ${lesson.caseId} is not in the registry`);
  if (c.info.agents.length !== lesson.team.length) throw new Error(`the lesson names ${lesson.team.length} agents; ${lesson.caseId} has ${c.info.agents.length}`);
  const d = app.limits.run.defaults;
  store.update({ settings: settingsFrom({ team: lesson.team, iterations: lesson.iterations, seed: lesson.seed, max_steps: d.max_steps, patience: 0, timeLimit: 0 }, app.limits.run) });
  if (!(await chooseCase(lesson.caseId, { team: lesson.team, iterations: lesson.iterations, seed: lesson.seed, maxSteps: d.max_steps }))) throw new Error(`cannot open ${lesson.caseId}`);
}

/**
 * A model step's state: the real situation (no `state`), or an agent's own
 * (its view of its beliefs), seen along `view` when the step names one.
 */
async function showModelState(step) {
  const target = step.state ? { of: "agent", agent: step.state } : { of: "truth" };
  const shown = app.target;
  if (shown.of !== target.of || shown.agent !== target.agent) await setTarget(target);
  const chain = step.view || (step.state ? [step.state] : []);
  const now = views.model.perspective;
  if (chain.length !== now.length || chain.some((a, i) => a !== now[i])) await views.model.setPerspective(chain);
}

/** Compute the run until it has `need` steps (or ends, or a person must act). */
async function computeTo(need) {
  while (app.run && !app.run.done && !isPersonTurn(app.run) && app.run.steps < need) {
    const before = app.run.steps;
    store.update({ position: app.run.steps });
    await advance(false);
    if (!app.run || app.run.steps === before) break;
  }
}

function setButtons() {
  const busy = !current || current.working || searching();
  $("lesson-back").disabled = busy || current.step <= 0;
  $("lesson-next").disabled = busy;
  if (current) $("lesson-next").textContent = current.step >= current.lesson.steps.length - 1 ? "Finish" : "Next ▶";
}

/** Show step `k` of the current lesson: move the run, show the panel, check the step. */
export async function showStep(k) {
  if (!current) return;
  const { lesson } = current;
  const step = lesson.steps[k];
  current.step = k;
  current.working = true;
  current.compare = null;
  const mine = current;
  document.body.dataset.lesson = lesson.id;
  document.body.dataset.lessonStep = String(k);
  document.body.dataset.lessonCheck = "working";
  $("lesson").dataset.check = "working";
  $("lesson-title").textContent = lesson.title;
  $("lesson-count").textContent = `Step ${k + 1} of ${lesson.steps.length}`;
  $("lesson-text").textContent = step.text;
  $("lesson-look").textContent = PANEL_PARTS[step.panel].words;
  $("lesson-check").textContent = "The run is moving to this step…";
  $("lesson-link").href = lessonLink(lesson.id, k);
  setButtons();
  let problems;
  try {
    if (!lessonRunOpen(lesson)) await openLessonRun(lesson);
    // Why and a tree are about the decisions asked for before the next step: compute it.
    const target = step.position === "end" ? Infinity : step.position;
    const need = step.panel === "why" || step.panel === "tree" ? target + 1 : target;
    if (step.position === "end" && !app.run.done) {
      store.update({ position: app.run.steps });
      await advance(true);
    } else await computeTo(need);
    if (current !== mine) return;
    await goTo(step.position === "end" ? app.run.steps : step.position);
    const part = PANEL_PARTS[step.panel];
    if (step.panel === "tree") await openTree(step.decision, {});
    else setTab(part.tab);
    if (step.panel === "model") await showModelState(step);
    if (step.panel === "compare") {
      // A compare step is about the EPike team against the Pike team (the selects' defaults).
      const n = lesson.team.length;
      $("compare-left").value = allOf(n, "epike").join(",");
      $("compare-right").value = allOf(n, "pike").join(",");
      current.compare = await compareTeams();
    }
    if (current !== mine) return;
    for (const el of document.querySelectorAll(".lesson-focus")) el.classList.remove("lesson-focus");
    const el = $(part.id);
    el.classList.add("lesson-focus");
    if (!document.body.classList.contains("embed")) {
      // Not under the card: it sticks at the top (at the bottom on a phone, below the header).
      const card = $("lesson");
      const height = card.getBoundingClientRect().height + 12;
      const docked = getComputedStyle(card).position === "fixed";
      el.style.scrollMarginTop = docked ? "5.5rem" : `${height}px`;
      el.style.scrollMarginBottom = docked ? `${height}px` : "0px";
      el.scrollIntoView({ block: "nearest" });
    }
    problems = checkStep(step, app.run, app.position, current.compare);
  } catch (e) {
    problems = [e.message || String(e)];
  }
  if (current !== mine) return;
  current.working = false;
  const ok = problems.length === 0;
  document.body.dataset.lessonCheck = ok ? "ok" : "stale";
  $("lesson").dataset.check = ok ? "ok" : "stale";
  $("lesson-check").replaceChildren(
    ok
      ? "✓ The run shows what this step describes."
      : h("span", {}, "⚠ This lesson no longer matches the run: ", problems.join("; "), ". The behaviour changed since it was written."),
  );
  store.update({ lesson: { id: lesson.id, step: k } });
  setButtons();
}

/** The lesson's next step (or its end). */
export function lessonNext() {
  if (!current || current.working) return;
  if (current.step >= current.lesson.steps.length - 1) closeLesson();
  else showStep(current.step + 1);
}

export function lessonBack() {
  if (!current || current.working || current.step <= 0) return;
  showStep(current.step - 1);
}

/** Install the lesson card's buttons. */
export function installLessons() {
  $("lessons-open").addEventListener("click", () => openLessons());
  $("lesson-next").addEventListener("click", () => lessonNext());
  $("lesson-back").addEventListener("click", () => lessonBack());
  $("lesson-close").addEventListener("click", () => closeLesson());
  document.addEventListener("epike:unlocked", () => current && setButtons());
  // Another case chosen (not by the lesson): the lesson ends.
  store.subscribe((state, patch) => {
    if (current && !current.working && "caseId" in patch && patch.caseId !== current.lesson.caseId) closeLesson();
  });
}
