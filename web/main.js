// The page: case chooser, team and budget, the stepper with the transcript
// and a person's turn, the decisions ("why"), the search-tree explorer, the
// belief-model view with the formula box, EPike vs Pike side by side, and
// the case editor. It talks only to two workers (worker-client.js): the
// core (epike wasm, worker.js) and the layout (Graphviz, layout-worker.js);
// no wasm runs on this thread. Every text that comes from a file or a
// person is put in the page with textContent or DOM APIs, never as HTML.
//
// The view state lives in the URL (case, team, budget, seed, step, shown
// state, tree node, perspective; a person's moves as events), so a link
// reproduces it: runs are deterministic, and the page replays them.

import { WorkerClient } from "./worker-client.js";
import { $, h, fill, download, safeName, thinks, score } from "./lib/dom.js";
import { ModelView } from "./views/model-view.js";
import { TreeView } from "./views/tree-view.js";
import { batchChart, seedTables } from "./views/batch-view.js";

/** Largest case or model file the page sends to the core (the core's own limit, src/files). */
const MAX_FILE_BYTES = 4 << 20;
/** How long a call runs before the page offers to cancel it (ms). */
const SHOW_BUSY_AFTER = 300;
const CASE_INDEX = "domains/index.json";
const MODEL_INDEX = "domains/models/index.json";
const EDITOR_KEY = "epike.editor.v1";
const CUSTOM_ID = "yours";

const core = new WorkerClient("./worker.js", "epike");
const layout = new WorkerClient("./layout-worker.js", "layout");

const params = new URL(location.href).searchParams;
const embed = params.get("embed") === "1";

const app = {
  families: [], // [{id, name, description}]
  cases: new Map(), // id -> {id, family, file, text, info, error}
  models: [], // domains/models/index.json entries
  mode: null, // "case" | "model"
  caseId: null,
  run: null, // the open run's data
  position: 0, // the step shown (0: the start)
  target: { of: "truth" }, // {of: truth} | {of: agent, agent} | {of: node, decision, node}
  tab: "run",
  batch: null, // the batch of seeds on the compare tab (runBatch)
  seq: 0, // increases with every new run: late replies of older runs are dropped
  restoring: false,
};
// For the browser tests and for people poking at the page from the console.
window.epikePage = { core, layout, app };
// (the views are added below, once made)

// ------------------------------------------------------------ errors --

/** Show an error (a WorkerError's data or any Error) in the error area. */
function showError(title, err) {
  const data = err && err.data ? err.data : { message: err && err.message ? err.message : String(err) };
  if (data.kind === "cancelled" || data.kind === "restarted") return;
  const box = $("errors");
  const item = h(
    "article",
    { class: "error" },
    h("h3", {}, title),
    data.location ? h("p", { class: "location" }, h("span", { class: "k" }, "Where: "), h("code", {}, data.location)) : null,
    h("p", { class: "message" }, data.message || "unknown error"),
    data.caret ? h("pre", { class: "caret" }, data.caret) : null,
    h("button", { type: "button", class: "dismiss", onclick: () => dismiss(item) }, "Dismiss"),
  );
  box.prepend(item);
  while (box.children.length > 5) box.lastElementChild.remove();
  box.hidden = false;
}

function dismiss(item) {
  item.remove();
  if (!$("errors").children.length) $("errors").hidden = true;
}

function clearErrors() {
  $("errors").replaceChildren();
  $("errors").hidden = true;
}

const modelView = new ModelView({ core, layout, showError, onChange: () => writeUrl() });
const treeView = new TreeView({ core, showError, onSelect: (n) => selectNode(n), onChange: () => writeUrl() });
Object.assign(window.epikePage, { modelView, treeView });

// ------------------------------------------------------------ status --

let busyTimer = null;
/** What a cancel stopped, when it was not a search of the open run (shown after the replay). */
let cancelNote = null;

/** The batch of seeds while it runs (it is busy between its calls too), else null. */
function runningBatch() {
  return app.batch && app.batch.state === "running" ? app.batch : null;
}

function updateStatus() {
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
    text.textContent = `Batch: seed ${batch.seed + 1} of ${batch.n}, ${batch.teams[batch.team].name}${search}`;
  } else if (progress && Number.isFinite(progress.total) && progress.total > 0) {
    bar.max = progress.total;
    bar.value = progress.done ?? 0;
    const what = progress.phase === "replay" ? "Replaying" : "Searching";
    text.textContent = `${what}: step ${(progress.steps ?? 0) + 1}, decision #${progress.decision ?? 0}, ${progress.done}/${progress.total} iterations`;
  } else {
    bar.removeAttribute("value");
    text.textContent = "";
  }
  if (busy && !busyTimer) {
    busyTimer = setTimeout(() => {
      if (core.busy || layout.busy || runningBatch()) {
        $("status").textContent = "Working…";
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
    bar.hidden = true;
    text.hidden = true;
    $("cancel").hidden = true;
    delete document.body.dataset.busy;
    $("status").textContent = readyText();
  }
}

function readyText() {
  if (!core.ready || !layout.ready) return "Starting…";
  const v = core.info && core.info.version ? `epike ${core.info.version}` : "epike";
  const g = layout.info && layout.info.graphviz ? ` · Graphviz ${layout.info.graphviz}` : "";
  return `${v} (WebAssembly)${g} · ready`;
}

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
  const note = cancelNote;
  cancelNote = null;
  if (!cancelled) showError("The core restarted", new Error(event.detail.reason));
  modelView.forget();
  if (app.mode === "model" && app.modelEntry) {
    await openModelFile(app.modelEntry, { keep: true });
    return;
  }
  const run = app.run;
  if (!run || app.restoring) {
    // A cancelled replay: start the run afresh.
    app.restoring = false;
    if (app.caseId) await startRun({});
    return;
  }
  app.restoring = true;
  const position = Math.min(app.position, run.steps);
  try {
    await startRun({ events: run.events, position, keepTarget: true });
  } finally {
    app.restoring = false;
  }
  if (cancelled) flash(note || "Cancelled: the run is back where it was before that search.");
});

function flash(text) {
  const p = $("position");
  p.dataset.flash = text;
  $("status").textContent = text;
  setTimeout(() => updateStatus(), 3000);
}

// ------------------------------------------------------------ chooser --

