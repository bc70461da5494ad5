// The page in a real browser: web/ served on loopback, Debian's Chromium
// driven headless by playwright-core. Run with `./build.sh browser-test`
// (after `./build.sh web`), or `node --test tests/browser/`.
// Screenshots: target/screenshots/*.png — look at them.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, WEB, missingBuild, serve, launch, screenshot } from "./harness.mjs";

const missing = missingBuild();
const skip = missing.length ? `not built (${missing.join(", ")}): run ./build.sh web` : false;

let server;
let browser;
let page;
const problems = []; // console errors, page errors, failed and outside requests

before(async () => {
  if (skip) return;
  server = await serve(WEB);
  browser = await launch();
  const origin = new URL(server.url).origin;
  // Offline by construction: anything not from the page's own server is refused and recorded.
  await browser.context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith(origin) || url.startsWith("blob:") || url.startsWith("data:")) return route.continue();
    problems.push(`request outside the page's origin: ${url}`);
    return route.abort();
  });
  page = await browser.context.newPage();
  page.on("console", (m) => {
    if (m.type() === "error") problems.push(`console error: ${m.text()}`);
  });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on("dialog", (d) => {
    problems.push(`dialog opened: ${d.message()}`);
    d.dismiss();
  });
});

after(async () => {
  if (browser) await browser.stop();
  if (server) await server.stop();
});

/** Take (and forget) the problems seen so far. */
function takeProblems() {
  return problems.splice(0);
}

async function openPage(query = "") {
  await page.goto(server.url + query);
  await page.waitForSelector("body[data-ready='true']", { timeout: 30000 });
}

async function chooseModel(file) {
  await page.click(`.model-choice[data-file='${file}']`);
  await page.waitForSelector(`body[data-model='${file}'] #picture svg`);
}

/** The world names drawn in the picture, in order. */
function drawnWorlds() {
  return page.$$eval("#picture g.node", (gs) => gs.map((g) => g.dataset.name));
}

async function evaluateFormula(text) {
  await page.fill("#formula", text);
  const before = await page.$eval("#formula-result", (e) => e.textContent);
  await page.click("#evaluate");
  await page.waitForFunction(
    (old) => {
      const r = document.querySelector("#formula-result");
      return r.dataset.state && r.textContent !== old;
    },
    before,
  );
  return page.$eval("#formula-result", (e) => e.dataset.state);
}

test("the page loads without console errors and from its own server only", { skip }, async () => {
  await openPage();
  const title = await page.textContent("header h1");
  assert.equal(title, "Epistemic Pike");
  const status = await page.textContent("#status");
  assert.match(status, /ready/);
  const listed = await page.$$eval(".model-choice", (bs) => bs.map((b) => b.dataset.file));
  const index = JSON.parse(await readFile(join(ROOT, "domains/models/index.json"), "utf8"));
  assert.deepEqual(listed, index.models.map((m) => m.file), "the chooser lists the index");
  await page.waitForSelector("#picture svg");
  await screenshot(page, "01-start");
  assert.deepEqual(takeProblems(), []);
});

test("Case 1: the picture shows two worlds, w1 designated, one colour per agent", { skip }, async () => {
  await openPage("?model=figure1.json");
  assert.equal(await page.getAttribute(".model-choice[data-file='figure1.json']", "aria-current"), "true");
  await chooseModel("breakfast_case1.json");
  assert.deepEqual(await drawnWorlds(), ["w1", "w2"]);
  assert.match(await page.textContent("#model-title"), /Case 1/);
  assert.deepEqual(await page.$$eval("#picture g.node.designated", (gs) => gs.map((g) => g.dataset.name)), ["w1"]);
  // The agents' arrows have their colours (src/view/dot.rs), and the legend shows both.
  const strokes = await page.$$eval("#picture g.edge path", (ps) => [...new Set(ps.map((p) => p.getAttribute("stroke")))]);
  assert.ok(strokes.length >= 1, `edges drawn: ${strokes}`);
  assert.deepEqual(await page.$$eval("#legend .swatch", (s) => s.map((e) => e.textContent)), ["R", "H"]);
  assert.match(await page.textContent("#legend"), /strictly more plausible/);
  assert.match(await page.textContent("#legend"), /equally plausible/);
  assert.match(await page.textContent("#constraint-list"), /mug has to go with the coffee/);
  assert.match(page.url(), /model=breakfast_case1\.json/);
  // The file's four formulas (the paper's statements) are listed, all true as expected.
  assert.deepEqual(await page.$$eval("#file-formulas .verdict", (v) => v.map((e) => e.textContent)), ["true", "true", "true", "true"]);
  assert.equal(await page.$$eval("#file-formulas .expect.ok", (v) => v.length), 4);
  await screenshot(page, "02-case1");
  assert.deepEqual(takeProblems(), []);
});

