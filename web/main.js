// The page's wiring: it makes the views, connects the page's controls to
// the modules of page/ (one concept each: the chooser, the open run and
// its panel, the settings, compare and batch, the editor, the status line,
// errors, tabs; the course: tour, lessons, glossary, shortcuts; the run
// lock and waiting after success), derives the URL from the store, and starts. The page talks
// only to two workers (page/app.js): the core (epike wasm, worker.js) and
// the layout (Graphviz, layout-worker.js). Every text that comes from a
// file or a person is put in the page with textContent or DOM APIs, never
// as HTML.
//
// The state lives in one store (lib/store.js); the URL is derived from it
// (lib/url.js: case, team, budget, seed, step, shown state, tree node,
// perspective; a person's moves as events), so a link reproduces the view:
// runs are deterministic, and the page replays them.

import { $, download, safeName } from "./lib/dom.js";
import { encode, decode } from "./lib/url.js";
import { ModelView } from "./views/model-view.js";
import { TreeView } from "./views/tree-view.js";
import { BatchView } from "./views/batch-view.js";
import { core, layout, store, views, config } from "./page/app.js";
import { showError } from "./page/errors.js";
import { updateStatus, flash } from "./page/status.js";
import { loadIndex } from "./page/chooser.js";
import { startRun, advance, goTo, openTree, selectNode, redrawRun } from "./page/run.js";
import { readSettings, settingsChanged } from "./page/settings.js";
import { compareTeams, runBatch, cancelBatch } from "./page/compare.js";
import { editorInput, checkEditor, editorLoad, editorOpenFile, editorDownload, editorRevert } from "./page/editor.js";
import { openModelFile, followUrl } from "./page/open.js";
import { setTab, installTabKeys } from "./page/tabs.js";
import { installTour, startTour, dismissWelcome, tourSeen } from "./page/tour.js";
import { installLessons, loadLessons, startLesson, openLessons } from "./page/lessons.js";
import { installGlossary, openGlossary } from "./page/glossary.js";
import { installShortcuts } from "./page/shortcuts.js";
import { installRunLock } from "./page/run-lock.js";
import { installAutoWait } from "./page/auto-wait.js";
import { installEmbed, embedUrlChanged, embedReady } from "./page/embed.js";
import { installHidden } from "./page/hidden.js";
import { installSessionLog } from "./page/session-log.js";

const app = store.state;
/** The link the page was opened with; the URL follows the store once it is followed. */
const opened = location.search;
const embed = new URLSearchParams(opened).get("embed") === "1";
let followed = false;

// ------------------------------------------------------------ views --

views.model = new ModelView($("model-view"), { core, layout, showError, onChange: () => store.update({ perspective: views.model.perspective }) });
views.tree = new TreeView($("tree-view"), {
  core,
  showError,
  onSelect: (n) => selectNode(n),
  onChange: () => writeUrl(),
  labels: () => store.state.limits?.labels,
});
views.batch = new BatchView($("batch-view"));

// ------------------------------------------------------------ the URL --

/** What the URL says about the store: a link to this view. */
function link() {
  if (app.mode === "model" && app.modelEntry) return { model: app.modelEntry.file };
  if (app.mode !== "case" || !app.caseId || !app.run) return null;
  const moved = app.run.team.includes("human") && app.run.events.some((e) => e.event !== "advance");
  const defaultMaxSteps = app.limits ? app.limits.run.defaults.max_steps : null;
  return { caseId: app.caseId, settings: config(), defaultMaxSteps, position: app.position, events: moved ? app.run.events : null, target: app.target, perspective: app.perspective, tab: app.tab, lesson: app.lesson };
}

/** The URL from the store now (not while a run is replayed after a restart). */
function writeUrlNow() {
  urlQueued = false;
  clearTimeout(urlTimer);
  // While a run opens (or after it failed to), the URL keeps the last run's link.
  if (app.restoring || !followed || (app.mode === "case" && !app.run)) return;
  const u = new URL(location.href);
  u.search = encode(link(), u.search);
  if (embed) embedUrlChanged(u);
  if (u.href !== location.href) history.replaceState(null, "", u);
}

