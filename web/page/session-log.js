// The person's play session, recorded as it happens and offered as a JSON
// file by the "Download session" button (drawn here, beside "Run JSON"):
// each move with its time and the words on screen when it was made. The
// file's shape: web/lib/session-export.js. web/page/run.js tells this
// module when a run opens and when the person moves; web/page/run-panel.js
// when the person's turn is shown.

import { $, h, download, safeName } from "../lib/dom.js";
import { newSession, turnShown, recordMove, exportSession } from "../lib/session-export.js";
import { store, currentCase, views } from "./app.js";
import { hiddenOn, characterOf } from "./hidden.js";
import { showError } from "./errors.js";

const app = store.state;
let session = null;

/** A run opened (`replay`: the same run again from its events, e.g. after a restart: the session goes on). */
export function sessionOpened(run, { replay = false } = {}) {
  const c = currentCase();
  if (!c || !c.info) return;
  if (replay && session && session.caseId === c.id && session.seed === String(run.seed)) return;
  const s = app.settings;
  session = newSession({
    caseId: c.id,
    name: c.info.name || null,
    team: run.team,
    agents: c.info.agents,
    character: characterOf(run),
    seed: run.seed,
    iterations: run.iterations,
    max_steps: run.max_steps,
    patience: s.patience || 0,
    hidden: hiddenOn(),
    link: location.search,
    startedAt: new Date().toISOString(),
    t0: performance.now(),
  });
}

/** The person's turn is on screen now. */
export function sessionTurnShown() {
  if (session) turnShown(session, performance.now());
}

/** The text of the elements `selector` matches, one string each (spaces tidied). */
function texts(selector) {
  return [...document.querySelectorAll(selector)].map((e) => e.textContent.replace(/\s+/g, " ").trim()).filter(Boolean);
}

/** What the page shows now: the step, whose state from which perspective, and the words on screen. */
function shownNow() {
  const t = app.target || { of: "truth" };
  const one = (id) => ($(id) ? $(id).textContent.replace(/\s+/g, " ").trim() : "");
  return {
    step: app.position,
    steps: app.run ? app.run.steps : 0,
    of: t.of,
    agent: t.of === "agent" ? t.agent : null,
    perspective: views.model ? [...views.model.perspective] : [],
    screen: {
      position: one("position"),
      model_title: one("model-title"),
      view_caption: one("view-caption"),
      transcript: texts("#transcript > li"),
      turn: $("turn") && !$("turn").hidden ? one("turn") : "",
    },
  };
}

/** The person moves now: `move` {kind, agent, action, answer, words} (see lib/session-export.js). */
export function sessionMove(move) {
  if (!session) return;
  recordMove(session, performance.now(), { ...move, shown: shownNow() });
}

/** The session so far as the file's data (null before a run). */
export function sessionData() {
  return session ? exportSession(session, app.run, performance.now(), new Date().toISOString()) : null;
}

function downloadSession() {
  const data = sessionData();
  if (!data) return;
  try {
    const name = `${safeName(data.case.id)}-session-seed${data.seed}.json`;
    download(name, "application/json", JSON.stringify(data, null, 2) + "\n");
  } catch (e) {
    showError("Cannot download the session", e);
  }
}

/** Draw the "Download session" button (beside the run's JSON). */
export function installSessionLog() {
  if ($("download-session")) return;
  const button = h(
    "button",
    { type: "button", id: "download-session", title: "Your moves, their times and what the page showed at each, as JSON", onclick: () => downloadSession() },
    "Download session",
  );
  const after = $("download-run");
  if (after) after.after(button);
  else if ($("runbar")) $("runbar").append(button);
}
