// The start-up message (web/boot.js; docs/embedding.md, "When the page does
// not start"): the page never hangs silently. The static message in
// index.html goes once the core runs; where the page cannot start it says
// why and what to do: opened from a file, a file missing on the server (the
// core's wasm, a vendored module), a browser without WebAssembly or module
// workers, and a core that has not started after boot.js's timeout. (A
// sandbox without allow-same-origin: tests/browser/embed.test.mjs, from a
// host page.)
//
// A failure makes the browser log its own errors (the refused module, the
// 404s): each test names the console errors its failure causes, and any
// other console error fails it.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { createReadStream, readFileSync, statSync } from "node:fs";
import { extname, join, normalize } from "node:path";
import { pathToFileURL } from "node:url";
import { WEB, serve, launch, screenshot, missingBuild } from "./harness.mjs";

let server; // web/ as people serve it
let browser;

// Its own set-up, not testPage() (hooks.mjs): the page must fail to start, from
// servers of this test and from file:, in tabs each with its own allowed
// origins, and without the test hooks (they import the page's modules).
before(async () => {
  const missing = missingBuild();
  assert.deepEqual(missing, [], `run ./build.sh web first; missing in web/: ${missing.join(", ")}`);
  server = await serve(WEB);
  browser = await launch();
});

after(async () => {
  if (browser) await browser.stop();
  if (server) await server.stop();
});

const TYPES = { ".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript", ".css": "text/css", ".json": "application/json", ".wasm": "application/wasm", ".svg": "image/svg+xml" };

/**
 * web/ from a server of this test, on 127.0.0.1: the files in `missing`
 * answer 404, those in `hang` only after `release()`. {url, release(), stop()}.
 */
async function serveWeb({ missing = [], hang = [] }) {
  const waiting = [];
  const srv = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname).replace(/^\/+/, "") || "index.html";
    const file = normalize(join(WEB, path));
    if (hang.includes(path) && !released) {
      waiting.push(() => answer(req, res, path, file));
      return;
    }
    answer(req, res, path, file);
  });
  let released = false;
  function answer(req, res, path, file) {
    let size = -1;
    try {
      if (file.startsWith(WEB + "/") && !missing.includes(path)) size = statSync(file).isFile() ? statSync(file).size : -1;
    } catch {
      size = -1;
    }
    if (size < 0) {
      res.writeHead(404, { "Content-Type": "text/plain" });
      res.end("not found");
      return;
    }
    res.writeHead(200, { "Content-Type": TYPES[extname(file)] || "application/octet-stream", "Content-Length": size, "Cache-Control": "no-store" });
    if (req.method === "HEAD") res.end();
    else createReadStream(file).pipe(res);
  }
  await new Promise((r) => srv.listen(0, "127.0.0.1", r));
  return {
    url: `http://127.0.0.1:${srv.address().port}/`,
    /** Answer the requests that wait, and all later ones. */
    release: () => {
      released = true;
      for (const go of waiting.splice(0)) go();
    },
    stop: async () => {
      srv.closeAllConnections();
      await new Promise((r) => srv.close(r));
    },
  };
}

/**
 * A new tab whose problems (console errors, page errors, dialogs) are kept,
 * and whose requests may go only to `origins` (and file: URLs when `files`).
 */
async function openTab(problems, { origins, files = false, init = null }) {
  const p = await browser.context.newPage();
  await p.route("**/*", (route) => {
    const url = route.request().url();
    if (origins.some((o) => url.startsWith(o)) || (files && url.startsWith("file:")) || url.startsWith("data:") || url.startsWith("blob:")) return route.continue();
    problems.push(`request outside the page's server: ${url}`);
    return route.abort();
  });
  if (init) await p.addInitScript(init);
  p.on("console", (m) => {
    if (m.type() === "error") problems.push(`console error: ${m.text()}`);
  });
  p.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  p.on("dialog", (d) => {
    problems.push(`dialog opened: ${d.message()}`);
    d.dismiss();
  });
  return p;
}

/** The start-up message once boot.js has given its reason: {reason, title, text}. */
async function bootMessage(p, reason) {
  await p.waitForSelector(`#boot[data-reason="${reason}"]`, { timeout: 60000 });
  return p.evaluate(() => ({
    boot: document.documentElement.dataset.boot,
    reason: document.getElementById("boot").dataset.reason,
    hidden: document.getElementById("boot").hidden,
    title: document.getElementById("boot-title").textContent,
    text: document.getElementById("boot-body").textContent,
    status: document.getElementById("status").textContent,
  }));
}

/** Problems that are not those `expected` allows. */
function unexpected(problems, expected) {
  return problems.filter((p) => !expected.some((re) => re.test(p)));
}