async function fetchText(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${response.statusText} (run ./build.sh web)`);
  return response.text();
}

async function loadIndex() {
  const text = await fetchText(CASE_INDEX);
  const index = await core.call("case_index", [text, CASE_INDEX]);
  app.families = index.families;
  const loaded = await Promise.all(
    index.cases.map(async (c) => {
      const entry = { ...c, text: null, info: null, error: null, registered: true };
      try {
        entry.text = await fetchText(`domains/${c.file.split("/").map(encodeURIComponent).join("/")}`);
        entry.info = await core.call("case_info", [entry.text, c.file, c.id]);
      } catch (e) {
        entry.error = e;
      }
      return entry;
    }),
  );
  for (const e of loaded) app.cases.set(e.id, e);
  try {
    app.randomLimits = await core.call("random_limits", []);
  } catch {
    app.randomLimits = null;
  }
  try {
    const models = JSON.parse(await fetchText(MODEL_INDEX));
    app.models = Array.isArray(models.models) ? models.models : [];
  } catch {
    app.models = [];
  }
  renderChooser();
}

function renderChooser() {
  const sections = app.families.map((f) => {
    const cases = [...app.cases.values()].filter((c) => c.family === f.id && c.registered);
    const random = f.id === "random" && app.randomLimits ? randomForm() : null;
    return h(
      "section",
      { class: "family", dataset: { family: f.id } },
      h("h3", {}, f.name),
      h("p", { class: "family-description" }, f.description),
      random,
      cases.length
        ? h("ul", { class: "case-list" }, cases.map((c) => h("li", {}, caseCard(c))))
        : random
          ? null
          : h("p", { class: "hint" }, "No cases in this family yet."),
    );
  });
  if (app.models.length) {
    sections.push(
      h(
        "section",
        { class: "family", dataset: { family: "models" } },
        h("h3", {}, "Belief models (pictures only)"),
        h("p", { class: "family-description" }, "Model files of docs/formats.md: one state to look at and ask about, no team to run."),
        h(
          "ul",
          { class: "case-list models" },
          app.models.map((m) =>
            h(
              "li",
              {},
              h(
                "button",
                { type: "button", class: "case-choice model-choice", dataset: { file: m.file }, onclick: () => openModelFile(m) },
                h("span", { class: "title" }, m.title || m.file),
                h("span", { class: "file" }, m.file),
              ),
            ),
          ),
        ),
      ),
    );
  }
  $("families").replaceChildren(...sections);
}

/** The random task generator's parameters, as a form. */
function randomForm() {
  const L = app.randomLimits;
  const d = L.defaults;
  const field = (name, label, value, lo, hi, title) =>
    h("label", { title }, `${label} `, h("input", { type: "number", id: `random-${name}`, min: lo, max: hi, value: String(value), required: true }));
  const form = h(
    "form",
    { class: "random-form", id: "random-form" },
    field("variables", "steps V", d.variables, L.variables[0], L.variables[1], "decision variables, one per step"),
    field("domain", "options per step", d.domain, L.domain[0], L.domain[1], "values per variable"),
    field("orderings", "orderings O", d.orderings, 0, 1000, "ordering constraints between time points of consecutive steps"),
    field("constraints", "constraints C", d.constraints, L.constraints[0], L.constraints[1], "constraints over pairs of steps"),
    field("diff", "differ on (Diff)", d.diff, L.diff[0], L.diff[1], "how many constraints the agents disagree on"),
    h(
      "label",
      { title: "who knows the truth about each constraint the agents differ on" },
      "knower ",
      h("select", { id: "random-knower" }, ...["random", "ego", "other"].map((k) => h("option", { value: k }, k))),
    ),
    h("label", {}, "seed ", h("input", { type: "text", id: "random-seed", value: String(d.seed), size: 6, inputmode: "numeric" })),
    h("button", { type: "submit", class: "primary" }, "Generate and open"),
  );
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const v = (k) => Number($(`random-${k}`).value);
    openRandom({ variables: v("variables"), domain: v("domain"), orderings: v("orderings"), constraints: v("constraints"), diff: v("diff"), knower: $("random-knower").value, seed: $("random-seed").value.trim() || "0" }, {});
  });
  return form;
}

const RANDOM_ID = /^random\/v(\d+)-d(\d+)-o(\d+)-c(\d+)-diff(\d+)(?:-k(ego|other))?-s(\d+)$/;

/** Generate a random task and open it (`opts` as for chooseCase). */
async function openRandom(params, opts) {
  let g;
  try {
    g = await core.call("generate_case", [params]);
  } catch (e) {
    showError("Cannot generate this task", e);
    return false;
  }
  try {
    const info = await core.call("case_info", [g.text, `${g.id}.json`, g.id]);
    app.cases.set(g.id, { id: g.id, family: "random", file: `${g.id}.json`, text: g.text, info, error: null, registered: false });
  } catch (e) {
    showError("The generated task does not load", e);
    return false;
  }
  return chooseCase(g.id, opts);
}

function caseCard(c) {
  const info = c.info;
  if (!info) {
    return h(
      "div",
      { class: "case-card" },
      h("button", { type: "button", class: "case-choice", dataset: { case: c.id }, disabled: true }, h("span", { class: "title" }, c.id), h("span", { class: "paragraph error-text" }, `Cannot load: ${c.error ? c.error.message : "?"}`)),
    );
  }
  const [first, ...rest] = info.description;
  return h(
    "div",
    { class: "case-card" },
    h(
      "button",
      { type: "button", class: "case-choice", dataset: { case: c.id }, onclick: () => chooseCase(c.id, {}) },
      h("span", { class: "title" }, info.name),
      first ? h("span", { class: "paragraph" }, first) : null,
      info.expected_behaviour ? h("span", { class: "expected" }, h("strong", {}, "Expected: "), info.expected_behaviour) : null,
      h("span", { class: "file" }, c.id),
    ),
    rest.length ? h("details", { class: "more" }, h("summary", {}, "More about this case"), rest.map((p) => h("p", {}, p))) : null,
  );
}

function markChosen() {
  for (const b of document.querySelectorAll(".case-choice")) {
    const on = app.mode === "case" ? b.dataset.case === app.caseId : app.modelEntry && b.dataset.file === app.modelEntry.file;
    if (on) b.setAttribute("aria-current", "true");
    else b.removeAttribute("aria-current");
  }
}

// ------------------------------------------------------------ the case --

function currentCase() {
  return app.cases.get(app.caseId) || null;
}

function renderCase() {
  const c = currentCase();
  const info = c.info;
  $("case").hidden = false;
  $("case-title").textContent = info.name;
  $("case-description").replaceChildren(...info.description.map((p) => h("p", {}, p)));
  $("case-expected").hidden = !info.expected_behaviour;
  $("case-expected").replaceChildren(h("strong", {}, "What EPike should do: "), info.expected_behaviour || "");
  $("chosen-case").textContent = ` — ${info.name}`;
  document.title = `${info.name} — Epistemic Pike`;
}

function kindsOf(n) {
  return Array.from({ length: n }, () => "epike");
}

/** The team controls: one select per agent. */
function renderTeam(team) {
  const info = currentCase().info;
  const selects = info.agents.map((a, i) => {
    const sel = h(
      "select",
      { id: `team-${a.name}`, dataset: { agent: a.name }, "aria-label": `${a.label} is played by`, onchange: () => settingsChanged() },
      h("option", { value: "epike" }, "EPike"),
      h("option", { value: "pike" }, "Pike"),
      h("option", { value: "me" }, "me (you play)"),
    );
    sel.value = team[i] || "epike";
    const swatch = h("span", { class: "swatch" }, a.name);
    swatch.style.backgroundColor = a.colour;
    return h("label", { class: "member" }, swatch, ` ${a.label}${a.name === info.ego ? " (asked first)" : ""}: `, sel);
  });
  $("team").replaceChildren(...selects);
  // Compare choices: every mix of EPike and Pike (up to 3 agents), or all-EPike and all-Pike.
  const n = info.agents.length;
  const teams = [];
  if (n <= 3) {
    for (let m = 0; m < 1 << n; m++) teams.push(info.agents.map((_, i) => (m & (1 << i) ? "pike" : "epike")));
  } else {
    teams.push(kindsOf(n), kindsOf(n).map(() => "pike"));
  }
  const name = (t) =>
    t.every((k) => k === "epike") ? "EPike team" : t.every((k) => k === "pike") ? "Pike team" : info.agents.map((a, i) => `${a.label} ${t[i] === "epike" ? "EPike" : "Pike"}`).join(", ");
  for (const [id, def] of [["compare-left", 0], ["compare-right", teams.length - 1]]) {
    const sel = $(id);
    sel.replaceChildren(...teams.map((t) => h("option", { value: t.join(",") }, name(t))));
    sel.value = teams[def].join(",");
  }
}

function readConfig() {
  const info = currentCase().info;
  const team = info.agents.map((a) => ($(`team-${a.name}`) ? $(`team-${a.name}`).value : "epike"));
  return {
    team,
    iterations: clampInt($("iterations").value, 1, 1000000, 1000),
    seed: /^\d{1,20}$/.test($("seed").value.trim()) ? $("seed").value.trim() : "0",
    max_steps: clampInt($("max-steps").value, 1, 1000, 40),
    ...(clampInt($("patience").value, 0, 100, 0) ? { patience: clampInt($("patience").value, 0, 100, 0) } : {}),
  };
}

function timeLimit() {
  return clampInt($("time-limit").value, 0, 3600000, 0);
}

function clampInt(v, lo, hi, d) {
  const n = Number(v);
  return Number.isInteger(n) && n >= lo && n <= hi ? n : d;
}

/** The controls changed: a new run, unless they still say what the open run is. */
function settingsChanged() {
  const run = app.run;
  if (run) {
    const c = readConfig();
    const team = run.team.map((k) => (k === "human" ? "me" : k));
    if (c.team.join(",") === team.join(",") && c.iterations === run.iterations && c.seed === run.seed && c.max_steps === run.max_steps && (c.patience ?? null) === (run.patience ?? null)) return;
  }
  startRun({});
}

/** Choose a case by id; `opts` may carry what a link asks for. */
async function chooseCase(id, opts) {
  const c = app.cases.get(id);
  if (!c || !c.info) return false;
  clearErrors();
  app.mode = "case";
  app.modelEntry = null;
  app.caseId = id;
  document.body.dataset.mode = "case";
  $("runbar").hidden = false;
  $("work").hidden = false;
  for (const t of document.querySelectorAll(".tab")) t.hidden = false;
  renderCase();
  const n = c.info.agents.length;
  const team = opts.team && opts.team.length === n ? opts.team : kindsOf(n);
  renderTeam(team);
  if (opts.iterations) $("iterations").value = String(opts.iterations);
  if (opts.seed !== undefined && opts.seed !== null) $("seed").value = String(opts.seed);
  if (opts.maxSteps) $("max-steps").value = String(opts.maxSteps);
  $("chooser").open = false;
  markChosen();
  forgetCompare();
  editorShowCase();
  modelView.setFormulas(
    c.info.checks.map((k) => ({
      text: k.formula,
      note: `at the start: ${k.actual}${k.actual === k.expect ? " (as the case expects)" : ` (the case expects ${k.expect})`}`,
      description: k.why,
    })),
    "The case's checks (click to evaluate on the shown state)",
  );
  treeView.clear();
  await startRun(opts);
  return true;
}

// ------------------------------------------------------------ the run --

function isPersonTurn(run) {
  return run && (run.status === "human_turn" || run.status === "needs_answer");
}

/** Close the open run (if any) and open a new one with the controls' settings. */
async function startRun({ events = null, position = null, decision = null, node = null, keepTarget = false, target = null, perspective = null }) {
  const c = currentCase();
  if (!c) return;
  const seq = ++app.seq;
  if (app.run) {
    const old = app.run.handle;
    app.run = null;
    core.call("close_run", [old]).catch(() => {});
  }
  const config = readConfig();
  let run;
  try {
    run = await core.call("open_run", [c.text, c.file, c.id, config, events, timeLimit()]);
    if (seq !== app.seq) return;
    // A link asks for a step (or a decision) not reached yet: step on to it.
    while (!run.done && !isPersonTurn(run) && ((position !== null && run.steps < position) || (decision !== null && run.record.decisions.length <= decision))) {
      run = await core.call("run_advance", [run.handle, false, timeLimit()]);
      if (seq !== app.seq) return;
    }
  } catch (e) {
    if (seq === app.seq) {
      if (e.kind !== "cancelled" && e.kind !== "restarted") showError(`Cannot run ${c.id}`, e);
    }
    return;
  }
  app.run = run;
  app.position = position === null ? 0 : Math.min(position, run.steps);
  if (!keepTarget) app.target = target || { of: "truth" };
  if (app.target.of === "node" && !run.trees.includes(app.target.decision)) app.target = { of: "truth" };
  renderRun();
  if (app.target.of === "node") {
    await openTree(app.target.decision, { select: app.target.node, perspective });
  } else {
    treeView.clear();
    fillTreeSelect();
    await showTarget({ perspective });
  }
  writeUrl();
}

async function advance(toEnd) {
  const run = app.run;
  if (!run) return;
  if (!toEnd && app.position < run.steps) {
    await goTo(app.position + 1);
    return;
  }
  if (toEnd && app.position < run.steps && (run.done || isPersonTurn(run))) {
    await goTo(run.steps);
    return;
  }
  if (run.done || isPersonTurn(run)) {
    await goTo(run.steps);
    return;
  }
  const seq = app.seq;
  try {
    const next = await core.call("run_advance", [run.handle, toEnd, timeLimit()]);
    if (seq !== app.seq) return;
    app.run = next;
  } catch (e) {
    if (seq === app.seq) showError("The step failed", e);
    return;
  }
  await goTo(app.run.steps);
}

async function goTo(p) {
  if (!app.run) return;
  app.position = Math.max(0, Math.min(p, app.run.steps));
  renderRun();
  // Stepping keeps the view (e.g. "what Robot believes") on the new state.
  if (app.target.of !== "node") await showTarget({ perspective: modelView.perspective.length ? modelView.perspective : null });
  writeUrl();
}

/** A person's action (`action` null: wait), then the team goes on until the person's next turn. */
/** A person's move (`run_act` or `run_answer`), then the automated agents' reply. */
async function personMoves(method, args, failure) {
  const run = app.run;
  const seq = app.seq;
  try {
    let next = await core.call(method, [run.handle, ...args]);
    if (seq !== app.seq) return;
    app.run = next;
    if (!next.done) next = await core.call("run_advance", [run.handle, true, timeLimit()]);
    if (seq !== app.seq) return;
    app.run = next;
  } catch (e) {
    if (seq === app.seq) showError(failure, e);
  }
  await goTo(app.run.steps);
}

function personActs(agent, action) {
  return personMoves("run_act", [agent, action], "Cannot take this action");
}

function personAnswers(answer) {
  return personMoves("run_answer", [answer], "Cannot answer");
}

/** Drop the steps after the shown one, and go on from there. */
async function continueHere() {
  const run = app.run;
  const seq = app.seq;
  try {
    let next = await core.call("run_truncate", [run.handle, app.position]);
    if (seq !== app.seq) return;
    app.run = next;
    if (!next.done && !isPersonTurn(next)) next = await core.call("run_advance", [run.handle, false, timeLimit()]);
    if (seq !== app.seq) return;
    app.run = next;
  } catch (e) {
    if (seq === app.seq) showError("Cannot go on from here", e);
  }
  await goTo(app.position);
}

$("step").addEventListener("click", () => advance(false));
$("to-end").addEventListener("click", () => advance(true));
$("back").addEventListener("click", () => goTo(app.position - 1));
$("to-start").addEventListener("click", () => goTo(0));
$("reset").addEventListener("click", () => startRun({}));
for (const id of ["iterations", "seed", "max-steps", "patience"]) $(id).addEventListener("change", () => settingsChanged());

function renderRun() {
  const run = app.run;
  if (!run) return;
  const rec = run.record;
  const p = app.position;
  $("position").textContent =
    p === 0 ? `at the start (${run.steps} step${run.steps === 1 ? "" : "s"} so far)` : `after step ${p} of ${run.steps}: ${rec.steps[p - 1].words}`;
  $("back").disabled = p === 0;
  $("to-start").disabled = p === 0;
  const atEnd = p === run.steps;
  const stuck = atEnd && (run.done || isPersonTurn(run));
  $("step").disabled = stuck;
  $("to-end").disabled = stuck;
  document.body.dataset.steps = String(run.steps);
  document.body.dataset.position = String(p);
  document.body.dataset.status = run.status;
  // Outcome.
  const out = $("outcome");
  if (run.done) {
    const o = rec.outcome;
    const text = { success: "Success", failure: "Failure", hang: "Nobody acts: unfinished" }[o] || o;
    const agree = rec.all_believe_success ? " · everybody knows" : rec.all_believe_failure ? " · everybody knows it failed" : "";
    out.textContent = `${text}${rec.step_cap_hit ? " (step cap)" : ""}${agree}`;
    out.className = `outcome ${o}`;
  } else {
    out.textContent = isPersonTurn(run) && atEnd ? "Your turn" : "";
    out.className = "outcome";
  }
  renderTranscript();
  renderTurn();
  renderDecisions();
  renderStateButtons();
}

function renderTranscript() {
  const run = app.run;
  const rec = run.record;
  const p = app.position;
  const items = [
    h(
      "li",
      { class: `line start${p === 0 ? " current" : ""}`, dataset: { step: "0" } },
      h("button", { type: "button", class: "goto", onclick: () => goTo(0) }, "Start"),
      h("span", { class: "words" }, " Nobody has acted yet."),
    ),
  ];
  for (const s of rec.steps) {
    const changes = s.changes.map((c) => h("li", { class: c.gained ? "gained" : "lost" }, `${c.agent} ${c.gained ? "now believes" : "no longer believes"}: ${c.now_believes}.`));
    items.push(
      h(
        "li",
        { class: `line${s.step === p ? " current" : ""}${s.step > p ? " later" : ""}`, dataset: { step: String(s.step) } },
        h("button", { type: "button", class: "goto", onclick: () => goTo(s.step), title: `Show the state after step ${s.step}` }, String(s.step)),
        h("span", { class: "words" }, " ", s.words),
        changes.length ? h("ul", { class: "changes" }, changes) : null,
      ),
    );
  }
  if (run.done) {
    const text = rec.transcript.length ? rec.transcript[rec.transcript.length - 1] : `Outcome: ${rec.outcome}.`;
    items.push(h("li", { class: `line outcome-line ${rec.outcome}` }, text));
  }
  $("transcript").replaceChildren(...items);
  const cur = $("transcript").querySelector(".current");
  if (cur && typeof cur.scrollIntoView === "function" && !embed) cur.scrollIntoView({ block: "nearest" });
}

const KIND_TITLES = { execution: "Do", explanation: "Tell", question: "Ask", intent: "Announce" };

function renderTurn() {
  const run = app.run;
  const box = $("turn");
  const atEnd = app.position === run.steps;
  if (!atEnd) {
    const people = run.team.includes("human");
    box.hidden = !people;
    if (people) {
      box.replaceChildren(
        h("p", {}, `You are looking at step ${app.position}; the run goes on to step ${run.steps}. `),
        h("button", { type: "button", id: "continue-here", onclick: () => continueHere() }, "Continue from here (drops the later steps)"),
      );
    }
    return;
  }
  if (run.status === "needs_answer") {
    box.hidden = false;
    box.replaceChildren(
      h("h3", {}, `${run.from} asks ${run.to} — you:`),
      h("p", { class: "question" }, run.question),
      h(
        "div",
        { class: "row answers" },
        h("button", { type: "button", class: "primary", dataset: { answer: "0" }, onclick: () => personAnswers(0) }, "Yes"),
        h("button", { type: "button", dataset: { answer: "1" }, onclick: () => personAnswers(1) }, "No"),
        h("button", { type: "button", dataset: { answer: "2" }, onclick: () => personAnswers(2) }, "I don't know"),
      ),
    );
    return;
  }
  if (run.status !== "human_turn") {
    box.hidden = true;
    box.replaceChildren();
    return;
  }
  box.hidden = false;
  const parts = [h("h3", {}, "Your turn")];
  for (const person of run.people) {
    parts.push(h("p", { class: "hint" }, `You play ${person.label}. Nobody else acts now. What do you do?`));
    const groups = new Map();
    for (const o of person.options) {
      if (!groups.has(o.kind)) groups.set(o.kind, []);
      groups.get(o.kind).push(o);
    }
    for (const [kind, options] of groups) {
      parts.push(
        h(
          "div",
          { class: "option-group" },
          h("span", { class: "label" }, KIND_TITLES[kind] || kind),
          h(
            "span",
            { class: "options" },
            options.map((o) =>
              h("button", { type: "button", class: "option", dataset: { action: o.action }, title: o.action, onclick: () => personActs(person.agent, o.action) }, o.words),
            ),
          ),
        ),
      );
    }
    parts.push(
      h(
        "div",
        { class: "option-group" },
        h("span", { class: "label" }, "Wait"),
        h("span", { class: "options" }, h("button", { type: "button", class: "option wait", onclick: () => personActs(person.agent, null) }, "Wait (if nobody acts, the run ends)")),
      ),
    );
  }
  box.replaceChildren(...parts);
}

function subroutineWords(s) {
  return (
    {
      SearchAction: "looking for the best next action",
      ExplainFailure: "explaining that the task failed",
      AskIfFailure: "asking whether the task failed",
      ExplainSuccess: "telling that the task succeeded",
    }[s] || s
  );
}

function renderDecisions() {
  const run = app.run;
  const ids = run.positions[app.position] || [];
  const rec = run.record;
  if (!ids.length) {
    $("decisions").replaceChildren(
      h("p", { class: "hint" }, app.position === run.steps && !run.done ? "Nobody has been asked yet at this point: press Step." : "No decision was asked for here."),
    );
    return;
  }
  const cards = ids.map((i) => {
    const d = rec.decisions[i];
    const best = [...d.root].sort((a, b) => b.score - a.score || b.visits - a.visits).slice(0, 4);
    const hasTree = run.trees.includes(i);
    return h(
      "article",
      { class: "decision", dataset: { decision: String(i) } },
      h(
        "h4",
        {},
        `#${i} ${d.agent}: `,
        d.subroutine ? `${subroutineWords(d.subroutine)} (${d.iterations} iterations${d.stop && d.stop !== "iterations" ? `, stopped: ${d.stop.replace("_", " ")}` : ""})` : "nothing to search",
        " → ",
        h("strong", {}, d.action ? d.action : "wait"),
      ),
      best.length
        ? h(
            "table",
            { class: "why-table small" },
            h("thead", {}, h("tr", {}, h("th", {}, "best actions"), h("th", {}, "score"), h("th", {}, "visits"))),
            h("tbody", {}, best.map((r) => h("tr", { class: r.action === (d.action ?? "noop") ? "chosen" : null }, h("td", {}, h("code", {}, r.action)), h("td", { class: "num" }, score(r.score)), h("td", { class: "num" }, String(r.visits))))),
          )
        : null,
      hasTree ? h("button", { type: "button", class: "open-tree", dataset: { decision: String(i) }, onclick: () => openTree(i, {}) }, "Open its search tree") : null,
    );
  });
  $("decisions").replaceChildren(...cards);
}

