// web/lib/run-record.js: the page's copy of a run from the core's changes.
import { test } from "node:test";
import assert from "node:assert/strict";
import { follow } from "../../web/lib/run-record.js";

function change(over) {
  return {
    steps_from: 0, steps: [], decisions_from: 0, decisions: [], transcript_from: 0, transcript: [], events_from: 0, events: [],
    outcome: "hang", outcome_label: "Nobody acts: unfinished", step_cap_hit: false, all_believe_failure: false, all_believe_success: false,
    ...over,
  };
}

test("changes append, and a shorter list after going back cuts the copy", () => {
  let run = follow(null, { handle: 3, steps: 0, change: change({}) });
  assert.deepEqual(run.record.steps, []);
  run = follow(run, { handle: 3, steps: 2, change: change({ steps: ["a", "b"], transcript: ["1. a", "2. b"], events: [{ event: "advance", steps: 2 }] }) });
  assert.deepEqual(run.record.steps, ["a", "b"]);
  run = follow(run, { handle: 3, steps: 3, change: change({ steps_from: 2, steps: ["c"], transcript_from: 2, transcript: ["3. c", "Outcome: Success."], events_from: 1, outcome: "success", outcome_label: "Success" }) });
  assert.deepEqual(run.record.steps, ["a", "b", "c"]);
  assert.equal(run.record.outcome_label, "Success");
  assert.equal("change" in run, false);
  assert.equal(run.events.length, 1, "events are kept from before");
  // Back to step 1: the core sends the lists from index 1, now empty.
  run = follow(run, { handle: 3, steps: 1, change: change({ steps_from: 1, transcript_from: 1, events_from: 1 }) });
  assert.deepEqual(run.record.steps, ["a"]);
  assert.deepEqual(run.record.transcript, ["1. a"]);
});

test("another run's data is not merged, and a change past the copy is an error", () => {
  const a = follow(null, { handle: 1, change: change({ steps: ["x"] }) });
  const b = follow(a, { handle: 2, change: change({ steps: ["y"] }) });
  assert.deepEqual(b.record.steps, ["y"]);
  assert.throws(() => follow(null, { handle: 4, change: change({ steps_from: 2 }) }), /past the 0 kept/);
  assert.throws(() => follow(null, { handle: 4 }), /without its change/);
});
