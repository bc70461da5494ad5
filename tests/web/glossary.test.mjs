// web/lib/glossary.js: every term defined once, and the spots' patterns.
import { test } from "node:test";
import assert from "node:assert/strict";
import { TERMS, termOf, spotMatches, tooltip, filterTerms } from "../../web/lib/glossary.js";

test("every term has an id, a name and a definition of its own", () => {
  const ids = new Set();
  for (const t of TERMS) {
    assert.match(t.id, /^[a-z0-9-]+$/);
    assert.ok(!ids.has(t.id), `${t.id} twice`);
    ids.add(t.id);
    assert.ok(t.term.trim() && t.definition.trim().length > 30, t.id);
    assert.ok(Array.isArray(t.spots));
  }
  // The terms the course promises.
  for (const id of ["score", "visits", "designated", "plausibility", "split", "predict", "subjective", "objective", "plan-constraint", "intent", "explanation", "question", "epike", "pike", "search-action", "explain-failure", "ask-if-failure", "explain-success"]) {
    assert.ok(termOf(id), id);
  }
  assert.equal(termOf("nope"), null);
});

test("a spot's pattern picks its element by text; filtering finds terms by name or definition", () => {
  const score = termOf("score").spots.find((s) => s[0] === "th");
  assert.equal(spotMatches(score, " score "), true);
  assert.equal(spotMatches(score, "scores"), false);
  assert.equal(spotMatches(["#outcome"], "anything"), true);
  assert.match(tooltip(termOf("visits")), /^visits: How many/);
  assert.deepEqual(filterTerms("").length, TERMS.length);
  const found = filterTerms("PLAUSIB").map((t) => t.id);
  assert.ok(found.includes("plausibility") && found.length < TERMS.length);
  assert.deepEqual(filterTerms("zzzz"), []);
});
