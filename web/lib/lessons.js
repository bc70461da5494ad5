// Lessons as data (web/lessons/lessons.json): reading them with clear
// errors, and checking that a run still does what a lesson step says.
// A lesson runs one case with one team, seed and budget; a step is a text,
// the run position it is about (a step number, or "end"), the panel to
// look at (a model step may name whose state, `state`: "truth" or an
// agent's name in formulas, and a perspective, `view`: a chain of agent
// names), and what the run must show there (`expect`). Pure: no DOM, no
// worker; unit-tested in tests/web/lessons.test.mjs.

/** The panels a lesson step can point at (web/page/lessons.js shows each). */
export const PANELS = ["model", "transcript", "why", "tree", "compare"];
/** The outcomes of a run (the core's wire names). */
export const OUTCOMES = ["success", "failure", "hang"];
const KINDS = ["epike", "pike"];

function fail(where, message) {
  throw new Error(`${where}: ${message}`);
}

function text(v, where) {
  if (typeof v !== "string" || !v.trim()) fail(where, "must be a non-empty string");
  return v;
}

function regex(v, where) {
  text(v, where);
  try {
    return new RegExp(v);
  } catch (e) {
    fail(where, `not a regular expression (${e.message})`);
  }
}

function only(obj, keys, where) {
  if (!obj || typeof obj !== "object" || Array.isArray(obj)) fail(where, "must be an object");
  for (const k of Object.keys(obj)) if (!keys.includes(k)) fail(where, `unknown field "${k}" (known: ${keys.join(", ")})`);
}

function readExpect(e, where) {
  only(e, ["step", "decision", "changed", "outcome", "everybodyKnows", "compare"], where);
  const out = {};
  if (e.step !== undefined) {
    only(e.step, ["agent", "words"], `${where}.step`);
    out.step = { agent: text(e.step.agent, `${where}.step.agent`), words: regex(e.step.words, `${where}.step.words`) };
  }
  if (e.decision !== undefined) {
    only(e.decision, ["agent", "subroutine", "action"], `${where}.decision`);
    const d = e.decision;
    if (d.action !== null && d.action !== undefined) regex(d.action, `${where}.decision.action`);
    out.decision = {
      agent: text(d.agent, `${where}.decision.agent`),
      subroutine: d.subroutine === undefined ? null : text(d.subroutine, `${where}.decision.subroutine`),
      // null: the agent waits.
      action: d.action === null || d.action === undefined ? null : new RegExp(d.action),
    };
  }
  if (e.changed !== undefined) out.changed = regex(e.changed, `${where}.changed`);
  if (e.outcome !== undefined) {
    if (!OUTCOMES.includes(e.outcome)) fail(`${where}.outcome`, `must be one of ${OUTCOMES.join(", ")}`);
    out.outcome = e.outcome;
  }
  if (e.everybodyKnows !== undefined) {
    if (typeof e.everybodyKnows !== "boolean") fail(`${where}.everybodyKnows`, "must be true or false");
    out.everybodyKnows = e.everybodyKnows;
  }
  if (e.compare !== undefined) {
    if (!Array.isArray(e.compare) || e.compare.length !== 2 || !e.compare.every((o) => OUTCOMES.includes(o))) fail(`${where}.compare`, `must be two outcomes (the EPike team's, the Pike team's) of ${OUTCOMES.join(", ")}`);
    out.compare = [...e.compare];
  }
  return out;
}

function readStep(s, where, n) {
  only(s, ["text", "position", "panel", "decision", "state", "view", "expect"], where);
  const position = s.position;
  if (!(position === "end" || (Number.isInteger(position) && position >= 0 && position <= 1000))) fail(`${where}.position`, 'must be a step number (0 to 1000) or "end"');
  if (!PANELS.includes(s.panel)) fail(`${where}.panel`, `must be one of ${PANELS.join(", ")}`);
  let decision = null;
  if (s.panel === "tree") {
    if (!Number.isInteger(s.decision) || s.decision < 0) fail(`${where}.decision`, "a tree step names its decision (a number from 0)");
    decision = s.decision;
  } else if (s.decision !== undefined) fail(`${where}.decision`, "only a tree step names a decision");
  if ((s.state !== undefined || s.view !== undefined) && s.panel !== "model") fail(`${where}.${s.state !== undefined ? "state" : "view"}`, "only a model step names a state or a view");
  const name = /^[A-Za-z_][A-Za-z0-9_]{0,39}$/;
  if (s.state !== undefined && !(typeof s.state === "string" && name.test(s.state))) fail(`${where}.state`, 'must be "truth" or an agent\'s name in formulas');
  if (s.view !== undefined && !(Array.isArray(s.view) && s.view.length >= 1 && s.view.length <= 6 && s.view.every((a) => typeof a === "string" && name.test(a)))) fail(`${where}.view`, "must be a chain of 1 to 6 agent names in formulas");
  const expect = s.expect === undefined ? {} : readExpect(s.expect, `${where}.expect`);
  if (expect.compare && s.panel !== "compare") fail(`${where}.expect.compare`, "only a compare step expects a comparison");
  if (s.panel === "compare" && !expect.compare) fail(`${where}.expect`, "a compare step says what both teams do (expect.compare)");
  const model = s.panel === "model" ? { state: s.state === undefined || s.state === "truth" ? null : s.state, view: s.view ? [...s.view] : null } : { state: null, view: null };
  return { index: n, text: text(s.text, `${where}.text`), position, panel: s.panel, decision, ...model, expect };
}

