// web/lib/lessons.js: the lessons file is read with errors that name the
// field, and a step's check says what the run does not show.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFile } from "node:fs/promises";
import { readLessons, checkStep, stepPosition, PANELS } from "../../web/lib/lessons.js";

const file = new URL("../../web/lessons/lessons.json", import.meta.url);
const index = new URL("../../domains/index.json", import.meta.url);

const lesson = (steps, more = {}) => ({ lessons: [{ id: "l", title: "T", summary: "S", case: "breakfast/case1", team: ["epike", "epike"], seed: "0", iterations: 1000, steps, ...more }] });

test("the page's lessons read, name registered cases, and cover what the course promises", async () => {
  const lessons = readLessons(JSON.parse(await readFile(file, "utf8")));
  const cases = new Set(JSON.parse(await readFile(index, "utf8")).cases.map((c) => c.id));
  for (const l of lessons) {
    assert.ok(cases.has(l.caseId), `${l.id}: ${l.caseId} is in domains/index.json`);
    assert.ok(l.steps.length >= 3, `${l.id}: one step at a time`);
    // Every lesson ends at the run's end, with its outcome said.
    const last = l.steps[l.steps.length - 1];
    assert.equal(last.position, "end", l.id);
    assert.ok(l.steps.some((s) => s.expect.outcome), `${l.id} says how the run ends`);
  }
  const ids = lessons.map((l) => l.id);
  for (const id of ["case1", "container_first", "distrust", "case2_ask", "case3", "pike_fails", "unseen_fetch"]) assert.ok(ids.includes(id), id);
  assert.ok(lessons.find((l) => l.id === "pike_fails").team.every((k) => k === "pike"));
});