test("served, the static start-up message goes once the core runs, with no console error", async () => {
  const html = readFileSync(join(WEB, "index.html"), "utf8");
  // The message is in the HTML itself: it shows before any script runs.
  assert.match(html, /<section id="boot"[^>]*>\s*<h2 id="boot-title">Starting the core…<\/h2>/);
  assert.match(html, /<noscript>[\s\S]*needs JavaScript[\s\S]*allow-same-origin[\s\S]*<\/noscript>/);
  assert.match(html, /<script src="boot.js"><\/script>\s*<script type="module" src="main.js"><\/script>/, "boot.js is a classic script before the modules");
  const problems = [];
  const p = await openTab(problems, { origins: [new URL(server.url).origin] });
  await p.goto(server.url);
  await p.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60000 });
  const state = await p.evaluate(() => ({ boot: document.documentElement.dataset.boot, hidden: document.getElementById("boot").hidden, status: document.getElementById("status").textContent }));
  assert.equal(state.boot, "ready");
  assert.equal(state.hidden, true, "the start-up message is gone");
  assert.match(state.status, /ready/);
  await p.close();
  assert.deepEqual(problems, []);
});

test("opened from a file, the page says to serve it (./build.sh serve)", async () => {
  const problems = [];
  const p = await openTab(problems, { origins: [], files: true });
  await p.goto(pathToFileURL(join(WEB, "index.html")).href);
  const m = await bootMessage(p, "file");
  await screenshot(p, "boot-file");
  assert.equal(m.boot, "failed");
  assert.equal(m.hidden, false);
  assert.match(m.title, /Opened from a file/);
  assert.match(m.text, /file:\/\//);
  assert.match(m.text, /\.\/build\.sh serve/);
  assert.match(m.text, /python3 -m http\.server/);
  assert.equal(m.status, "Cannot start");
  // The chooser and the course buttons, which cannot work, are not shown.
  assert.equal(await p.isVisible("#chooser"), false);
  assert.equal(await p.isVisible("#tour-start"), false);
  await p.close();
  // Chromium refuses the module main.js from a file: that, and nothing else.
  assert.deepEqual(unexpected(problems, [/console error: Access to script at 'file:.*\/main\.js' from origin 'null' has been blocked by CORS policy/, /console error: Failed to load resource: net::ERR_FAILED/]), []);
});

for (const [file, why] of [
  ["pkg/epike_bg.wasm", "the core's wasm, fetched by the worker"],
  ["vendor/d3-zoom.mjs", "a vendored module that main.js imports"],
]) {
  test(`a missing ${file} (${why}) is named, with the build command`, async () => {
    const site = await serveWeb({ missing: [file] });
    const problems = [];
    const p = await openTab(problems, { origins: [new URL(site.url).origin] });
    try {
      await p.goto(site.url);
      const m = await bootMessage(p, "missing");
      await screenshot(p, `boot-missing-${file.replace(/\W+/g, "-")}`);
      assert.equal(m.boot, "failed");
      assert.match(m.title, /A file of the page is missing/);
      assert.ok(m.text.includes(`${file} (HTTP 404)`), m.text);
      // Only the file that is missing is named.
      assert.equal((m.text.match(/HTTP 404/g) || []).length, 1, m.text);
      assert.match(m.text, /\.\/build\.sh web/);
    } finally {
      await p.close();
      await site.stop();
    }
    assert.deepEqual(unexpected(problems, [/console error: Failed to load resource: the server responded with a status of 404/, /console error: Failed to load resource: net::ERR_FAILED/]), []);
  });
}

test("a browser without WebAssembly is told so", async () => {
  const problems = [];
  const p = await openTab(problems, {
    origins: [new URL(server.url).origin],
    init: () => {
      delete globalThis.WebAssembly;
    },
  });
  await p.goto(server.url);
  const m = await bootMessage(p, "no-wasm");
  assert.match(m.title, /no WebAssembly/);
  assert.match(m.text, /current Firefox, Chrome, Edge or Safari/);
  await p.close();
  assert.deepEqual(problems, []);
});

test("a browser without module workers is told which versions have them", async () => {
  const problems = [];
  const p = await openTab(problems, {
    origins: [new URL(server.url).origin],
    // A Worker that takes no options, as before module workers.
    init: () => {
      const W = globalThis.Worker;
      globalThis.Worker = function Worker(url) {
        return new W(url);
      };
    },
  });
  await p.goto(server.url);
  const m = await bootMessage(p, "no-module-workers");
  assert.match(m.title, /module workers/);
  assert.match(m.text, /Firefox 114/);
  await p.close();
  assert.deepEqual(problems, []);
});

test("a core that has not started says what is known after the timeout, and the note goes when it starts", async () => {
  // The wasm does not arrive: the worker waits, and nothing fails.
  const site = await serveWeb({ hang: ["pkg/epike_bg.wasm"] });
  const problems = [];
  const p = await openTab(problems, { origins: [new URL(site.url).origin] });
  try {
    await p.goto(site.url);
    const m = await bootMessage(p, "slow");
    await screenshot(p, "boot-slow");
    assert.equal(m.boot, "running", "a note, not a failure: the page may yet start");
    assert.match(m.title, /Still starting after \d+ seconds/);
    assert.match(m.text, /the core \(pkg\/epike_bg\.wasm in worker\.js\) has not answered/);
    assert.match(m.text, /the layout worker answered/);
    // The wasm arrives after all: the core starts, the note goes.
    site.release();
    await p.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 60000 });
    assert.equal(await p.evaluate(() => document.documentElement.dataset.boot), "ready");
    assert.equal(await p.isVisible("#boot"), false);
  } finally {
    await p.close();
    await site.stop();
  }
  assert.deepEqual(problems, []);
});