// ------------------------------------------------------------ states --

function renderStateButtons() {
  const info = currentCase() ? currentCase().info : null;
  if (!info || !app.run) {
    $("state-buttons").replaceChildren();
    return;
  }
  const t = app.target;
  const buttons = [
    h("button", { type: "button", class: "state-choice", dataset: { of: "truth" }, "aria-current": t.of === "truth" ? "true" : null, onclick: () => setTarget({ of: "truth" }) }, "The real situation"),
    ...info.agents.map((a) => {
      const b = h(
        "button",
        { type: "button", class: "state-choice", dataset: { of: "agent", agent: a.name }, "aria-current": t.of === "agent" && t.agent === a.name ? "true" : null, onclick: () => setTarget({ of: "agent", agent: a.name }) },
        `${a.label}'s beliefs`,
      );
      b.style.borderColor = a.colour;
      return b;
    }),
  ];
  if (t.of === "node") {
    buttons.push(h("button", { type: "button", class: "state-choice", dataset: { of: "node" }, "aria-current": "true" }, `Tree node #${t.node}`));
  }
  $("state-buttons").replaceChildren(...buttons);
}

async function setTarget(target) {
  app.target = target;
  renderStateButtons();
  await showTarget({});
  writeUrl();
}

/** Show the state app.target names (at app.position) in the model view. */
async function showTarget({ perspective = null }) {
  const run = app.run;
  if (!run) return;
  const seq = app.seq;
  const t = app.target;
  const spec = t.of === "node" ? { of: "node", decision: t.decision, node: t.node } : { of: t.of, agent: t.agent, step: app.position };
  let data;
  try {
    data = await core.call("run_state", [run.handle, spec]);
  } catch (e) {
    if (seq === app.seq) showError("Cannot show this state", e);
    return;
  }
  if (seq !== app.seq || app.target !== t) {
    core.call("drop_model", [data.handle]).catch(() => {});
    return;
  }
  const info = currentCase().info;
  const when = app.position === 0 ? "at the start" : `after step ${app.position}`;
  let source;
  if (t.of === "truth") {
    source = {
      title: `The real situation ${when}`,
      description: "What is actually the case: the true world is marked. Each agent's arrows show which worlds it finds plausible; follow an agent's view to see what it believes.",
      name: `${info.id}-truth-${app.position}`,
    };
  } else if (t.of === "agent") {
    const a = info.agents.find((x) => x.name === t.agent);
    source = {
      title: `${a ? a.label : t.agent}'s beliefs ${when}`,
      description:
        run.team[info.agents.indexOf(a)] === "pike"
          ? `${a.label} runs Pike: it assumes everybody shares its own most plausible beliefs, so its model is one class of equally plausible worlds.`
          : `The model ${a ? a.label : t.agent} keeps: every world it cannot rule out, and what it thinks the others believe.`,
      name: `${info.id}-${t.agent}-${app.position}`,
    };
  } else {
    source = {
      title: `Search tree node #${t.node} of decision #${t.decision}`,
      description: `A situation imagined during the search${data.node && data.node.words ? ` (after “${data.node.words}”)` : ""}, seen as ${data.node ? data.node.chain_words : ""} …`,
      baseLabels: data.chain_labels,
      name: `${info.id}-decision${t.decision}-node${t.node}`,
    };
  }
  const chain = perspective || (t.of === "agent" ? data.suggested_perspective : []);
  await modelView.show(data, source, { perspective: chain });
  document.body.dataset.target = t.of === "node" ? `node:${t.decision}:${t.node}` : t.of === "agent" ? `agent:${t.agent}` : "truth";
}

