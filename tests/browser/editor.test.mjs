// The case editor (CodeMirror, web/views/code-editor.js and
// web/page/editor.js) in headless Chromium: a JSON syntax error and a
// schema error are shown at their place (a lint diagnostic: underline,
// gutter marker, message) and in the result panel as "yours.json: line L,
// column C", which puts the cursor there; the fixed case loads and runs; a
// model file shows its own text; the page's policy refuses nothing
// (CodeMirror's styles go in a constructed stylesheet). A screenshot of the
// editor with an inline error goes to target/screens/.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile, mkdir } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, replaceText } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const SCREENS = join(ROOT, "target", "screens");

const t = testPage();
const { skip } = t;
let page;
before(async () => {
  page = await t.ready;
  if (!skip) await mkdir(SCREENS, { recursive: true });
});

/** The editor's text, as the page reads it. */
const editorText = () => page.$eval("#editor", (e) => e.value);

/** Replace the whole text by typing it (select all, then the keyboard's text input). */
const typeText = (text) => replaceText(page, "#editor", text);

/** The diagnostics CodeMirror shows: the text under each underline. */
async function diagnostics() {
  return page.$$eval(".cm-lintRange-error, .cm-lintRange-warning", (els) => els.map((e) => ({ text: e.textContent })));
}

/** Wait until the editor has the focus and the cursor is on a line matching `re` (CodeMirror syncs the DOM selection). */
async function cursorOn(re) {
  await page.waitForFunction(
    (src) => {
      const content = document.querySelector("#editor");
      const sel = window.getSelection();
      const node = sel.anchorNode && (sel.anchorNode.nodeType === 1 ? sel.anchorNode : sel.anchorNode.parentElement);
      const line = node && node.closest(".cm-line");
      return document.activeElement === content && line && new RegExp(src).test(line.textContent);
    },
    re.source,
    { timeout: 10000 },
  );
}