/**
 * Longest a change of the store waits for the workers before the URL
 * follows it, ms. Writing the URL (history.replaceState) takes Chromium
 * milliseconds, so it is not done between a step's worker calls, where it
 * would hold back the next call: the URL follows once the workers are
 * idle (the step drawn), or after this long (a long search, a batch).
 */
const URL_WAIT_MS = 500;
const workersBusy = () => core.busy || layout.busy;

let urlQueued = false;
let urlTimer = null;
/** Write the URL if it waits and no worker call runs: after this task (the next call of a step is posted in it). */
function writeUrlWhenIdle() {
  setTimeout(() => urlQueued && !workersBusy() && writeUrlNow(), 0);
}
/** The URL follows the store: once for the changes of a turn of the event loop, when the workers are idle. */
function writeUrl() {
  if (urlQueued) return;
  urlQueued = true;
  urlTimer = setTimeout(writeUrlNow, URL_WAIT_MS);
  writeUrlWhenIdle();
}
store.subscribe(writeUrl);
/** A worker answered: the URL may follow now. */
function workersAnswered() {
  if (urlQueued && !workersBusy()) writeUrlWhenIdle();
}
core.addEventListener("state", workersAnswered);
layout.addEventListener("state", workersAnswered);

// ------------------------------------------------------------ status --

core.addEventListener("state", updateStatus);
layout.addEventListener("state", updateStatus);

$("cancel").addEventListener("click", () => {
  if (app.batch && app.batch.state === "running") cancelBatch();
  else if (core.busy) core.cancel();
  if (layout.busy) layout.cancel();
});

// A new core worker has none of the old one's models and runs: replay the
// run from its events (the same seed gives the same run), then show the
// same state again.
core.addEventListener("restart", async (event) => {
  const cancelled = event.detail.reason === "cancelled";
  const note = app.cancelNote;
  store.update({ cancelNote: null });
  if (!cancelled) showError("The core restarted", new Error(event.detail.reason));
  views.model.forget();
  if (app.mode === "model" && app.modelEntry) {
    await openModelFile(app.modelEntry, { keep: true });
    return;
  }
  const run = app.run;
  if (!run || app.restoring) {
    // A cancelled replay: start the run afresh.
    store.update({ restoring: false });
    if (app.caseId) await startRun({});
    return;
  }
  store.update({ restoring: true });
  try {
    await startRun({ events: run.events, position: Math.min(app.position, run.steps), keepTarget: true });
  } finally {
    store.update({ restoring: false });
  }
  if (cancelled) flash(note || "Cancelled: the run is back where it was before that search.");
});

// ------------------------------------------------------------ controls --

$("step").addEventListener("click", () => advance(false));
$("to-end").addEventListener("click", () => advance(true));
$("back").addEventListener("click", () => goTo(app.position - 1));
$("to-start").addEventListener("click", () => goTo(0));
$("reset").addEventListener("click", () => startRun({}));
for (const id of ["iterations", "seed", "max-steps", "time-limit"]) $(id).addEventListener("input", () => readSettings());
for (const id of ["iterations", "seed", "max-steps", "patience"]) $(id).addEventListener("change", () => settingsChanged());

$("tree-decision").addEventListener("change", () => {
  const v = $("tree-decision").value;
  if (v !== "") openTree(Number(v), {});
});
$("tree-min-visits").addEventListener("change", () => {
  if (views.tree.data) openTree(views.tree.data.decision, {});
});

for (const t of document.querySelectorAll(".tab")) t.addEventListener("click", () => setTab(t.dataset.tab));

$("compare-run").addEventListener("click", () => compareTeams());
$("compare-seeds").addEventListener("click", () => runBatch());
$("compare-seeds-cancel").addEventListener("click", () => cancelBatch());
$("compare-batch-size").addEventListener("change", () => views.batch.label());
views.batch.label();