// ------------------------------------------------------------ the tree --

function fillTreeSelect() {
  const run = app.run;
  const sel = $("tree-decision");
  if (!run) {
    sel.replaceChildren();
    return;
  }
  sel.replaceChildren(
    h("option", { value: "" }, run.trees.length ? "— choose a decision —" : "— no search yet —"),
    ...run.trees.map((i) => {
      const d = run.record.decisions[i];
      const step = run.positions.findIndex((p) => p.includes(i));
      return h("option", { value: String(i) }, `#${i} ${d.agent} before step ${step + 1} → ${d.action || "wait"}`);
    }),
  );
  sel.value = treeView.data ? String(treeView.data.decision) : "";
}

$("tree-decision").addEventListener("change", () => {
  const v = $("tree-decision").value;
  if (v !== "") openTree(Number(v), {});
});
$("tree-min-visits").addEventListener("change", () => {
  if (treeView.data) openTree(treeView.data.decision, {});
});

async function openTree(decision, { select = null, perspective = null } = {}) {
  setTab("tree");
  fillTreeSelect();
  $("tree-decision").value = String(decision);
  const info = currentCase().info;
  const ok = await treeView.open(app.run, decision, {
    agents: info.agents,
    minVisits: clampInt($("tree-min-visits").value, 1, 1e9, 1),
    select,
  });
  if (ok && select !== null) {
    app.target = { of: "node", decision, node: select };
    renderStateButtons();
    await showTarget({ perspective });
  }
  writeUrl();
  return ok;
}

