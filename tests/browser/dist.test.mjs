// The deployable folder of `./build.sh dist` (docs/embedding.md, "Deploy")
// as a course site would host it: served under a sub-path,
// http://127.0.0.1:PORT/course/epike/, with nothing else on the server.
// Opens a case, steps it, and checks that every request stays inside the
// sub-path and succeeds, and that the folder holds the page and no
// development files. Builds nothing: `./build.sh browser-test` (and so
// `./build.sh test`) assembles the folder from web/ and passes it as
// EPIKE_DIST; without it the test reads dist/ and fails if that is missing.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { existsSync, readFileSync, readdirSync, statSync } from "node:fs";
import { mkdtemp, mkdir, rm, symlink } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join, relative } from "node:path";
import { gunzipSync, brotliDecompressSync } from "node:zlib";
import { ROOT, serve, launch, screenshot } from "./harness.mjs";
import { installHooks } from "./hooks.mjs";

const DIST = process.env.EPIKE_DIST || join(ROOT, "dist");
const SUBPATH = "/course/epike/";

let site; // a temporary server root: course/epike -> DIST
let server;
let browser;
let page;
const problems = [];
const requests = [];

/** Every file under `dir`, relative to it. */
function filesUnder(dir) {
  const out = [];
  const walk = (d) => {
    for (const e of readdirSync(d, { withFileTypes: true })) {
      const p = join(d, e.name);
      if (e.isDirectory()) walk(p);
      else out.push(relative(dir, p));
    }
  };
  walk(dir);
  return out.sort();
}

before(async () => {
  assert.ok(
    existsSync(join(DIST, "index.html")),
    `no dist folder at ${DIST}: run ./build.sh dist (or ./build.sh browser-test, which assembles one and sets EPIKE_DIST)`,
  );
  site = await mkdtemp(join(tmpdir(), "epike-site-"));
  await mkdir(join(site, "course"));
  await symlink(DIST, join(site, "course", "epike"));
  server = await serve(site);
  browser = await launch();
  const base = new URL(SUBPATH, server.url).href;
  await browser.context.route("**/*", (route) => {
    const url = route.request().url();
    requests.push(url);
    if (url.startsWith(base) || url.startsWith("blob:") || url.startsWith("data:")) return route.continue();
    problems.push(`request outside ${SUBPATH}: ${url}`);
    return route.abort();
  });
  await installHooks(browser.context);
  page = await browser.context.newPage();
  page.on("console", (m) => {
    if (m.type() === "error") problems.push(`console error: ${m.text()}`);
  });
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  page.on("response", (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
});

after(async () => {
  if (browser) await browser.stop();
  if (server) await server.stop();
  if (site) await rm(site, { recursive: true, force: true });
});

test("the dist folder holds the page and no development files", () => {
  const files = filesUnder(DIST);
  for (const need of ["index.html", "main.js", "worker.js", "pkg/epike.js", "pkg/epike_bg.wasm", "vendor/viz.js", "domains/index.json"]) {
    assert.ok(files.includes(need), `dist lacks ${need}`);
  }
  for (const f of files) {
    assert.ok(!f.startsWith("node_modules/"), `dist holds ${f}`);
    assert.ok(!/(^|\/)package(-lock)?\.json$/.test(f) || f.startsWith("domains/"), `dist holds the package file ${f}`);
    assert.ok(!f.endsWith(".d.ts"), `dist holds ${f}`);
  }
  // Each precompressed copy decodes to its file; the wasm has both.
  const squeezed = files.filter((f) => f.endsWith(".gz") || f.endsWith(".br"));
  assert.ok(squeezed.includes("pkg/epike_bg.wasm.gz") && squeezed.includes("pkg/epike_bg.wasm.br"), "no .gz/.br of the wasm");
  for (const f of squeezed) {
    const orig = f.replace(/\.(gz|br)$/, "");
    assert.ok(files.includes(orig), `${f} without ${orig}`);
    const packed = readFileSync(join(DIST, f));
    const unpacked = f.endsWith(".gz") ? gunzipSync(packed) : brotliDecompressSync(packed);
    assert.ok(unpacked.equals(readFileSync(join(DIST, orig))), `${f} does not decode to ${orig}`);
    assert.ok(statSync(join(DIST, f)).size < statSync(join(DIST, orig)).size, `${f} is not smaller than ${orig}`);
  }
});

test("served under a sub-path: open a case, step it; every request stays inside and succeeds", async () => {
  await page.goto(new URL(SUBPATH, server.url).href + "?case=breakfast/case1");
  await page.waitForSelector("body[data-ready='true']", { timeout: 60000 });
  await page.waitForFunction(() => window.epikePage && !window.epikePage.core.busy, null, { timeout: 60000 });
  await page.waitForSelector("#picture svg", { timeout: 60000 });
  const before = await page.$$eval("#transcript .line", (ls) => ls.length);
  await page.click("#step");
  await page.waitForFunction((n) => document.querySelectorAll("#transcript .line").length > n, before, { timeout: 60000 });
  await page.click("#to-end");
  await page.waitForSelector("#outcome.success", { timeout: 60000 });
  await page.waitForFunction(() => !window.epikePage.core.busy && !window.epikePage.layout.busy, null, { timeout: 60000 });
  await screenshot(page, "dist-subpath");
  const loaded = requests.map((u) => new URL(u).pathname);
  // (worker.js itself is fetched through the hooks' route, not this one; the
  // worker's own requests, pkg/ among them, pass here.)
  for (const f of ["index.html", "pkg/epike.js", "pkg/epike_bg.wasm", "domains/index.json"]) {
    const path = SUBPATH + (f === "index.html" ? "" : f);
    assert.ok(loaded.includes(path), `the page never requested ${path} (requests: ${loaded.join(", ")})`);
  }
  assert.deepEqual(problems, []);
});
