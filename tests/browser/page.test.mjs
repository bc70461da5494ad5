// The page in a real browser: web/ served on loopback, Debian's Chromium
// driven headless by playwright-core. Run with `./build.sh browser-test`
// (after `./build.sh web`), or `node --test tests/browser/`.
// Screenshots: target/screenshots/*.png — look at them.
//
// What a newcomer does: pick Breakfast Case 1, watch EPike succeed, see
// Pike fail, run both over 20 seeds and read the chart, open a decision's
// search tree, click a node and see its state with the perspective chain,
// evaluate a formula, break a case in the editor, follow a link; and play
// the human.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { join } from "node:path";
import { ROOT, screenshot, replaceText } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

// Offline by construction; window.epikePage and the core's selftest_trap: test-only, not in web/.
const t = testPage();
const { skip, settled, takeProblems } = t;
let page;
before(async () => (page = await t.ready));

async function chooseCase(id) {
  if (!(await page.isVisible(`.case-choice[data-case='${id}']`))) await page.click("#chooser > summary");
  await page.click(`.case-choice[data-case='${id}']`);
  await page.waitForFunction((i) => new URL(location.href).searchParams.get("case") === i, id);
  await settled();
}

async function runToEnd() {
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success, #outcome.failure, #outcome.hang, body[data-status='human_turn'], body[data-status='needs_answer']", { timeout: 60000 });
  await settled();
}

const transcript = () => page.$$eval("#transcript .line .words", (ws) => ws.map((w) => w.textContent.trim()));

async function setTeam(kinds) {
  const selects = await page.$$("#team select");
  assert.equal(selects.length, kinds.length);
  for (let i = 0; i < kinds.length; i++) {
    const sel = selects[i];
    if ((await sel.inputValue()) !== kinds[i]) {
      await sel.selectOption(kinds[i]);
      await settled();
    }
  }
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

test("the page lists the cases by family, with descriptions, from its own server only", { skip }, async () => {
  await t.open();
  assert.equal(await page.textContent("header h1"), "Epistemic Pike");
  assert.match(await page.textContent("#status"), /ready/);
  const index = JSON.parse(await readFile(join(ROOT, "domains/index.json"), "utf8"));
  const families = await page.$$eval(".family", (fs) => fs.map((f) => f.dataset.family));
  assert.deepEqual(families.filter((f) => f !== "models"), index.families.map((f) => f.id), "one section per family, in order");
  const listed = await page.$$eval(".case-choice[data-case]", (bs) => bs.map((b) => b.dataset.case));
  assert.deepEqual(listed, index.cases.map((c) => c.id), "every registered case, in order");
  const card = await page.textContent(".case-choice[data-case='breakfast/case1']");
  assert.match(card, /Breakfast, Case 1/);
  assert.match(card, /Expected: EPike waits/);
  // The random task generator has its parameters.
  assert.equal(await page.$$eval("#random-form input", (i) => i.length), 6);
  await screenshot(page, "01-chooser");
  assert.deepEqual(takeProblems(), []);
});

test("Breakfast Case 1: EPike waits for the drink, fetches the matching container, and succeeds", { skip }, async () => {
  await t.open();
  await chooseCase("breakfast/case1");
  assert.match(await page.textContent("#case-title"), /Breakfast, Case 1/);
  assert.match(await page.textContent("#case-expected"), /EPike waits for the human's drink/);
  assert.equal(await page.textContent("#position"), "at the start (0 steps so far)");
  // The real situation: two worlds, the true one named, C1 in the case's words and highlighted.
  assert.match(await page.textContent("#model-title"), /The real situation at the start/);
  assert.match(await page.textContent("#picture"), /the true world/);
  assert.match(await page.textContent("#worlds .world[data-name='w1']"), /The mug has to go with the coffee/);
  assert.equal(await page.$$eval("#worlds .kb li.differs", (l) => l.length) >= 1, true);
  await page.click("#step");
  await settled();
  // One step at a time: the robot waited, the human acted.
  assert.equal(await page.getAttribute("body", "data-steps"), "1");
  await runToEnd();
  const lines = await transcript();
  assert.ok(lines.some((l) => /Human: (Brew the coffee|Take the orange juice)/.test(l)), lines.join(" | "));
  assert.ok(lines.some((l) => /Robot: Pick up the (mug|glass)/.test(l)), lines.join(" | "));
  assert.match(await page.textContent("#outcome"), /Success/);
  assert.match(await page.textContent("#transcript .outcome-line"), /Outcome: Success/);
  // The decisions before step 1: the robot waited (noop had the best score).
  await page.click("#transcript .line[data-step='0'] .goto");
  await settled();
  const first = await page.textContent("#decisions .decision");
  assert.match(first, /Robot: wait — SearchAction: looking for the best next action/);
  assert.match(first, /→ wait|→ noop/);
  await screenshot(page, "02-case1-epike-waits");
  await page.click("#to-end");
  await settled();
  await screenshot(page, "03-case1-epike-success");
  assert.deepEqual(takeProblems(), []);
});

test("Case 1 with the container first: EPike explains C1, and succeeds", { skip }, async () => {
  await t.open();
  await chooseCase("breakfast/case1_container_first");
  await runToEnd();
  const lines = await transcript();
  assert.match(lines[1], /^Robot: The mug has to go with the coffee and the glass has to go with the orange juice\./, lines.join(" | "));
  assert.match(await page.textContent("#transcript .line[data-step='1'] .changes"), /Human now believes that the mug has to go with the coffee/);
  assert.match(await page.textContent("#outcome"), /Success/);
  await screenshot(page, "04-container-first-explains");
  assert.deepEqual(takeProblems(), []);
});

test("Pike fails on Case 1, and EPike vs Pike side by side", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=pike,pike&seed=0");
  await settled();
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Failure/, (await transcript()).join(" | "));
  await screenshot(page, "05-case1-pike-fails");

  await page.click(".tab[data-tab='compare']");
  assert.equal(await page.inputValue("#compare-left"), "epike,epike");
  assert.equal(await page.inputValue("#compare-right"), "pike,pike");
  await page.click("#compare-run");
  await page.waitForSelector("#compare .column[data-outcome]");
  const outcomes = await page.$$eval("#compare .column", (cs) => cs.map((c) => c.dataset.outcome));
  assert.deepEqual(outcomes, ["success", "failure"]);
  await screenshot(page, "06-epike-vs-pike");
  assert.deepEqual(takeProblems(), []);
});