async function selectNode(n) {
  if (!treeView.data) return;
  app.target = { of: "node", decision: treeView.data.decision, node: n.id };
  renderStateButtons();
  await showTarget({});
  writeUrl();
}

// ------------------------------------------------------------ tabs --

function setTab(tab) {
  app.tab = tab;
  $("work").dataset.tab = tab;
  for (const t of document.querySelectorAll(".tab")) t.setAttribute("aria-selected", String(t.dataset.tab === tab));
  for (const p of document.querySelectorAll(".tab-panel")) p.hidden = p.dataset.panel !== tab;
  if (tab === "tree") fillTreeSelect();
  // The chart takes the width of the tab it is drawn in.
  if (tab === "compare" && app.batch) renderBatch(app.batch);
  writeUrl();
}

for (const t of document.querySelectorAll(".tab")) t.addEventListener("click", () => setTab(t.dataset.tab));

// ------------------------------------------------------------ compare --

async function runTeam(c, team, config, limit = timeLimit()) {
  const run = await core.call("open_run", [c.text, c.file, c.id, { ...config, team }, null, limit]);
  try {
    return await core.call("run_advance", [run.handle, true, limit]);
  } finally {
    core.call("close_run", [run.handle]).catch(() => {});
  }
}

function teamName(team) {
  const info = currentCase().info;
  return info.agents.map((a, i) => `${a.label}: ${team[i] === "epike" ? "EPike" : "Pike"}`).join(", ");
}

