// The run panel: where the run is (position, outcome), the transcript with
// the beliefs that changed, a person's turn (actions to take, a question to
// answer), the decisions asked for at the shown point ("why"), the buttons
// choosing whose state the model view shows, and the tree tab's decisions.
// Drawn from the store; the buttons call the run's actions (run.js).

import { $, h, score } from "../lib/dom.js";
import { store, views, currentCase } from "./app.js";
import { goTo, continueHere, personActs, personAnswers, openTree, setTarget, isPersonTurn } from "./run.js";

const app = store.state;

export function renderRun() {
  const run = app.run;
  if (!run) return;
  const rec = run.record;
  const p = app.position;
  $("position").textContent =
    p === 0 ? `at the start (${run.steps} step${run.steps === 1 ? "" : "s"} so far)` : `after step ${p} of ${run.steps}: ${rec.steps[p - 1].words}`;
  $("back").disabled = p === 0;
  $("to-start").disabled = p === 0;
  const atEnd = p === run.steps;
  const stuck = atEnd && (run.done || isPersonTurn(run));
  $("step").disabled = stuck;
  $("to-end").disabled = stuck;
  document.body.dataset.steps = String(run.steps);
  document.body.dataset.position = String(p);
  document.body.dataset.status = run.status;
  // Outcome.
  const out = $("outcome");
  if (run.done) {
    const o = rec.outcome;
    const text = rec.outcome_label;
    const agree = rec.all_believe_success ? " · everybody knows" : rec.all_believe_failure ? " · everybody knows it failed" : "";
    out.textContent = `${text}${rec.step_cap_hit ? " (step cap)" : ""}${agree}`;
    out.className = `outcome ${o}`;
  } else {
    out.textContent = isPersonTurn(run) && atEnd ? "Your turn" : "";
    out.className = "outcome";
  }
  renderTranscript();
  renderTurn();
  renderDecisions();
  renderStateButtons();
}

export function renderTranscript() {
  const run = app.run;
  const rec = run.record;
  const p = app.position;
  const items = [
    h(
      "li",
      { class: `line start${p === 0 ? " current" : ""}`, dataset: { step: "0" } },
      h("button", { type: "button", class: "goto", onclick: () => goTo(0) }, "Start"),
      h("span", { class: "words" }, " Nobody has acted yet."),
    ),
  ];
  for (const s of rec.steps) {
    const changes = s.changes.map((c) => h("li", { class: c.gained ? "gained" : "lost" }, `${c.agent} ${c.gained ? "now believes" : "no longer believes"}: ${c.now_believes}.`));
    items.push(
      h(
        "li",
        { class: `line${s.step === p ? " current" : ""}${s.step > p ? " later" : ""}`, dataset: { step: String(s.step) } },
        h("button", { type: "button", class: "goto", onclick: () => goTo(s.step), title: `Show the state after step ${s.step}` }, String(s.step)),
        h("span", { class: "words" }, " ", s.words),
        changes.length ? h("ul", { class: "changes" }, changes) : null,
      ),
    );
  }
  if (run.done) {
    const text = rec.transcript.length ? rec.transcript[rec.transcript.length - 1] : `Outcome: ${rec.outcome}.`;
    items.push(h("li", { class: `line outcome-line ${rec.outcome}` }, text));
  }
  $("transcript").replaceChildren(...items);
  const cur = $("transcript").querySelector(".current");
  if (cur && typeof cur.scrollIntoView === "function" && !document.body.classList.contains("embed")) cur.scrollIntoView({ block: "nearest" });
}

/** The core's label of a wire name (`kind`: outcome, goal, act_kind, stop_reason, …), else the name. */
function label(kind, name) {
  const labels = app.limits && app.limits.labels[kind];
  return (labels && labels[name]) || name;
}