/** The batch chart's bars: what each says as text, and its counts. */
const chartBars = () =>
  page.$$eval("#compare-seeds-result svg.batch-chart g.team-bar", (gs) =>
    gs.map((g) => ({
      team: g.dataset.team,
      name: g.querySelector("text.team-name").textContent,
      summary: g.querySelector("text.summary").textContent,
      rate: g.querySelector("text.rate").textContent,
      inside: Object.fromEntries([...g.querySelectorAll("text.count")].map((c) => [c.classList[1], c.textContent])),
      runs: Number(g.dataset.runs),
    })),
  );

/** "14 success · 6 failure (… believed by every agent) · 0 hang" as numbers. */
function counts(summary) {
  const m = /^(\d+) success · (\d+) failure(?: \((all|none|\d+) believed by every agent\))? · (\d+) hang/.exec(summary);
  assert.ok(m, summary);
  const failure = Number(m[2]);
  return { success: Number(m[1]), failure, believed: m[3] === "all" ? failure : m[3] === "none" ? 0 : Number(m[3] || 0), hang: Number(m[4]) };
}

async function runBatch(size) {
  await page.selectOption("#compare-batch-size", String(size));
  assert.equal(await page.textContent("#compare-seeds"), `Seeds 0–${size - 1}`);
  await page.click("#compare-seeds");
  await page.waitForSelector("#compare-seeds-progress[data-state='done']", { timeout: 60000 });
  return chartBars();
}