/** The team a compare select names: its kinds, its short name (the option's text) and its long one. */
function chosenTeam(id) {
  const sel = $(id);
  const kinds = sel.value.split(",");
  const option = sel.selectedOptions[0];
  return { kinds, name: option ? option.textContent : teamName(kinds), long: teamName(kinds) };
}

function outcomeBadge(rec) {
  const text = { success: "Success", failure: "Failure", hang: "Unfinished" }[rec.outcome] || rec.outcome;
  return h("span", { class: `outcome ${rec.outcome}` }, text);
}

$("compare-run").addEventListener("click", async () => {
  const c = currentCase();
  if (!c) return;
  const config = readConfig();
  const teams = [$("compare-left").value.split(","), $("compare-right").value.split(",")];
  const seq = app.seq;
  const columns = [];
  try {
    for (const team of teams) {
      const r = await runTeam(c, team, config);
      if (seq !== app.seq) return;
      columns.push(
        h(
          "div",
          { class: "column", dataset: { team: team.join(","), outcome: r.record.outcome } },
          h("h4", {}, teamName(team), " ", outcomeBadge(r.record)),
          h("ol", { class: "transcript compact" }, r.record.transcript.map((l) => h("li", {}, l))),
        ),
      );
    }
  } catch (e) {
    showError("Cannot compare", e);
    return;
  }
  $("compare").replaceChildren(h("p", { class: "hint" }, `Seed ${config.seed}, ${config.iterations} iterations per decision.`), h("div", { class: "columns" }, columns));
});

// ---- a batch: both teams over seeds 0 .. n-1

function batchSize() {
  return clampInt($("compare-batch-size").value, 1, 1000, 20);
}

function labelBatchButton() {
  const n = batchSize();
  $("compare-seeds").textContent = `Seeds 0–${n - 1}`;
  $("compare-seeds").title = `Run both teams with seeds 0 to ${n - 1}`;
}
$("compare-batch-size").addEventListener("change", labelBatchButton);
labelBatchButton();

/** The chart's width: the result area's, less the frame (640 while the tab is hidden). */
function chartWidth() {
  const w = $("compare-seeds-result").clientWidth;
  return w > 0 ? w - 30 : 640;
}

/** The batch shown (app.batch): {caseId, n, config, limit, teams, state, seed, team}. */
function renderBatch(batch) {
  updateStatus();
  const running = batch.state === "running";
  $("compare-seeds").disabled = running;
  $("compare-batch-size").disabled = running;
  $("compare-seeds-cancel").hidden = !running;
  const bar = $("compare-seeds-bar");
  const runs = batch.teams.reduce((k, t) => k + t.results.length, 0);
  bar.hidden = !running;
  bar.max = batch.n * batch.teams.length;
  bar.value = runs;
  const finished = Math.min(...batch.teams.map((t) => t.results.length));
  const progress = $("compare-seeds-progress");
  progress.dataset.state = batch.state;
  progress.textContent = {
    running: `Seed ${batch.seed + 1} of ${batch.n}: ${batch.teams[batch.team].name} running…`,
    done: `Done: ${batch.n} seeds for each team.`,
    cancelled: `Cancelled at seed ${batch.seed + 1} of ${batch.n}: ${finished} seed${finished === 1 ? "" : "s"} finished for both teams.`,
    failed: `Stopped at seed ${batch.seed + 1} of ${batch.n} by an error.`,
  }[batch.state];
  const c = batch.config;
  $("compare-seeds-result").replaceChildren(
    h("h4", { class: "batch-title", title: batch.caseName }, `Seeds 0–${batch.n - 1}, ${c.iterations} iterations per decision, step cap ${c.max_steps}${batch.limit ? `, at most ${batch.limit} ms per search` : ""}`),
    h("div", { class: "batch-chart-frame" }, batchChart(batch.teams, batch.n, chartWidth())),
    h("p", { class: "hint" }, "✓ success, ✗ failure (on stripes: every agent believes it failed), … hang (nobody acts). Click one to open that run."),
    seedTables(batch.teams, batch.n, (t, seed) => openSeed(batch, t, seed)),
  );
}