function renderTurn() {
  const run = app.run;
  const box = $("turn");
  const atEnd = app.position === run.steps;
  if (!atEnd) {
    const people = run.team.includes("human");
    box.hidden = !people;
    if (people) {
      box.replaceChildren(
        h("p", {}, `You are looking at step ${app.position}; the run goes on to step ${run.steps}. `),
        h("button", { type: "button", id: "continue-here", onclick: () => continueHere() }, "Continue from here (drops the later steps)"),
      );
    }
    return;
  }
  if (run.status === "needs_answer") {
    box.hidden = false;
    box.replaceChildren(
      h("h3", {}, `${run.from} asks ${run.to} — you:`),
      h("p", { class: "question" }, run.question),
      h(
        "div",
        { class: "row answers" },
        h("button", { type: "button", class: "primary", dataset: { answer: "0" }, onclick: () => personAnswers(0) }, "Yes"),
        h("button", { type: "button", dataset: { answer: "1" }, onclick: () => personAnswers(1) }, "No"),
        h("button", { type: "button", dataset: { answer: "2" }, onclick: () => personAnswers(2) }, "I don't know"),
      ),
    );
    return;
  }
  if (run.status !== "human_turn") {
    box.hidden = true;
    box.replaceChildren();
    return;
  }
  box.hidden = false;
  const parts = [h("h3", {}, "Your turn")];
  for (const person of run.people) {
    parts.push(h("p", { class: "hint" }, `You play ${person.label}. Nobody else acts now. What do you do?`));
    const groups = new Map();
    for (const o of person.options) {
      if (!groups.has(o.kind)) groups.set(o.kind, []);
      groups.get(o.kind).push(o);
    }
    for (const [kind, options] of groups) {
      parts.push(
        h(
          "div",
          { class: "option-group" },
          h("span", { class: "label" }, label("act_kind", kind)),
          h(
            "span",
            { class: "options" },
            options.map((o) =>
              h("button", { type: "button", class: "option", dataset: { action: o.action }, title: o.action, onclick: () => personActs(person.agent, o.action) }, o.words),
            ),
          ),
        ),
      );
    }
    parts.push(
      h(
        "div",
        { class: "option-group" },
        h("span", { class: "label" }, "Wait"),
        h("span", { class: "options" }, h("button", { type: "button", class: "option wait", onclick: () => personActs(person.agent, null) }, "Wait (if nobody acts, the run ends)")),
      ),
    );
  }
  box.replaceChildren(...parts);
}

function renderDecisions() {
  const run = app.run;
  const ids = run.positions[app.position] || [];
  const rec = run.record;
  if (!ids.length) {
    $("decisions").replaceChildren(
      h("p", { class: "hint" }, app.position === run.steps && !run.done ? "Nobody has been asked yet at this point: press Step." : "No decision was asked for here."),
    );
    return;
  }
  const cards = ids.map((i) => {
    const d = rec.decisions[i];
    const best = [...d.root].sort((a, b) => b.score - a.score || b.visits - a.visits).slice(0, 4);
    const hasTree = run.trees.includes(i);
    return h(
      "article",
      { class: "decision", dataset: { decision: String(i) } },
      h(
        "h4",
        {},
        `#${i} ${d.agent}: `,
        d.subroutine ? `${label("goal", d.subroutine)} (${d.iterations} iterations${d.stop && d.stop !== "iterations" ? `, stopped: ${label("stop_reason", d.stop)}` : ""})` : "nothing to search",
        " → ",
        h("strong", {}, d.action ? d.action : "wait"),
      ),
      best.length
        ? h(
            "table",
            { class: "why-table small" },
            h("thead", {}, h("tr", {}, h("th", {}, "best actions"), h("th", {}, "score"), h("th", {}, "visits"))),
            h("tbody", {}, best.map((r) => h("tr", { class: r.action === (d.action ?? "noop") ? "chosen" : null }, h("td", {}, h("code", {}, r.action)), h("td", { class: "num" }, score(r.score)), h("td", { class: "num" }, String(r.visits))))),
          )
        : null,
      hasTree ? h("button", { type: "button", class: "open-tree", dataset: { decision: String(i) }, onclick: () => openTree(i, {}) }, "Open its search tree") : null,
    );
  });
  $("decisions").replaceChildren(...cards);
}

export function renderStateButtons() {
  const info = currentCase() ? currentCase().info : null;
  if (!info || !app.run) {
    $("state-buttons").replaceChildren();
    return;
  }
  const t = app.target;
  const buttons = [
    h("button", { type: "button", class: "state-choice", dataset: { of: "truth" }, "aria-current": t.of === "truth" ? "true" : null, onclick: () => setTarget({ of: "truth" }) }, "The real situation"),
    ...info.agents.map((a) => {
      const b = h(
        "button",
        { type: "button", class: "state-choice", dataset: { of: "agent", agent: a.name }, "aria-current": t.of === "agent" && t.agent === a.name ? "true" : null, onclick: () => setTarget({ of: "agent", agent: a.name }) },
        `${a.label}'s beliefs`,
      );
      b.style.borderColor = a.colour;
      return b;
    }),
  ];
  if (t.of === "node") {
    buttons.push(h("button", { type: "button", class: "state-choice", dataset: { of: "node" }, "aria-current": "true" }, `Tree node #${t.node}`));
  }
  $("state-buttons").replaceChildren(...buttons);
}

export function fillTreeSelect() {
  const run = app.run;
  const sel = $("tree-decision");
  if (!run) {
    sel.replaceChildren();
    return;
  }
  sel.replaceChildren(
    h("option", { value: "" }, run.trees.length ? "— choose a decision —" : "— no search yet —"),
    ...run.trees.map((i) => {
      const d = run.record.decisions[i];
      const step = run.positions.findIndex((p) => p.includes(i));
      return h("option", { value: String(i) }, `#${i} ${d.agent} before step ${step + 1} → ${d.action || "wait"}`);
    }),
  );
  sel.value = views.tree.data ? String(views.tree.data.decision) : "";
}