test("a batch of seeds: a chart of success, failure and hang per team, with progress and cancel", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0&it=200&tab=compare");
  await settled();
  assert.equal(await page.inputValue("#compare-batch-size"), "20");
  const [epike, pike] = await runBatch(20);
  assert.equal(epike.team, "epike,epike");
  assert.equal(epike.name, "EPike team");
  assert.equal(pike.team, "pike,pike");
  assert.deepEqual(counts(epike.summary), { success: 20, failure: 0, believed: 0, hang: 0 }, epike.summary);
  assert.equal(epike.inside.success, "20");
  assert.equal(epike.rate, "20 of 20 succeed");
  const p = counts(pike.summary);
  assert.ok(p.success < 20 && p.failure > 0, pike.summary);
  assert.equal(p.success + p.failure + p.hang, 20, pike.summary);
  assert.equal(p.believed, 0, "Pike never makes its failure known");
  assert.equal(await page.textContent("#compare-seeds-progress"), "Done: 20 seeds for each team.");
  assert.match(await page.textContent("#compare-seeds-result .batch-title"), /^Seeds 0–19, 200 iterations per decision, step cap 40$/);
  assert.match(await page.textContent("#compare-seeds-result svg.batch-chart"), /every agent believes it failed/, "the legend");
  // The table: every seed of both teams, as the chart counts them.
  const cells = await page.$$eval("#compare-seeds-result tbody tr", (rs) => rs.map((r) => [r.dataset.team, [...r.querySelectorAll("td")].map((td) => td.dataset.outcome)]));
  const byTeam = (k) => cells.filter(([team]) => team === k).flatMap(([, o]) => o);
  assert.equal(byTeam("epike,epike").filter((o) => o === "success").length, 20);
  assert.equal(byTeam("pike,pike").filter((o) => o === "failure").length, p.failure);
  await screenshot(page, "20-batch-chart");
  // A failed seed of Pike opens as a run, with the batch's budget.
  const seed = byTeam("pike,pike").indexOf("failure");
  await page.click(`#compare-seeds-result tr[data-team='pike,pike'] td[data-seed='${seed}'] button`);
  await page.waitForSelector("#outcome.failure", { timeout: 30000 });
  await settled();
  assert.equal(await page.inputValue("#seed"), String(seed));
  const link = new URL(page.url()).searchParams;
  assert.deepEqual([link.get("team"), link.get("it"), link.get("seed")], ["pike,pike", "200", String(seed)]);

  // A long batch shows its progress and can be cancelled; the run shown comes back.
  await page.click(".tab[data-tab='compare']");
  assert.equal(await page.isVisible("#compare-seeds-result svg.batch-chart"), true, "the batch stays when a run is opened");
  await page.fill("#iterations", "20000");
  await page.dispatchEvent("#iterations", "change");
  await settled();
  await page.click("#step");
  await settled();
  const steps = await page.getAttribute("body", "data-steps");
  assert.equal(steps, "1");
  await page.selectOption("#compare-batch-size", "50");
  await page.click("#compare-seeds");
  await page.waitForSelector("#compare-seeds-cancel", { state: "visible" });
  await page.waitForFunction(() => Number(document.querySelector("#compare-seeds-result g.team-bar")?.dataset.runs) >= 2, null, { timeout: 30000 });
  assert.match(await page.textContent("#compare-seeds-progress"), /^Seed \d+ of 50: (EPike|Pike) team running…$/);
  await page.click("#compare-seeds-cancel");
  await page.waitForSelector("#compare-seeds-progress[data-state='cancelled']");
  assert.match(await page.textContent("#compare-seeds-progress"), /^Cancelled at seed \d+ of 50: \d+ seeds? finished for both teams\.$/);
  assert.equal(await page.isVisible("#compare-seeds-cancel"), false);
  assert.equal(await page.isEnabled("#compare-seeds"), true);
  const partial = await chartBars();
  assert.ok(partial.every((b) => b.runs >= 1 && b.runs < 50), JSON.stringify(partial));
  assert.match(partial[0].summary, /\(\d+ of 50 run\)$/);
  await page.waitForFunction(() => window.epikePage.app.run && !window.epikePage.core.busy && /ready|Batch cancelled/.test(document.querySelector("#status").textContent));
  await settled();
  assert.equal(await page.isVisible("#errors"), false, "a cancel is not an error");
  assert.equal(await page.getAttribute("body", "data-steps"), steps, "the open run is replayed as it was");
  await screenshot(page, "21-batch-cancelled");
  assert.deepEqual(takeProblems(), []);
});

