// Test-only hooks into the page, installed by the browser tests on their
// browser context; none of this ships in web/.
//
// - `window.epikePage` in every page: {core, layout, app (the store's
//   state), store, modelView, treeView}, from the page's own module
//   page/app.js (a module imported again is the same instance).
// - The core worker gets one more method, `selftest_trap`, which throws
//   what a Rust panic throws (a wasm trap), to test the page's recovery:
//   the worker script is served with it added.

import { WEB, serve, launch } from "./harness.mjs";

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
  const newPage = async () => {
    const p = await browser.context.newPage();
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
  };
  return { server, browser, newPage };
}
