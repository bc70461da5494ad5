// web/lib/url.js: links round-trip, and bad links decode to something safe.
import { test } from "node:test";
import assert from "node:assert/strict";
import { encode, decode, isRandomId } from "../../web/lib/url.js";

const settings = { team: ["epike", "me"], iterations: 500, seed: "12345678901234567890", max_steps: 40 };

test("a case link round-trips: team, budget, seed, step, shown node, view, tab, events", () => {
  const events = [{ event: "act", agent: "H", action: "tell(R, C1)" }, { event: "advance" }];
  const link = { caseId: "breakfast/case1", settings: { ...settings, max_steps: 12 }, position: 3, events, target: { of: "node", decision: 2, node: 17 }, perspective: ["R", "H"], tab: "tree" };
  const d = decode(encode(link));
  assert.equal(d.caseId, "breakfast/case1");
  assert.deepEqual(d.team, ["epike", "me"]);
  assert.equal(d.iterations, 500);
  assert.equal(d.seed, "12345678901234567890");
  assert.equal(d.maxSteps, 12);
  assert.equal(d.position, 3);
  assert.deepEqual(d.events, events);
  assert.deepEqual(d.target, { of: "node", decision: 2, node: 17 });
  assert.equal(d.decision, 2);
  assert.deepEqual(d.perspective, ["R", "H"]);
  assert.equal(d.tab, "tree");
  assert.deepEqual(d.problems, []);
});

test("defaults stay out of the link: step cap 40, the truth, no view, the run tab", () => {
  const q = encode({ caseId: "wordpuzzle/case1", settings, defaultMaxSteps: 40, position: 0, events: null, target: { of: "truth" }, perspective: [], tab: "run" });
  assert.equal(q, "?case=wordpuzzle%2Fcase1&team=epike%2Cme&it=500&seed=12345678901234567890&step=0");
  const d = decode(q);
  assert.equal(d.maxSteps, null);
  assert.deepEqual(d.target, { of: "truth" });
  assert.equal(d.perspective, null);
  assert.equal(d.tab, null);
  // The default is the core's, given with the link.
  assert.match(encode({ caseId: "w/c", settings, defaultMaxSteps: 20, position: 0 }), /cap=40/);
});

test("an agent's state and a model file round-trip; embed is kept as it was", () => {
  const d = decode(encode({ caseId: "b/c", settings, target: { of: "agent", agent: "R" } }, "?embed=1&case=x"));
  assert.deepEqual(d.target, { of: "agent", agent: "R" });
  assert.equal(d.embed, true);
  const m = encode({ model: "breakfast case1.json" }, "?embed=1");
  assert.equal(m, "?embed=1&model=breakfast+case1.json");
  assert.equal(decode(m).model, "breakfast case1.json");
  assert.equal(encode({ model: null }), "");
  assert.equal(encode(null, "?embed=0"), "?embed=0");
  assert.equal(decode("?embed=0").embed, false);
});

test("bad links: numbers that are not, a seed too long, events not JSON, a half node", () => {
  const d = decode("?case=a&it=-5&step=1e3&cap=x&seed=123456789012345678901&show=node&decision=2&events=%7Bnope");
  assert.equal(d.iterations, null);
  assert.equal(d.position, null);
  assert.equal(d.maxSteps, null);
  assert.equal(d.seed, null);
  assert.deepEqual(d.target, { of: "truth" }, "a node without its number is the truth");
  assert.equal(d.events, null);
  assert.equal(d.problems.length, 1);
  assert.match(d.problems[0].title, /not JSON/);
  assert.equal(d.problems[0].detail, "{nope");
  for (const junk of ["", "?", "?case=", "??&&==", "%%%", undefined, null, 42]) {
    const j = decode(junk);
    assert.equal(j.caseId, null, String(junk));
    assert.equal(j.model, null);
    assert.deepEqual(j.team, []);
  }
  assert.ok(decode("?events=" + "x".repeat(10000)).problems[0].detail.length <= 80);
});

test("random task ids are told apart; their parameters are the core's to read", () => {
  assert.equal(isRandomId("random/v3-d2-o1-c4-diff1-s7"), true);
  assert.equal(decode("?case=random/v3-d2-o1-c4-diff1-s7").random, true);
  assert.equal(decode("?case=breakfast/case1").random, false);
  for (const other of ["breakfast/case1", "randomly", "", null, undefined]) assert.equal(isRandomId(other), false, String(other));
});

test("a lesson link round-trips with its step; a bad lesson id is a problem, not a lesson", () => {
  const q = encode({ caseId: "breakfast/case1", settings, defaultMaxSteps: 40, position: 2, lesson: { id: "case1", step: 3 } }, "?embed=1");
  const d = decode(q);
  assert.deepEqual(d.lesson, { id: "case1", step: 3 });
  assert.equal(d.embed, true);
  assert.equal(d.caseId, "breakfast/case1");
  // Step 0 stays out of the link; a lesson alone is a link too.
  assert.doesNotMatch(encode({ caseId: "b/c", settings, lesson: { id: "case1", step: 0 } }), /lstep/);
  assert.deepEqual(decode("?lesson=distrust").lesson, { id: "distrust", step: 0 });
  assert.equal(decode("?case=b/c").lesson, null);
  const bad = decode("?lesson=%3Cscript%3E&lstep=x");
  assert.equal(bad.lesson, null);
  assert.equal(bad.problems.length, 1);
  assert.match(bad.problems[0].title, /lesson/);
  // A model link carries no lesson.
  assert.equal(encode({ model: "m.json", lesson: { id: "case1", step: 1 } }), "?model=m.json");
});