$("editor").addEventListener("input", () => editorInput());
$("editor-validate").addEventListener("click", () => checkEditor());
$("editor-load").addEventListener("click", () => editorLoad());
$("editor-file").addEventListener("change", (event) => editorOpenFile(event.target));
$("editor-download").addEventListener("click", () => editorDownload());
$("editor-revert").addEventListener("click", () => editorRevert());

$("copy-link").addEventListener("click", async () => {
  writeUrlNow();
  try {
    await navigator.clipboard.writeText(location.href);
    flash("Link copied: it opens this case, team, seed and step.");
  } catch {
    flash(location.href);
  }
});

$("download-run").addEventListener("click", async () => {
  if (!app.run) return;
  const c = config();
  const name = `${safeName(app.caseId)}-${c.team.join("-")}-seed${c.seed}.json`;
  try {
    // The whole record, exactly as `epike run --json` prints it (the page keeps only its parts).
    download(name, "application/json", (await core.call("run_record_json", [app.run.handle])) + "\n");
  } catch (e) {
    showError("Cannot download the run", e);
  }
});

// ------------------------------------------------------------ the course --

installTabKeys(document.querySelector(".tabs[role=tablist]"));
installRunLock();
installAutoWait();
installHidden(() => redrawRun());
installSessionLog();
installTour();
installLessons();
installShortcuts({ glossary: () => openGlossary(), tour: () => startTour() });
$("welcome-tour").addEventListener("click", () => startTour());
$("welcome-lesson").addEventListener("click", () => startLesson("case1"));
$("welcome-lessons").addEventListener("click", () => openLessons());
$("welcome-dismiss").addEventListener("click", () => dismissWelcome());
// The welcome note is for the first screen: once a case or model is open it goes (it comes back on the next first visit).
store.subscribe((state, patch) => {
  if ("caseId" in patch || "modelEntry" in patch) $("welcome").hidden = true;
});
for (const d of document.querySelectorAll("dialog.course-dialog")) {
  // The close button, or a click on the backdrop (outside the dialog's box), closes it.
  d.addEventListener("click", (event) => {
    if (event.target.closest("[data-close]") || event.target === d) d.close();
  });
}

// ------------------------------------------------------------ start --

async function main() {
  if (embed) installEmbed();
  // boot.js found that the page cannot run here (e.g. no WebAssembly): its message stays.
  if (document.documentElement.dataset.boot === "failed") return;
  // The start-up message (boot.js) hears how far the start got.
  bootReport({ state: "running" });
  core.whenReady.then(() => bootReport({ state: "part", part: "core" }), () => {});
  layout.whenReady.then(() => bootReport({ state: "part", part: "layout" }), () => {});
  try {
    await Promise.all([core.whenReady, layout.whenReady]);
  } catch (e) {
    $("status").textContent = "Failed to start";
    bootReport({ state: "failed", message: e && e.message ? e.message : String(e) });
    // Without boot.js (it did not load) the error area says it.
    if (!document.documentElement.hasAttribute("data-boot")) showError("The page cannot start (was ./build.sh web run?)", e);
    return;
  }
  bootReport({ state: "ready" });
  $("boot").hidden = true; // also without boot.js
  updateStatus();
  try {
    await loadIndex();
  } catch (e) {
    showError("Cannot list the cases", e);
    return;
  }
  views.tree.clear();
  installGlossary(app.limits ? app.limits.labels : null);
  await loadLessons();
  const start = decode(opened);
  if (!embed && !tourSeen() && !start.lesson && !start.caseId && !start.model) $("welcome").hidden = false;
  if (start.lesson) {
    if (!(await startLesson(start.lesson.id, start.lesson.step))) await followUrl(opened);
  } else {
    await followUrl(opened);
  }
  followed = true;
  if (link()) writeUrlNow();
  document.body.dataset.ready = "true";
  if (embed) embedReady();
}

/** Tell the start-up message (boot.js) how far the start got. */
function bootReport(detail) {
  document.dispatchEvent(new CustomEvent("epike:boot", { detail }));
}

main();
