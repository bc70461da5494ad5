// The open run: start it (or replay it from its events), step, go back,
// run to the end, a person's moves, continue from an earlier step; which
// state the model view shows (the truth, an agent's, a tree node's) and the
// search tree of a decision. Every reply of the core is taken through the
// session's ticket (lib/session.js): a reply for a run the page has left is
// dropped in one place.

import { $ } from "../lib/dom.js";
import { clampInt } from "../lib/store.js";
import { isStale } from "../lib/session.js";
import { follow } from "../lib/run-record.js";
import { timing } from "../lib/step-timing.js";
import { core, store, session, views, currentCase, config } from "./app.js";
import { showError } from "./errors.js";
import { renderRun, renderStateButtons, fillTreeSelect } from "./run-panel.js";
import { setTab } from "./tabs.js";
import { hiddenOn, characterOf } from "./hidden.js";
import { sessionOpened, sessionMove } from "./session-log.js";

const app = store.state;

export function isPersonTurn(run) {
  return run && (run.status === "human_turn" || run.status === "needs_answer");
}

const limit = () => app.settings.timeLimit;

/** `core.call(method, args)`, measured (lib/step-timing.js). */
const ask = (method, args) => timing.call("core", method, core.call(method, args));

/**
 * `follow` (lib/run-record.js), keeping beside the record the core's plain
 * words of its steps and decisions (`change.step_words`, `change.decision_words`,
 * one for each step and decision of the change, cut at the same indices).
 */
function take(previous, reply) {
  const change = reply.change;
  const next = follow(previous, reply);
  const same = previous && previous.handle === reply.handle;
  const cut = (old, from, items) => (same && old ? old.slice(0, from) : []).concat(items || []);
  next.stepWords = cut(previous && previous.stepWords, change.steps_from, change.step_words);
  next.decisionWords = cut(previous && previous.decisionWords, change.decisions_from, change.decision_words);
  return next;
}

/** Show an error unless the reply was stale (the page moved on). */
function failed(title, e) {
  if (!isStale(e)) showError(title, e);
}

/** Close the open run (if any) and open a new one with the settings of the store. */
export async function startRun({ events = null, position = null, decision = null, node = null, keepTarget = false, target = null, perspective = null }) {
  const c = currentCase();
  if (!c) return;
  const t = session.begin();
  if (app.run) {
    const old = app.run.handle;
    store.update({ run: null });
    core.call("close_run", [old]).catch(() => {});
  }
  let run;
  try {
    run = take(null, await t.reply(ask("open_run", [c.text, c.file, c.id, config(), events, limit()])));
    // A link asks for a step (or a decision) not reached yet: step on to it.
    while (!run.done && !isPersonTurn(run) && ((position !== null && run.steps < position) || (decision !== null && run.record.decisions.length <= decision))) {
      run = take(run, await t.reply(ask("run_advance", [run.handle, false, limit()])));
    }
  } catch (e) {
    failed(`Cannot run ${c.id}`, e);
    return;
  }
  let shown = keepTarget ? app.target : target || { of: "truth" };
  if (shown.of === "node" && (hiddenOn() || !run.trees.includes(shown.decision))) shown = { of: "truth" };
  store.update({ run, position: position === null ? 0 : Math.min(position, run.steps), target: shown });
  sessionOpened(run, { replay: events !== null });
  renderRun();
  if (shown.of === "node") {
    await openTree(shown.decision, { select: shown.node, perspective });
  } else {
    views.tree.clear();
    fillTreeSelect();
    await showTarget({ perspective });
  }
}

/** Call `method` on the open run and take its new data; then `more(run)` may call again. */
async function runCall(title, method, args, more = null) {
  const run = app.run;
  if (!run) return false;
  const t = session.ticket();
  try {
    const next = take(run, await t.reply(ask(method, [run.handle, ...args])));
    store.update({ run: next });
    const again = more && more(next);
    if (again) store.update({ run: take(next, await t.reply(ask(...again))) });
    return true;
  } catch (e) {
    failed(title, e);
    return !isStale(e);
  }
}

