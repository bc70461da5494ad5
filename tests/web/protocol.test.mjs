// web/protocol.js: the worker side of the message protocol, run in Node
// with a stand-in for the worker's global scope (self.onmessage, postMessage).
import { test } from "node:test";
import assert from "node:assert/strict";

const posted = [];
globalThis.self = globalThis.self || {};
globalThis.postMessage = (m) => posted.push(m);
const { serve } = await import("../../web/protocol.js");

/** Serve `methods`, send `messages` (some before it is ready), and wait for the replies. */
async function exchange(methods, messages, init = async () => ({ version: "t" })) {
  posted.length = 0;
  serve(methods, init);
  for (const m of messages) self.onmessage({ data: m });
  await new Promise((r) => setTimeout(r, 20));
  return posted.slice();
}

test("ready first, then answers, results and errors as data", async () => {
  const out = await exchange(
    {
      add: ([a, b]) => a + b,
      later: async ([x]) => x,
      bad: () => ({ ok: false, error: { message: "no such case", location: "cases[0]", kind: "invalid" } }),
      throws: () => {
        throw Object.assign(new Error("broken"), { kind: "limit" });
      },
      trap: () => {
        throw new WebAssembly.RuntimeError("unreachable");
      },
      step: (_, ctx) => {
        ctx.progress({ done: 1, total: 2 });
        return { ok: true, steps: 1 };
      },
    },
    [
      { id: 1, method: "add", args: [2, 3] },
      { id: 2, method: "later", args: ["x"] },
      { id: 3, method: "bad", args: [] },
      { id: 4, method: "throws" },
      { id: 5, method: "trap", args: [] },
      { id: 6, method: "step", args: [] },
      { id: 7, method: "toString", args: [] },
      { id: 8, method: "nope", args: [] },
      { method: "add", args: [1, 1] },
      null,
    ],
  );
  assert.deepEqual(out[0], { ready: true, info: { version: "t" } });
  // Every answer says the worker's own time in the call; the rest is compared without it.
  for (const m of out.slice(1)) {
    if ("progress" in m) continue;
    assert.ok(Number.isFinite(m.ms) && m.ms >= 0, `an answer's own time: ${JSON.stringify(m)}`);
    delete m.ms;
  }
  const byId = (id) => out.filter((m) => m.id === id);
  assert.deepEqual(byId(1), [{ id: 1, ok: true, result: 5 }]);
  assert.deepEqual(byId(2), [{ id: 2, ok: true, result: "x" }]);
  assert.deepEqual(byId(3), [{ id: 3, ok: false, error: { message: "no such case", location: "cases[0]", kind: "invalid" } }]);
  assert.deepEqual(byId(4), [{ id: 4, ok: false, error: { message: "broken", location: "", kind: "limit", fatal: false } }]);
  assert.deepEqual(byId(5), [{ id: 5, ok: false, error: { message: "unreachable", location: "", kind: "internal", fatal: true } }], "a wasm trap is fatal");
  assert.deepEqual(byId(6), [{ id: 6, progress: { done: 1, total: 2 } }, { id: 6, ok: true, result: { ok: true, steps: 1 } }]);
  assert.equal(byId(7)[0].ok, false, "only the methods' own names answer");
  assert.match(byId(7)[0].error.message, /unknown method toString/);
  assert.match(byId(8)[0].error.message, /unknown method nope/);
  assert.equal(out.length, 1 + 9, "messages without a numeric id get no answer");
});

test("a worker that cannot start says so once", async () => {
  const out = await exchange({}, [], async () => {
    throw new Error("no wasm");
  });
  assert.deepEqual(out, [{ ready: false, error: { message: "no wasm", location: "", kind: "internal", fatal: true } }]);
});
