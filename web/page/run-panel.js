// The run panel: where the run is (position, outcome), the transcript with
// the beliefs that changed and every decision that waited (muted lines), a
// person's turn (actions to take, a question to answer), the decisions that
// produced the shown step ("why"), the buttons choosing whose state the
// model view shows, and the tree tab's decisions. Drawn from the store; every
// sentence comes from the core (run.stepWords, run.decisionWords: see
// src/agents/words.rs), the machine form on demand. The buttons call the
// run's actions (run.js). Without the truth (page/hidden.js) the panel
// keeps what the person's character observed: the steps, its own changes
// of belief, its turn; no other agent's decisions, scores or outcome.

import { $, h, score } from "../lib/dom.js";
import { store, views, currentCase } from "./app.js";
import { goTo, continueHere, personActs, personAnswers, openTree, setTarget, isPersonTurn } from "./run.js";
import { hiddenOn, characterOf } from "./hidden.js";
import { sessionTurnShown } from "./session-log.js";

const app = store.state;

export function renderRun() {
  const run = app.run;
  if (!run) return;
  const rec = run.record;
  const p = app.position;
  $("position").textContent =
    p === 0 ? `at the start (${run.steps} step${run.steps === 1 ? "" : "s"} so far)` : `after step ${p} of ${run.steps}: ${stepLine(run, p - 1)}`;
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
  if (run.done && hiddenOn()) {
    out.textContent = "The run has ended";
    out.className = "outcome";
  } else if (run.done) {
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

/** The core's plain line of step index `k` (0-based), else the record's. */
function stepLine(run, k) {
  const w = run.stepWords && run.stepWords[k];
  return w ? w.line : run.record.steps[k].words;
}

/** The core's words of decision `i`, if sent. */
function decisionWords(run, i) {
  return (run.decisionWords && run.decisionWords[i]) || null;
}

/** Transcript lines of the decisions at position `q` that waited (muted: "Robot waits — …"). */
function waitLines(run, q, p) {
  const ids = (run.positions[q] || []).filter((i) => run.record.decisions[i] && !run.record.decisions[i].action);
  return ids.map((i) => {
    const w = decisionWords(run, i);
    const d = run.record.decisions[i];
    return h(
      "li",
      { class: `line decision-line${q >= p && q < run.steps ? " later" : ""}`, dataset: { decision: String(i) }, title: `decision #${i}: ${d.subroutine || "no subroutine"} → ${d.action || "noop"}` },
      h("span", { class: "words" }, w ? w.line : `${d.agent} waits.`),
    );
  });
}

/** Is a belief change `c` (its `agent`: a label or name) one the shown transcript keeps? In hidden mode only the character's own. */
function keptChange(c, who) {
  return !who || c.agent === who.label || c.agent === who.name;
}

export function renderTranscript() {
  const run = app.run;
  const rec = run.record;
  const p = app.position;
  const hidden = hiddenOn();
  const who = hidden ? characterOf(run) || { name: null, label: null } : null;
  const waits = (q) => (hidden ? [] : waitLines(run, q, p));
  const items = [
    h(
      "li",
      { class: `line start${p === 0 ? " current" : ""}`, dataset: { step: "0" } },
      h("button", { type: "button", class: "goto", onclick: () => goTo(0) }, "Start"),
      h("span", { class: "words" }, " Nobody has acted yet."),
    ),
    ...waits(0),
  ];
  rec.steps.forEach((s, k) => {
    // An execution some agent did not see: marked, with who saw it; in hidden mode, left out for a character who did not.
    const seenBy = s.observed_by || null;
    if (seenBy && who && !seenBy.includes(who.label) && !seenBy.includes(who.name)) return;
    const said = run.stepWords && run.stepWords[k];
    const changes = s.changes.flatMap((c, j) =>
      keptChange(c, who)
        ? [h("li", { class: c.gained ? "gained" : "lost" }, said && said.changes[j] ? said.changes[j] : `${c.agent} ${c.gained ? "now believes" : "no longer believes"}: ${c.now_believes}.`)]
        : [],
    );
    items.push(
      h(
        "li",
        { class: `line${s.step === p ? " current" : ""}${s.step > p ? " later" : ""}${seenBy ? " unseen" : ""}`, dataset: { step: String(s.step) } },
        h("button", { type: "button", class: "goto", onclick: () => goTo(s.step), title: `Show the state after step ${s.step}` }, String(s.step)),
        h("span", { class: "words", title: s.action }, " ", stepLine(run, k)),
        seenBy ? h("span", { class: "seen-by", title: "An execution the others did not observe (docs/algorithm.md, “Partially observable execution”)" }, ` seen by ${seenBy.join(", ")} only`) : null,
        changes.length ? h("ul", { class: "changes" }, changes) : null,
      ),
    );
    items.push(...waits(s.step));
  });
  if (run.done && hidden) {
    items.push(h("li", { class: "line outcome-line" }, "The run has ended."));
  } else if (run.done) {
    const text = rec.transcript.length ? rec.transcript[rec.transcript.length - 1] : `Outcome: ${rec.outcome}.`;
    items.push(h("li", { class: `line outcome-line ${rec.outcome}` }, text));
  }
  $("transcript").replaceChildren(...items);
  scrollToCurrent();
}

let scrollQueued = false;
/**
 * The shown step's line in view, just before the next frame: its layout is
 * the frame's own then (scrolling at once would lay the page out here, and
 * again after the rest of the step is drawn).
 */
function scrollToCurrent() {
  if (scrollQueued || document.body.classList.contains("embed")) return;
  scrollQueued = true;
  requestAnimationFrame(() => {
    scrollQueued = false;
    const cur = $("transcript").querySelector(".current");
    if (cur && typeof cur.scrollIntoView === "function") cur.scrollIntoView({ block: "nearest" });
  });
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
        h("button", { type: "button", class: "primary", dataset: { answer: "0" }, onclick: () => personAnswers(0, "Yes") }, "Yes"),
        h("button", { type: "button", dataset: { answer: "1" }, onclick: () => personAnswers(1, "No") }, "No"),
        h("button", { type: "button", dataset: { answer: "2" }, onclick: () => personAnswers(2, "I don't know") }, "I don't know"),
      ),
    );
    sessionTurnShown();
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
              h("button", { type: "button", class: "option", dataset: { action: o.action }, title: o.action, onclick: () => personActs(person.agent, o.action, o.words) }, o.words),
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
        h("span", { class: "options" }, h("button", { type: "button", class: "option wait", onclick: () => personActs(person.agent, null, "Wait") }, "Wait (if nobody acts, the run ends)")),
      ),
    );
  }
  box.replaceChildren(...parts);
  sessionTurnShown();
}

