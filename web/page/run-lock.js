// While the core computes a run (the open one: a search, a replay, a
// person's move and the team's reply; or a comparison's, or a batch of
// seeds from its first run to its last), the buttons that would ask it for more —
// Step, Run to end, Reset and the lesson's Next — are disabled, and so
// are their shortcuts (web/page/shortcuts.js presses only enabled
// buttons). Afterwards they are what the run panel makes them. The body
// carries data-searching="true" meanwhile.

import { $ } from "../lib/dom.js";
import { core, store } from "./app.js";
import { isPersonTurn } from "./run.js";
import { runningBatch } from "./status.js";

/** The core's methods that compute a run (web/worker.js). */
const RUN_METHODS = new Set(["open_run", "run_advance", "run_act", "run_answer", "run_truncate"]);
const LOCKED = ["step", "to-end", "reset", "lesson-next", "lesson-back"];

/** Is the core computing a run (the open one, a comparison's, a batch's)? */
export function searching() {
  return runningBatch() !== null || [...core.pending.values()].some((c) => RUN_METHODS.has(c.method));
}

/** What Step and Run to end are when no search runs (as the run panel draws them). */
function stuck() {
  const run = store.state.run;
  if (!run) return true;
  return store.state.position === run.steps && (run.done || isPersonTurn(run));
}

let locked = false;
/** Lock or unlock the buttons for the core's state now. */
export function applyRunLock() {
  const now = searching();
  if (now) {
    for (const id of LOCKED) $(id).disabled = true;
    document.body.dataset.searching = "true";
  } else if (locked) {
    const s = stuck();
    $("step").disabled = s;
    $("to-end").disabled = s;
    $("reset").disabled = false;
    delete document.body.dataset.searching;
  }
  locked = now;
  // The lesson's buttons are the lesson's to draw when no search runs.
  if (!now) document.dispatchEvent(new CustomEvent("epike:unlocked"));
}

/** Follow the core's state; a redraw of the run panel while a search runs is locked again. */
export function installRunLock() {
  core.addEventListener("state", applyRunLock);
  // The status line is redrawn when a batch starts, moves on and ends.
  document.addEventListener("epike:status", applyRunLock);
  store.subscribe(() => {
    if (locked) queueMicrotask(applyRunLock);
  });
}
