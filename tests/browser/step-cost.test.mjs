// Where a step's time goes in the page: a benchmark, not a timed assertion.
// Steps Breakfast Case 1 (and a bigger case, Search and Rescue's three
// rooms) again and again, reads the User Timing entries the page records in
// its step path (web/lib/step-timing.js: epike:step, epike:core,
// epike:layout, epike:dom), and splits each step into
//
//   decision   the wasm's time in run_advance (the search), in the core worker
//   core       the wasm's time in the other core calls of the step (the
//              state's model and its view: run_state, model_view)
//   transfer   the core and layout calls' round trips beyond the workers'
//              own time: posting, structured clone, and a reply's wait for
//              a busy page thread
//   layout     Graphviz's time in the layout worker (render_svg)
//   dom        drawing on the page's thread (run panel, model cards, picture)
//   other      the rest of the step (the page's other tasks meanwhile:
//              style, layout and paint of the browser, timers)
//
// The workers' own times are those their replies carry (`ms`, web/protocol.js;
// the page records them as detail.worker). Prints a table of medians and
// writes target/screenshots/step-cost.json.
// It asserts only that every phase was measured — no timing assertions.

import { test, before } from "node:test";
import assert from "node:assert/strict";
import { mkdir, writeFile } from "node:fs/promises";
import { loadavg, cpus } from "node:os";
import { join } from "node:path";
import { SCREENSHOTS } from "./harness.mjs";
import { testPage } from "./hooks.mjs";

/** Steps measured per case (at least 10: the medians are over these; EPIKE_STEP_COST_STEPS asks for more). */
const STEPS = Math.max(12, Number(process.env.EPIKE_STEP_COST_STEPS) || 0);
const CASES = [
  { id: "breakfast/case1", team: "epike,epike" },
  { id: "sar/three_rooms", team: "epike,epike" },
];

// Appended to worker.js and layout-worker.js as served: the worker names its
// thread in a trace (the CPU columns), when it starts and on `selftest_mark`.
const ANCHOR = "\nserve(methods,";
const NAME = `
// (added by tests/browser/step-cost.test.mjs) Names this thread in a trace.
methods.selftest_mark = () => performance.mark("epike-bench-thread:" + self.name) && null;
performance.mark("epike-bench-thread:" + self.name);
`;

const t = testPage({
  // After hooks.mjs's routes: this one answers worker.js first.
  routes: (context) =>
    context.route(/\/(layout-)?worker\.js(\?.*)?$/, async (route) => {
      const response = await route.fetch();
      const text = await response.text();
      if (!text.includes(ANCHOR)) throw new Error("step-cost.test.mjs: the worker no longer calls serve(methods, …); update the thread's name");
      await route.fulfill({ response, body: text.replace(ANCHOR, `${NAME}${ANCHOR}`) });
    }),
});
const { skip, settled } = t;
let page;
before(async () => (page = await t.ready));

/** Click Step (or Reset at the end of the run) and wait; the step's entries. */
async function oneStep() {
  return page.evaluate(async () => {
    const E = window.epikePage;
    const idle = () => new Promise((r) => {
      const f = () => (!E.core.busy && !E.layout.busy && document.querySelector("#picture svg") ? r() : setTimeout(f, 2));
      setTimeout(f, 2);
    });
    performance.clearMeasures();
    await new Promise((r) => setTimeout(r, 20));
    performance.mark("epike-bench-click");
    document.getElementById("step").click();
    await idle();
    // The step's span closes after its last await: let it; and the frame after it.
    await new Promise((r) => setTimeout(r, 0));
    await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
    performance.mark("epike-bench-done");
    const entries = performance.getEntriesByType("measure").filter((e) => e.name.startsWith("epike:")).map((e) => ({ name: e.name, duration: e.duration, detail: e.detail }));
    return { entries, steps: E.app.run.steps };
  });
}

const sum = (xs) => xs.reduce((a, b) => a + b, 0);

/**
 * CPU time (ms) of the page's thread and of each worker between each
 * "epike-bench-click" and the next "epike-bench-done" mark of a Chromium
 * trace: the top-level tasks' thread durations (`tdur`), a figure a busy
 * machine inflates far less than wall time. [{page, core, layout}] in order.
 */
