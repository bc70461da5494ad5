// Test-only hooks into the page, installed by the browser tests on their
// browser context; none of this ships in web/.
//
// - `window.epikePage` in every page: {core, layout, app (the store's
//   state), store, modelView, treeView}, from the page's own module
//   page/app.js (a module imported again is the same instance).
// - The core worker gets one more method, `selftest_trap`, which throws
//   what a Rust panic throws (a wasm trap), to test the page's recovery:
//   the worker script is served with it added.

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