test("evaluating B[R] in(C1) gives true and highlights w1", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  assert.equal(await evaluateFormula("B[R] in(C1)"), "true");
  assert.match(await page.textContent("#formula-result .verdict"), /^true/);
  assert.deepEqual(await page.$$eval("#picture g.node.match", (gs) => gs.map((g) => g.dataset.name)), ["w1"]);
  assert.deepEqual(await page.$$eval("#picture g.node.no-match", (gs) => gs.map((g) => g.dataset.name)), ["w2"]);
  assert.equal(await page.isVisible("#formula-caret"), false);
  await screenshot(page, "03-evaluate-true");

  assert.equal(await evaluateFormula("B[H] in(C1)"), "false");
  // A formula listed in the file, by click.
  await page.click("#file-formulas .formula-choice >> nth=1");
  await page.waitForFunction(() => document.querySelector("#formula").value.startsWith("B[R] B[H]"));
  await page.waitForSelector("#formula-result[data-state='true']");
  assert.deepEqual(takeProblems(), []);
});

test("a broken formula shows the error with a caret under the position", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  assert.equal(await evaluateFormula("B[R] in(C1) & "), "error");
  assert.match(await page.textContent("#formula-result"), /does not parse/);
  assert.equal(await page.isVisible("#formula-caret"), true);
  const caret = await page.textContent("#formula-caret");
  const [line, mark] = caret.split("\n");
  assert.equal(line, "B[R] in(C1) & ");
  assert.match(mark, /^ *\^$/);
  assert.equal(await page.$$eval("#picture g.node.match, #picture g.node.no-match", (gs) => gs.length), 0, "no stale highlight");
  await screenshot(page, "04-formula-error");
  assert.equal(await evaluateFormula("B[Nobody] suc"), "error");
  assert.equal(await evaluateFormula("suc | !suc"), "true");
  assert.equal(await page.isVisible("#formula-caret"), false);
  assert.deepEqual(takeProblems(), []);
});

test("a broken model file (pasted or opened) gives a readable error and keeps the shown model", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  const good = await readFile(join(ROOT, "domains/models/breakfast_case1.json"), "utf8");
  const broken = good.replace('"kb": ["C1"]', '"kb": ["C9"]');
  await page.click("#own-file summary");
  await page.fill("#model-text", broken);
  await page.click("#load-text");
  await page.waitForSelector("#errors .error");
  const text = await page.textContent("#errors .error");
  assert.match(text, /Cannot load pasted\.json/);
  assert.match(text, /pasted\.json: worlds\[0\]\.kb\[0\]/);
  assert.match(text, /C9/);
  assert.deepEqual(await drawnWorlds(), ["w1", "w2"], "the shown model stays");
  await screenshot(page, "05-broken-model");

  // Opening a file: the error names the file; a formula syntax error in it has a caret.
  const badFormula = good.replace('"formula": "B[R] in((mug', '"formula": "B[R] in((mug &');
  await page.setInputFiles("#file-input", { name: "mine.json", mimeType: "application/json", buffer: Buffer.from(badFormula) });
  await page.waitForFunction(() => /mine\.json/.test(document.querySelector("#errors .error h3")?.textContent || ""));
  const first = await page.textContent("#errors .error");
  assert.match(first, /mine\.json: formulas\[0\]\.formula/);
  assert.equal(await page.$$eval("#errors .error:first-child pre.caret", (p) => p.length), 1);

  // Not JSON at all.
  await page.fill("#model-text", "{ this is not json");
  await page.click("#load-text");
  await page.waitForFunction(() => document.querySelectorAll("#errors .error").length >= 3);
  // Dismissing every error hides the area; a good file loads.
  while (await page.$("#errors .error .dismiss")) await page.click("#errors .error .dismiss >> nth=0");
  assert.equal(await page.isVisible("#errors"), false);
  await page.fill("#model-text", good);
  await page.click("#load-text");
  await page.waitForSelector("body[data-model='pasted.json'] #picture svg");
  assert.equal(await page.textContent("#model-title"), "Your model");
  assert.deepEqual(takeProblems(), []);
});

