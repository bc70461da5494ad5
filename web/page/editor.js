// The case editor: the chosen case as JSON in a code editor (CodeMirror,
// web/views/code-editor.js), checked by the core; its errors are shown at
// their place in the text (underline, gutter marker, message) and in the
// result panel as "FILE: line L, column C", which jumps there. A case loads
// and runs as the case "yours"; it can be opened from a file and downloaded;
// the person's text is kept in localStorage. A model file of
// domains/models (opened in the chooser) is shown as its own text and
// checked as a model file; edits to it are not kept.

import { $, h, fill, download, safeName } from "../lib/dom.js";
import { spanPlace, placeText, locationPath } from "../lib/editor-positions.js";
import { createCodeEditor } from "../views/code-editor.js";
import { core, store, currentCase, fetchText, MAX_FILE_BYTES, CUSTOM_ID } from "./app.js";
import { chooseCase } from "./open.js";
import { allOf } from "./settings.js";
import { setTab } from "./tabs.js";

const EDITOR_KEY = "epike.editor.v1";
const app = store.state;

/** The code editor; its editable element has the id "editor". */
const editor = createCodeEditor($("editor-host"), { onChange: () => editorInput() });

/** The model file shown in the editor (`{file, text}`), or null when it shows a case. */
let model = null;

export function readEditorStore() {
  try {
    const v = JSON.parse(localStorage.getItem(EDITOR_KEY) || "null");
    return v && typeof v.text === "string" ? v : null;
  } catch {
    return null;
  }
}

let saveTimer = null;

/** The text was edited: keep it (a moment later); a model file's edits are not kept. */
export function editorInput() {
  clearTimeout(saveTimer);
  if (model) return;
  saveTimer = setTimeout(saveEditor, 300);
}

function saveEditor() {
  if (model) return;
  try {
    localStorage.setItem(EDITOR_KEY, JSON.stringify({ text: editor.text(), base: app.editorBase || null, saved: Date.now() }));
  } catch {
    /* storage full or off: nothing to keep */
  }
}

/** The file name errors name for the editor's text. */
function fileName() {
  return model ? model.file : `${CUSTOM_ID}.json`;
}

/** Case mode or model mode: the hint, the note and the buttons that only make sense for cases. */
function showMode() {
  $("editor-hint").hidden = !!model;
  const note = $("editor-note");
  note.hidden = !model;
  note.textContent = model
    ? `This is the model file ${model.file} (a model file, not a case): Check checks it as one. Load and run is for case files, and edits here are not kept — Download saves them.`
    : "";
  const load = $("editor-load");
  load.disabled = !!model;
  load.title = model ? "Load and run runs case files; open a case in the chooser" : "";
}

function result(state, ...children) {
  const r = $("editor-result");
  fill(r, ...children);
  if (state) r.dataset.state = state;
  else delete r.dataset.state;
}

/** Put the chosen case's text in the editor, unless the person's own edit of it is kept. */
export function editorShowCase() {
  const c = currentCase();
  model = null;
  showMode();
  if (!c) return;
  const kept = readEditorStore();
  if (kept && (kept.base === c.id || (c.id === CUSTOM_ID && kept.text))) {
    editor.setText(kept.text);
    store.update({ editorBase: kept.base });
    result(null, kept.text === c.text ? null : h("p", { class: "hint" }, "Your edited text (kept in this browser). Revert brings back the file."));
    return;
  }
  editor.setText(c.text);
  store.update({ editorBase: c.id });
  result(null);
}

/** A model file was opened in the chooser: the editor shows its text, never the previous case's. */
async function editorShowModel(entry) {
  model = { file: entry.file, text: "" };
  showMode();
  editor.setText("");
  result(null, h("p", { class: "hint" }, `Fetching ${entry.file}…`));
  try {
    const text = await fetchText(`domains/models/${encodeURIComponent(entry.file)}`);
    if (!model || model.file !== entry.file) return; // another file or a case came first
    model.text = text;
    editor.setText(text);
    result(null);
  } catch (e) {
    if (model && model.file === entry.file) result("error", h("p", { class: "verdict error" }, `Cannot fetch ${entry.file}: ${e.message}`));
  }
}

store.subscribe((state, patch) => {
  if ("modelEntry" in patch && state.mode === "model" && state.modelEntry && (!model || model.file !== state.modelEntry.file)) {
    editorShowModel(state.modelEntry);
  }
});

/** `n thing` or `n things`. */
const count = (n, thing) => `${n} ${thing}${n === 1 ? "" : "s"}`;

/** A "FILE: line L, column C" button that puts the cursor at `place`. */
function placeButton(place) {
  return h("button", { type: "button", class: "place", title: "Go to this place in the text", onclick: () => editor.goTo(place.from, place.to) }, placeText(fileName(), place));
}

/** The core's error `d` for `text`: a diagnostic in the editor, and the result panel. */
function showError(text, d) {
  const file = fileName();
  const place = spanPlace(text, d);
  const message = String(d.message || "unknown error");
  editor.showErrors([{ from: place.from, to: place.to, message, severity: "error", source: "EPike" }]);
  const path = locationPath(d.location, file);
  result(
    "error",
    h("p", { class: "verdict error" }, model ? "The model file has an error" : "The case has an error"),
    h("p", { class: "location" }, h("span", { class: "k" }, "Where: "), placeButton(place)),
    path ? h("p", { class: "location field" }, h("span", { class: "k" }, "Field: "), h("code", {}, d.location)) : null,
    h("p", { class: "message" }, message),
    d.caret ? h("pre", { class: "caret" }, d.caret) : null,
  );
}

