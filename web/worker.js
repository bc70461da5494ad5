// The core worker: runs the epike wasm (web/pkg, built by `./build.sh web`)
// off the main thread. Protocol: protocol.js. Handles of loaded models live
// in the wasm's registry of this worker; a restarted worker has none.

import init, * as epike from "./pkg/epike.js";
import { serve, busy } from "./protocol.js";

// A handle is what load_model returned: a u32. Anything else is refused here,
// so that `undefined` cannot silently become handle 0.
function handleOf(h) {
  if (Number.isInteger(h) && h >= 0 && h <= 0xffffffff) return h;
  throw Object.assign(new Error(`not a model handle: ${String(h)}`), { kind: "invalid" });
}

const methods = {
  version: () => epike.version(),
  // (text, file name) -> {ok, handle, description, agents, formulas, view}
  load_model: ([text, file]) => epike.load_model(String(text ?? ""), file == null ? undefined : String(file)),
  // (handle, formula, perspective) -> {ok, worlds, matching, designated, holds, ...}
  evaluate: ([handle, formula, perspective]) =>
    epike.evaluate(handleOf(handle), String(formula ?? ""), perspective ?? undefined),
  // (handle, perspective) -> {ok, perspective, designated, considered, graph, dot}
  model_view: ([handle, perspective]) => epike.model_view(handleOf(handle), perspective ?? undefined),
  model_dot: ([handle, perspective]) => epike.model_dot(handleOf(handle), perspective ?? undefined),
  drop_model: ([handle]) => epike.drop_model(handleOf(handle)),
  open_models: () => epike.open_models(),
  busy,
  // What a Rust panic looks like from here (a wasm trap), to test recovery.
  selftest_trap: () => {
    throw new WebAssembly.RuntimeError("unreachable (self-test)");
  },
};

serve(methods, async () => {
  await init();
  return { version: epike.version() };
});
