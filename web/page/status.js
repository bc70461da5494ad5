// The status line: ready, or (after a moment) "Working…" with the search's
// or the batch's progress and a Cancel; a short note after a cancel.

import { $ } from "../lib/dom.js";
import { core, layout, store } from "./app.js";

/** How long a call runs before the page offers to cancel it (ms). */
const SHOW_BUSY_AFTER = 300;

let busyTimer = null;

// The status line is updated on every change of the workers' state (a few
// times a step): only what differs is written, so that a step does not
// redraw the line (nor re-annotate it, page/glossary.js) to say the same.
const setText = (el, text) => {
  if (el.textContent !== text) el.textContent = text;
};
const setHidden = (el, hidden) => {
  if (el.hidden !== hidden) el.hidden = hidden;
};

/** The batch of seeds while it runs (it is busy between its calls too), else null. */
export function runningBatch() {
  const batch = store.state.batch;
  return batch && batch.state === "running" ? batch : null;
}

export function updateStatus() {
  const batch = runningBatch();
  const busy = core.busy || layout.busy || batch !== null;
  const progress = core.progress || layout.progress;
  const bar = $("progress");
  const text = $("progress-text");
  if (batch) {
    // The bar counts the batch's runs; the text says which and how far its search is.
    bar.max = batch.n * batch.teams.length;
    bar.value = batch.teams.reduce((k, t) => k + t.results.length, 0);
    const search = progress && progress.total > 0 && progress.phase !== "replay" ? ` · ${progress.done}/${progress.total} iterations` : "";
    setText(text, `Batch: seed ${batch.seed + 1} of ${batch.n}, ${batch.teams[batch.team].name}${search}`);
  } else if (progress && Number.isFinite(progress.total) && progress.total > 0) {
    bar.max = progress.total;
    bar.value = progress.done ?? 0;
    const what = progress.phase === "replay" ? "Replaying" : "Searching";
    setText(text, `${what}: step ${(progress.steps ?? 0) + 1}, decision #${progress.decision ?? 0}, ${progress.done}/${progress.total} iterations`);
  } else {
    if (bar.hasAttribute("value")) bar.removeAttribute("value");
    setText(text, "");
  }
  if (busy && !busyTimer) {
    busyTimer = setTimeout(() => {
      if (core.busy || layout.busy || runningBatch()) {
        setText($("status"), "Working…");
        bar.hidden = false;
        text.hidden = false;
        $("cancel").hidden = false;
        document.body.dataset.busy = "true";
      }
    }, SHOW_BUSY_AFTER);
  }
  if (!busy) {
    clearTimeout(busyTimer);
    busyTimer = null;
    setHidden(bar, true);
    setHidden(text, true);
    setHidden($("cancel"), true);
    if ("busy" in document.body.dataset) delete document.body.dataset.busy;
    setText($("status"), readyText());
  }
  // For what follows the core's work (page/run-lock.js).
  document.dispatchEvent(new CustomEvent("epike:status"));
}

function readyText() {
  if (!core.ready || !layout.ready) return "Starting…";
  const v = core.info && core.info.version ? `epike ${core.info.version}` : "epike";
  const g = layout.info && layout.info.graphviz ? ` · Graphviz ${layout.info.graphviz}` : "";
  return `${v} (WebAssembly)${g} · ready`;
}

/** A note in the status line for a few seconds. */
export function flash(text) {
  $("position").dataset.flash = text;
  $("status").textContent = text;
  setTimeout(() => updateStatus(), 3000);
}
