// No "Wait" to click after success: when it is a person's turn at the end
// of the run and the task has succeeded with every agent believing it
// (`suc` and `B[a] suc` for every agent a at the true world: what makes an
// EPike agent wait, Algorithm 1 of the paper, arXiv 2307.03362, "Online
// Execution Problem"), the page waits for the person, so the run ends as it
// would with automated agents. The check asks the core (a formula on the
// real situation) once per run and step. Not while the person plays
// without seeing the truth (page/hidden.js): they are not told it succeeded.

import { isStale } from "../lib/session.js";
import { core, store, session, currentCase } from "./app.js";
import { personActs, isPersonTurn } from "./run.js";
import { flash } from "./status.js";
import { hiddenOn } from "./hidden.js";

const checked = new Set();

/** The formula "it succeeded and everybody believes it" for the case's agents. */
export function everybodyBelievesSuccess(agents) {
  return ["suc", ...agents.map((a) => `B[${a.name}] suc`)].join(" & ");
}

async function check(run) {
  const info = currentCase() && currentCase().info;
  if (!info) return;
  const t = session.ticket(() => store.state.run === run);
  let holds = false;
  let model = null;
  try {
    const state = await t.reply(core.call("run_state", [run.handle, { of: "truth", step: run.steps }]), (late) => core.call("drop_model", [late.handle]).catch(() => {}));
    model = state.handle;
    holds = (await t.reply(core.call("evaluate", [model, everybodyBelievesSuccess(info.agents), []]))).holds;
  } catch (e) {
    if (!isStale(e)) holds = false;
    return;
  } finally {
    if (model !== null) core.call("drop_model", [model]).catch(() => {});
  }
  if (!holds || store.state.run !== run || store.state.position !== run.steps) return;
  const person = run.people && run.people[0];
  if (!person) return;
  flash("The task has succeeded and everybody knows it: you wait, and the run ends.");
  await personActs(person.agent, null);
}

/** Watch the store for a person's turn after success. */
export function installAutoWait() {
  store.subscribe((state) => {
    const run = state.run;
    if (!run || run.done || run.status !== "human_turn" || !isPersonTurn(run) || state.position !== run.steps) return;
    // Without the truth the person is not told that the task succeeded: they decide to wait.
    if (hiddenOn()) return;
    const key = `${run.handle}:${run.steps}:${run.events.length}`;
    if (checked.has(key)) return;
    checked.add(key);
    queueMicrotask(() => check(run));
  });
}
