// A person's play session as a JSON file, as a user study keeps it: the
// case, team and seed, every move the person made (what they chose, when,
// how long they took) with what the page showed them at that moment, and
// the outcome. The page (web/page/session-log.js) records; the "Download
// session" button writes `exportSession(...)`. Pure: no DOM, no clock (the
// page passes times in). The run itself is the paper's online execution
// (Zhang & Williams, ICAPS 2023, arXiv 2307.03362, "Online Execution
// Problem"); its events replay it exactly (docs/formats.md, the run record).
//
// The file (`format` "epike-session/1"):
//
//   {
//     "format": "epike-session/1",
//     "started_at": ISO time the run opened, "exported_at": ISO time,
//     "duration_ms": ms from the start to the export,
//     "hidden": true when played without seeing the truth (?hidden=1),
//     "link": the page's query string (it reproduces the run),
//     "case": {"id", "name"}, "team": ["epike" | "pike" | "human", …] (per
//     agent, in the case's order), "agents": [{"name", "label"}],
//     "character": {"name", "label"} the agent the person plays, or null,
//     "seed": "…", "iterations": N, "max_steps": N, "patience": N (0: none),
//     "moves": [{
//        "n": 1, 2, …,
//        "kind": "act" | "wait" | "answer" | "continue",
//        "agent": who moved (the person's agent; for "answer" the one asked),
//        "action": the machine action ("act"), or null,
//        "answer": "yes" | "no" | "unknown" ("answer"), or null,
//        "words": the words of the button the person pressed,
//        "at_ms": ms since the start, "think_ms": ms since the turn was
//        shown (null when the page did not show a turn, e.g. "continue"),
//        "shown": {"step": the step shown, "steps": the run's steps then,
//          "of": "agent" | "truth" | "node", "agent": whose state (or
//          null), "perspective": [agent, …] the model view's chain,
//          "screen": {"position", "model_title", "view_caption",
//          "transcript": [line, …], "turn": text} — the words on screen}
//     }],
//     "outcome": {"done", "outcome" (wire name or null), "label",
//     "steps", "all_believe_success", "all_believe_failure"},
//     "events": the run's events (as a link's `events`: replay them to get
//     the same run)
//   }

/** The format's name and version. */
export const FORMAT = "epike-session/1";

/** The answers a person gives, by the core's answer index (web/page/run-panel.js: Yes, No, I don't know). */
export const ANSWERS = ["yes", "no", "unknown"];

/** A new session for a run just opened: `start` {caseId, name, team, agents, character, seed, iterations, max_steps, patience, hidden, link, startedAt (ISO), t0 (ms)}. */
export function newSession(start) {
  return {
    caseId: String(start.caseId ?? ""),
    name: start.name ?? null,
    team: [...(start.team || [])],
    agents: (start.agents || []).map((a) => ({ name: a.name, label: a.label })),
    character: start.character ? { name: start.character.name, label: start.character.label } : null,
    seed: String(start.seed ?? ""),
    iterations: start.iterations ?? null,
    max_steps: start.max_steps ?? null,
    patience: start.patience ?? 0,
    hidden: Boolean(start.hidden),
    link: start.link ?? "",
    startedAt: start.startedAt ?? null,
    t0: Number(start.t0) || 0,
    turnAt: null,
    moves: [],
  };
}

/** The person's turn was shown at `t` (ms, the page's clock); the next move's think time counts from it. */
export function turnShown(session, t) {
  if (session.turnAt === null) session.turnAt = t;
}

/**
 * Record a move at `t` (ms): `move` {kind, agent, action, answer (index),
 * words, shown}. Returns the recorded move. A bad kind is an error.
 */
export function recordMove(session, t, move) {
  if (!["act", "wait", "answer", "continue"].includes(move.kind)) throw new Error(`not a move: ${String(move.kind)}`);
  const m = {
    n: session.moves.length + 1,
    kind: move.kind,
    agent: move.agent ?? null,
    action: move.kind === "act" ? String(move.action) : null,
    answer: move.kind === "answer" ? (ANSWERS[move.answer] ?? null) : null,
    words: String(move.words ?? ""),
    at_ms: Math.round(t - session.t0),
    think_ms: session.turnAt === null ? null : Math.round(t - session.turnAt),
    shown: move.shown ?? null,
  };
  session.moves.push(m);
  session.turnAt = null;
  return m;
}

/**
 * The file's data: `session` with the run's end as it is now (`run`: the
 * page's run data, with `record` and `events`), exported at `t` (ms) and
 * `exportedAt` (ISO).
 */
export function exportSession(session, run, t, exportedAt) {
  const rec = run ? run.record : null;
  return {
    format: FORMAT,
    started_at: session.startedAt,
    exported_at: exportedAt,
    duration_ms: Math.round(t - session.t0),
    hidden: session.hidden,
    link: session.link,
    case: { id: session.caseId, name: session.name },
    team: session.team,
    agents: session.agents,
    character: session.character,
    seed: session.seed,
    iterations: session.iterations,
    max_steps: session.max_steps,
    patience: session.patience,
    moves: session.moves,
    outcome: {
      done: Boolean(run && run.done),
      outcome: run && run.done ? rec.outcome : null,
      label: run && run.done ? rec.outcome_label : null,
      steps: run ? run.steps : 0,
      all_believe_success: Boolean(rec && rec.all_believe_success),
      all_believe_failure: Boolean(rec && rec.all_believe_failure),
    },
    events: run ? run.events : [],
  };
}
