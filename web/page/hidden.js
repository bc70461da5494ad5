// Playing without seeing the truth: a hidden-information mode for a person
// who plays an agent of the team (a user study's participant). On, the
// person sees only what their character believes and observes: the model
// view shows the character's own state from its own perspective (no true
// world, no choice of whose state, no other perspective), the transcript
// only the steps taken (executions and communication) and the character's
// own changes of belief (no other agent's decisions, no Why panel, no
// scores, no outcome), and the search tree, comparison, editor and the
// case's description (which tells the truth) are gone. Turned on by the
// link (`&hidden=1`, web/lib/url.js) or the setting drawn here; what the
// page draws asks `hiddenOn()` (web/page/run.js, run-panel.js). The
// session is recorded by web/page/session-log.js.

import { $, h } from "../lib/dom.js";
import { decode } from "../lib/url.js";
import { store, currentCase } from "./app.js";
import { setTab } from "./tabs.js";

const app = store.state;

/** The tabs kept in hidden mode (the others show the truth or the robot's reasoning). */
const KEPT_TABS = new Set(["run"]);

/** Is the hidden-information mode on? */
export function hiddenOn() {
  return Boolean(app.hidden);
}

/** The agent a person plays in `run` ({name, label, colour} of the case), or null. */
export function characterOf(run) {
  const c = currentCase();
  if (!run || !c || !c.info) return null;
  const i = run.team.indexOf("human");
  return i >= 0 ? c.info.agents[i] || null : null;
}

/** Hide what the mode hides (again: opening a case shows every tab). */
function apply() {
  const on = hiddenOn();
  document.body.classList.toggle("hidden-info", on);
  if (on) document.body.dataset.hidden = "true";
  else delete document.body.dataset.hidden;
  if (app.mode === "case") for (const t of document.querySelectorAll(".tab")) t.hidden = on && !KEPT_TABS.has(t.dataset.tab);
  if (on && !KEPT_TABS.has(app.tab)) setTab("run");
  const box = $("hidden-mode");
  if (box) box.checked = on;
  const note = $("hidden-note");
  if (note) {
    const who = characterOf(app.run);
    note.hidden = !on;
    note.textContent = who
      ? `You play ${who.label}. You see only what ${who.label} believes and observes: not the real situation, nor what the others think or decide.`
      : "Hidden information: choose “me (you play)” for an agent of the team; you will see only what that agent believes and observes.";
  }
}

/** The link's `hidden` follows the mode (the rest of the link is main.js's: lib/url.js keeps it). */
function writeLink(on) {
  const u = new URL(location.href);
  if (on) u.searchParams.set("hidden", "1");
  else u.searchParams.delete("hidden");
  if (u.href !== location.href) history.replaceState(null, "", u);
}

/**
 * Turn the mode on or off; `redraw()` draws the run again (the page's
 * `run.js` passes its own: the run panel and the shown state).
 */
export async function setHidden(on, redraw) {
  store.update({ hidden: Boolean(on) });
  writeLink(Boolean(on));
  apply();
  if (redraw) await redraw();
}

/**
 * Install the mode: read the link, draw the setting (in the run bar's
 * settings row) and the note (in the case panel), and keep hiding the
 * tabs when a case opens. `redraw()`: as for setHidden.
 */
export function installHidden(redraw) {
  store.update({ hidden: decode(location.search).hidden });
  const row = document.querySelector("#runbar .team-row");
  if (row && !$("hidden-mode")) {
    row.append(
      h(
        "label",
        { class: "hidden-setting", title: "Play as in a user study: you see only what your character believes and observes (the link keeps it: &hidden=1)" },
        h("input", { type: "checkbox", id: "hidden-mode", onchange: (event) => setHidden(event.target.checked, redraw) }),
        " Hide the truth",
      ),
    );
  }
  const panel = $("case");
  if (panel && !$("hidden-note")) panel.append(h("p", { id: "hidden-note", class: "hidden-note", hidden: true }));
  store.subscribe((state, patch) => {
    if ("mode" in patch || "caseId" in patch || "run" in patch || "tab" in patch) apply();
  });
  apply();
}
