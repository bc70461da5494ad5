// The page's one state store: which case or model is open, the run
// settings, the open run and the position shown, the state shown, the tab,
// the batch. Inputs in the page show the settings and write them back
// here; the URL is derived from it (lib/url.js). Pure: no DOM.

/** A whole number in [lo, hi], else `fallback`. */
export function clampInt(v, lo, hi, fallback) {
  const n = typeof v === "string" && v.trim() === "" ? NaN : Number(v);
  return Number.isInteger(n) && n >= lo && n <= hi ? n : fallback;
}

/** Longest time limit of a search, ms (the page's own setting: the core takes no clock). */
export const MAX_TIME_LIMIT_MS = 3600000;

/**
 * The run settings' defaults, from the core's run limits (`limits().run`:
 * `{iterations: [min, max], max_steps, patience, defaults: {iterations,
 * seed, max_steps}}`); null limits (the core not read yet): no defaults.
 */
export function defaultSettings(run) {
  const d = run ? run.defaults : { iterations: null, seed: null, max_steps: null };
  return { team: [], iterations: d.iterations, seed: d.seed, max_steps: d.max_steps, patience: 0, timeLimit: 0 };
}

/**
 * Run settings from what inputs say (strings or numbers): each part checked
 * against the core's run limits `run`, a bad one its default. Patience 0 is none.
 */
export function settingsFrom(raw, run) {
  if (!run) throw new Error("the core's run limits are needed to check run settings");
  const d = defaultSettings(run);
  const seed = String(raw.seed ?? "").trim();
  return {
    team: Array.isArray(raw.team) ? raw.team.map(String) : [],
    iterations: clampInt(raw.iterations, run.iterations[0], run.iterations[1], d.iterations),
    seed: /^\d{1,20}$/.test(seed) ? seed : d.seed,
    max_steps: clampInt(raw.max_steps, run.max_steps[0], run.max_steps[1], d.max_steps),
    patience: clampInt(raw.patience, 0, run.patience[1], d.patience),
    timeLimit: clampInt(raw.timeLimit, 0, MAX_TIME_LIMIT_MS, d.timeLimit),
  };
}

/** The settings the core's open_run takes. */
export function runConfig(settings) {
  const config = { team: settings.team, iterations: settings.iterations, seed: settings.seed, max_steps: settings.max_steps };
  // Patience 0 is the paper's agents: left out, as the core leaves it out of a run's options.
  return settings.patience ? { ...config, patience: settings.patience } : config;
}

/** Do the settings still say what the open run is? (The core names a person "human".) */
export function sameRun(settings, run) {
  if (!run) return false;
  const team = run.team.map((k) => (k === "human" ? "me" : k));
  return settings.team.join(",") === team.join(",") && settings.iterations === run.iterations && settings.seed === run.seed && settings.max_steps === run.max_steps && (settings.patience || null) === (run.patience ?? null);
}

/** A store: `state` (read it freely), `update(patch)` (then every listener runs), `subscribe(fn)`. */
export function createStore(initial) {
  const state = { ...initial };
  const listeners = new Set();
  return {
    state,
    update(patch) {
      Object.assign(state, patch);
      for (const f of listeners) f(state, patch);
    },
    subscribe(f) {
      listeners.add(f);
      return () => listeners.delete(f);
    },
  };
}

/** The page's state when it starts. */
export function initialState() {
  return {
    families: [], // [{id, name, description}]
    cases: new Map(), // id -> {id, family, file, text, info, error, registered}
    models: [], // domains/models/index.json entries
    limits: null, // the core's limits, defaults and labels (its `limits`)
    randomLimits: null,
    mode: null, // "case" | "model"
    caseId: null,
    modelEntry: null,
    settings: defaultSettings(null), // the core's defaults once its limits are read
    run: null, // the open run's data
    position: 0, // the step shown (0: the start)
    target: { of: "truth" }, // {of: truth} | {of: agent, agent} | {of: node, decision, node}
    perspective: [], // the model view's chain
    tab: "run",
    batch: null, // the batch of seeds on the compare tab
    restoring: false, // replaying after a restart: the URL stays as it was
    editorBase: null, // the case the editor's text started from
    cancelNote: null, // what a cancel stopped, when it was not a search of the open run
    lesson: null, // {id, step}: the lesson shown (web/page/lessons.js), or null
    hidden: false, // play without seeing the truth (web/page/hidden.js)
  };
}
