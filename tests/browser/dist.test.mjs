// The deployable folder of `./build.sh dist` (docs/embedding.md, "Deploy")
// as a course site would host it: served under a sub-path,
// http://127.0.0.1:PORT/course/epike/, with nothing else on the server.
// Opens a case, steps it, and checks that every request stays inside the
// sub-path and succeeds, and that the folder holds the page and no
// development files. Beside it on the same server, the npm package's two
// page examples (npm/README.md, "In a plain page" and "In a Worker") run as
// written; and docs/embedding.md's recipe that publishes the folder as a
// branch runs on a copy of it, pushing to a local bare repository.
// Builds nothing: `./build.sh browser-test` (and so `./build.sh test`)
// assembles both folders from web/ and passes them as EPIKE_DIST and
// EPIKE_PACKAGE; without them the test reads dist/ and target/npm-package/
// (`./build.sh dist`, `./build.sh package`) and fails if they are missing.

import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { cpSync, existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from "node:fs";
import { execFileSync } from "node:child_process";
import { mkdtemp, mkdir, rm, symlink, writeFile } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join, relative } from "node:path";
import { gunzipSync, brotliDecompressSync } from "node:zlib";
import { ROOT, serve, launch, screenshot } from "./harness.mjs";
import { installHooks } from "./hooks.mjs";

const DIST = process.env.EPIKE_DIST || join(ROOT, "dist");
const PACKAGE = process.env.EPIKE_PACKAGE || join(ROOT, "target", "npm-package");
const SUBPATH = "/course/epike/";
const EXAMPLES = "/examples/"; // the package at /examples/epike/, the example pages beside it
let allowed = SUBPATH; // where the page under test may send requests

let site; // a temporary server root: course/epike -> DIST
let server;
let browser;
let page;
const problems = [];
const requests = [];

/** The html block under `heading` in the package's README. */
function readmeBlock(heading) {
  const text = readFileSync(join(PACKAGE, "README.md"), "utf8");
  const at = text.indexOf(`\n${heading}\n`);
  assert.ok(at >= 0, `the package README has no "${heading}"`);
  const m = /```html\n([\s\S]*?)\n```/.exec(text.slice(at));
  assert.ok(m, `the package README has no html block under "${heading}"`);
  return m[1];
}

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

// Its own set-up, not testPage() (hooks.mjs): it serves the dist folder and the
// npm package under sub-paths of a temporary site, not web/, records every
// request, and runs the package's examples in a browser without the hooks.
before(async () => {
  assert.ok(
    existsSync(join(DIST, "index.html")),
    `no dist folder at ${DIST}: run ./build.sh dist (or ./build.sh browser-test, which assembles one and sets EPIKE_DIST)`,
  );
  site = await mkdtemp(join(tmpdir(), "epike-site-"));
  await mkdir(join(site, "course"));
  await symlink(DIST, join(site, "course", "epike"));
  assert.ok(
    existsSync(join(PACKAGE, "package.json")),
    `no npm package at ${PACKAGE}: run ./build.sh package (or ./build.sh browser-test, which assembles one and sets EPIKE_PACKAGE)`,
  );
  await mkdir(join(site, "examples"));
  await symlink(PACKAGE, join(site, "examples", "epike"));
  for (const [name, heading] of [["plain.html", "## In a plain page (no bundler)"], ["worker.html", "## In a Worker (what the page does)"]]) {
    await writeFile(join(site, "examples", name), `<!doctype html>\n<html><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>${name}</title></head><body>\n${readmeBlock(heading)}\n</body></html>\n`);
  }
  server = await serve(site);
  browser = await launch();
  await watch(browser.context);
  await installHooks(browser.context);
  page = await watchPage(await browser.context.newPage());
});

/** Refuse (and record) every request outside `allowed`. */
async function watch(context) {
  await context.route("**/*", (route) => {
    const url = route.request().url();
    requests.push(url);
    if (url.startsWith(new URL(allowed, server.url).href) || url.startsWith("blob:") || url.startsWith("data:")) return route.continue();
    problems.push(`request outside ${allowed}: ${url}`);
    return route.abort();
  });
}