test("the editor shows a syntax error and a schema error at their place, jumps there, and the fixed case runs", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await page.click(".tab[data-tab='editor']");
  await page.waitForSelector("#editor-host .cm-editor .cm-lineNumbers");
  const good = await readFile(join(ROOT, "domains/breakfast/case1.json"), "utf8");
  assert.equal(await editorText(), good, "the chosen case's text");
  const lines = good.split("\n");

  // 1. A JSON syntax error: a comma before a closing brace on the ego's line.
  const egoLine = lines.findIndex((l) => l.includes('"ego": "R"'));
  assert.ok(egoLine >= 0);
  const broken = good.replace('"ego": "R",', '"ego": "R",,');
  await typeText(broken);
  // As one types, the browser's JSON.parse marks it (a moment later) …
  await page.waitForSelector(".cm-lintRange-error", { timeout: 10000 });
  // … and Check gives the core's error, at serde_json's line and column.
  await page.click("#editor-validate");
  await page.waitForSelector("#editor-result[data-state='error']");
  const where = await page.textContent("#editor-result .location button.place");
  const col = lines[egoLine].indexOf('"ego": "R",') + '"ego": "R",'.length + 1;
  assert.equal(where, `yours.json: line ${egoLine + 1}, column ${col}`);
  assert.doesNotMatch(await page.textContent("#editor-result"), /\?|null/);
  assert.match(await page.textContent("#editor-result .message"), /not valid JSON/);
  const syntax = await diagnostics();
  assert.equal(syntax.length, 1, JSON.stringify(syntax));
  assert.equal(syntax[0].text, ",");
  await page.waitForSelector(".cm-gutter-lint .cm-lint-marker-error");
  // Clicking the place puts the cursor there.
  await page.click("#editor-result .location button.place");
  await cursorOn(/"ego": "R",,/);
  // The message is on the diagnostic too (hovering the underline shows it).
  await page.hover(".cm-lintRange-error");
  await page.waitForSelector(".cm-tooltip-lint .cm-diagnostic-error", { timeout: 10000 });
  assert.match(await page.textContent(".cm-tooltip-lint"), /not valid JSON/);

  // 2. A schema error: an agent that does not exist. The field's value is marked.
  await typeText(good.replace('"ego": "R"', '"ego": "Q"'));
  await page.click("#editor-validate");
  await page.waitForFunction(() => /unknown agent "Q"/.test(document.querySelector("#editor-result").textContent));
  const qcol = lines[egoLine].indexOf('"R"') + 1;
  assert.equal(await page.textContent("#editor-result .location button.place"), `yours.json: line ${egoLine + 1}, column ${qcol}`);
  assert.match(await page.textContent("#editor-result .field"), /yours\.json: ego/);
  const schema = await diagnostics();
  assert.deepEqual(schema.map((d) => d.text), ['"Q"']);
  await page.mouse.move(0, 0);
  await page.hover(".cm-lintRange-error");
  await page.waitForFunction(() => /unknown agent "Q"/.test(document.querySelector(".cm-tooltip-lint")?.textContent || ""), null, { timeout: 10000 });
  await page.screenshot({ path: join(SCREENS, "editor-inline-error.png") });
  await page.click("#editor-result .location button.place");
  await cursorOn(/"ego": "Q"/);

  // 3. Fix it in place (the cursor is on the value) and undo/redo keep working.
  await page.keyboard.press("Control+z");
  assert.equal(await editorText(), broken, "undo brings back the text before");
  await page.keyboard.press("Control+y");
  assert.match(await editorText(), /"ego": "Q"/, "redo");

  // 4. A check that fails: a warning on the whole of its entry, where the core says it is.
  const failing = '"formula": "B[R] B[H] !in((mug & coffee) | (glass & juice))",';
  const at = lines.findIndex((l) => l.includes(failing));
  assert.ok(at > 0 && /"expect": true/.test(lines[at + 1]), "case1's second check expects true");
  const flipped = [...lines.slice(0, at + 1), lines[at + 1].replace("true", "false"), ...lines.slice(at + 2)].join("\n");
  await typeText(flipped);
  await page.click("#editor-validate");
  await page.waitForFunction(() => /Loads, but 1 check fails/.test(document.querySelector("#editor-result").textContent));
  // Show the end of the file (the checks), so that CodeMirror draws their lines.
  await page.click("#editor");
  await page.keyboard.press("Control+End");
  await page.waitForSelector(".cm-lintRange-warning", { timeout: 10000 });
  const marked = await page.$$eval(".cm-lintRange-warning", (els) => [...new Set(els.map((e) => e.closest(".cm-line")?.textContent ?? ""))]);
  // The entry: its opening brace, formula, expect, why and closing brace lines, and nothing else.
  assert.equal(lines[at - 1].trim(), "{");
  assert.deepEqual(marked, flipped.split("\n").slice(at - 1, at + 4), JSON.stringify(marked));
  await page.waitForSelector(".cm-gutter-lint .cm-lint-marker-warning");
  const renamed = good.replace('"name": "Breakfast, Case 1:', '"name": "Fixed Case 1:');
  await typeText(renamed);
  await page.click("#editor-validate");
  await page.waitForFunction(() => /The case is valid/.test(document.querySelector("#editor-result").textContent));
  assert.doesNotMatch(await page.textContent("#editor-result"), /null|undefined/);
  assert.equal((await diagnostics()).length, 0, "a valid case has no diagnostics");
  await page.click("#editor-load");
  await page.waitForFunction(() => /Fixed Case 1/.test(document.querySelector("#case-title").textContent), null, { timeout: 60000 });
  // The URL follows once the run of the loaded case is open (the title comes first).
  await page.waitForFunction(() => /case=yours/.test(location.search), null, { timeout: 60000 });
  // The text is kept in this browser.
  const kept = await page.evaluate(() => JSON.parse(localStorage.getItem("epike.editor.v1")));
  assert.equal(kept.text, renamed);
  assert.deepEqual(t.takeProblems(), []);
});

test("a model file shows its own text in the editor, never the previous case's", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await page.click(".tab[data-tab='editor']");
  const index = JSON.parse(await readFile(join(ROOT, "domains/models/index.json"), "utf8"));
  const entry = (index.models || index)[0];
  const own = await readFile(join(ROOT, "domains/models", entry.file), "utf8");
  if (!(await page.isVisible(`.model-choice[data-file='${entry.file}']`))) await page.click("#chooser > summary");
  await page.click(`.model-choice[data-file='${entry.file}']`);
  await page.waitForFunction((t) => document.querySelector("#editor").value === t, own, { timeout: 30000 });
  assert.match(await page.textContent("#editor-note"), new RegExp(`model file ${entry.file.replace(".", "\\.")}`));
  assert.ok(await page.isDisabled("#editor-load"));
  // Check checks it as a model file; a broken one is marked at its place.
  await page.click("#editor-validate");
  await page.waitForFunction(() => /The model file is valid|Loads, but/.test(document.querySelector("#editor-result").textContent));
  await typeText(own.replace(/"worlds"\s*:/, '"worlds" :: '));
  await page.click("#editor-validate");
  await page.waitForSelector("#editor-result[data-state='error']");
  assert.match(await page.textContent("#editor-result .location"), new RegExp(`${entry.file.replace(".", "\\.")}: line \\d+, column \\d+`));
  assert.equal((await diagnostics()).length, 1);
  // The case's kept text is untouched by the model file's edits.
  const kept = await page.evaluate(() => localStorage.getItem("epike.editor.v1"));
  assert.ok(kept === null || !JSON.parse(kept).text.includes('"worlds" ::'));
  assert.deepEqual(t.takeProblems(), []);
});