async function runBatch() {
  const c = currentCase();
  if (!c || (app.batch && app.batch.state === "running")) return;
  const batch = {
    caseId: c.id,
    caseName: c.info.name,
    n: batchSize(),
    config: readConfig(),
    limit: timeLimit(),
    teams: [chosenTeam("compare-left"), chosenTeam("compare-right")].map((t) => ({ ...t, results: [] })),
    state: "running",
    seed: 0,
    team: 0,
  };
  app.batch = batch;
  try {
    for (let seed = 0; seed < batch.n && batch.state === "running"; seed++) {
      for (let t = 0; t < batch.teams.length && batch.state === "running"; t++) {
        batch.seed = seed;
        batch.team = t;
        renderBatch(batch);
        const r = await runTeam(c, batch.teams[t].kinds, { ...batch.config, seed: String(seed) }, batch.limit);
        if (app.batch !== batch || batch.state !== "running") return;
        batch.teams[t].results.push({ outcome: r.record.outcome, believed: r.record.all_believe_failure });
      }
    }
    batch.state = "done";
  } catch (e) {
    if (app.batch !== batch) return;
    const stopped = e.kind === "cancelled" || e.kind === "restarted";
    batch.state = stopped ? "cancelled" : "failed";
    if (!stopped) showError("The batch stopped", e);
  }
  if (app.batch === batch) renderBatch(batch);
}

/** Cancel the running batch: the worker is stopped (and the open run replayed). */
function cancelBatch() {
  const batch = app.batch;
  if (!batch || batch.state !== "running") return;
  batch.state = "cancelled";
  renderBatch(batch);
  if (core.busy) {
    cancelNote = `Batch cancelled at seed ${batch.seed + 1} of ${batch.n}.`;
    core.cancel();
  }
}

/** Forget the batch and the comparison (another case was chosen). */
function forgetCompare() {
  if (app.batch) app.batch.state = "stopped";
  app.batch = null;
  $("compare-seeds").disabled = false;
  $("compare-batch-size").disabled = false;
  $("compare-seeds-cancel").hidden = true;
  $("compare-seeds-bar").hidden = true;
  $("compare-seeds-progress").textContent = "";
  $("compare-seeds-result").replaceChildren();
  $("compare").replaceChildren();
  updateStatus();
}

$("compare-seeds").addEventListener("click", () => runBatch());
$("compare-seeds-cancel").addEventListener("click", () => cancelBatch());

/** Open one run of a batch, with the batch's settings. */
async function openSeed(batch, t, seed) {
  if (currentCase() !== app.cases.get(batch.caseId)) return;
  const info = currentCase().info;
  const team = batch.teams[t].kinds;
  info.agents.forEach((a, i) => {
    $(`team-${a.name}`).value = team[i];
  });
  $("seed").value = String(seed);
  $("iterations").value = String(batch.config.iterations);
  $("max-steps").value = String(batch.config.max_steps);
  $("time-limit").value = String(batch.limit);
  setTab("run");
  await startRun({});
  await advance(true);
}

// ------------------------------------------------------------ editor --

function readEditorStore() {
  try {
    const v = JSON.parse(localStorage.getItem(EDITOR_KEY) || "null");
    return v && typeof v.text === "string" ? v : null;
  } catch {
    return null;
  }
}

let saveTimer = null;
$("editor").addEventListener("input", () => {
  clearTimeout(saveTimer);
  saveTimer = setTimeout(saveEditor, 300);
});

function saveEditor() {
  try {
    localStorage.setItem(EDITOR_KEY, JSON.stringify({ text: $("editor").value, base: app.editorBase || null, saved: Date.now() }));
  } catch {
    /* storage full or off: nothing to keep */
  }
}

/** Put the chosen case's text in the editor, unless the person's own edit of it is kept. */
function editorShowCase() {
  const c = currentCase();
  const kept = readEditorStore();
  if (kept && (kept.base === c.id || (c.id === CUSTOM_ID && kept.text))) {
    $("editor").value = kept.text;
    app.editorBase = kept.base;
    $("editor-result").replaceChildren(h("p", { class: "hint" }, kept.text === c.text ? "" : "Your edited text (kept in this browser). Revert brings back the file."));
    return;
  }
  $("editor").value = c.text;
  app.editorBase = c.id;
  $("editor-result").replaceChildren();
}

async function checkEditor() {
  const text = $("editor").value;
  const result = $("editor-result");
  if (text.length > MAX_FILE_BYTES) {
    result.replaceChildren(h("p", { class: "verdict error" }, `The text has ${text.length} characters; at most ${MAX_FILE_BYTES} are accepted.`));
    result.dataset.state = "error";
    return null;
  }
  try {
    const info = await core.call("case_info", [text, `${CUSTOM_ID}.json`, CUSTOM_ID]);
    const failed = info.checks.filter((k) => k.actual !== k.expect);
    fill(
      result,
      h("p", { class: `verdict ${failed.length ? "false" : "true"}` }, failed.length ? `Loads, but ${failed.length} check${failed.length === 1 ? "" : "s"} fail` : "The case is valid"),
      h("p", {}, `${info.name} — ${info.agents.map((a) => `${a.name} (${a.label})`).join(", ")}; ${info.checks.length} checks.`),
      failed.length ? h("ul", {}, failed.map((k) => h("li", {}, h("code", {}, k.formula), ` is ${k.actual}, expected ${k.expect}`))) : null,
    );
    result.dataset.state = "ok";
    return info;
  } catch (e) {
    const d = e.data || { message: e.message };
    fill(
      result,
      h("p", { class: "verdict error" }, "The case has an error"),
      d.location ? h("p", { class: "location" }, h("span", { class: "k" }, "Where: "), h("code", {}, d.location)) : null,
      h("p", { class: "message" }, d.message),
      d.caret ? h("pre", { class: "caret" }, d.caret) : null,
    );
    result.dataset.state = "error";
    return null;
  }
}

$("editor-validate").addEventListener("click", () => checkEditor());
$("editor-load").addEventListener("click", async () => {
  const info = await checkEditor();
  if (!info) return;
  const text = $("editor").value;
  app.cases.set(CUSTOM_ID, { id: CUSTOM_ID, family: info.family, file: `${CUSTOM_ID}.json`, text, info, error: null, registered: false });
  app.editorBase = CUSTOM_ID;
  saveEditor();
  await chooseCase(CUSTOM_ID, { team: readTeamFor(info) });
  setTab("run");
});
$("editor-file").addEventListener("change", async (event) => {
  const file = event.target.files && event.target.files[0];
  event.target.value = "";
  if (!file) return;
  if (file.size > MAX_FILE_BYTES) {
    $("editor-result").replaceChildren(h("p", { class: "verdict error" }, `${file.name} has ${file.size} bytes; at most ${MAX_FILE_BYTES} are accepted.`));
    return;
  }
  $("editor").value = await file.text();
  saveEditor();
  await checkEditor();
});
$("editor-download").addEventListener("click", () => {
  const c = currentCase();
  download(`${safeName(c ? c.id : "case")}.json`, "application/json", $("editor").value);
});
$("editor-revert").addEventListener("click", () => {
  const c = currentCase();
  const base = c && c.id !== CUSTOM_ID ? c : app.cases.get(app.editorBase);
  if (!base || base.id === CUSTOM_ID) return;
  $("editor").value = base.text;
  app.editorBase = base.id;
  saveEditor();
  $("editor-result").replaceChildren(h("p", { class: "hint" }, `Back to ${base.file}.`));
});

