// The layout worker: Graphviz (the npm package @viz-js/viz, its own wasm
// build, copied to web/vendor/ by `./build.sh web`) turns the core's DOT
// into SVG text off the main thread. Protocol: protocol.js.

import { instance } from "./vendor/viz.js";
import { serve } from "./protocol.js";

let viz = null;

const methods = {
  // (dot) -> SVG text, or {ok: false, error} when Graphviz refuses the DOT.
  render_svg: ([dot]) => {
    const r = viz.render(String(dot ?? ""), { format: "svg", engine: "dot" });
    if (r.status === "success") return r.output;
    const message = r.errors.map((e) => `${e.level}: ${e.message}`).join("\n") || "Graphviz failed";
    return { ok: false, error: { message, location: "DOT", kind: "layout" } };
  },
};

serve(methods, async () => {
  viz = await instance();
  return { graphviz: viz.graphvizVersion };
});