function cpuOfSteps(events) {
  const clicks = events.filter((e) => e.name === "epike-bench-click").sort((a, b) => a.ts - b.ts);
  const dones = events.filter((e) => e.name === "epike-bench-done").sort((a, b) => a.ts - b.ts);
  if (!clicks.length) return [];
  const thread = (e) => `${e.pid}:${e.tid}`;
  const roles = new Map([[thread(clicks[0]), "page"]]);
  for (const e of events) {
    const m = /^epike-bench-thread:(.*)$/.exec(e.name);
    if (m) roles.set(thread(e), m[1] === "layout" ? "layout" : "core");
  }
  // Top-level tasks only: a task inside another one of its thread is not counted twice.
  const tasks = events.filter((e) => e.ph === "X" && e.name === "ThreadControllerImpl::RunTask" && roles.has(thread(e)) && Number.isFinite(e.tdur)).sort((a, b) => a.ts - b.ts);
  const open = new Map();
  const top = [];
  for (const t of tasks) {
    const k = thread(t);
    const end = open.get(k);
    if (end !== undefined && t.ts < end) continue;
    open.set(k, t.ts + t.dur);
    top.push(t);
  }
  // The browser's own work on the page's thread: how many layouts and paints a step takes.
  const page = thread(clicks[0]);
  const rendering = events.filter((e) => e.ph === "X" && thread(e) === page && (e.name === "Layout" || e.name === "Paint"));
  return clicks.map((c, i) => {
    const until = dones[i] ? dones[i].ts : Infinity;
    const cpu = { page: 0, core: 0, layout: 0, layouts: 0, paints: 0 };
    for (const t of top) if (t.ts >= c.ts && t.ts < until) cpu[roles.get(thread(t))] += t.tdur / 1000;
    for (const e of rendering) if (e.ts >= c.ts && e.ts < until) cpu[e.name === "Layout" ? "layouts" : "paints"]++;
    return cpu;
  });
}
/** The workers' own time (detail.worker) in `calls`. */
const own = (calls) => sum(calls.map((e) => e.detail.worker));

/** One step's phases (ms) from its entries (the calls' with the workers' own times). */
function phasesOf({ entries }) {
  const steps = entries.filter((e) => e.name === "epike:step" && e.detail.kind === "step");
  assert.equal(steps.length, 1, `one step span per Step click (${JSON.stringify(entries.map((e) => e.name))})`);
  const id = steps[0].detail.step;
  const mine = entries.filter((e) => e.detail.step === id);
  const coreCalls = mine.filter((e) => e.name === "epike:core");
  const layoutCalls = mine.filter((e) => e.name === "epike:layout");
  const timed = [...coreCalls, ...layoutCalls].every((e) => Number.isFinite(e.detail.worker));
  const decision = own(coreCalls.filter((e) => e.detail.method === "run_advance"));
  const coreWork = own(coreCalls.filter((e) => e.detail.method !== "run_advance"));
  const layoutWork = own(layoutCalls);
  const trips = sum(coreCalls.map((e) => e.duration)) + sum(layoutCalls.map((e) => e.duration));
  const domEntries = mine.filter((e) => e.name === "epike:dom");
  const dom = sum(domEntries.map((e) => e.duration));
  const domParts = {};
  for (const e of domEntries) domParts[e.detail.part] = (domParts[e.detail.part] || 0) + e.duration;
  const total = steps[0].duration;
  const transfer = trips - decision - coreWork - layoutWork;
  return {
    total,
    decision,
    core: coreWork,
    transfer,
    layout: layoutWork,
    dom,
    other: total - decision - coreWork - transfer - layoutWork - dom,
    beyond: total - decision,
    dom_parts: domParts,
    methods: coreCalls.map((e) => e.detail.method),
    measured: { core: coreCalls.length, layout: layoutCalls.length, dom: domEntries.length, decision: coreCalls.some((e) => e.detail.method === "run_advance"), timed },
  };
}

const median = (xs) => {
  const v = [...xs].sort((a, b) => a - b);
  const m = v.length >> 1;
  return v.length % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
};
const COLUMNS = ["decision", "core", "transfer", "layout", "dom", "other", "total", "beyond"];
const CPU_COLUMNS = ["cpu_page", "cpu_core", "cpu_layout", "cpu_beyond", "layouts", "paints"];

