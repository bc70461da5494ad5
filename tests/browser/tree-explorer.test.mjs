// The search-tree explorer on a tree of more than 10^4 nodes (a random
// task, V=12, 30 000 iterations: web/views/tree-view.js), in headless
// Chromium: fit, zoom, pan, focus, breadcrumbs, search by action and by
// agent, unfolding by visits and along the most visited path, keyboard,
// overview and SVG export. Behaviour is asserted; the time of each
// interaction is printed as a benchmark (never asserted: the machine is
// shared). Screenshots: target/screens/tree-*.png.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { readFile, mkdir } from "node:fs/promises";
import { join } from "node:path";
import { ROOT } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

const SCREENS = process.env.EPIKE_TREE_SCREENS || join(ROOT, "target", "screens");
const CASE = "?case=random/v12-d3-o22-c12-diff1-s0&team=epike,epike&seed=0&it=30000";

// A search of 30 000 iterations and a tree of 10^4 nodes take their time.
const t = testPage({ timeout: 300000 });
const { skip, idle } = t;
let page;
before(async () => (page = await t.ready));

async function shot(name) {
  await mkdir(SCREENS, { recursive: true });
  const path = join(SCREENS, `${name}.png`);
  await page.locator("section.left").screenshot({ path }); // the tree's panel
  return path;
}

/** Facts about the view, read in the page. */
const view = () =>
  page.evaluate(() => {
    const t = window.epikePage.treeView;
    const r0 = t.frame.getBoundingClientRect();
    const f = { left: r0.left + t.frame.clientLeft, top: r0.top + t.frame.clientTop, width: t.frame.clientWidth, height: t.frame.clientHeight };
    const tr = t.transform;
    const b = t.layout.bounds;
    const root = t.screenOf(t.data.nodes[0].id);
    const groups = [...t.layer.querySelectorAll("g.node")].map((g) => {
      const r = g.querySelector(".hit").getBoundingClientRect(); // the node's whole box
      return { id: Number(g.dataset.id), x0: r.left - f.left, y0: r.top - f.top, x1: r.right - f.left, y1: r.bottom - f.top };
    });
    return {
      w: f.width,
      h: f.height,
      k: tr.k,
      tx: tr.x,
      ty: tr.y,
      box: [tr.applyX(b.x0), tr.applyY(b.y0), tr.applyX(b.x1), tr.applyY(b.y1)],
      root,
      mode: t.mode,
      drawn: Number(t.layer.dataset.drawn),
      laidOut: t.layout.count,
      loaded: t.data.nodes.length,
      groups,
      selected: t.selected,
      crumbs: [...document.querySelectorAll("#tree-crumbs .crumb")].map((c) => Number(c.dataset.id)),
    };
  });

/**
 * Time `expr` (a method call on the tree view, as text) in the page: from
 * the call to the frame after it (so drawing counts), `n` times; the
 * longest task the page ran meanwhile too.
 */
async function bench(name, expr, n = 5) {
  const cpu0 = await mainThreadCpu();
  const r = await page.evaluate(
    async ([code, runs]) => {
      const t = window.epikePage.treeView;
      const f = new Function("t", `return (${code});`);
      let longest = 0;
      const obs = new PerformanceObserver((l) => {
        for (const e of l.getEntries()) longest = Math.max(longest, e.duration);
      });
      obs.observe({ type: "longtask", buffered: false });
      const ms = [];
      for (let i = 0; i < runs; i++) {
        const t0 = performance.now();
        f(t);
        await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
        ms.push(performance.now() - t0);
      }
      await new Promise((r) => setTimeout(r, 50));
      obs.disconnect();
      ms.sort((a, b) => a - b);
      return { median: ms[ms.length >> 1], max: ms[ms.length - 1], longest, timing: { ...t.timing } };
    },
    [expr, n],
  );
  const cpu = ((await mainThreadCpu()) - cpu0) / n;
  figures.push([name, cpu, r.median, r.max, r.longest, r.timing]);
  return r;
}
const figures = [];
let cdp = null;