function readTeamFor(info) {
  return info.agents.map(() => "epike");
}

// ------------------------------------------------------------ model files --

async function openModelFile(entry, { keep = false } = {}) {
  let text;
  try {
    text = await fetchText(`domains/models/${encodeURIComponent(entry.file)}`);
  } catch (e) {
    showError(`Cannot fetch ${entry.file}`, e);
    return false;
  }
  let data;
  try {
    data = await core.call("load_model", [text, entry.file]);
  } catch (e) {
    showError(`Cannot load ${entry.file}`, e);
    return false;
  }
  app.seq++;
  if (app.run) {
    core.call("close_run", [app.run.handle]).catch(() => {});
    app.run = null;
  }
  app.mode = "model";
  app.modelEntry = entry;
  app.caseId = null;
  document.body.dataset.mode = "model";
  $("case").hidden = false;
  $("case-title").textContent = entry.title || entry.file;
  $("case-description").replaceChildren(h("p", {}, data.description || ""));
  $("case-expected").hidden = true;
  $("chosen-case").textContent = ` — ${entry.title || entry.file}`;
  $("runbar").hidden = true;
  $("work").hidden = false;
  for (const t of document.querySelectorAll(".tab")) t.hidden = t.dataset.tab !== "editor";
  setTab("editor");
  $("state-buttons").replaceChildren();
  $("chooser").open = false;
  markChosen();
  modelView.setFormulas(
    data.formulas.map((f) => ({
      text: f.text,
      note: `${f.holds}${f.expect === null || f.expect === undefined ? "" : f.expect === f.holds ? " · as the file expects" : ` · the file expects ${f.expect}`}`,
      description: f.description,
    })),
    "Formulas in the file",
  );
  await modelView.show(data, { title: entry.title || entry.file, description: "", name: entry.file }, { keepFormula: keep });
  writeUrl();
  return true;
}

// ------------------------------------------------------------ the URL --

function writeUrl() {
  if (app.restoring) return;
  const u = new URL(location.href);
  const keep = new Set(["embed"]);
  for (const k of [...u.searchParams.keys()]) if (!keep.has(k)) u.searchParams.delete(k);
  if (app.mode === "model" && app.modelEntry) {
    u.searchParams.set("model", app.modelEntry.file);
  } else if (app.mode === "case" && app.caseId && app.run) {
    const config = readConfig();
    u.searchParams.set("case", app.caseId);
    u.searchParams.set("team", config.team.join(","));
    u.searchParams.set("it", String(config.iterations));
    u.searchParams.set("seed", config.seed);
    if (config.max_steps !== 40) u.searchParams.set("cap", String(config.max_steps));
    u.searchParams.set("step", String(app.position));
    if (app.run.team.includes("human") && app.run.events.some((e) => e.event !== "advance")) {
      u.searchParams.set("events", JSON.stringify(app.run.events));
    }
    const t = app.target;
    if (t.of === "agent") u.searchParams.set("show", `agent:${t.agent}`);
    if (t.of === "node") {
      u.searchParams.set("show", "node");
      u.searchParams.set("decision", String(t.decision));
      u.searchParams.set("node", String(t.node));
    }
    if (modelView.perspective.length) u.searchParams.set("view", modelView.perspective.join("."));
    if (app.tab !== "run") u.searchParams.set("tab", app.tab);
  }
  history.replaceState(null, "", u);
}

$("copy-link").addEventListener("click", async () => {
  writeUrl();
  try {
    await navigator.clipboard.writeText(location.href);
    flash("Link copied: it opens this case, team, seed and step.");
  } catch {
    flash(location.href);
  }
});

$("download-run").addEventListener("click", () => {
  if (!app.run) return;
  const config = readConfig();
  download(`${safeName(app.caseId)}-${config.team.join("-")}-seed${config.seed}.json`, "application/json", app.run.record_json + "\n");
});

/** Follow the link the page was opened with. */
async function followUrl() {
  const model = params.get("model");
  if (model) {
    const entry = app.models.find((m) => m.file === model);
    if (entry) return openModelFile(entry);
  }
  const id = params.get("case");
  if (!id) return false;
  if (id === CUSTOM_ID) {
    const kept = readEditorStore();
    if (kept) {
      try {
        const info = await core.call("case_info", [kept.text, `${CUSTOM_ID}.json`, CUSTOM_ID]);
        app.cases.set(CUSTOM_ID, { id: CUSTOM_ID, family: info.family, file: `${CUSTOM_ID}.json`, text: kept.text, info, error: null, registered: false });
      } catch (e) {
        showError("Your edited case does not load", e);
      }
    }
  }
  const random = RANDOM_ID.exec(id);
  if (!app.cases.has(id) && !random) {
    showError("The link names an unknown case", new Error(id));
    return false;
  }
  const num = (k) => (params.has(k) && /^\d+$/.test(params.get(k)) ? Number(params.get(k)) : null);
  const show = params.get("show") || "truth";
  let target = { of: "truth" };
  if (show.startsWith("agent:")) target = { of: "agent", agent: show.slice(6) };
  if (show === "node" && num("decision") !== null && num("node") !== null) target = { of: "node", decision: num("decision"), node: num("node") };
  let events = null;
  if (params.has("events")) {
    try {
      events = JSON.parse(params.get("events"));
    } catch {
      showError("The link's events are not JSON", new Error(params.get("events").slice(0, 80)));
    }
  }
  const view = params.get("view");
  const tab = params.get("tab");
  const opts = {
    team: (params.get("team") || "").split(",").filter(Boolean),
    iterations: num("it"),
    seed: params.has("seed") && /^\d{1,20}$/.test(params.get("seed")) ? params.get("seed") : null,
    maxSteps: num("cap"),
    events,
    position: num("step"),
    decision: target.of === "node" ? target.decision : null,
    target,
    perspective: view ? view.split(".").filter(Boolean) : null,
  };
  let ok;
  if (!app.cases.has(id) && random) {
    const [v, d, o, c, diff, knower, seed] = random.slice(1);
    ok = await openRandom({ variables: Number(v), domain: Number(d), orderings: Number(o), constraints: Number(c), diff: Number(diff), knower: knower || "random", seed }, opts);
  } else {
    ok = await chooseCase(id, opts);
  }
  if (ok && tab && tab !== "tree" && tab !== app.tab) setTab(tab);
  return ok;
}

// ------------------------------------------------------------ start --

async function main() {
  if (embed) document.body.classList.add("embed");
  try {
    await Promise.all([core.whenReady, layout.whenReady]);
  } catch (e) {
    $("status").textContent = "Failed to start";
    showError("The page cannot start (was ./build.sh web run?)", e);
    return;
  }
  updateStatus();
  try {
    await loadIndex();
  } catch (e) {
    showError("Cannot list the cases", e);
    return;
  }
  treeView.clear();
  await followUrl();
  document.body.dataset.ready = "true";
}

main();
