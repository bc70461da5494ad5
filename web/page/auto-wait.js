// No "Wait" to click after success: when it is a person's turn at the end
// of the run and the task has succeeded with every agent believing it
// (`suc` and `B[a] suc` for every agent a at the true world: what makes an
// EPike agent wait, Algorithm 1 of the paper, arXiv 2307.03362, "Online
// Execution Problem"), the page waits for the person, so the run ends as it
// would with automated agents. The core says so in the run reply of a
// person's turn (`success_known`). Not while the person plays without seeing the truth
// (page/hidden.js): they are not told it succeeded.

import { store } from "./app.js";
import { personActs, isPersonTurn } from "./run.js";
import { flash } from "./status.js";
import { hiddenOn } from "./hidden.js";

const checked = new Set();

async function waitFor(run) {
  if (store.state.run !== run || store.state.position !== run.steps) return;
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
    if (hiddenOn() || !run.success_known) return;
    const key = `${run.handle}:${run.steps}:${run.events.length}`;
    if (checked.has(key)) return;
    checked.add(key);
    queueMicrotask(() => waitFor(run));
  });
}
