// The page's shared pieces, made once: the two workers (the core, epike
// wasm in worker.js, and the layout, Graphviz in layout-worker.js), the one
// state store, the run session (late replies), and the views (filled in by
// main.js). No wasm runs on the page's thread.

import { WorkerClient } from "../worker-client.js";
import { createStore, initialState, runConfig } from "../lib/store.js";
import { Session } from "../lib/session.js";

/** Largest case or model file the page sends to the core (the core's own limit, src/files). */
export const MAX_FILE_BYTES = 4 << 20;
export const CASE_INDEX = "domains/index.json";
export const MODEL_INDEX = "domains/models/index.json";
/** The id of the person's own case (the editor's). */
export const CUSTOM_ID = "yours";

export const core = new WorkerClient("./worker.js", "epike");
export const layout = new WorkerClient("./layout-worker.js", "layout");
export const store = createStore(initialState());
/** A new run, model or case begins a new generation: replies for the old one are dropped. */
export const session = new Session();
/** {model, tree, batch}: the views, made by main.js. */
export const views = {};

/** The chosen case's entry ({id, family, file, text, info, ...}) or null. */
export function currentCase() {
  return store.state.cases.get(store.state.caseId) || null;
}

/** What open_run takes from the settings. */
export function config() {
  return runConfig(store.state.settings);
}

export async function fetchText(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${response.statusText} (run ./build.sh web)`);
  return response.text();
}