/** Record the page's console errors, page errors, failed requests and HTTP errors. */
function watchPage(p) {
  p.on("console", (m) => {
    if (m.type() === "error") problems.push(`console error: ${m.text()}`);
  });
  p.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  p.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  p.on("response", (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`);
  });
  return p;
}

after(async () => {
  if (browser) await browser.stop();
  if (server) await server.stop();
  if (site) await rm(site, { recursive: true, force: true });
});

test("the dist folder holds the page and no development files", () => {
  const files = filesUnder(DIST);
  for (const need of ["index.html", "boot.js", "main.js", "worker.js", "embed-host.js", "pkg/epike.js", "pkg/epike_bg.wasm", "vendor/viz.js", "domains/index.json"]) {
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

test("the npm package's page examples run as written: the bindings on the page, then in a worker", async (t) => {
  allowed = EXAMPLES;
  // A browser of its own: the test hooks (hooks.mjs) belong to the EPike page.
  const plainBrowser = await launch();
  t.after(() => plainBrowser.stop());
  await watch(plainBrowser.context);
  const page = watchPage(await plainBrowser.context.newPage());
  const version = JSON.parse(readFileSync(join(PACKAGE, "package.json"), "utf8")).version;
  // What the example appended to the body (its text nodes; the script is an element).
  const said = () => page.evaluate(() => [...document.body.childNodes].filter((n) => n.nodeType === Node.TEXT_NODE).map((n) => n.textContent).join("").trim());
  await page.goto(new URL(`${EXAMPLES}plain.html`, server.url).href);
  await page.waitForFunction(() => /epike /.test(document.body.lastChild?.textContent ?? ""), null, { timeout: 60000 });
  assert.equal(await said(), `epike ${version}: Breakfast, Case 1: the human does not know that the container must match the drink`);
  await page.goto(new URL(`${EXAMPLES}worker.html`, server.url).href);
  await page.waitForFunction(() => /worker: /.test(document.body.lastChild?.textContent ?? ""), null, { timeout: 60000 });
  // EPike on Breakfast Case 1 succeeds (the paper's motivating example).
  assert.match(await said(), /^worker: success in [1-9][0-9]* steps$/);
  assert.deepEqual(problems, []);
});

test("docs/embedding.md's branch recipe publishes exactly the dist folder (and .nojekyll) as gh-pages", () => {
  const doc = readFileSync(join(ROOT, "docs", "embedding.md"), "utf8");
  const at = doc.indexOf("\n### Any other static host");
  assert.ok(at >= 0, "docs/embedding.md has no section \"Any other static host\"");
  const block = /```sh\n([\s\S]*?)\n```/.exec(doc.slice(at));
  assert.ok(block, "no sh block in that section");
  const lines = block[1].split("\n");
  assert.equal(lines[0], "./build.sh dist", "the recipe starts with ./build.sh dist");
  const work = mkdtempSync(join(tmpdir(), "epike-branch-"));
  try {
    cpSync(DIST, join(work, "dist"), { recursive: true });
    const remote = join(work, "remote.git");
    execFileSync("git", ["init", "-q", "--bare", remote]);
    // The recipe after its build line, as written, with REMOTE set.
    execFileSync("bash", ["-euo", "pipefail", "-c", lines.slice(1).join("\n")], {
      cwd: work,
      env: { ...process.env, REMOTE: remote, GIT_CONFIG_GLOBAL: "/dev/null", GIT_CONFIG_NOSYSTEM: "1" },
      stdio: ["ignore", "pipe", "pipe"],
    });
    const published = execFileSync("git", ["-C", remote, "ls-tree", "-r", "--name-only", "gh-pages"], { encoding: "utf8" }).trim().split("\n").sort();
    assert.deepEqual(published, [...filesUnder(DIST), ".nojekyll"].sort());
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
});
