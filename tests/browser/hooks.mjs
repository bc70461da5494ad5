// Test-only hooks into the page, installed by the browser tests on their
// browser context; none of this ships in web/.
//
// - `window.epikePage` in every page: {core, layout, app (the store's
//   state), store, modelView, treeView}, from the page's own module
//   page/app.js (a module imported again is the same instance).
// - The core worker gets one more method, `selftest_trap`, which throws
//   what a Rust panic throws (a wasm trap), to test the page's recovery:
//   the worker script is served with it added.
//
// And the set-up every browser test of the page shares: `testPage()`
// registers the node:test hooks that serve web/, launch Chromium offline
// with these hooks, and stop both; it returns the page and the waits the
// tests use (`open`, `idle`, `settled`). Files that serve something else
// than web/ as it is (boot, embed, dist) keep a set-up of their own and say
// why at their `before` hook.

import { before, after } from "node:test";
import { WEB, serve, launch, missingBuild } from "./harness.mjs";

const PAGE_HOOKS = () => {
  if (!/^https?:$/.test(location.protocol)) return;
  import(new URL("page/app.js", location.href).href)
    .then((m) => {
      window.epikePage = {
        core: m.core,
        layout: m.layout,
        store: m.store,
        get app() {
          return m.store.state;
        },
        get modelView() {
          return m.views.model;
        },
        get treeView() {
          return m.views.tree;
        },
      };
    })
    .catch(() => {
      /* not the page (e.g. a download) */
    });
};

const ANCHOR = "\nserve(methods,";
const TRAP = `
// (added by tests/browser/hooks.mjs) What a Rust panic looks like from here.
methods.selftest_trap = () => {
  throw new WebAssembly.RuntimeError("unreachable (self-test)");
};
`;

/** Install the hooks on a playwright browser context (after its other routes). */
export async function installHooks(context) {
  await context.addInitScript(PAGE_HOOKS);
  await context.route(/\/worker\.js(\?.*)?$/, async (route) => {
    const response = await route.fetch();
    const text = await response.text();
    if (!text.includes(ANCHOR)) throw new Error("tests/browser/hooks.mjs: worker.js no longer calls serve(methods, …); update the hook");
    await route.fulfill({ response, body: text.replace(ANCHOR, `${TRAP}${ANCHOR}`) });
  });
}

/**
 * The page under test, offline by construction: serve web/, launch Chromium,
 * refuse (and record in `problems`) every request not to the page's own
 * server, install the test hooks. Returns {server, browser, newPage()};
 * `newPage()` opens a tab whose console errors, page errors, failed
 * requests and dialogs go into `problems`.
 */
export async function openTestPage(problems) {
  const server = await serve(WEB);
  const browser = await launch();
  const origin = new URL(server.url).origin;
  await browser.context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith(origin) || url.startsWith("blob:") || url.startsWith("data:")) return route.continue();
    problems.push(`request outside the page's origin: ${url}`);
    return route.abort();
  });
  await installHooks(browser.context);
  const newPage = async () => watchPage(await browser.context.newPage(), problems);
  return { server, browser, newPage };
}

/**
 * Record a tab's console errors (with where they come from), page errors,
 * failed requests and dialogs (dismissed) in `problems`; returns the tab.
 */
export function watchPage(p, problems) {
  p.on("console", (m) => {
    if (m.type() === "error") {
      const at = m.location();
      const where = at && at.url ? ` (at ${at.url.replace(/^https?:\/\/[^/]+/, "")}:${at.lineNumber})` : "";
      problems.push(`console error: ${m.text()}${where}`);
    }
  });
  p.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  p.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  p.on("dialog", (d) => {
    problems.push(`dialog opened: ${d.message()}`);
    d.dismiss();
  });
  return p;
}

/** Why a test file skips its page tests (web/ not built), or false. */
export function skipUnbuilt() {
  const missing = missingBuild();
  return missing.length ? `not built (${missing.join(", ")}): run ./build.sh web` : false;
}

/** The page's workers are idle (the store's calls answered): the test hooks' window.epikePage says so. */
const workersIdle = () => window.epikePage && !window.epikePage.core.busy && !window.epikePage.layout.busy;

/**
 * The page under test for one test file, set up by node:test hooks that
 * this registers (call it at the top level of the file): before the tests,
 * web/ served and Chromium launched offline with the test hooks
 * (`openTestPage`), and one tab opened; after them, both stopped. Skips
 * (`skip`, to pass to each test) when web/ is not built.
 *
 * Options (all optional):
 * - `viewport`: {width, height} of the first tab (Chromium's window is 1400 × 900).
 * - `timeout`: how long the waits for the workers wait, ms (60 000).
 * - `picture`: the selector `settled()` waits for once the workers are
 *   idle ("#picture svg"; `null`: none).
 * - `routes(context)`: the file's own routes, installed after the hooks'
 *   (so they answer first), before the first tab opens.
 *
 * Returns {skip, ready, problems, takeProblems(), page, server, browser,
 * context, newPage(), open(query, {page}), idle(page), settled(page)};
 * `page`, `server`, `browser` and `context` are getters: they exist once
 * the set-up is done, which `ready` (a promise of the first tab) tells — a
 * file's own `before` hooks must await it: node:test (Node 20) does not
 * wait for one top-level `before` hook before it starts the next.
 */
export function testPage({ viewport = null, timeout = 60000, picture = "#picture svg", routes = null } = {}) {
  const skip = skipUnbuilt();
  const problems = [];
  let opened = null;
  let page = null;
  const ready = skip
    ? Promise.resolve(null)
    : new Promise((resolve, reject) => {
        before(async () => {
          try {
            opened = await openTestPage(problems);
            if (routes) await routes(opened.browser.context);
            page = await opened.newPage();
            if (viewport) await page.setViewportSize(viewport);
            resolve(page);
          } catch (e) {
            reject(e);
            throw e;
          }
        });
      });
  // Not unhandled when no file hook awaits it: the failed `before` hook reports the error.
  ready.catch(() => {});
  after(async () => {
    if (opened) await opened.browser.stop();
    if (opened) await opened.server.stop();
  });
  const idle = (p = page) => p.waitForFunction(workersIdle, null, { timeout });
  const settled = async (p = page) => {
    await idle(p);
    if (picture) await p.waitForSelector(picture, { timeout });
  };
  return {
    skip,
    /** The first tab, once the set-up is done (null when skipped). */
    ready,
    /** Console errors, page errors, failed and outside requests, dialogs, in every tab. */
    problems,
    /** Take (and forget) the problems seen so far. */
    takeProblems: () => problems.splice(0),
    get page() {
      return page;
    },
    get server() {
      return opened.server;
    },
    get browser() {
      return opened.browser;
    },
    get context() {
      return opened.browser.context;
    },
    /** Another tab, watched like the first. */
    newPage: () => opened.newPage(),
    /** Go to the page with `query` (in `page`, the first tab by default); wait until it is ready and its workers are idle. */
    async open(query = "", { page: p = page } = {}) {
      await p.goto(opened.server.url + query);
      await p.waitForSelector("body[data-ready='true']", { timeout: 60000 });
      await idle(p);
    },
    /** Wait until no call to the workers runs. */
    idle,
    /** Wait until no call to the workers runs and the picture is drawn. */
    settled,
  };
}