test("a decision's search tree: click a node, see its state as Robot thinks Human thinks", { skip }, async () => {
  await t.open("?case=breakfast/case1_container_first&team=epike,epike&seed=0");
  await settled();
  await page.click("#step");
  await settled();
  await page.click("#to-start");
  await settled();
  await page.click("#decisions .open-tree");
  await page.waitForSelector("#tree svg g.node");
  assert.equal(await page.getAttribute(".tab[data-tab='tree']", "aria-selected"), "true");
  // The paper's shapes: a bold root circle, diamonds, squares, circles.
  assert.equal(await page.$$eval("#tree g.node.root_decision circle", (c) => c.length), 1);
  for (const kind of ["split", "predict", "decision"]) {
    assert.ok((await page.$$eval(`#tree g.node.${kind}`, (g) => g.length)) > 0, kind);
  }
  assert.ok((await page.$$eval("#tree path.edge.subjective", (p) => p.map((e) => Number(e.getAttribute("stroke-width"))))).every((w) => w > 3));
  assert.match(await page.textContent("#tree-why"), /explain/);
  assert.match(await page.textContent("#tree-caption"), /The tree has \d+ nodes/);
  // A node seen from the human's perspective inside the robot's: unfold to it, then click it.
  const target = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    const n = t.data.nodes.find((x) => x.chain.join(",") === "R,H" && x.kind === "decision");
    return n ? n.id : null;
  });
  assert.notEqual(target, null, "the tree has a node seen as R thinks H thinks");
  // Only the nodes in view are drawn: unfold to the target and centre it.
  await page.evaluate((id) => window.epikePage.treeView.focus(id), target);
  await page.click(`#tree g.node[data-id='${target}']`);
  await page.waitForFunction((n) => document.body.dataset.target?.endsWith(`:${n}`), target);
  await settled();
  assert.match(await page.textContent("#model-title"), new RegExp(`Search tree node #${target} of decision #0`));
  assert.match(await page.textContent("#model-description"), /Robot thinks Human thinks/);
  assert.match(await page.textContent("#perspective-chain"), /Robot thinks Human thinks/);
  assert.match(await page.textContent("#tree-node"), /Seen as: Robot thinks Human thinks/);
  assert.equal(await page.getAttribute(".state-choice[data-of='node']", "aria-current"), "true");
  await screenshot(page, "07-tree-node-state");
  // Nested further: what the human believes there.
  await page.click(".agent-view[data-agent='H']");
  await page.waitForFunction(() => /Robot thinks Human thinks Human believes|What Robot thinks Human thinks Human believes/.test(document.querySelector("#view-caption").textContent));
  assert.deepEqual(takeProblems(), []);
});

test("a formula on the run's state: matching worlds highlighted, parse errors with a caret", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await settled();
  assert.equal(await evaluateFormula("B[R] in(C1)"), "true");
  assert.deepEqual(await page.$$eval("#picture g.node.match", (gs) => gs.map((g) => g.dataset.name)), ["w1"]);
  assert.deepEqual(await page.$$eval("#worlds .world.match", (gs) => gs.map((g) => g.dataset.name)), ["w1"]);
  assert.equal(await evaluateFormula("B[H] in(C1)"), "false");
  // The human's own view: H does not believe C1.
  await page.click(".agent-view[data-agent='H']");
  await page.waitForFunction(() => /B\[H\]/.test(document.querySelector("#formula-result .reading")?.textContent || ""));
  // After the run, at the end: everybody believes the task succeeded.
  await runToEnd();
  await page.click(".state-choice[data-of='truth']");
  await settled();
  assert.equal(await evaluateFormula("suc & B[R] suc & B[H] suc"), "true");
  await page.click("#file-formulas-box > summary");
  await page.click("#file-formulas .formula-choice >> nth=0");
  await page.waitForFunction(() => document.querySelector("#formula").value.startsWith("B[R] in("));
  assert.equal(await evaluateFormula("B[R] in(C1) & "), "error");
  assert.match(await page.textContent("#formula-result"), /does not parse/);
  const [line, mark] = (await page.textContent("#formula-caret")).split("\n");
  assert.equal(line, "B[R] in(C1) & ");
  assert.match(mark, /^ *\^$/);
  await screenshot(page, "08-formula-error");
  assert.equal(await evaluateFormula("B[R] in(C1)"), "true");
  await screenshot(page, "09-formula-true");
  assert.deepEqual(takeProblems(), []);
});

