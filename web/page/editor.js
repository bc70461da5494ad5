// The case editor: the chosen case as JSON, checked by the core (errors
// name the file and field), loaded and run as the case "yours", opened from
// a file, downloaded; the person's text is kept in localStorage.

import { $, h, fill, download, safeName } from "../lib/dom.js";
import { core, store, currentCase, MAX_FILE_BYTES, CUSTOM_ID } from "./app.js";
import { chooseCase } from "./open.js";
import { allOf } from "./settings.js";
import { setTab } from "./tabs.js";

const EDITOR_KEY = "epike.editor.v1";
const app = store.state;

export function readEditorStore() {
  try {
    const v = JSON.parse(localStorage.getItem(EDITOR_KEY) || "null");
    return v && typeof v.text === "string" ? v : null;
  } catch {
    return null;
  }
}

let saveTimer = null;

/** The text was edited: keep it (a moment later). */
export function editorInput() {
  clearTimeout(saveTimer);
  saveTimer = setTimeout(saveEditor, 300);
}

function saveEditor() {
  try {
    localStorage.setItem(EDITOR_KEY, JSON.stringify({ text: $("editor").value, base: app.editorBase || null, saved: Date.now() }));
  } catch {
    /* storage full or off: nothing to keep */
  }
}

/** Put the chosen case's text in the editor, unless the person's own edit of it is kept. */
export function editorShowCase() {
  const c = currentCase();
  const kept = readEditorStore();
  if (kept && (kept.base === c.id || (c.id === CUSTOM_ID && kept.text))) {
    $("editor").value = kept.text;
    store.update({ editorBase: kept.base });
    $("editor-result").replaceChildren(h("p", { class: "hint" }, kept.text === c.text ? "" : "Your edited text (kept in this browser). Revert brings back the file."));
    return;
  }
  $("editor").value = c.text;
  store.update({ editorBase: c.id });
  $("editor-result").replaceChildren();
}

export async function checkEditor() {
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

/** Check the text and, if it loads, run it as the case "yours". */
export async function editorLoad() {
  const info = await checkEditor();
  if (!info) return;
  const text = $("editor").value;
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
    $("editor-result").replaceChildren(h("p", { class: "verdict error" }, `${file.name} has ${file.size} bytes; at most ${MAX_FILE_BYTES} are accepted.`));
    return;
  }
  $("editor").value = await file.text();
  saveEditor();
  await checkEditor();
}

export function editorDownload() {
  const c = currentCase();
  download(`${safeName(c ? c.id : "case")}.json`, "application/json", $("editor").value);
}

/** Back to the chosen case's file. */
export function editorRevert() {
  const c = currentCase();
  const base = c && c.id !== CUSTOM_ID ? c : app.cases.get(app.editorBase);
  if (!base || base.id === CUSTOM_ID) return;
  $("editor").value = base.text;
  store.update({ editorBase: base.id });
  saveEditor();
  $("editor-result").replaceChildren(h("p", { class: "hint" }, `Back to ${base.file}.`));
}