/** The lessons of a lessons file (its parsed JSON), checked; an error names the bad field. */
export function readLessons(data) {
  only(data, ["about", "lessons"], "lessons file");
  if (!Array.isArray(data.lessons) || !data.lessons.length) fail("lessons", "must be a non-empty list");
  const ids = new Set();
  return data.lessons.map((l, i) => {
    const where = `lessons[${i}]`;
    only(l, ["id", "title", "summary", "case", "team", "seed", "iterations", "steps"], where);
    if (typeof l.id !== "string" || !/^[a-z0-9_]{1,40}$/.test(l.id)) fail(`${where}.id`, "must be 1 to 40 of a-z, 0-9 and _");
    if (ids.has(l.id)) fail(`${where}.id`, `"${l.id}" is used twice`);
    ids.add(l.id);
    if (!Array.isArray(l.team) || !l.team.length || !l.team.every((k) => KINDS.includes(k))) fail(`${where}.team`, `must list ${KINDS.join(" or ")} per agent`);
    if (typeof l.seed !== "string" || !/^\d{1,20}$/.test(l.seed)) fail(`${where}.seed`, "must be a seed as text (1 to 20 digits)");
    if (!Number.isInteger(l.iterations) || l.iterations < 1) fail(`${where}.iterations`, "must be a whole number from 1");
    if (!Array.isArray(l.steps) || !l.steps.length) fail(`${where}.steps`, "must be a non-empty list");
    return {
      id: l.id,
      title: text(l.title, `${where}.title`),
      summary: text(l.summary, `${where}.summary`),
      caseId: text(l.case, `${where}.case`),
      team: [...l.team],
      seed: l.seed,
      iterations: l.iterations,
      steps: l.steps.map((s, k) => readStep(s, `${where}.steps[${k}]`, k)),
    };
  });
}

/** The run position a step shows, for a run of `steps` steps that is `done` or not. */
export function stepPosition(step, run) {
  return step.position === "end" ? run.steps : Math.min(step.position, run.steps);
}

/**
 * What a step expects that the run does not show: a list of sentences
 * (empty: the step holds). `run`: the page's run data ({steps, done,
 * positions, record, stepWords: the core's words of each step}); `position` the position shown; `compare` the two
 * outcomes of EPike vs Pike, the EPike team's and the Pike team's (or null
 * when it has not run).
 */
export function checkStep(step, run, position, compare = null) {
  const e = step.expect;
  const problems = [];
  const rec = run.record;
  if (step.position === "end" && !run.done) problems.push("the run has not ended");
  if (step.position !== "end" && position !== step.position) problems.push(`the page shows step ${position}, not step ${step.position}`);
  const shown = position > 0 ? rec.steps[position - 1] : null;
  if (e.step) {
    if (!shown) problems.push(`no step is shown; the lesson expects ${e.step.agent} to act`);
    else if (shown.agent !== e.step.agent || !e.step.words.test(shown.words)) problems.push(`step ${position} is “${shown.words}”; the lesson expects ${e.step.agent}: /${e.step.words.source}/`);
  }
  if (e.changed) {
    // The core's sentences for the step's belief changes (run.stepWords, one per step).
    const said = shown && run.stepWords ? run.stepWords[position - 1] : null;
    const lines = said ? said.changes : [];
    if (!lines.some((l) => e.changed.test(l))) problems.push(`no belief change after step ${position} matches /${e.changed.source}/`);
  }
  if (e.decision) {
    const ids = run.positions[position] || [];
    const d = ids.map((i) => rec.decisions[i]).find((x) => x.agent === e.decision.agent);
    if (!d) problems.push(`${e.decision.agent} was not asked at step ${position}`);
    else {
      if (e.decision.subroutine && d.subroutine !== e.decision.subroutine) problems.push(`${d.agent}'s decision ran ${d.subroutine || "no search"}, not ${e.decision.subroutine}`);
      const action = d.action ?? null;
      if (e.decision.action === null ? action !== null : action === null || !e.decision.action.test(action)) {
        problems.push(`${d.agent} chose ${action ?? "to wait"}; the lesson expects ${e.decision.action === null ? "it to wait" : `/${e.decision.action.source}/`}`);
      }
    }
  }
  if (e.outcome) {
    if (!run.done) problems.push(`the run has not ended; the lesson expects ${e.outcome}`);
    else if (rec.outcome !== e.outcome) problems.push(`the run ended in ${rec.outcome}, not ${e.outcome}`);
  }
  if (e.everybodyKnows !== undefined && run.done) {
    const knows = rec.outcome === "success" ? rec.all_believe_success : rec.outcome === "failure" ? rec.all_believe_failure : false;
    if (knows !== e.everybodyKnows) problems.push(e.everybodyKnows ? "not everybody knows how the run ended" : "everybody knows how the run ended");
  }
  if (e.compare) {
    if (!compare) problems.push("the comparison has not run");
    else if (compare[0] !== e.compare[0] || compare[1] !== e.compare[1]) problems.push(`the comparison gave ${compare.join(" and ")}, not ${e.compare.join(" and ")}`);
  }
  return problems;
}