test("perspectives: each agent's view and nested views", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  const designated = () => page.$$eval("#picture g.node.designated", (gs) => gs.map((g) => g.dataset.name));
  const ruledOut = () => page.$$eval("#picture g.node.ruled-out", (gs) => gs.map((g) => g.dataset.name));
  const viewChange = async (click) => {
    const old = await page.textContent("#view-caption");
    await page.click(click);
    await page.waitForFunction((o) => document.querySelector("#view-caption").textContent !== o, old);
    await page.waitForSelector("#picture svg");
  };

  await viewChange(".agent-view[data-agent='H']");
  assert.deepEqual(await designated(), ["w2"], "H finds w2 most plausible");
  assert.deepEqual(await ruledOut(), [], "H cannot tell w1 from w2");
  assert.match(await page.textContent("#view-caption"), /What H believes/);
  assert.equal(await evaluateFormula("in(C1)"), "false");
  assert.match(await page.textContent("#formula-result .reading"), /B\[H\]/);
  await screenshot(page, "06-view-H");

  await viewChange(".crumb >> text=Outside");
  await viewChange(".agent-view[data-agent='R']");
  assert.deepEqual(await designated(), ["w1"]);
  assert.deepEqual(await ruledOut(), ["w2"], "R tells the worlds apart");
  // The formula is re-evaluated in the new view.
  await page.waitForFunction(() => /B\[R\]/.test(document.querySelector("#formula-result .reading")?.textContent || ""));
  assert.equal(await page.$eval("#formula-result", (e) => e.dataset.state), "true");

  await viewChange(".agent-view[data-agent='H']");
  assert.match(await page.textContent("#view-caption"), /What R thinks H believes/);
  assert.deepEqual(await designated(), ["w2"]);
  await page.waitForFunction(() => /B\[R\] B\[H\]/.test(document.querySelector("#formula-result .reading")?.textContent || ""));
  assert.equal(await page.$eval("#formula-result", (e) => e.dataset.state), "false", "R believes H does not believe C1");
  await screenshot(page, "07-view-R-H");
  assert.deepEqual(takeProblems(), []);
});

test("a long call shows progress and can be cancelled; the page recovers", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  const outcome = page.evaluate(() =>
    window.epikePage.core.call("busy", [60000, 600]).then(
      () => "finished",
      (e) => e.kind,
    ),
  );
  await page.waitForSelector("#cancel", { state: "visible" });
  await page.waitForFunction(() => document.querySelector("#progress").value > 0);
  await screenshot(page, "08-busy");
  const started = Date.now();
  await page.click("#cancel");
  assert.equal(await outcome, "cancelled");
  assert.ok(Date.now() - started < 10000, "cancel is immediate");
  await page.waitForSelector("#cancel", { state: "hidden" });
  await page.waitForFunction(() => /ready/.test(document.querySelector("#status").textContent));
  // The new worker has the model again (a new handle): evaluation works.
  await page.waitForFunction(() => window.epikePage.page.current !== null);
  assert.equal(await evaluateFormula("B[R] B[H] !in(C1)"), "true");
  assert.deepEqual(await drawnWorlds(), ["w1", "w2"]);
  assert.equal(await page.isVisible("#errors"), false, "a cancel is not an error");
  assert.deepEqual(takeProblems(), []);
});

test("every example model is drawn with all its worlds", { skip }, async () => {
  const index = JSON.parse(await readFile(join(ROOT, "domains/models/index.json"), "utf8"));
  await openPage();
  for (const m of index.models) {
    await chooseModel(m.file);
    await screenshot(page, `09-example-${m.file.replace(/\.json$/, "")}`);
    const file = JSON.parse(await readFile(join(ROOT, "domains/models", m.file), "utf8"));
    assert.deepEqual(await drawnWorlds(), file.worlds.map((w) => w.name), m.file);
    const bad = await page.$$eval("#file-formulas .expect.bad", (v) => v.length);
    assert.equal(bad, 0, `${m.file}: every formula as the file expects`);
  }
  assert.deepEqual(takeProblems(), []);
});