export function advance(toEnd) {
  return timing.span(toEnd ? "to-end" : "step", () => advanceNow(toEnd));
}

async function advanceNow(toEnd) {
  const run = app.run;
  if (!run) return;
  if (!toEnd && app.position < run.steps) return goTo(app.position + 1);
  if (run.done || isPersonTurn(run)) return goTo(run.steps);
  const t = session.ticket();
  try {
    store.update({ run: take(run, await t.reply(ask("run_advance", [run.handle, toEnd, limit()]))) });
  } catch (e) {
    failed("The step failed", e);
    return;
  }
  await goTo(app.run.steps);
}

export function goTo(p) {
  return timing.span("goto", () => goToNow(p));
}

async function goToNow(p) {
  if (!app.run) return;
  store.update({ position: Math.max(0, Math.min(p, app.run.steps)) });
  let drawn = false;
  const draw = () => {
    drawn = true;
    timing.dom("run-panel", renderRun);
  };
  // Stepping keeps the view (e.g. "what Robot believes") on the new state;
  // the run panel is drawn with the new state's model, in the same task.
  if (app.target.of !== "node") await showTarget({ perspective: views.model.perspective.length ? views.model.perspective : null, beforeDraw: draw });
  if (!drawn) draw();
}

/** A person's move (`run_act` or `run_answer`), then the automated agents' reply. */
function personMoves(method, args, failure) {
  return timing.span("move", () => personMovesNow(method, args, failure));
}

async function personMovesNow(method, args, failure) {
  const handle = app.run.handle;
  const live = await runCall(failure, method, args, (next) => (next.done ? null : ["run_advance", [handle, true, limit()]]));
  if (live) await goTo(app.run.steps);
}

/** A person's action (`action` null: wait; `words`: the button's), then the team goes on until the person's next turn. */
export function personActs(agent, action, words = null) {
  sessionMove({ kind: action === null ? "wait" : "act", agent, action, words: words ?? (action === null ? "Wait" : action) });
  return personMoves("run_act", [agent, action], "Cannot take this action");
}

/** A person's answer to a question (0 yes, 1 no, 2 I don't know; `words`: the button's). */
export function personAnswers(answer, words = null) {
  sessionMove({ kind: "answer", agent: app.run ? app.run.to : null, answer, words: words ?? String(answer) });
  return personMoves("run_answer", [answer], "Cannot answer");
}

/** Drop the steps after the shown one, and go on from there. */
export async function continueHere() {
  sessionMove({ kind: "continue", agent: null, words: "Continue from here" });
  const handle = app.run.handle;
  const live = await runCall("Cannot go on from here", "run_truncate", [app.position], (next) =>
    next.done || isPersonTurn(next) ? null : ["run_advance", [handle, false, limit()]],
  );
  if (live) await goTo(app.position);
}

export async function setTarget(target) {
  if (hiddenOn()) return;
  store.update({ target });
  renderStateButtons();
  await showTarget({});
}