/** One decision's card: its words (choice, subroutine, why), the root's actions in words, the machine form on demand. */
function decisionCard(run, i) {
  const d = run.record.decisions[i];
  const w = decisionWords(run, i);
  const order = d.root.map((r, j) => ({ r, j })).sort((a, b) => b.r.score - a.r.score || b.r.visits - a.r.visits).slice(0, 4);
  const hasTree = run.trees.includes(i);
  const chosen = d.action ?? "noop";
  return h(
    "article",
    { class: "decision", dataset: { decision: String(i), agent: d.agent, action: chosen } },
    h("h4", {}, `${d.agent}: `, h("strong", {}, w ? w.choice : d.action || "wait"), w && w.subroutine ? h("span", { class: "subroutine" }, ` — ${w.subroutine}`) : null),
    w ? h("p", { class: "reason" }, w.reason) : null,
    order.length
      ? h(
          "table",
          { class: "why-table small" },
          h("thead", {}, h("tr", {}, h("th", {}, "what it could do"), h("th", {}, "score"), h("th", {}, "visits"))),
          h(
            "tbody",
            {},
            order.map(({ r, j }) =>
              h(
                "tr",
                { class: r.action === chosen ? "chosen" : null },
                h("td", { title: r.action }, w && w.root[j] ? w.root[j] : r.action),
                h("td", { class: "num" }, score(r.score)),
                h("td", { class: "num" }, String(r.visits)),
              ),
            ),
          ),
        )
      : null,
    h(
      "details",
      { class: "machine" },
      h("summary", {}, "Machine form"),
      h(
        "code",
        {},
        `#${i} ${d.agent}: ${d.subroutine || "no subroutine"} (${d.iterations} iterations${d.stop ? `, stop: ${d.stop}` : ""}) → ${d.action || "noop"}`,
        ...d.root.map((r) => `\n  ${r.action}  ${score(r.score)}  ${r.visits}`),
      ),
    ),
    hasTree ? h("button", { type: "button", class: "open-tree", dataset: { decision: String(i) }, onclick: () => openTree(i, {}) }, "Open its search tree") : null,
  );
}

/**
 * The Why panel: the decisions that produced the step shown (the start: none
 * yet), then those asked for since, which lead to the next step or, after the
 * last one, say why nobody acted.
 */
function renderDecisions() {
  if (hiddenOn()) {
    $("decisions").replaceChildren();
    return;
  }
  const run = app.run;
  const p = app.position;
  const rec = run.record;
  const parts = [];
  if (p === 0) {
    parts.push(h("p", { class: "hint" }, "At the start nobody has acted yet."));
  } else {
    const step = rec.steps[p - 1];
    parts.push(h("p", { class: "why-step" }, `Why step ${p}: ${stepLine(run, p - 1)}`));
    if (!step.decisions.length) parts.push(h("p", { class: "hint" }, `Step ${p} was a person's move: nothing was searched for it.`));
    parts.push(...step.decisions.map((i) => decisionCard(run, i)));
  }
  const next = run.positions[p] || [];
  if (next.length) {
    const end = p === run.steps;
    const title = end && run.done ? (p ? `After step ${p} nobody acted, so the run ended:` : "Nobody acted, so the run ended:") : end ? "Since then:" : `Then, for step ${p + 1}:`;
    parts.push(h("p", { class: "why-step" }, title), ...next.map((i) => decisionCard(run, i)));
  } else if (p === run.steps && !run.done && !isPersonTurn(run)) {
    parts.push(h("p", { class: "hint" }, "Nobody has been asked about the next step yet: press Step."));
  }
  $("decisions").replaceChildren(...parts);
}

export function renderStateButtons() {
  const info = currentCase() ? currentCase().info : null;
  if (!info || !app.run) {
    $("state-buttons").replaceChildren();
    return;
  }
  if (hiddenOn()) {
    // No choice of whose state: the person's character's own.
    const who = characterOf(app.run);
    const chip = h("span", { class: "state-chip", dataset: { of: "agent", agent: who ? who.name : "" } }, who ? `${who.label}'s beliefs (yours)` : "nobody played");
    if (who) chip.style.borderColor = who.colour;
    $("state-buttons").replaceChildren(chip);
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
      const w = decisionWords(run, i);
      return h("option", { value: String(i), title: d.action || "noop" }, `#${i} ${d.agent} before step ${step + 1} → ${w ? w.choice : d.action || "wait"}`);
    }),
  );
  sel.value = views.tree.data ? String(views.tree.data.decision) : "";
}