test("text from a model file is shown as text, never as markup", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  const hostile = {
    description: '<img src=x onerror="window.__pwned=1"> <b>bold?</b> &amp; "quotes"',
    agents: ["R", "H"],
    constraints: {
      C1: { constraint: "true", label: '<script>window.__pwned=2</script> "\\ \n label & <tag>' },
    },
    worlds: [
      { name: '<svg onload="window.__pwned=3">', kb: ["C1"] },
      { name: 'w"2\\" ] ; x -> y [label="injected', kb: [] },
    ],
    plausibility: {
      R: [[['<svg onload="window.__pwned=3">'], ['w"2\\" ] ; x -> y [label="injected']]],
      H: [[['<svg onload="window.__pwned=3">']], [['w"2\\" ] ; x -> y [label="injected']]],
    },
    designated: ['<svg onload="window.__pwned=3">'],
  };
  await page.click("#own-file summary");
  await page.fill("#model-text", JSON.stringify(hostile, null, 1));
  await page.click("#load-text");
  await page.waitForSelector("body[data-model='pasted.json'] #picture svg");
  assert.equal(await page.textContent("#model-description"), hostile.description);
  assert.equal(await page.$$eval("img, script:not([src]), #picture foreignObject", (e) => e.length), 0);
  assert.equal(await page.evaluate(() => window.__pwned), undefined);
  // DOT escaping holds: exactly the two worlds, no injected node, names intact.
  assert.deepEqual(await drawnWorlds(), hostile.worlds.map((w) => w.name));
  const labels = await page.$eval("#picture svg", (s) => s.textContent);
  assert.ok(labels.includes('<svg onload="window.__pwned=3">'), labels);
  assert.ok(!/\binjected\b/.test(await page.$$eval("#picture g.node title", (t) => t.map((e) => e.textContent).join(" "))));
  await screenshot(page, "10-hostile-text");
  assert.deepEqual(takeProblems(), []);
});

test("the SVG and DOT of the picture can be downloaded", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  const [svg] = await Promise.all([page.waitForEvent("download"), page.click("#download-svg")]);
  assert.equal(svg.suggestedFilename(), "breakfast_case1.svg");
  const svgText = await readFile(await svg.path(), "utf8");
  assert.match(svgText, /<svg[\s>]/);
  assert.match(svgText, /strictly more plausible/, "the exported picture has the core's legend");
  const [dot] = await Promise.all([page.waitForEvent("download"), page.click("#download-dot")]);
  assert.equal(dot.suggestedFilename(), "breakfast_case1.dot");
  assert.match(await readFile(await dot.path(), "utf8"), /^digraph model/);
  assert.deepEqual(takeProblems(), []);
});

test("the picture fits the width but stays readable, and zooms", { skip }, async () => {
  await openPage("?model=breakfast_case2.json");
  const width = () => page.$eval("#picture svg", (s) => s.getBoundingClientRect().width);
  const level = () => page.textContent("#zoom-level");
  const fit = await width();
  const natural = await page.$eval("#picture svg", (s) => Number(s.dataset.naturalWidth));
  assert.ok(fit >= natural * 0.75 - 1, `fit keeps at least 75% (${fit} of ${natural})`);
  assert.match(await level(), /\(fit\)/);
  await page.click("#zoom-in");
  assert.ok((await width()) > fit * 1.2, "zoom in");
  assert.doesNotMatch(await level(), /fit/);
  await page.click("#zoom-out");
  await page.click("#zoom-out");
  assert.ok((await width()) < fit, "zoom out");
  await page.click("#zoom-fit");
  assert.ok(Math.abs((await width()) - fit) < 1, "back to fit");
  await screenshot(page, "11-case2-fit");
  assert.deepEqual(takeProblems(), []);
});

test("a crash of the core (a wasm trap) restarts its worker and reopens the model", { skip }, async () => {
  await openPage("?model=breakfast_case1.json");
  assert.equal(await evaluateFormula("B[R] in(C1)"), "true");
  const handle = await page.evaluate(() => window.epikePage.page.current.handle);
  const kind = await page.evaluate(() => window.epikePage.core.call("selftest_trap").catch((e) => e.kind));
  assert.equal(kind, "internal");
  await page.waitForSelector("#errors .error");
  assert.match(await page.textContent("#errors .error"), /The core restarted/);
  await page.waitForFunction((old) => {
    const c = window.epikePage.page.current;
    return c && c.handle !== undefined && window.epikePage.core.ready && document.querySelector("#formula-result").dataset.state === "true";
  }, handle);
  assert.deepEqual(await drawnWorlds(), ["w1", "w2"]);
  assert.equal(await evaluateFormula("B[R] B[H] !in(C1)"), "true");
  // The error shown is the restart, not a console error.
  assert.deepEqual(takeProblems(), []);
});
