// Embedding (docs/embedding.md, "Embed"): a course page on another origin
// (a second server on another port) embeds the page with the guide's
// iframe snippet and host script as written (its address replaced by the
// test server's). The frame's height follows the page as it changes, the
// "Open the full page" link opens the same view without embed, `panels=`
// shows the panels named and says which names are not panels, and a
// sandbox without allow-same-origin gets web/boot.js's explanation.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { mkdtemp, rm, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { ROOT, WEB, serve, launch, screenshot, missingBuild } from "./harness.mjs";

const GUIDE = readFileSync(join(ROOT, "docs", "embedding.md"), "utf8");
const PLACEHOLDER = "https://example.org/epike/";

let server; // the page: web/
let host; // the course page's server: another origin
let hostDir;
let browser;
const problems = [];
/** Console errors a test expects (its failure causes them): patterns. */
let expected = [];

/** The first ```lang block after `heading` in the guide. */
function guideBlock(heading, lang) {
  const at = GUIDE.indexOf(`\n${heading}\n`);
  assert.ok(at >= 0, `docs/embedding.md has no "${heading}"`);
  const m = new RegExp("```" + lang + "\\n([\\s\\S]*?)\\n```").exec(GUIDE.slice(at));
  assert.ok(m, `docs/embedding.md has no ${lang} block under "${heading}"`);
  return m[1];
}

/** A course page around `html`, written to the host server's folder. */
async function hostPage(name, html) {
  await writeFile(
    join(hostDir, name),
    `<!doctype html>\n<html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>A course page</title></head>\n<body style="font-family: sans-serif; margin: 1rem">\n<h1>A course page</h1>\n<p>Some text of the course before the demo.</p>\n${html}\n<p>And after it.</p>\n</body></html>\n`,
  );
  return new URL(name, host.url).href;
}

/** The guide's snippet, pointing at the test's page, with `src` and `sandbox` replaced when given. */
function snippet({ query = null, sandbox = null } = {}) {
  let html = guideBlock("### The iframe", "html").replaceAll(PLACEHOLDER, server.url);
  if (query) html = html.replace(/src="[^"]*\?[^"]*"/, `src="${server.url}${query}"`);
  if (sandbox !== null) html = html.replace(/sandbox="[^"]*"/, `sandbox="${sandbox}"`);
  return html;
}

function watch(p) {
  p.on("console", (m) => {
    if (m.type() !== "error") return;
    const text = `console error: ${m.text()}`;
    if (!expected.some((re) => re.test(text))) problems.push(text);
  });
  p.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  p.on("dialog", (d) => {
    problems.push(`dialog opened: ${d.message()}`);
    d.dismiss();
  });
}

// Its own set-up, not testPage() (hooks.mjs): two servers on two origins (the
// page and the course page that embeds it), both allowed; console errors a
// test expects; no test hooks in the frames.
before(async () => {
  const missing = missingBuild();
  assert.deepEqual(missing, [], `run ./build.sh web first; missing in web/: ${missing.join(", ")}`);
  server = await serve(WEB);
  hostDir = await mkdtemp(join(tmpdir(), "epike-host-"));
  host = await serve(hostDir);
  assert.notEqual(new URL(server.url).origin, new URL(host.url).origin, "the host page is on another origin");
  browser = await launch();
  const origins = [new URL(server.url).origin, new URL(host.url).origin];
  await browser.context.route("**/*", (route) => {
    const url = route.request().url();
    if (origins.some((o) => url.startsWith(o)) || url.startsWith("blob:") || url.startsWith("data:")) return route.continue();
    problems.push(`request outside the two servers: ${url}`);
    return route.abort();
  });
  // The host page keeps the height messages it gets.
  await browser.context.addInitScript((hostOrigin) => {
    if (location.origin !== hostOrigin) return;
    window.heights = [];
    window.addEventListener("message", (e) => window.heights.push({ data: e.data, origin: e.origin }));
  }, new URL(host.url).origin);
  browser.context.on("page", watch);
});

after(async () => {
  if (browser) await browser.stop();
  if (server) await server.stop();
  if (host) await host.stop();
  if (hostDir) await rm(hostDir, { recursive: true, force: true });
});

/**
 * Open a host page; the frame of its `index`th iframe, once its page runs.
 * `height`: the host window's (tall enough for every frame to be on screen:
 * Chromium may hold back the rendering of a cross-origin frame out of view).
 */