test("the case editor: a broken case names the field; edits load, run and survive a reload", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await settled();
  await page.click(".tab[data-tab='editor']");
  const good = await readFile(join(ROOT, "domains/breakfast/case1.json"), "utf8");
  assert.equal(await page.$eval("#editor", (e) => e.value), good);
  await replaceText(page, "#editor", good.replace('"ego": "R"', '"ego": "Q"'));
  await page.click("#editor-validate");
  await page.waitForSelector("#editor-result[data-state='error']");
  assert.match(await page.textContent("#editor-result"), /yours\.json: ego/);
  assert.match(await page.textContent("#editor-result"), /unknown agent "Q"/);
  await screenshot(page, "10-editor-error");
  // A formula that does not parse: a caret under it.
  await replaceText(page, "#editor", good.replace('"formula": "B[H] in(C1)"', '"formula": "B[H] in(C1"'));
  await page.click("#editor-validate");
  await page.waitForSelector("#editor-result[data-state='error'] pre.caret");
  assert.match(await page.textContent("#editor-result"), /checks\[4\]\.formula/);
  // An edit that loads: the name changes and the run starts.
  const renamed = good.replace('"name": "Breakfast, Case 1:', '"name": "My Case 1:');
  await replaceText(page, "#editor", renamed);
  await page.click("#editor-load");
  await page.waitForFunction(() => /My Case 1/.test(document.querySelector("#case-title").textContent));
  await settled();
  assert.match(page.url(), /case=yours/);
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Success/);
  // Reload: the edited case comes back from this browser's storage.
  await page.reload();
  await page.waitForSelector("body[data-ready='true']");
  await settled();
  assert.match(await page.textContent("#case-title"), /My Case 1/);
  await page.click(".tab[data-tab='editor']");
  assert.equal(await page.$eval("#editor", (e) => e.value), renamed);
  // Download gives the text; revert brings the file back.
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#editor-download")]);
  assert.equal(await readFile(await dl.path(), "utf8"), renamed);
  // Upload: an oversize file gets a clear message.
  await page.setInputFiles("#editor-file", { name: "huge.json", mimeType: "application/json", buffer: Buffer.alloc((4 << 20) + 1, 32) });
  await page.waitForFunction(() => /huge\.json has \d+ bytes/.test(document.querySelector("#editor-result").textContent));
  assert.deepEqual(takeProblems(), []);
});

test("a link reproduces the run, the step, the tree node and the view", { skip }, async () => {
  await t.open("?case=breakfast/case1_container_first&team=epike,epike&seed=4&it=800");
  await settled();
  await runToEnd();
  await page.click("#transcript .line[data-step='1'] .goto");
  await settled();
  await page.click("#decisions .open-tree");
  await page.waitForSelector("#tree svg g.node.split");
  const node = await page.$eval("#tree g.node.split", (g) => g.dataset.id);
  await page.click(`#tree g.node[data-id='${node}']`);
  await page.waitForFunction((n) => document.body.dataset.target?.endsWith(`:${n}`), Number(node));
  await settled();
  await page.click(".agent-view[data-agent='H']");
  await page.waitForFunction(() => /view=H/.test(location.search));
  const url = page.url();
  assert.match(url, /step=1/);
  assert.match(url, /show=node/);
  assert.match(url, /node=\d+/);
  const want = {
    title: await page.textContent("#model-title"),
    caption: await page.textContent("#view-caption"),
    target: await page.getAttribute("body", "data-target"),
    lines: await transcript(),
  };
  const other = await t.newPage();
  await other.goto(url);
  await other.waitForSelector("body[data-ready='true']");
  await settled(other);
  await other.waitForFunction((t) => document.body.dataset.target === t, want.target);
  assert.equal(await other.textContent("#model-title"), want.title);
  assert.equal(await other.textContent("#view-caption"), want.caption);
  assert.equal(await other.getAttribute("body", "data-position"), "1");
  assert.deepEqual((await other.$$eval("#transcript .line .words", (ws) => ws.map((w) => w.textContent.trim()))).slice(0, 2), want.lines.slice(0, 2));
  assert.equal(await other.getAttribute(`#tree g.node[data-id='${node}']`, "class"), "node split selected");
  await screenshot(other, "11-deep-link");
  await other.close();
  assert.deepEqual(takeProblems(), []);
});