/** The failing checks of a case that loads, as warnings at their entries. */
function showFailedChecks(text, info) {
  const failed = [];
  info.checks.forEach((k) => {
    if (k.actual !== k.expect) failed.push({ k, place: spanPlace(text, k) });
  });
  editor.showErrors(failed.map(({ k, place }) => ({ from: place.from, to: place.to, severity: "warning", source: "EPike", message: `${k.formula} is ${k.actual}, expected ${k.expect}` })));
  return failed;
}

/** Check the text with the core: a case (or the model file shown). Returns the case's info, or null. */
export async function checkEditor() {
  const text = editor.text();
  if (text.length > MAX_FILE_BYTES) {
    editor.clearErrors();
    result("error", h("p", { class: "verdict error" }, `The text has ${text.length} characters; at most ${MAX_FILE_BYTES} are accepted.`));
    return null;
  }
  if (model) return checkModel(text);
  try {
    const info = await core.call("case_info", [text, `${CUSTOM_ID}.json`, CUSTOM_ID]);
    if (model) return null; // a model file was opened meanwhile
    const failed = showFailedChecks(text, info);
    const agents = (info.agents || []).map((a) => (a.label && a.label !== a.name ? `${a.name} (${a.label})` : a.name)).join(", ");
    result(
      "ok",
      h("p", { class: `verdict ${failed.length ? "false" : "true"}` }, failed.length ? `Loads, but ${count(failed.length, "check")} fail${failed.length === 1 ? "s" : ""}` : "The case is valid"),
      h("p", {}, [info.name || CUSTOM_ID, agents ? ` — ${agents}` : "", `; ${count(info.checks.length, "check")}.`].join("")),
      failed.length
        ? h(
            "ul",
            {},
            failed.map(({ k, place }) => h("li", {}, placeButton(place), " ", h("code", {}, k.formula), ` is ${k.actual}, expected ${k.expect}`)),
          )
        : null,
    );
    return info;
  } catch (e) {
    if (model) return null;
    showError(text, e.data || { message: e.message });
    return null;
  }
}

async function checkModel(text) {
  const file = model.file;
  try {
    const data = await core.call("load_model", [text, file]);
    if (Number.isInteger(data.handle)) core.call("drop_model", [data.handle]).catch(() => {});
    if (!model || model.file !== file) return null;
    editor.clearErrors();
    const formulas = data.formulas || [];
    const off = formulas.filter((f) => f.expect !== null && f.expect !== undefined && f.expect !== f.holds);
    result(
      "ok",
      h("p", { class: `verdict ${off.length ? "false" : "true"}` }, off.length ? `Loads, but ${count(off.length, "formula")} differ${off.length === 1 ? "s" : ""} from the file's expectation` : "The model file is valid"),
      h("p", {}, `${file}: ${count(formulas.length, "formula")}.`),
    );
  } catch (e) {
    if (model && model.file === file) showError(text, e.data || { message: e.message });
  }
  return null;
}

/** Check the text and, if it loads, run it as the case "yours". */
export async function editorLoad() {
  if (model) return;
  const info = await checkEditor();
  if (!info) return;
  const text = editor.text();
  app.cases.set(CUSTOM_ID, { id: CUSTOM_ID, family: info.family, file: `${CUSTOM_ID}.json`, text, info, error: null, registered: false });
  store.update({ editorBase: CUSTOM_ID });
  saveEditor();
  await chooseCase(CUSTOM_ID, { team: allOf(info.agents.length, "epike") });
  setTab("run");
}

/** A file was chosen (`input`: the file input). */
export async function editorOpenFile(input) {
  const file = input.files && input.files[0];
  input.value = "";
  if (!file) return;
  if (file.size > MAX_FILE_BYTES) {
    editor.clearErrors();
    result("error", h("p", { class: "verdict error" }, `${file.name} has ${file.size} bytes; at most ${MAX_FILE_BYTES} are accepted.`));
    return;
  }
  editor.setText(await file.text(), { keepHistory: true });
  saveEditor();
  await checkEditor();
}

export function editorDownload() {
  const c = currentCase();
  const name = model ? model.file : `${safeName(c ? c.id : "case")}.json`;
  download(name, "application/json", editor.text());
}

/** Back to the chosen case's file (or the model file's text). */
export function editorRevert() {
  if (model) {
    editor.setText(model.text, { keepHistory: true });
    result(null, h("p", { class: "hint" }, `Back to ${model.file}.`));
    return;
  }
  const c = currentCase();
  const base = c && c.id !== CUSTOM_ID ? c : app.cases.get(app.editorBase);
  if (!base || base.id === CUSTOM_ID) return;
  editor.setText(base.text, { keepHistory: true });
  store.update({ editorBase: base.id });
  saveEditor();
  result(null, h("p", { class: "hint" }, `Back to ${base.file}.`));
}