async function openHost(url, index = 0, height = 800) {
  const p = await browser.context.newPage();
  await p.setViewportSize({ width: 1000, height });
  await p.goto(url);
  const frame = await (await p.locator("iframe").nth(index).elementHandle()).contentFrame();
  return { p, frame };
}

async function ready(frame) {
  await frame.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60000 });
}

/** Wait until the iframe is as tall as its page's body (the host script did its work): that height. */
async function fits(p, frame, index = 0) {
  let last = null;
  for (let i = 0; i < 100; i++) {
    const body = await frame.evaluate(() => Math.ceil(document.body.getBoundingClientRect().height));
    const box = await p.locator("iframe").nth(index).evaluate((f) => f.clientHeight);
    last = { body, box };
    if (body > 0 && body === box) return body;
    await p.waitForTimeout(100);
  }
  assert.fail(`the iframe never took its page's height: ${JSON.stringify(last)}`);
}

test("the guide's host script is web/embed-host.js's code", () => {
  const file = readFileSync(join(WEB, "embed-host.js"), "utf8")
    .split("\n")
    .filter((l) => !l.startsWith("//"))
    .join("\n")
    .trim();
  assert.equal(guideBlock("### The iframe", "js").trim(), file);
  assert.match(guideBlock("### The iframe", "html"), /<script src="https:\/\/example\.org\/epike\/embed-host\.js"><\/script>/);
});

test("in a cross-origin iframe, the guide's snippet sizes the frame to the page, on every change", async () => {
  expected = [];
  const { p, frame } = await openHost(await hostPage("lesson.html", snippet()));
  await ready(frame);
  const first = await fits(p, frame);
  // The page posted its height, in the documented shape, from its own origin.
  const got = await p.evaluate(() => window.heights);
  const mine = got.filter((m) => m.data && m.data.type === "epike:height");
  assert.ok(mine.length >= 1, `no height message: ${JSON.stringify(got)}`);
  for (const m of mine) {
    assert.deepEqual(Object.keys(m.data).sort(), ["height", "type"]);
    assert.ok(Number.isInteger(m.data.height) && m.data.height > 0, JSON.stringify(m.data));
    assert.equal(m.origin, new URL(server.url).origin);
  }
  assert.equal(mine.at(-1).data.height, first);
  assert.notEqual(first, 640, "the height is the page's, not the snippet's");
  // Nothing scrolls inside the frame.
  assert.ok(await frame.evaluate(() => document.documentElement.scrollHeight <= window.innerHeight + 1));
  await screenshot(p, "embed-host-lesson");

  // The lesson moves on: the transcript grows, the page says so, the frame follows.
  const before = mine.length;
  for (let k = 0; k < 3; k++) {
    const at = await frame.evaluate(() => new URLSearchParams(location.search).get("lstep"));
    await frame.click("#lesson-next");
    await frame.waitForFunction((s) => new URLSearchParams(location.search).get("lstep") !== s && !document.body.dataset.busy, at, { timeout: 60000 });
  }
  const later = await fits(p, frame);
  assert.notEqual(later, first, "three lesson steps later the page has another height");
  const after = (await p.evaluate(() => window.heights)).filter((m) => m.data && m.data.type === "epike:height");
  assert.ok(after.length > before, "the page posted its new height");
  assert.equal(after.at(-1).data.height, later);
  await screenshot(p, "embed-host-lesson-stepped");
  await p.close();
  assert.deepEqual(problems, []);
});

test("'Open the full page' opens the same view without embed, in a new tab", async () => {
  expected = [];
  const { p, frame } = await openHost(await hostPage("full.html", snippet({ query: "?case=breakfast/case1&embed=1&panels=stepper,transcript" })));
  await ready(frame);
  await frame.click("#step");
  await frame.waitForFunction(() => new URLSearchParams(location.search).get("step") === "1", null, { timeout: 60000 });
  const link = await frame.evaluate(() => {
    const a = document.getElementById("full-page");
    return { href: a.href, target: a.target, visible: a.offsetParent !== null, here: location.href };
  });
  assert.equal(link.visible, true);
  assert.equal(link.target, "_blank");
  const want = new URL(link.here);
  want.searchParams.delete("embed");
  want.searchParams.delete("panels");
  assert.equal(link.href, want.href, "the link is this view, without embed and panels");
  assert.equal(new URL(link.href).searchParams.get("step"), "1", "it follows the view");
  const [tab] = await Promise.all([browser.context.waitForEvent("page"), frame.click("#full-page")]);
  await tab.waitForFunction(() => document.body && document.body.dataset.ready === "true", null, { timeout: 60000 });
  const full = await tab.evaluate(() => ({ embed: document.body.classList.contains("embed"), chooser: document.getElementById("chooser").offsetParent !== null, step: new URLSearchParams(location.search).get("step"), case: new URLSearchParams(location.search).get("case"), top: window.top === window }));
  assert.deepEqual(full, { embed: false, chooser: true, step: "1", case: "breakfast/case1", top: true });
  await tab.close();
  await p.close();
  assert.deepEqual(problems, []);
});

