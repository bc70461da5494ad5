// web/lib/store.js: settings checked in one place, the store notifies.
import { test } from "node:test";
import assert from "node:assert/strict";
import { createStore, settingsFrom, sameRun, clampInt, initialState, defaultSettings, runConfig } from "../../web/lib/store.js";

// The core's run limits as its `limits()` export gives them (src/agents/limits.rs).
const RUN = { iterations: [1, 1000000], max_steps: [1, 1000], patience: [1, 100], defaults: { iterations: 1000, seed: "0", max_steps: 40 } };

test("settings from inputs: bad parts fall back to their defaults", () => {
  assert.deepEqual(settingsFrom({ team: ["epike"], iterations: "250", seed: " 42 ", max_steps: "7", timeLimit: "100" }, RUN), { team: ["epike"], iterations: 250, seed: "42", max_steps: 7, patience: 0, timeLimit: 100 });
  assert.equal(settingsFrom({ patience: "3" }, RUN).patience, 3);
  assert.equal(settingsFrom({ patience: "101" }, RUN).patience, 0);
  const bad = settingsFrom({ team: "x", iterations: "1.5", seed: "-1", max_steps: "1001", timeLimit: "" }, RUN);
  assert.deepEqual(bad, { ...defaultSettings(RUN), team: [] });
  assert.deepEqual(defaultSettings(RUN), { team: [], iterations: 1000, seed: "0", max_steps: 40, patience: 0, timeLimit: 0 });
  assert.equal(settingsFrom({ seed: "123456789012345678901" }, RUN).seed, "0");
  // The ranges are the core's: a narrower core refuses more.
  const narrow = { ...RUN, max_steps: [1, 5] };
  assert.equal(settingsFrom({ max_steps: "7" }, narrow).max_steps, 40);
  assert.throws(() => settingsFrom({}, null), /run limits/);
  assert.equal(clampInt("", 0, 5, 3), 3);
  assert.equal(clampInt(0, 0, 5, 3), 0);
});

test("sameRun: a person is 'me' in the settings and 'human' in the run", () => {
  const run = { team: ["epike", "human"], iterations: 1000, seed: "0", max_steps: 40 };
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40 }, run), true);
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "1", max_steps: 40 }, run), false);
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40 }, null), false);
  // Patience 0 is a run without patience (the core leaves it out).
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40, patience: 0 }, run), true);
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40, patience: 2 }, run), false);
  assert.equal(sameRun({ team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40, patience: 2 }, { ...run, patience: 2 }), true);
});

test("runConfig leaves patience 0 out, as the paper's agents", () => {
  const s = settingsFrom({ team: ["epike", "pike"], iterations: "10", seed: "1", max_steps: "5" }, RUN);
  assert.equal("patience" in runConfig(s), false);
  assert.equal(runConfig({ ...s, patience: 4 }).patience, 4);
});

test("update notifies every listener with the patch; unsubscribe stops it", () => {
  const store = createStore(initialState());
  const seen = [];
  const off = store.subscribe((state, patch) => seen.push([state.position, Object.keys(patch)]));
  store.update({ position: 3 });
  off();
  store.update({ position: 4 });
  assert.deepEqual(seen, [[3, ["position"]]]);
  assert.equal(store.state.position, 4);
});