test("me as the human: the page offers my actions; the robot answers them", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,me&seed=0");
  await settled();
  await runToEnd();
  assert.equal(await page.getAttribute("body", "data-status"), "human_turn");
  assert.match(await page.textContent("#turn"), /Your turn/);
  const options = await page.$$eval("#turn .option[data-action]", (bs) => bs.map((b) => b.textContent));
  assert.ok(options.includes("Human: Brew the coffee."), options.join(" | "));
  assert.ok(options.includes("Human: Take the orange juice from the fridge."), options.join(" | "));
  await screenshot(page, "12-my-turn");
  await page.click("#turn .option[data-action='execute e_juice']");
  await page.waitForSelector("#outcome.success, #outcome.failure, #outcome.hang, body[data-status='human_turn']");
  await settled();
  // After success, with everybody believing it (the core's success_known), the page waits for me: the run ends.
  await page.waitForSelector("#outcome.success", { timeout: 60000 });
  assert.equal(await page.getAttribute("body", "data-status"), "done");
  assert.equal(await page.evaluate(() => window.epikePage.app.run.success_known), true);
  const lines = await transcript();
  assert.ok(lines.includes("Human: Take the orange juice from the fridge."), lines.join(" | "));
  assert.ok(lines.includes("Robot: Pick up the glass."), lines.join(" | "));
  // The moves are in the link.
  assert.match(page.url(), /events=/);
  await screenshot(page, "13-played-human");

  // The robot asks me; I answer.
  await t.open("?case=breakfast/case2_container_first&team=epike,me&seed=0");
  await settled();
  await runToEnd();
  assert.equal(await page.getAttribute("body", "data-status"), "needs_answer");
  assert.match(await page.textContent("#turn"), /Robot asks Human — you:/);
  // The two questions tie (score 0.9 each); with seed 0 the robot asks about the juice.
  assert.match(await page.textContent("#turn .question"), /Robot \(to Human\): Is the drink orange juice\?/);
  await screenshot(page, "14-robot-asks-me");
  await page.click("#turn button[data-answer='1']");
  await page.waitForFunction(() => document.body.dataset.status !== "needs_answer" || document.querySelector("#transcript").textContent.includes("Human: No."));
  await settled();
  const asked = await transcript();
  assert.ok(asked.some((l) => /Robot \(to Human\): Is the drink orange juice\? Human: No\./.test(l)), asked.join(" | "));
  assert.deepEqual(takeProblems(), []);
});

test("embed mode shows just the model and the stepper", { skip }, async () => {
  await t.open("?embed=1&case=breakfast/case1&team=epike,epike&seed=0&step=1");
  await settled();
  assert.equal(await page.isVisible("#chooser"), false);
  assert.equal(await page.isVisible(".work > .left"), false);
  assert.equal(await page.isVisible(".team-row"), false);
  assert.equal(await page.isVisible("#step"), true);
  assert.equal(await page.isVisible("#picture svg"), true);
  assert.equal(await page.getAttribute("body", "data-position"), "1");
  await page.setViewportSize({ width: 900, height: 700 });
  await screenshot(page, "15-embed");
  await page.setViewportSize({ width: 1400, height: 900 });
  assert.deepEqual(takeProblems(), []);
});

test("a long search shows progress and can be cancelled: the run comes back as it was", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0&it=1000000");
  await settled();
  await page.click("#step");
  await page.waitForSelector("#cancel", { state: "visible" });
  await page.waitForFunction(() => Number(document.querySelector("#progress").value) > 0);
  assert.match(await page.textContent("#progress-text"), /Searching: step 1, decision #0/);
  await screenshot(page, "16-searching");
  const started = Date.now();
  await page.click("#cancel");
  await page.waitForSelector("#cancel", { state: "hidden" });
  assert.ok(Date.now() - started < 15000, "cancel is quick");
  await page.waitForFunction(() => window.epikePage.app.run && /ready/.test(document.querySelector("#status").textContent));
  await settled();
  assert.equal(await page.getAttribute("body", "data-steps"), "0");
  assert.equal(await page.isVisible("#errors"), false, "a cancel is not an error");
  // The replayed run works: a smaller budget runs to the end.
  await page.fill("#iterations", "500");
  await page.dispatchEvent("#iterations", "change");
  await settled();
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Success/);
  assert.deepEqual(takeProblems(), []);
});