test("panels= shows the panels named, and says which names are not panels", async () => {
  expected = [];
  const frames = [snippet({ query: "?case=breakfast/case1&embed=1&panels=tree,stepper,trees" }), snippet({ query: "?case=breakfast/case1&embed=1&panels=model,transcript" })].join("\n");
  const url = await hostPage("panels.html", frames);
  const { p, frame } = await openHost(url, 0, 2400);
  const second = await (await p.locator("iframe").nth(1).elementHandle()).contentFrame();
  await ready(frame);
  await ready(second);
  const seen = (f) =>
    f.evaluate(() => {
      const v = (id) => document.getElementById(id).offsetParent !== null;
      return { model: v("model-view"), stepper: v("runbar"), transcriptTab: v("tab-run"), transcript: v("panel-run"), treeTab: v("tab-tree"), tree: v("tree-view"), compareTab: v("tab-compare"), editorTab: v("tab-editor"), errors: document.getElementById("errors").textContent };
    });
  const a = await seen(frame);
  assert.match(a.errors, /"trees" is not a panel of the page: the panels are stepper, transcript, tree, compare, model/);
  assert.deepEqual({ ...a, errors: undefined }, { model: false, stepper: true, transcriptTab: false, transcript: false, treeTab: true, tree: true, compareTab: false, editorTab: false, errors: undefined });
  assert.equal(await frame.getAttribute("#tab-tree", "aria-selected"), "true");
  const b = await seen(second);
  assert.equal(b.errors, "");
  assert.deepEqual({ ...b, errors: undefined }, { model: true, stepper: false, transcriptTab: true, transcript: true, treeTab: false, tree: false, compareTab: false, editorTab: false, errors: undefined });
  // The arrow keys move only between the tabs shown: the transcript is the second frame's only one.
  await second.focus("#tab-run");
  await second.press("#tab-run", "ArrowRight");
  assert.equal(await second.getAttribute("#tab-run", "aria-selected"), "true");
  assert.equal(await second.evaluate(() => document.activeElement.id), "tab-run");
  await fits(p, frame, 0);
  await fits(p, second, 1);
  await screenshot(p, "embed-host-panels");
  // The second frame, in view (a full-page shot may leave a frame below the fold unpainted).
  await p.locator("iframe").nth(1).scrollIntoViewIfNeeded();
  await screenshot(p, "embed-host-panels-second");
  await p.close();
  assert.deepEqual(problems, []);
});

test("a sandbox without allow-same-origin gets the explanation and the flags to add", async () => {
  // The opaque origin's request for the module main.js is refused (CORS): the browser logs that.
  expected = [/console error: Access to script at '.*\/main\.js' from origin 'null' has been blocked by CORS policy/, /console error: Failed to load resource: net::ERR_FAILED/];
  const { p, frame } = await openHost(await hostPage("sandboxed.html", snippet({ sandbox: "allow-scripts" })));
  await frame.waitForSelector('#boot[data-reason="sandbox"]', { timeout: 60000 });
  const m = await frame.evaluate(() => ({ title: document.getElementById("boot-title").textContent, text: document.getElementById("boot-body").textContent, boot: document.documentElement.dataset.boot }));
  assert.equal(m.boot, "failed");
  assert.match(m.title, /allow-same-origin/);
  assert.ok(m.text.includes('sandbox="allow-scripts allow-same-origin allow-popups allow-popups-to-escape-sandbox"'), m.text);
  // And the address to open it on its own, without embed.
  assert.ok(m.text.endsWith(`Or open it on its own: ${server.url}?lesson=case1`), m.text);
  await screenshot(p, "embed-host-sandboxed");
  await p.close();
  expected = [];
  assert.deepEqual(problems, []);
});
