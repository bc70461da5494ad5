// Where a step's time goes, recorded as User Timing entries (always on,
// cheap: one `performance.measure` per phase). A step (web/page/run.js:
// Step, Back, a person's move, …) opens a span; while it is open every
// phase begun gets its number in `detail.step`:
//
//   epike:step     the whole step, from the click to the picture drawn
//   epike:core     a call to the core worker, posted to answered (the
//                  wasm's time in it, e.g. the decision, plus the transfer)
//                  — detail.method names the call (run_advance, run_state, …),
//                  detail.worker is the worker's own time in it (its reply's
//                  `ms`, web/protocol.js; null if it sent none): the rest of
//                  the entry is the transfer (posting, structured clone, the
//                  reply waiting for a busy page thread)
//   epike:layout   a call to the layout worker (Graphviz), posted to answered,
//                  with detail.method and detail.worker as for the core
//   epike:dom      drawing on the page's thread (the run panel, the model
//                  view's cards, the picture) — detail.part names which
//
// A phase measured outside a step has `detail.step` null. Read them with
// `performance.getEntriesByType("measure")` (tests/browser/step-cost.test.mjs
// prints a table). The entries are cleared after MAX_STEPS steps so that a
// long session keeps a bounded timeline. No DOM; `clock` is the page's
// `performance` (a fake one in the unit tests).

/** The names' common prefix. */
export const PREFIX = "epike:";
/** Steps kept before the recorded entries are cleared. */
export const MAX_STEPS = 500;
/** The phases, by entry name. */
export const PHASES = ["step", "core", "layout", "dom"];

export class StepTiming {
  /** `clock`: an object with now(), measure(name, options), clearMeasures(name) (the page's `performance`). */
  constructor(clock = globalThis.performance) {
    this.clock = clock;
    this.step = null; // {id, start, kind} of the open step
    this.steps = 0;
  }

  /** The open step's number, or null. */
  get current() {
    return this.step ? this.step.id : null;
  }

  #measure(phase, start, step, detail) {
    const c = this.clock;
    if (!c || typeof c.measure !== "function") return;
    try {
      c.measure(PREFIX + phase, { start, end: c.now(), detail: { step, ...detail } });
    } catch {
      // A clock without User Timing Level 3: nothing recorded.
    }
  }

  /** Open a step (`kind`: "step", "goto", "move", …); one already open is closed first. Returns its number. */
  begin(kind) {
    if (this.step) this.end();
    if (this.steps >= MAX_STEPS) this.clear();
    this.steps++;
    this.step = { id: this.steps, start: this.clock.now(), kind };
    return this.step.id;
  }

  /** `fn()` (async) as a step of `kind`, unless a step is open already (then it is part of that one). */
  async span(kind, fn) {
    const id = this.step ? null : this.begin(kind);
    try {
      return await fn();
    } finally {
      if (id !== null) this.end(id);
    }
  }

  /** Close the open step if it is `id` (none: whichever is open): its `epike:step` entry. */
  end(id = null) {
    const s = this.step;
    if (!s || (id !== null && s.id !== id)) return;
    this.#measure("step", s.start, s.id, { kind: s.kind });
    this.step = null;
  }

  /**
   * `promise` (a worker call, `phase` "core" or "layout"), measured until it
   * settles; returns it. The worker's own time is the settled promise's
   * `ms` (web/worker-client.js), if any.
   */
  call(phase, method, promise) {
    const start = this.clock.now();
    const step = this.current;
    const done = () => this.#measure(phase, start, step, { method, worker: Number.isFinite(promise.ms) ? promise.ms : null });
    promise.then(done, done);
    return promise;
  }

  /** Run `fn()` (drawing `part`) as an `epike:dom` entry; returns what it returns. */
  dom(part, fn) {
    const start = this.clock.now();
    const step = this.current;
    try {
      return fn();
    } finally {
      this.#measure("dom", start, step, { part });
    }
  }

  /** Forget the entries recorded so far. */
  clear() {
    const c = this.clock;
    if (c && typeof c.clearMeasures === "function") for (const p of PHASES) c.clearMeasures(PREFIX + p);
    this.steps = 0;
  }
}

/** The page's one recorder. */
export const timing = new StepTiming();

/**
 * Entries (`{name, duration, detail}`, as `getEntriesByType("measure")`
 * gives) grouped by step: [{step, kind, total, core: {method: ms}, layout,
 * dom: {part: ms}, worker: {method: ms}, transfer}] in step order, where
 * `worker` is the workers' own time by method and `transfer` the calls'
 * round trips beyond it (calls that sent no time count whole); entries of
 * no step are left out.
 */
export function bySteps(entries) {
  const steps = new Map();
  const of = (id) => {
    if (!steps.has(id)) steps.set(id, { step: id, kind: null, total: null, core: {}, layout: 0, dom: {}, worker: {}, transfer: 0 });
    return steps.get(id);
  };
  for (const e of entries) {
    if (!e.name.startsWith(PREFIX) || !e.detail || e.detail.step === null || e.detail.step === undefined) continue;
    const s = of(e.detail.step);
    const phase = e.name.slice(PREFIX.length);
    if (phase === "step") {
      s.total = e.duration;
      s.kind = e.detail.kind;
    } else if (phase === "core" || phase === "layout") {
      if (phase === "core") s.core[e.detail.method] = (s.core[e.detail.method] || 0) + e.duration;
      else s.layout += e.duration;
      const own = Number.isFinite(e.detail.worker) ? e.detail.worker : 0;
      s.worker[e.detail.method] = (s.worker[e.detail.method] || 0) + own;
      s.transfer += e.duration - own;
    } else if (phase === "dom") s.dom[e.detail.part] = (s.dom[e.detail.part] || 0) + e.duration;
  }
  return [...steps.values()].sort((a, b) => a.step - b.step);
}

/** The median of numbers (null for none). */
export function median(xs) {
  const v = xs.filter((x) => Number.isFinite(x)).sort((a, b) => a - b);
  if (!v.length) return null;
  const m = v.length >> 1;
  return v.length % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}
