// The core worker: runs the epike wasm (web/pkg, built by `./build.sh web`)
// off the main thread. Protocol: protocol.js. Handles of open models and
// runs live in the wasm's registries of this worker; a restarted worker has
// none (the page replays its run from the run's events: runs are
// deterministic).

import init, * as epike from "./pkg/epike.js";
import { serve } from "./protocol.js";

// A handle is what the bindings returned: a u32. Anything else is refused
// here, so that `undefined` cannot silently become handle 0.
function handleOf(h) {
  if (Number.isInteger(h) && h >= 0 && h <= 0xffffffff) return h;
  throw Object.assign(new Error(`not a handle: ${String(h)}`), { kind: "invalid" });
}

function count(n, fallback) {
  const v = Number(n);
  return Number.isInteger(v) && v >= 0 && v <= 0xffffffff ? v : fallback;
}

/** Least time between two progress messages, ms (a search calls back
 *  before every iteration and inside long ones). */
const PROGRESS_EVERY_MS = 80;

// The bindings' progress callback: posts {phase, done, total, steps,
// decision} now and then, and stops a search past `limitMs` (0: never).
function progress(ctx, phase, limitMs) {
  let last = -Infinity;
  let started = performance.now();
  const limit = Number(limitMs) > 0 ? Number(limitMs) : 0;
  return (done, total, steps, decision) => {
    const now = performance.now();
    if (done === 0) started = now;
    if (now - last >= PROGRESS_EVERY_MS) {
      last = now;
      ctx.progress({ phase, done, total, steps, decision });
    }
    return limit > 0 && done > 0 && now - started >= limit;
  };
}

const methods = {
  version: () => epike.version(),

  // ---- models (model files and states of runs)
  // (text, file name) -> {ok, handle, description, agents, formulas, view}
  load_model: ([text, file]) => epike.load_model(String(text ?? ""), file == null ? undefined : String(file)),
  // (handle, formula, perspective) -> {ok, worlds, matching, designated, holds, ...}
  evaluate: ([handle, formula, perspective]) =>
    epike.evaluate(handleOf(handle), String(formula ?? ""), perspective ?? undefined),
  // (handle, perspective) -> {ok, perspective, designated, considered, true_world, graph, words, dot, picture_dot}
  model_view: ([handle, perspective]) => epike.model_view(handleOf(handle), perspective ?? undefined),
  model_dot: ([handle, perspective]) => epike.model_dot(handleOf(handle), perspective ?? undefined),
  model_file: ([handle]) => epike.model_file(handleOf(handle)),
  world_subplans: ([handle, world]) => epike.world_subplans(handleOf(handle), count(world, 0)),
  drop_model: ([handle]) => epike.drop_model(handleOf(handle)),
  open_models: () => epike.open_models(),

  // ---- cases
  case_index: ([text, file]) => epike.case_index(String(text ?? ""), file == null ? undefined : String(file)),
  case_info: ([text, file, id]) =>
    epike.case_info(String(text ?? ""), file == null ? undefined : String(file), id == null ? undefined : String(id)),

  // () -> {run: {iterations, max_steps, patience, defaults, ...}, random, labels}
  limits: () => epike.limits(),
  random_limits: () => epike.random_limits(),
  // (id) -> {variables, domain, orderings, constraints, diff, seed, knower}
  random_task_of_id: ([id]) => epike.random_task_of_id(String(id ?? "")),
  // ({variables, domain, orderings, constraints, diff, seed}) -> {ok, id, name, text, max_orderings}
  generate_case: ([params]) => epike.generate_case(params ?? {}),

  // ---- runs
  // (case text, file, id, {team, iterations, seed, max_steps}, events?, time limit ms) -> run data
  // (each run reply carries `change`: what changed since the last reply; lib/run-record.js merges it)
  open_run: ([text, file, id, config, events, limitMs], ctx) =>
    epike.open_run(
      String(text ?? ""),
      file == null ? undefined : String(file),
      id == null ? undefined : String(id),
      config ?? {},
      events ?? undefined,
      progress(ctx, events && events.length ? "replay" : "search", limitMs),
    ),
  // (handle, to the end?, time limit ms) -> run data
  run_advance: ([handle, toEnd, limitMs], ctx) =>
    epike.run_advance(handleOf(handle), Boolean(toEnd), progress(ctx, "search", limitMs)),
  run_act: ([handle, agent, action]) =>
    epike.run_act(handleOf(handle), String(agent ?? ""), action == null ? undefined : String(action)),
  run_answer: ([handle, answer]) => epike.run_answer(handleOf(handle), count(answer, 3)),
  run_truncate: ([handle, steps], ctx) =>
    epike.run_truncate(handleOf(handle), count(steps, 0), progress(ctx, "replay", 0)),
  run_data: ([handle]) => epike.run_data_of(handleOf(handle)),
  run_record_json: ([handle]) => epike.run_record_json(handleOf(handle)),
  // (handle, {of, step, agent, decision, node}) -> a model (as load_model) plus {of, step, chain, node, ...}
  run_state: ([handle, spec]) => epike.run_state(handleOf(handle), spec ?? {}),
  run_tree: ([handle, decision, maxNodes, minVisits]) =>
    epike.run_tree(handleOf(handle), count(decision, 0), count(maxNodes, 3000), count(minVisits, 1)),
  run_tree_dot: ([handle, decision, maxNodes, minVisits]) =>
    epike.run_tree_dot(handleOf(handle), count(decision, 0), count(maxNodes, 300), count(minVisits, 1)),
  close_run: ([handle]) => epike.close_run(handleOf(handle)),
  open_runs: () => epike.open_runs(),
};

serve(methods, async () => {
  await init();
  return { version: epike.version() };
});