test("where a step's time goes: decision, transfer, layout, DOM (medians)", { skip, timeout: 600000 }, async () => {
  const report = { when: new Date().toISOString(), load: loadavg(), cpus: cpus().length, steps_per_case: STEPS, cases: {} };
  await t.open();
  const cdp = await t.context.newCDPSession(page);
  for (const c of CASES) {
    await t.open(`?case=${c.id}&team=${c.team}&it=1000&seed=0&step=0`);
    await settled();
    const events = [];
    const collect = (d) => events.push(...d.value);
    cdp.on("Tracing.dataCollected", collect);
    const traced = new Promise((r) => cdp.once("Tracing.tracingComplete", r));
    await cdp.send("Tracing.start", { traceConfig: { includedCategories: ["toplevel", "blink.user_timing", "devtools.timeline"] }, transferMode: "ReportEvents" });
    // The workers name their threads in the trace: load them again now.
    await page.evaluate(async () => {
      const E = window.epikePage;
      await Promise.all([E.core.call("selftest_mark", []).catch(() => {}), E.layout.call("selftest_mark", []).catch(() => {})]);
    });
    const rows = [];
    let guard = 0;
    while (rows.length < STEPS && guard++ < STEPS * 4) {
      if (await page.isDisabled("#step")) {
        // The run ended: the same run again from its start (a new run, not a replay).
        await page.click("#reset");
        await page.waitForFunction(() => document.body.dataset.steps === "0");
        await settled();
        continue;
      }
      rows.push(phasesOf(await oneStep()));
    }
    await cdp.send("Tracing.end");
    await traced;
    cdp.off("Tracing.dataCollected", collect);
    const cpu = cpuOfSteps(events);
    assert.equal(rows.length, STEPS, `${c.id}: ${STEPS} steps measured`);
    assert.equal(cpu.length, STEPS, `${c.id}: the trace has every step`);
    rows.forEach((r, i) => {
      r.cpu_page = cpu[i].page;
      r.cpu_core = cpu[i].core;
      r.cpu_layout = cpu[i].layout;
      r.layouts = cpu[i].layouts;
      r.paints = cpu[i].paints;
      // The core's CPU beyond the decision (its wall time in the worker, at most its CPU).
      r.cpu_beyond = cpu[i].page + cpu[i].layout + Math.max(0, cpu[i].core - r.decision);
    });
    for (const r of rows) {
      assert.ok(r.measured.decision, `${c.id}: the decision was measured`);
      assert.ok(r.measured.timed, `${c.id}: every worker call's reply carried its own time`);
      assert.ok(r.measured.core >= 2, `${c.id}: the step's core calls were measured (${r.measured.core})`);
      assert.ok(r.measured.layout >= 1, `${c.id}: the layout was measured`);
      assert.ok(r.measured.dom >= 1, `${c.id}: the drawing was measured`);
    }
    const med = Object.fromEntries([...COLUMNS, ...CPU_COLUMNS].map((k) => [k, median(rows.map((r) => r[k]))]));
    const parts = [...new Set(rows.flatMap((r) => Object.keys(r.dom_parts)))];
    med.dom_parts = Object.fromEntries(parts.map((k) => [k, median(rows.map((r) => r.dom_parts[k] || 0))]));
    report.cases[c.id] = { medians: med, steps: rows.map(({ measured: _, ...r }) => r) };
  }
  report.load_after = loadavg();
  await mkdir(SCREENSHOTS, { recursive: true });
  await writeFile(join(SCREENSHOTS, "step-cost.json"), JSON.stringify(report, null, 2) + "\n");
  const pad = (s, n) => String(s).padStart(n);
  const lines = [`per-step medians over ${STEPS} steps, ms (load ${report.load.map((x) => x.toFixed(2)).join(" ")} on ${report.cpus} cpus)`, pad("case", 22) + COLUMNS.map((k) => pad(k, 10)).join("")];
  for (const [id, r] of Object.entries(report.cases)) lines.push(pad(id, 22) + COLUMNS.map((k) => pad(r.medians[k].toFixed(1), 10)).join(""));
  lines.push("CPU time, ms (page thread, core worker, layout worker; beyond: all but the decision); the browser's layouts and paints in a step", pad("case", 22) + CPU_COLUMNS.map((k) => pad(k, 12)).join(""));
  for (const [id, r] of Object.entries(report.cases)) lines.push(pad(id, 22) + CPU_COLUMNS.map((k) => pad(r.medians[k].toFixed(1), 12)).join(""));
  lines.push("drawing by part, ms (medians)");
  for (const [id, r] of Object.entries(report.cases)) lines.push(pad(id, 22) + "  " + Object.entries(r.medians.dom_parts).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(", "));
  console.log(lines.join("\n"));
  assert.deepEqual(t.problems, [], "no console or page errors");
});