/** The page's main thread's CPU time so far (ms): Chromium's TaskDuration metric in thread ticks. */
async function mainThreadCpu() {
  if (!cdp) {
    cdp = await page.context().newCDPSession(page);
    await cdp.send("Performance.enable", { timeDomain: "threadTicks" });
  }
  const { metrics } = await cdp.send("Performance.getMetrics");
  return 1000 * metrics.find((m) => m.name === "TaskDuration").value;
}

const near = (a, b, eps = 1.5) => Math.abs(a - b) <= eps;

test("a 10^4-node search tree: fit, zoom, pan, focus, breadcrumbs, search, unfold, keyboard, overview, export", { skip, timeout: 600000 }, async () => {
  await t.open(CASE);
  await page.click("#step");
  await idle();
  await page.click("#to-start");
  await idle();
  await page.click("#decisions .open-tree");
  await page.waitForFunction(() => window.epikePage.treeView.layout && window.epikePage.treeView.layout.count > 0, null, { timeout: 120000 });
  let v = await view();
  assert.ok(v.loaded >= 10000, `the page loads at least 10^4 nodes of this tree (got ${v.loaded})`);
  assert.match(await page.textContent("#tree-caption"), new RegExp(`the ${v.loaded} most visited are loaded, ${v.laidOut} of them unfolded`));
  // The first view: the root is in the frame, with nodes around it.
  assert.ok(v.root.x >= 0 && v.root.x <= v.w && v.root.y >= 0 && v.root.y <= v.h, "the root is in view");
  assert.ok(v.groups.some((g) => g.id === 0) || v.mode === "canvas");

  // Unfold everything loaded: more than 10^4 nodes laid out, fitted, on the canvas.
  await bench("unfold all (layout + fit)", "t.unfoldAll()", 3);
  v = await view();
  assert.equal(v.laidOut, v.loaded);
  assert.equal(v.mode, "canvas");
  assert.equal(v.groups.length, 0, "no node groups in the DOM at the overview");
  assert.equal(v.drawn, v.laidOut, "fitted: every node is in view");
  for (const [c, lim] of [[v.box[0], 0], [v.box[1], 0]]) assert.ok(c >= lim - 0.5, `drawn box inside the frame (${v.box})`);
  assert.ok(v.box[2] <= v.w + 0.5 && v.box[3] <= v.h + 0.5, `drawn box inside the frame (${v.box}, ${v.w}×${v.h})`);
  assert.ok(v.root.x >= 0 && v.root.x <= v.w && v.root.y >= 0 && v.root.y <= v.h, "the root is in the frame");
  await shot("tree-fit");

  await bench("fit", "t.fit()");
  // Zoom steps around the centre: scale ×1.25, the centre stays.
  const before = await view();
  await bench("zoom in step", "t.zoomBy(1.25)", 1);
  v = await view();
  assert.ok(near(v.k, before.k * 1.25, 1e-9), `zoom ×1.25 (${before.k} → ${v.k})`);
  assert.ok(near((v.w / 2 - v.tx) / v.k, (before.w / 2 - before.tx) / before.k, 1e-6), "the centre stays");
  await bench("zoom step in/out", "t.zoomBy(1.25), t.zoomBy(0.8)");
  // Pan: the view moves by exactly the pixels asked.
  const p0 = await view();
  await bench("pan 40 px", "t.panBy(40, 0)", 1);
  v = await view();
  assert.ok(near(v.tx, p0.tx + 40, 1e-6) && near(v.ty, p0.ty, 1e-6), "pan by 40 px");
  await bench("pan", "t.panBy(-13, 17)");
  await page.evaluate(() => {
    const t = window.epikePage.treeView;
    // The overview's shapes where the tree is densest: the middle of its largest column.
    const col = t.layout.columns.reduce((a, c) => (c.end - c.start > a.end - a.start ? c : a));
    const mid = (col.start + col.end) >> 1;
    t.centreOn(t.layout.x[mid] - 1000, t.layout.y[mid], 0.025);
  });
  v = await view();
  assert.equal(v.mode, "canvas");
  assert.ok(v.drawn > 400 && v.drawn < v.laidOut, `zoomed: ${v.drawn} of ${v.laidOut} in view`);
  const outside = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    const [x0, y0, x1, y1] = t.viewport();
    const L = t.layout;
    return t.drawn.nodes.filter((i) => L.x[i] + 214 < x0 || L.x[i] - 16 > x1 || L.y[i] + 17 < y0 || L.y[i] - 17 > y1).length;
  });
  assert.equal(outside, 0, "only nodes in view are drawn");
  await shot("tree-zoomed");
  await bench("zoom step (zoomed in)", "t.zoomBy(1.25), t.zoomBy(0.8)");
  await bench("pan (zoomed in)", "t.panBy(-31, 23)");

  // Focus a deep node: it is centred; only nodes in view are in the DOM.
  const deep = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    let best = t.data.nodes[0];
    for (const n of t.data.nodes) if (n.depth > best.depth || (n.depth === best.depth && n.visits > best.visits)) best = n;
    return best.id;
  });
  await bench("select + focus a node", `t.select(${deep})`, 1);
  await bench("focus", `t.focus(${deep})`);
  v = await view();
  const at = await page.evaluate((id) => window.epikePage.treeView.screenOf(id), deep);
  assert.ok(near(at.x, v.w / 2) && near(at.y, v.h / 2), `the focused node is centred (${at.x},${at.y} in ${v.w}×${v.h})`);
  assert.equal(v.mode, "svg");
  assert.ok(v.groups.length > 0 && v.groups.length === v.drawn && v.drawn < v.laidOut, `${v.drawn} of ${v.laidOut} drawn`);
  for (const g of v.groups) assert.ok(g.x1 >= -1 && g.x0 <= v.w + 1 && g.y1 >= -1 && g.y0 <= v.h + 1, `node ${g.id} in the DOM is in view (${g.x0},${g.y0}–${g.x1},${g.y1})`);
  assert.ok(v.groups.some((g) => g.id === deep));
  assert.equal(await page.getAttribute(`#tree g.node[data-id='${deep}']`, "class"), `node ${await page.evaluate((id) => window.epikePage.treeView.byId.get(id).kind, deep)} selected`);
  // Node kinds read as the core's labels (limits().labels.node_kind), passed in the drawing options.
  const labels = await page.evaluate(() => window.epikePage.core.call("limits", []).then((l) => l.labels.node_kind));
  assert.equal(labels.root_decision, "root decision", "the core's label of the root kind");
  const kinds = await page.$$eval("#tree g.node", (gs) => gs.map((g) => ({ kind: g.dataset.kind, aria: g.getAttribute("aria-label"), title: g.querySelector("title")?.textContent || "" })));
  assert.ok(kinds.length > 0);
  for (const k of kinds) {
    assert.ok(labels[k.kind], `a label for ${k.kind}`);
    assert.ok(k.aria.startsWith(`${labels[k.kind]} node `) && k.title.startsWith(`${labels[k.kind]} #`), JSON.stringify(k));
  }
  // Breadcrumbs: the path from the root, by the parents.
  const path = await page.evaluate((id) => {
    const t = window.epikePage.treeView;
    const out = [];
    for (let n = t.byId.get(id); n; n = n.parent === null ? null : t.byId.get(n.parent)) out.unshift(n.id);
    return out;
  }, deep);
  assert.deepEqual(v.crumbs, path);
  assert.ok(path.length >= 4, "a deep node");
  assert.match(await page.textContent("#tree-node"), new RegExp(`node #${deep}\\b`));
  await shot("tree-focus-breadcrumbs");
  // A breadcrumb takes you there.
  await page.click(`#tree-crumbs .crumb[data-id='${path[1]}']`);
  v = await view();
  assert.equal(v.selected, path[1]);
  const c1 = await page.evaluate((id) => window.epikePage.treeView.screenOf(id), path[1]);
  assert.ok(near(c1.x, v.w / 2) && near(c1.y, v.h / 2), "the breadcrumb's node is centred");
  assert.deepEqual(v.crumbs, path.slice(0, 2));

  // Keyboard: the selected node's group takes focus; ← goes to the parent, → to the first child.
  await page.focus(`#tree g.node[data-id='${path[1]}']`);
  await page.keyboard.press("ArrowLeft");
  assert.equal((await view()).selected, path[0]);
  assert.equal(await page.evaluate(() => document.activeElement.dataset.id), String(path[0]), "focus follows");
  await page.keyboard.press("ArrowRight");
  const firstChild = await page.evaluate((id) => window.epikePage.treeView.byId.get(id).children[0], path[0]);
  assert.equal((await view()).selected, firstChild);
  // From the frame, Enter goes into the tree at the selected node.
  await page.evaluate(() => window.epikePage.treeView.fit());
  await page.focus("#tree-frame");
  await page.keyboard.press("Enter");
  assert.equal(await page.evaluate(() => document.activeElement.dataset.id), String(firstChild), "Enter on the frame focuses the selected node");
  // A click on a node group selects it (and shows its state).
  await page.evaluate(() => window.epikePage.treeView.zoomBy(0.6));
  const vk = await view();
  const other = vk.groups.find((g) => g.id !== firstChild && g.id !== path[0] && g.x0 >= 0 && g.x1 <= vk.w && g.y0 >= 0 && g.y1 <= vk.h);
  await page.click(`#tree g.node[data-id='${other.id}']`);
  assert.equal((await view()).selected, other.id);

  // Search by action: exactly the nodes whose action or sentence has the word; Next goes to each.
  const word = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    const n = t.data.nodes.find((x) => x.depth >= 2 && x.action && x.action !== "noop");
    return n.action.split(/[^A-Za-z0-9_]+/).filter((s) => s.length > 2).pop();
  });
  await page.fill("#tree-search", word);
  const want = await page.evaluate(
    (w) =>
      window.epikePage.treeView.data.nodes
        .filter((n) => `${n.action || ""} ${n.words || ""}`.toLowerCase().includes(w.toLowerCase()))
        .map((n) => n.id),
    word,
  );
  const hits = await page.evaluate(() => window.epikePage.treeView.hits);
  assert.ok(want.length > 0);
  assert.deepEqual(hits, want, `search “${word}”`);
  await page.press("#tree-search", "Enter");
  v = await view();
  assert.equal(v.selected, hits[0]);
  const h0 = await page.evaluate((id) => window.epikePage.treeView.screenOf(id), hits[0]);
  assert.ok(near(h0.x, v.w / 2) && near(h0.y, v.h / 2), "the match is centred");
  assert.match(await page.getAttribute(`#tree g.node[data-id='${hits[0]}']`, "class"), /\bmatch\b.*\bcurrent\b/);
  assert.match(await page.textContent("#tree-hits"), new RegExp(`^1 of ${hits.length} match`));
  await page.click("#tree-next");
  assert.equal((await view()).selected, hits[1 % hits.length]);
  await page.click("#tree-prev");
  assert.equal((await view()).selected, hits[0]);
  await page.evaluate(() => window.epikePage.treeView.zoomBy(0.5));
  await shot("tree-search");
  // Show all matches: the paths to every hit unfold, and the view fits them.
  await page.click("#tree-collapse");
  await page.click("#tree-unfold-hits");
  const shown = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    return t.hits.filter((id) => t.layout.indexOf(id) < 0).length;
  });
  assert.equal(shown, 0, "every match is unfolded");
  await shot("tree-search-all");
  await bench("search (type a word)", `t.find(${JSON.stringify(word)})`);
  await bench("next match", "t.nextMatch(1)");
  // By agent: only that agent's nodes.
  await page.fill("#tree-search", "");
  await page.selectOption("#tree-agent", "H");
  const byAgent = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    return { hits: t.hits, want: t.data.nodes.filter((n) => n.agent === "H").map((n) => n.id) };
  });
  assert.ok(byAgent.want.length > 0);
  assert.deepEqual(byAgent.hits, byAgent.want);
  await bench("search by agent", `t.find("", "H")`);
  await page.selectOption("#tree-agent", "");

  // Unfold by visits: exactly the nodes with ≥ N visits (and their ancestors have them) show children.
  await page.click(`#tree-crumbs .crumb[data-id='${path[0]}']`); // the root: nothing else to keep unfolded
  await page.fill("#tree-unfold-visits", "50");
  await page.click("#tree-unfold");
  const byVisits = await page.evaluate(() => {
    const t = window.epikePage.treeView;
    const L = t.layout;
    let bad = 0;
    for (let i = 1; i < L.count; i++) if (L.nodes[L.parent[i]].visits < 50) bad++;
    return { bad, count: L.count, loaded: t.data.nodes.length };
  });
  assert.equal(byVisits.bad, 0, "only nodes with ≥ 50 visits show their children");
  assert.ok(byVisits.count > 1 && byVisits.count < byVisits.loaded, `${byVisits.count} unfolded`);
  await bench("unfold ≥ 50 visits", "t.unfoldByVisits(50)");
  // The most visited path from the root ends at a node without loaded children, centred.
  await page.click("#tree-collapse");
  assert.equal((await view()).selected, path[0], "from the selected node: the root");
  await page.click("#tree-path");
  v = await view();
  const end = await page.evaluate((id) => window.epikePage.treeView.byId.get(id), v.selected);
  assert.equal(end.children.length, 0);
  const e0 = await page.evaluate((id) => window.epikePage.treeView.screenOf(id), v.selected);
  assert.ok(near(e0.x, v.w / 2) && near(e0.y, v.h / 2));
  await bench("expand more (one level)", "t.expandMore()", 3);
  await bench("collapse", "t.collapse()");
  await bench("most visited path", "t.mostVisited()");

  // The overview: a click moves the view there.
  await page.evaluate(() => window.epikePage.treeView.unfoldAll());
  await page.evaluate(() => window.epikePage.treeView.zoomBy(10));
  const m0 = await view();
  const box = await page.locator("#tree-minimap").boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height * 0.8);
  const m1 = await view();
  assert.ok(m1.ty < m0.ty - 10 || m1.ty > m0.ty + 10, "the view moved");
  assert.ok(near(m1.k, m0.k, 1e-9), "at the same scale");

  // Export of what is unfolded (after folding back to the first view, to keep the file small).
  await page.evaluate(() => window.epikePage.treeView.collapse());
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#tree-svg")]);
  const svg = await readFile(await dl.path(), "utf8");
  v = await view();
  assert.match(svg, /^<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"/);
  assert.equal((svg.match(/<g class="node /g) || []).length, v.laidOut);
  assert.ok((svg.match(/class="edge subjective"[^>]*stroke-width="4"|stroke-width="4"[^>]*class="edge subjective"/g) || []).length > 0, "thick subjective edges");

  console.log("\nSearch tree explorer, %d nodes loaded: per interaction, the main thread's CPU time (mean) and the wall time from the call to the next frame (median, max), ms", v.loaded);
  console.log("%s", ["interaction".padEnd(28), "CPU".padStart(7), "median".padStart(8), "max".padStart(8), "longest task".padStart(13), "  last layout/overview/draw"].join(""));
  for (const [name, cpu, median, max, longest, t] of figures)
    console.log("%s%s%s%s%s  %s", name.padEnd(28), cpu.toFixed(1).padStart(7), median.toFixed(1).padStart(8), max.toFixed(1).padStart(8), longest.toFixed(0).padStart(13), `${t.layout.toFixed(1)}/${t.overview.toFixed(1)}/${t.draw.toFixed(1)}`);
  assert.deepEqual(t.takeProblems(), []);
});