test("text from a case file is shown as text, never as markup", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0");
  await settled();
  const good = JSON.parse(await readFile(join(ROOT, "domains/breakfast/case1.json"), "utf8"));
  const hostile = structuredClone(good);
  hostile.name = '<img src=x onerror="window.__pwned=1"> Case';
  hostile.description = ['<script>window.__pwned=2</script> & "quotes"', "<b>bold?</b>"];
  hostile.agents = { R: '<svg onload="window.__pwned=3">', H: "H&amp;<i>" };
  hostile.constraints.C1.label = '<img src=y onerror="window.__pwned=4"> ]]> "\\ label';
  hostile.time_points.e_mug.label = "<u>pick</u> the mug";
  await page.click(".tab[data-tab='editor']");
  await replaceText(page, "#editor", JSON.stringify(hostile, null, 1));
  await page.click("#editor-load");
  await page.waitForFunction(() => document.querySelector("#case-title").textContent.includes("<img"));
  await settled();
  await runToEnd();
  assert.equal(await page.textContent("#case-title"), hostile.name);
  assert.equal(await page.$$eval("img, script:not([src]), #picture foreignObject", (e) => e.length), 0);
  assert.equal(await page.evaluate(() => window.__pwned), undefined);
  assert.match(await page.textContent("#picture"), /C1: <img src=y/);
  assert.ok((await transcript()).some((l) => l.includes("<u>pick</u> the mug") || l.includes("Pick up") || l.length > 0));
  await screenshot(page, "17-hostile-text");
  assert.deepEqual(takeProblems(), []);
});

test("exports: the run's JSON, the model's SVG and DOT, the tree's SVG and DOT", { skip }, async () => {
  await t.open("?case=breakfast/case1_container_first&team=epike,epike&seed=0");
  await settled();
  await runToEnd();
  const [run] = await Promise.all([page.waitForEvent("download"), page.click("#download-run")]);
  assert.equal(run.suggestedFilename(), "breakfast_case1_container_first-epike-epike-seed0.json");
  const record = JSON.parse(await readFile(await run.path(), "utf8"));
  assert.equal(record.case, "breakfast/case1_container_first");
  assert.equal(record.outcome, "success");
  const [svg] = await Promise.all([page.waitForEvent("download"), page.click("#download-svg")]);
  assert.match(await readFile(await svg.path(), "utf8"), /<svg[\s>]/);
  const [dot] = await Promise.all([page.waitForEvent("download"), page.click("#download-dot")]);
  assert.match(await readFile(await dot.path(), "utf8"), /^digraph model/);
  const [model] = await Promise.all([page.waitForEvent("download"), page.click("#download-model")]);
  assert.ok(Array.isArray(JSON.parse(await readFile(await model.path(), "utf8")).worlds));
  await page.click("#transcript .line[data-step='0'] .goto");
  await settled();
  await page.click("#decisions .open-tree");
  await page.waitForSelector("#tree svg g.node");
  const [tsvg] = await Promise.all([page.waitForEvent("download"), page.click("#tree-svg")]);
  assert.match(await readFile(await tsvg.path(), "utf8"), /^<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"/);
  const [tdot] = await Promise.all([page.waitForEvent("download"), page.click("#tree-dot")]);
  assert.match(await readFile(await tdot.path(), "utf8"), /^digraph search_tree/);
  assert.deepEqual(takeProblems(), []);
});

test("the generator's knower goes into the id, and patience springs a wait trap", { skip }, async () => {
  await t.open();
  await page.fill("#random-variables", "4");
  await page.fill("#random-diff", "2");
  await page.selectOption("#random-knower", "ego");
  await page.click("#random-form button[type='submit']");
  await page.waitForFunction(() => /case=random%2Fv4-d2-o\d+-c\d+-diff2-kego-s0|case=random\/v4-d2-o\d+-c\d+-diff2-kego-s0/.test(location.search));
  await settled();
  assert.match(await page.textContent("#case-title"), /Random task: V=4.*knower ego/);
  // The link opens the same task again.
  await t.open(new URL(page.url()).search);
  await settled();
  assert.match(await page.textContent("#case-title"), /knower ego/);
  // A wait trap: the paper's agents hang; with patience 2 the team succeeds.
  await t.open("?case=breakfast/wait_trap&it=100");
  await settled();
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Hang|Nobody acts/);
  await page.fill("#patience", "2");
  await page.dispatchEvent("#patience", "change");
  await settled();
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Success/);
  assert.deepEqual(takeProblems(), []);
});

