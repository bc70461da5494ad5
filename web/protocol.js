// The message protocol between the page and its Web Workers, worker side.
//
// Page -> worker:  {id, method, args}            (args: an array of plain data)
// Worker -> page:  {ready: true, info}           once, when the worker can answer
//                  {ready: false, error}         once, when it cannot start
//                  {id, progress: {...}}         any number of times while `id` runs
//                  {id, ok: true, result, ms}    the answer
//                  {id, ok: false, error, ms}    or the error: {message, location?, kind, caret?, position?,
//                                                line?, column?, end_line?, end_column? (its place in the text sent), fatal?}
//
// `ms` is the worker's own time in the call (the method run and its reply
// built, before it is posted): the page tells it from the round trip's
// transfer (posting, structured clone, waiting for a busy page thread) by
// itself (lib/step-timing.js).
//
// Cancelling is terminating the worker and starting a new one (see
// worker-client.js): a long computation never has to poll for a flag, and a
// wasm trap (a Rust panic) is handled the same way (`fatal: true`).
//
// `serve(methods, init)` runs in the worker: `init()` may return a promise
// (loading wasm); each method gets `(args, ctx)` where `ctx.progress(p)`
// posts a progress message for the running call. A method may return
// `{ok: false, error}` (the bindings' convention for errors as data) or any
// other value (passed on as the result); a thrown exception is an error too.

export function serve(methods, init) {
  const queue = [];
  let ready = false;

  function errorOf(e, fatal) {
    const message = e && e.message ? e.message : String(e);
    const kind = e && typeof e.kind === "string" ? e.kind : "internal";
    return { message, location: "", kind, fatal };
  }

  async function answer(msg) {
    const { id, method, args } = msg || {};
    if (typeof id !== "number") return;
    const fn = Object.prototype.hasOwnProperty.call(methods, method) ? methods[method] : null;
    if (!fn) {
      postMessage({ id, ok: false, error: { message: `unknown method ${String(method)}`, location: "", kind: "invalid" }, ms: 0 });
      return;
    }
    const ctx = { progress: (p) => postMessage({ id, progress: p }) };
    const start = performance.now();
    const ms = () => performance.now() - start;
    try {
      const r = await fn(Array.isArray(args) ? args : [], ctx);
      if (r && typeof r === "object" && r.ok === false && r.error) {
        postMessage({ id, ok: false, error: r.error, ms: ms() });
      } else {
        postMessage({ id, ok: true, result: r, ms: ms() });
      }
    } catch (e) {
      // A RuntimeError is a wasm trap (a Rust panic): this instance is
      // unusable, so the page restarts the worker.
      const fatal = typeof WebAssembly !== "undefined" && e instanceof WebAssembly.RuntimeError;
      postMessage({ id, ok: false, error: errorOf(e, fatal), ms: ms() });
    }
  }

  self.onmessage = (event) => {
    if (ready) answer(event.data);
    else queue.push(event.data);
  };

  Promise.resolve()
    .then(init)
    .then((info) => {
      ready = true;
      postMessage({ ready: true, info: info ?? null });
      for (const m of queue.splice(0)) answer(m);
    })
    .catch((e) => postMessage({ ready: false, error: errorOf(e, true) }));
}
