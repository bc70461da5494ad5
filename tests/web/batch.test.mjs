// web/views/batch-view.js: a batch's tallies and their words.
import { test } from "node:test";
import assert from "node:assert/strict";
import { tally, summary, PARTS } from "../../web/views/batch-view.js";

test("tally counts outcomes, failures split by whether every agent believed them", () => {
  const t = tally([
    { outcome: "success", believed: false },
    { outcome: "failure", believed: true },
    { outcome: "failure", believed: false },
    { outcome: "failure", believed: true },
    { outcome: "hang", believed: false },
  ]);
  assert.deepEqual(t, { runs: 5, success: 1, failure: 3, failure_believed: 2, failure_unnoticed: 1, hang: 1 });
  assert.equal(PARTS.reduce((k, p) => k + t[p.key], 0), t.runs, "the bar's parts add up to the runs");
  assert.deepEqual(tally([]), { runs: 0, success: 0, failure: 0, failure_believed: 0, failure_unnoticed: 0, hang: 0 });
});

test("summary words", () => {
  assert.equal(summary(tally([{ outcome: "success" }, { outcome: "hang" }])), "1 success · 0 failure · 1 hang");
  assert.equal(summary(tally([{ outcome: "failure", believed: true }])), "0 success · 1 failure (all believed by every agent) · 0 hang");
  assert.equal(summary(tally([{ outcome: "failure", believed: false }])), "0 success · 1 failure (none believed by every agent) · 0 hang");
  assert.equal(summary(tally([{ outcome: "failure", believed: true }, { outcome: "failure" }])), "0 success · 2 failure (1 believed by every agent) · 0 hang");
});