/** Show the state the store's target names (at its position) in the model view (`beforeDraw()` just before it is drawn). */
export async function showTarget({ perspective = null, beforeDraw = null }) {
  const run = app.run;
  if (!run) return;
  const hidden = hiddenOn();
  if (hidden) {
    // Only the person's character's own state, from its own perspective.
    const who = characterOf(run);
    if (!who) {
      if (beforeDraw) beforeDraw();
      views.model.clear();
      views.model.part("model-title").textContent = "Nobody to play";
      views.model.part("model-description").textContent = "Without seeing the truth, the page shows only what your character believes: choose “me (you play)” for an agent of the team.";
      return;
    }
    if (app.target.of !== "agent" || app.target.agent !== who.name) store.update({ target: { of: "agent", agent: who.name } });
  }
  const target = app.target;
  // Hidden: the core leaves the true world out of the reply and of every later view of it.
  const spec =
    target.of === "node"
      ? { of: "node", decision: target.decision, node: target.node }
      : { of: target.of, agent: target.agent, step: app.position, ...(hidden ? { without_truth: true } : {}) };
  // Stale also when another state was asked for meanwhile; a late model is dropped.
  const t = session.ticket(() => app.target === target);
  let data;
  try {
    data = await t.reply(ask("run_state", [run.handle, spec]), (late) => core.call("drop_model", [late.handle]).catch(() => {}));
  } catch (e) {
    failed("Cannot show this state", e);
    return;
  }
  const info = currentCase().info;
  const when = app.position === 0 ? "at the start" : `after step ${app.position}`;
  let source;
  if (hidden) {
    source = {
      title: `What you believe (as ${characterOf(run).label}) ${when}`,
      description: "Your own view: every world you cannot rule out; the bold ones are those you find most plausible. The real situation is not shown.",
      name: `${info.id}-${target.agent}-${app.position}`,
    };
  } else if (target.of === "truth") {
    source = {
      title: `The real situation ${when}`,
      description: "What is actually the case: the true world is marked. Each agent's arrows show which worlds it finds plausible; follow an agent's view to see what it believes.",
      name: `${info.id}-truth-${app.position}`,
    };
  } else if (target.of === "agent") {
    const a = info.agents.find((x) => x.name === target.agent);
    source = {
      title: `${a ? a.label : target.agent}'s beliefs ${when}`,
      description:
        run.team[info.agents.indexOf(a)] === "pike"
          ? `${a.label} runs Pike: it assumes everybody shares its own most plausible beliefs, so its model is one class of equally plausible worlds.`
          : `The model ${a ? a.label : target.agent} keeps: every world it cannot rule out, and what it thinks the others believe.`,
      name: `${info.id}-${target.agent}-${app.position}`,
    };
  } else {
    source = {
      title: `Search tree node #${target.node} of decision #${target.decision}`,
      description: `A situation imagined during the search${data.node && data.node.words ? ` (after “${data.node.words}”)` : ""}, seen as ${data.node ? data.node.chain_words : ""} …`,
      baseLabels: data.chain_labels,
      name: `${info.id}-decision${target.decision}-node${target.node}`,
    };
  }
  const chain = hidden ? data.suggested_perspective : perspective || (target.of === "agent" ? data.suggested_perspective : []);
  await views.model.show(data, source, { perspective: chain, beforeDraw });
  store.update({ perspective: views.model.perspective });
  document.body.dataset.target = target.of === "node" ? `node:${target.decision}:${target.node}` : target.of === "agent" ? `agent:${target.agent}` : "truth";
}

/** Draw the open run again (the run panel and the shown state): after the hidden mode is turned on or off. */
export async function redrawRun() {
  if (!app.run) return;
  if (hiddenOn() && app.target.of === "node") store.update({ target: { of: "truth" } });
  renderRun();
  if (app.target.of !== "node") await showTarget({ perspective: hiddenOn() ? null : views.model.perspective.length ? views.model.perspective : null });
}

/** Open the search tree of `decision` on the tree tab (and show node `select`'s state). */
export async function openTree(decision, { select = null, perspective = null } = {}) {
  if (hiddenOn()) return false;
  setTab("tree");
  fillTreeSelect();
  $("tree-decision").value = String(decision);
  const info = currentCase().info;
  const ok = await views.tree.open(app.run, decision, {
    agents: info.agents,
    minVisits: clampInt($("tree-min-visits").value, 1, 1e9, 1),
    select,
  });
  if (ok && select !== null) {
    store.update({ target: { of: "node", decision, node: select } });
    renderStateButtons();
    await showTarget({ perspective });
  }
  return ok;
}

/** A node of the shown tree was clicked: show its state. */
export async function selectNode(n) {
  if (!views.tree.data || hiddenOn()) return;
  store.update({ target: { of: "node", decision: views.tree.data.decision, node: n.id } });
  renderStateButtons();
  await showTarget({});
}