test("a random task from the generator's parameters runs", { skip }, async () => {
  await t.open();
  await page.fill("#random-variables", "3");
  await page.fill("#random-seed", "11");
  await page.click("#random-form button[type='submit']");
  await page.waitForFunction(() => /case=random/.test(location.search));
  await settled();
  assert.match(await page.textContent("#case-title"), /Random task: V=3/);
  await runToEnd();
  assert.match(await page.textContent("#outcome"), /Success|Failure|Nobody acts/);
  const url = page.url();
  await t.open(new URL(url).search);
  await settled();
  assert.match(await page.textContent("#case-title"), /Random task: V=3.*seed 11/);
  await screenshot(page, "18-random-task");
  // A batch of seeds on the random task, the same way as on a case of the registry.
  await page.fill("#iterations", "200");
  await page.dispatchEvent("#iterations", "change");
  await settled();
  await page.click(".tab[data-tab='compare']");
  const bars = await runBatch(10);
  assert.equal(bars.length, 2);
  for (const b of bars) {
    const k = counts(b.summary);
    assert.equal(k.success + k.failure + k.hang, 10, b.summary);
    assert.equal(b.runs, 10);
  }
  assert.match(await page.textContent("#compare-seeds-result .batch-title"), /^Seeds 0–9, 200 iterations per decision/);
  assert.deepEqual(takeProblems(), []);
});

test("model files still show, with their formulas, and perspectives", { skip }, async () => {
  await t.open("?model=breakfast_case1.json");
  await settled();
  assert.deepEqual(await page.$$eval("#picture g.node", (gs) => gs.map((g) => g.dataset.name)), ["w1", "w2"]);
  assert.equal(await page.$$eval("#file-formulas .formula-choice", (f) => f.length), 4);
  await page.click(".agent-view[data-agent='R']");
  await page.waitForFunction(() => /What R believes/.test(document.querySelector("#view-caption").textContent));
  await page.click(".agent-view[data-agent='H']");
  await page.waitForFunction(() => /What R thinks H believes/.test(document.querySelector("#view-caption").textContent));
  // The caption comes before the picture (laid out by Graphviz in its worker).
  await settled();
  assert.deepEqual(await page.$$eval("#picture g.node.designated", (gs) => gs.map((g) => g.dataset.name)), ["w2"]);
  await screenshot(page, "19-model-file");
  assert.deepEqual(takeProblems(), []);
});

test("a crash of the core (a wasm trap) restarts its worker and brings the run back", { skip }, async () => {
  await t.open("?case=breakfast/case1&team=epike,epike&seed=0&step=1");
  await settled();
  const kind = await page.evaluate(() => window.epikePage.core.call("selftest_trap").catch((e) => e.kind));
  assert.equal(kind, "internal");
  await page.waitForSelector("#errors .error");
  assert.match(await page.textContent("#errors .error"), /The core restarted/);
  await page.waitForFunction(() => window.epikePage.app.run && !window.epikePage.core.busy);
  await settled();
  assert.equal(await page.getAttribute("body", "data-position"), "1");
  assert.equal(await evaluateFormula("B[R] in(C1)"), "true");
  assert.deepEqual(takeProblems(), []);
});

test("a bad link says what is wrong and the page goes on: an unknown case, events that are not JSON", { skip }, async () => {
  await t.open("?case=nope&it=abc");
  assert.match(await page.textContent("#errors .error"), /The link names an unknown case/);
  await t.open("?case=breakfast/case1&events=%7Bbad&seed=123456789012345678901&step=-1");
  await settled();
  assert.match(await page.textContent("#errors"), /The link's events are not JSON/);
  const q = new URL(page.url()).searchParams;
  assert.equal(q.get("seed"), "0", "a seed of 21 digits is not taken");
  assert.equal(q.get("step"), "0");
  assert.equal(q.get("events"), null);
  assert.deepEqual(takeProblems(), []);
});
