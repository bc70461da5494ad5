// web/lib/session-export.js: a play session's moves, times and what was
// shown, as the "Download session" file.
import { test } from "node:test";
import assert from "node:assert/strict";
import { FORMAT, newSession, turnShown, recordMove, exportSession } from "../../web/lib/session-export.js";

const start = {
  caseId: "breakfast/case1",
  name: "Case 1",
  team: ["epike", "human"],
  agents: [{ name: "R", label: "Robot", colour: "#1f77b4" }, { name: "H", label: "Human", colour: "#d62728" }],
  character: { name: "H", label: "Human", colour: "#d62728" },
  seed: 7,
  iterations: 1000,
  max_steps: 40,
  hidden: true,
  link: "?case=breakfast/case1&hidden=1",
  startedAt: "2026-01-01T00:00:00.000Z",
  t0: 1000,
};
const shown = { step: 0, steps: 0, of: "agent", agent: "H", perspective: ["H"], screen: { transcript: ["Start Nobody has acted yet."] } };

test("moves keep their order, time since the start and since their turn was shown", () => {
  const s = newSession(start);
  turnShown(s, 1500);
  turnShown(s, 1700); // the same turn drawn again: it was shown at 1500
  const a = recordMove(s, 2250, { kind: "act", agent: "H", action: "execute e_coffee", words: "Brew the coffee.", shown });
  assert.deepEqual([a.n, a.at_ms, a.think_ms, a.action, a.answer], [1, 1250, 750, "execute e_coffee", null]);
  const c = recordMove(s, 2600, { kind: "continue", words: "Continue from here" });
  assert.equal(c.think_ms, null, "no turn was shown since the last move");
  turnShown(s, 3000);
  const b = recordMove(s, 3100, { kind: "answer", agent: "H", answer: 1, words: "No", shown });
  assert.deepEqual([b.n, b.think_ms, b.answer, b.action], [3, 100, "no", null]);
  assert.throws(() => recordMove(s, 4000, { kind: "teleport" }), /not a move/);
  assert.equal(s.moves.length, 3);
});

test("the file names its format, the case, team, seed, character, moves, outcome and events", () => {
  const s = newSession(start);
  turnShown(s, 1100);
  recordMove(s, 1400, { kind: "wait", agent: "H", action: null, words: "Wait", shown });
  const run = {
    done: true,
    steps: 2,
    events: [{ event: "act", agent: "H", action: null }],
    record: { outcome: "success", outcome_label: "Success", all_believe_success: true, all_believe_failure: false },
  };
  const f = exportSession(s, run, 5000, "2026-01-01T00:00:04.000Z");
  assert.equal(f.format, FORMAT);
  assert.equal(f.duration_ms, 4000);
  assert.deepEqual(f.case, { id: "breakfast/case1", name: "Case 1" });
  assert.deepEqual(f.team, ["epike", "human"]);
  assert.equal(f.seed, "7");
  assert.deepEqual(f.character, { name: "H", label: "Human" }, "names and labels only");
  assert.deepEqual(f.agents, [{ name: "R", label: "Robot" }, { name: "H", label: "Human" }]);
  assert.equal(f.hidden, true);
  assert.equal(f.moves.length, 1);
  assert.equal(f.moves[0].kind, "wait");
  assert.equal(f.moves[0].action, null);
  assert.deepEqual(f.moves[0].shown, shown);
  assert.deepEqual(f.outcome, { done: true, outcome: "success", label: "Success", steps: 2, all_believe_success: true, all_believe_failure: false });
  assert.deepEqual(f.events, run.events);
  // Round-trips through JSON unchanged.
  assert.deepEqual(JSON.parse(JSON.stringify(f)), f);
});

test("a session of a run not ended has no outcome yet", () => {
  const s = newSession({ ...start, hidden: false, character: null });
  const f = exportSession(s, { done: false, steps: 1, events: [], record: { outcome: null, outcome_label: null } }, 1000, "t");
  assert.deepEqual([f.outcome.done, f.outcome.outcome, f.outcome.label, f.character, f.hidden], [false, null, null, null, false]);
  assert.deepEqual(f.moves, []);
});