test("bad lessons: each error names its field", () => {
  const step = { text: "x", position: 0, panel: "model" };
  const bad = [
    [{ lessons: [] }, /lessons: must be a non-empty list/],
    [{ lessons: [{ ...lesson([step]).lessons[0], id: "Bad Id" }] }, /lessons\[0\]\.id/],
    [lesson([step], { team: ["human"] }), /lessons\[0\]\.team/],
    [lesson([step], { seed: 0 }), /lessons\[0\]\.seed/],
    [lesson([{ ...step, position: -1 }]), /steps\[0\]\.position/],
    [lesson([{ ...step, panel: "map" }]), /steps\[0\]\.panel: must be one of model/],
    [lesson([{ ...step, panel: "tree" }]), /steps\[0\]\.decision: a tree step names its decision/],
    [lesson([{ ...step, expect: { step: { agent: "Robot", words: "(" } } }]), /steps\[0\]\.expect\.step\.words: not a regular expression/],
    [lesson([{ ...step, expect: { outcome: "won" } }]), /expect\.outcome/],
    [lesson([{ ...step, expect: { mood: 1 } }]), /unknown field "mood"/],
    [lesson([{ ...step, panel: "compare" }]), /a compare step says what both teams do/],
    [lesson([{ ...step, expect: { compare: ["success", "failure"] } }]), /only a compare step/],
    [{ lessons: [lesson([step]).lessons[0], lesson([step]).lessons[0]] }, /"l" is used twice/],
    [lesson([{ ...step, panel: "transcript", state: "H" }]), /steps\[0\]\.state: only a model step names a state or a view/],
    [lesson([{ ...step, state: "the human" }]), /steps\[0\]\.state: must be "truth" or an agent's name/],
    [lesson([{ ...step, view: [] }]), /steps\[0\]\.view: must be a chain of 1 to 6 agent names/],
    [lesson([{ ...step, view: ["R", 3] }]), /steps\[0\]\.view/],
  ];
  for (const [data, message] of bad) assert.throws(() => readLessons(data), message);
  assert.deepEqual(PANELS, ["model", "transcript", "why", "tree", "compare"]);
});

test("a model step may name whose state and which perspective it shows (the real situation, outside, by default)", () => {
  const [plain, agent, chain, truth] = readLessons(
    lesson([
      { text: "x", position: 0, panel: "model" },
      { text: "x", position: 0, panel: "model", state: "H" },
      { text: "x", position: 0, panel: "model", state: "R", view: ["R", "H"] },
      { text: "x", position: 0, panel: "model", state: "truth" },
    ]),
  )[0].steps;
  assert.deepEqual([plain.state, plain.view], [null, null]);
  assert.deepEqual([agent.state, agent.view], ["H", null]);
  assert.deepEqual([chain.state, chain.view], ["R", ["R", "H"]]);
  assert.deepEqual([truth.state, truth.view], [null, null]);
});

/** A run of two steps: Human brews the coffee, Robot picks up the mug; success. */
function run({ done = true, outcome = "success", robotAction = null } = {}) {
  return {
    steps: 2,
    done,
    positions: [[0, 1], [2], []],
    record: {
      steps: [
        { step: 1, agent: "Human", words: "Human: Brew the coffee.", changes: [] },
        { step: 2, agent: "Robot", words: "Robot: Pick up the mug.", changes: [{ agent: "Human", now_believes: "the task has succeeded", gained: true }] },
      ],
      decisions: [
        { agent: "Robot", subroutine: "SearchAction", action: robotAction },
        { agent: "Human", subroutine: "SearchAction", action: "execute e_coffee" },
        { agent: "Robot", subroutine: "SearchAction", action: "execute e_mug" },
      ],
      outcome,
      all_believe_success: true,
      all_believe_failure: false,
    },
    stepWords: [
      { line: "Human: Brew the coffee.", changes: [] },
      { line: "Robot: Pick up the mug.", changes: ["Human now believes that the task has succeeded."] },
    ],
  };
}

const stepOf = (s) => readLessons(lesson([{ text: "x", panel: "transcript", ...s }]))[0].steps[0];

test("a step holds when the run shows what it says, and each mismatch is said", () => {
  const waits = stepOf({ position: 0, panel: "why", expect: { decision: { agent: "Robot", subroutine: "SearchAction", action: null } } });
  assert.deepEqual(checkStep(waits, run(), 0), []);
  assert.match(checkStep(waits, run({ robotAction: "execute e_glass" }), 0).join(), /Robot chose execute e_glass; the lesson expects it to wait/);
  const acts = stepOf({ position: 0, panel: "why", expect: { decision: { agent: "Robot", subroutine: "ExplainFailure", action: "^explain" } } });
  const got = checkStep(acts, run(), 0);
  assert.equal(got.length, 2, got.join(" | "));
  assert.match(got[0], /ran SearchAction, not ExplainFailure/);

  const end = stepOf({ position: "end", expect: { step: { agent: "Robot", words: "Pick up the mug" }, changed: "Human now believes that the task has succeeded", outcome: "success", everybodyKnows: true } });
  assert.deepEqual(checkStep(end, run(), 2), []);
  assert.match(checkStep(end, run({ outcome: "failure" }), 2).join(), /ended in failure, not success/);
  const believes = stepOf({ position: "end", expect: { changed: "Robot now believes that the drink is" } });
  assert.match(checkStep(believes, run(), 2).join(), /no belief change after step 2 matches/);
  assert.match(checkStep(end, run({ done: false }), 2).join(), /has not ended/);
  assert.match(checkStep(end, run(), 1).join(), /step 1 is “Human: Brew the coffee.”; the lesson expects Robot/);
  const first = stepOf({ position: 1, expect: { step: { agent: "Human", words: "Brew" } } });
  assert.deepEqual(checkStep(first, run(), 1), []);
  assert.match(checkStep(first, run(), 2).join(), /shows step 2, not step 1/);
  assert.match(checkStep(first, run(), 0).join(), /no step is shown/);
  assert.equal(stepPosition(end, { steps: 2 }), 2);
  assert.equal(stepPosition(first, { steps: 0 }), 0);
});

test("a compare step holds only with the two outcomes it names", () => {
  const s = readLessons(lesson([{ text: "x", position: "end", panel: "compare", expect: { compare: ["success", "failure"] } }]))[0].steps[0];
  assert.deepEqual(checkStep(s, run(), 2, ["success", "failure"]), []);
  assert.match(checkStep(s, run(), 2, ["success", "success"]).join(), /gave success and success/);
  assert.match(checkStep(s, run(), 2, null).join(), /has not run/);
});
