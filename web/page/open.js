// Opening things: a case of the registry (or the editor's, or a generated
// random task) with what a link asks for, a model file, and the link the
// page was opened with.

import { $, h } from "../lib/dom.js";
import { settingsFrom } from "../lib/store.js";
import { decode } from "../lib/url.js";
import { core, store, session, views, currentCase, fetchText, CUSTOM_ID } from "./app.js";
import { showError, clearErrors } from "./errors.js";
import { markChosen } from "./chooser.js";
import { renderTeam, showSettings, allOf } from "./settings.js";
import { startRun } from "./run.js";
import { forgetCompare } from "./compare.js";
import { editorShowCase, readEditorStore } from "./editor.js";
import { setTab } from "./tabs.js";

const app = store.state;

/** Generate a random task and open it (`opts` as for chooseCase). */
export async function openRandom(params, opts) {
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

function renderCase() {
  const info = currentCase().info;
  $("case").hidden = false;
  $("case-title").textContent = info.name;
  $("case-description").replaceChildren(...info.description.map((p) => h("p", {}, p)));
  $("case-expected").hidden = !info.expected_behaviour;
  $("case-expected").replaceChildren(h("strong", {}, "What EPike should do: "), info.expected_behaviour || "");
  $("chosen-case").textContent = ` — ${info.name}`;
  document.title = `${info.name} — Epistemic Pike`;
}

/** Choose a case by id; `opts` may carry what a link asks for (team, iterations, seed, maxSteps, and startRun's). */
export async function chooseCase(id, opts) {
  const c = app.cases.get(id);
  if (!c || !c.info) return false;
  clearErrors();
  const n = c.info.agents.length;
  const s = app.settings;
  const settings = settingsFrom({
    ...s,
    team: opts.team && opts.team.length === n ? opts.team : allOf(n, "epike"),
    iterations: opts.iterations || s.iterations,
    seed: opts.seed !== undefined && opts.seed !== null ? opts.seed : s.seed,
    max_steps: opts.maxSteps || s.max_steps,
  }, app.limits.run);
  store.update({ mode: "case", modelEntry: null, caseId: id, settings });
  document.body.dataset.mode = "case";
  $("runbar").hidden = false;
  $("work").hidden = false;
  for (const t of document.querySelectorAll(".tab")) t.hidden = false;
  renderCase();
  renderTeam();
  showSettings();
  $("chooser").open = false;
  markChosen();
  forgetCompare();
  editorShowCase();
  views.model.setFormulas(
    c.info.checks.map((k) => ({
      text: k.formula,
      note: `at the start: ${k.actual}${k.actual === k.expect ? " (as the case expects)" : ` (the case expects ${k.expect})`}`,
      description: k.why,
    })),
    "The case's checks (click to evaluate on the shown state)",
  );
  views.tree.clear();
  await startRun(opts);
  return true;
}

/** Open a model file of domains/models/ (`keep`: keep the formula, after a restart). */
export async function openModelFile(entry, { keep = false } = {}) {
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
  session.begin();
  if (app.run) core.call("close_run", [app.run.handle]).catch(() => {});
  store.update({ run: null, mode: "model", modelEntry: entry, caseId: null });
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
  views.model.setFormulas(
    data.formulas.map((f) => ({
      text: f.text,
      note: `${f.holds}${f.expect === null || f.expect === undefined ? "" : f.expect === f.holds ? " · as the file expects" : ` · the file expects ${f.expect}`}`,
      description: f.description,
    })),
    "Formulas in the file",
  );
  await views.model.show(data, { title: entry.title || entry.file, description: "", name: entry.file }, { keepFormula: keep });
  return true;
}

/** Follow the link the page was opened with (`search`: its query string). */
export async function followUrl(search) {
  const link = decode(search);
  if (link.model) {
    const entry = app.models.find((m) => m.file === link.model);
    if (entry) return openModelFile(entry);
  }
  const id = link.caseId;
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
  if (!app.cases.has(id) && !link.random) {
    showError("The link names an unknown case", new Error(id));
    return false;
  }
  const opts = {
    team: link.team,
    iterations: link.iterations,
    seed: link.seed,
    maxSteps: link.maxSteps,
    events: link.events,
    position: link.position,
    decision: link.decision,
    target: link.target,
    perspective: link.perspective,
  };
  let ok;
  if (!app.cases.has(id) && link.random) {
    // The core reads the generator's parameters from the id (a bad id is its error, naming the part).
    let params;
    try {
      params = await core.call("random_task_of_id", [id]);
    } catch (e) {
      showError("The link names a random task that cannot be made", e);
      return false;
    }
    ok = await openRandom(params, opts);
  } else {
    ok = await chooseCase(id, opts);
  }
  // After the case is open (opening one clears the errors shown).
  for (const p of link.problems) showError(p.title, new Error(p.detail));
  if (ok && link.tab && link.tab !== "tree" && link.tab !== app.tab) setTab(link.tab);
  return ok;
}
