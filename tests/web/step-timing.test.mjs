// web/lib/step-timing.js: a step's phases as User Timing entries, grouped by step.
import { test } from "node:test";
import assert from "node:assert/strict";
import { StepTiming, bySteps, median, MAX_STEPS, PREFIX } from "../../web/lib/step-timing.js";

/** A clock whose time moves only when told, recording what is measured. */
function fakeClock() {
  const c = {
    t: 0,
    entries: [],
    now: () => c.t,
    measure: (name, { start, end, detail }) => c.entries.push({ name, duration: end - start, detail }),
    clearMeasures: (name) => (c.entries = c.entries.filter((e) => e.name !== name)),
  };
  return c;
}

test("a step's calls and drawing carry its number; the step's span covers them; a reply's own time splits the transfer off", async () => {
  const clock = fakeClock();
  const timing = new StepTiming(clock);
  let answer;
  const reply = new Promise((r) => (answer = r));
  const stepped = timing.span("step", async () => {
    const call = timing.call("core", "run_advance", reply);
    clock.t = 5;
    // The worker's own time, as web/worker-client.js puts it on the call's promise.
    reply.ms = 2;
    answer("ok");
    await call;
    clock.t = 8;
    timing.dom("run-panel", () => {
      clock.t = 11;
    });
  });
  await stepped;
  // Outside a step: no step number.
  timing.dom("picture", () => {});
  const steps = bySteps(clock.entries);
  assert.equal(steps.length, 1);
  assert.deepEqual(steps[0], { step: 1, kind: "step", total: 11, core: { run_advance: 5 }, layout: 0, dom: { "run-panel": 3 }, worker: { run_advance: 2 }, transfer: 3 });
  assert.equal(clock.entries.find((e) => e.name === `${PREFIX}core`).detail.worker, 2);
  assert.ok(clock.entries.some((e) => e.name === `${PREFIX}dom` && e.detail.step === null));
});

test("a span inside an open step is part of it; a failed call is measured too", async () => {
  const clock = fakeClock();
  const timing = new StepTiming(clock);
  await timing.span("step", async () => {
    await timing.span("goto", async () => {
      clock.t = 2;
      await timing.call("layout", "render_svg", Promise.reject(new Error("no"))).catch(() => {});
    });
  });
  const steps = bySteps(clock.entries);
  assert.equal(steps.length, 1);
  assert.equal(steps[0].kind, "step");
  assert.equal(steps[0].layout, 0);
  assert.equal(clock.entries.filter((e) => e.name === `${PREFIX}layout`).length, 1);
  assert.equal(clock.entries.find((e) => e.name === `${PREFIX}layout`).detail.worker, null, "no time from the worker: none recorded");
  assert.deepEqual(steps[0].worker, { render_svg: 0 });
});

test("the entries are cleared after MAX_STEPS steps; a clock without User Timing records nothing", () => {
  const clock = fakeClock();
  const timing = new StepTiming(clock);
  for (let i = 0; i < MAX_STEPS + 3; i++) {
    timing.begin("step");
    timing.end();
  }
  assert.equal(clock.entries.filter((e) => e.name === `${PREFIX}step`).length, 3);
  const bare = new StepTiming({ now: () => 0 });
  bare.begin("step");
  assert.doesNotThrow(() => bare.end());
});

test("median", () => {
  assert.equal(median([3, 1, 2]), 2);
  assert.equal(median([4, 1, 3, 2]), 2.5);
  assert.equal(median([]), null);
});
