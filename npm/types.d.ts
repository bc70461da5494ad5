// Written types for the main replies of the epike package (docs/embedding.md,
// "Types"). The generated declarations (pkg/epike.d.ts, wasm-bindgen) type
// every reply as `any`; this file re-exports them and gives the calls below
// their reply types. tests/web/npm-package.mjs checks real replies against
// the field lists of these interfaces, so a field the core adds or drops
// fails there until this file says so.

export * from "./pkg/epike.js";
export { default } from "./pkg/epike.js";

/** An error as the core reports it (never thrown: a reply with `ok: false`). */
export interface CoreError {
  message: string;
  /** File and field, e.g. `case1.json: agents[1].name` (may be empty). */
  location: string;
  /** `invalid`, `limit`, `internal`, … */
  kind: string;
  /** 1-based line and column in the file, when the error has a position. */
  line?: number;
  column?: number;
  /** Where the marked range ends (exclusive), when it is known. */
  end_line?: number;
  end_column?: number;
  /** A line of the input with a caret under the error, for parse errors. */
  caret?: string;
  /** The error's character position in a one-line input (a formula). */
  position?: number;
}

/** A call that failed. */
export interface Failure {
  ok: false;
  error: CoreError;
}

/** A reply: the data with `ok: true`, or a failure. */
export type Reply<T> = ({ ok: true } & T) | Failure;

/** A family of cases in `domains/index.json`. */
export interface Family {
  id: string;
  name: string;
  description: string;
}

/** A case in `domains/index.json`; `file` is relative to `domains/`. */
export interface CaseEntry {
  id: string;
  family: string;
  file: string;
  /** The subheading the chooser lists it under within its family; absent: none. */
  group?: string;
}

/** The checked case registry (`case_index`). */
export interface CaseIndex {
  families: Family[];
  cases: CaseEntry[];
}

/** An agent of a case. */
export interface AgentInfo {
  name: string;
  label: string;
  colour: string;
  ego: boolean;
}

/** A named constraint of a case, in the case's words and as text. */
export interface ConstraintInfo {
  name: string;
  label: string;
  text: string;
  kind: string;
}

/** A formula the case file expects to hold (or not) at the start. */
export interface CaseCheck {
  formula: string;
  expect: boolean;
  actual: boolean;
  why: string;
  /** Where the check's entry is in the case's text (1-based line, UTF-16 column; end exclusive), when the text is known. */
  line?: number;
  column?: number;
  end_line?: number;
  end_column?: number;
}

/** A case described (`case_info`, and `case` in a run's data). */
export interface CaseSummary {
  id: string;
  name: string;
  family: string;
  description: string[];
  expected_behaviour: string;
  agents: AgentInfo[];
  ego: string;
  constraints: ConstraintInfo[];
  checks: CaseCheck[];
}

/** `config` of `open_run`: one kind per agent, in the case's order. */
export interface RunConfig {
  team: ("epike" | "pike" | "me")[];
  iterations?: number;
  /** A number, or a decimal string for seeds beyond 2^53. */
  seed?: number | string;
  max_steps?: number;
  patience?: number;
}

/** A belief an agent gained or lost with a step. */
export interface BeliefChange {
  agent: string;
  now_believes: string;
  gained: boolean;
}

/** One step of a run. */
export interface Step {
  step: number;
  agent: string;
  action: string;
  words: string;
  /** Indices of the decisions (searches) taken for this step. */
  decisions: number[];
  changes: BeliefChange[];
  /** Who saw an execution (names for people), present only when not everybody did. */
  observed_by?: string[];
}

/** What changed since the previous reply about the same run. */
export interface RunChange {
  steps_from: number;
  steps: Step[];
  decisions_from: number;
  decisions: unknown[];
  transcript_from: number;
  transcript: unknown[];
  events_from: number;
  events: unknown[];
  outcome: "success" | "failure" | "hang";
  outcome_label: string;
  step_cap_hit: boolean;
  all_believe_failure: boolean;
  all_believe_success: boolean;
  /** The words of each step from `steps_from` on (one per item of `steps`). */
  step_words: StepWords[];
  /** The words of each decision from `decisions_from` on (one per item of `decisions`). */
  decision_words: DecisionWords[];
}

/** A step in people's words. */
export interface StepWords {
  line: string;
  /** Each belief change as a sentence: "Human now believes that the drink is coffee.". */
  changes: string[];
}

/** A decision of Algorithm 1 in people's words. */
export interface DecisionWords {
  /** The decision as a transcript line: "Robot waits — …". */
  line: string;
  /** The chosen action as a phrase ("pick up the mug", "wait"). */
  choice: string;
  /** The subroutine and what it does; null when nothing was searched. */
  subroutine: string | null;
  /** Why, in sentences. */
  reason: string;
  /** The root's actions in words, in the record's order. */
  root: string[];
}

/** An action a person may take at their turn. */
export interface PersonOption {
  action: string;
  words: string;
  kind: string;
}

/** A person (an agent played by "me") whose turn it is. */
export interface Person {
  agent: string;
  label: string;
  options: PersonOption[];
}

/** An open run's data (`open_run`, `run_data_of`, `run_advance`, …). */
export interface RunData {
  handle: number;
  case: CaseSummary;
  team: string[];
  /** The seed as a decimal string. */
  seed: string;
  iterations: number;
  max_steps: number;
  patience?: number;
  /** Steps taken so far. */
  steps: number;
  done: boolean;
  status: "ready" | "acted" | "done" | "human_turn" | "needs_answer";
  /** For `needs_answer`: who asks whom, and the question. */
  from?: string;
  to?: string;
  question?: string;
  /** The task has succeeded and every agent believes so, at the true world now: a person's turn needs no choice. Given at `human_turn` and `done` only. */
  success_known?: boolean;
  change: RunChange;
  positions: number[][];
  people: Person[];
  trees: number[];
}

/** Progress callback of the long calls: called now and then during searches. */
export type Progress = ((info: unknown) => unknown) | null | undefined;

export function case_index(text: string, file?: string | null): Reply<CaseIndex>;
export function case_info(text: string, file?: string | null, id?: string | null): Reply<CaseSummary>;
export function open_run(
  text: string,
  file: string | null | undefined,
  id: string | null | undefined,
  config: RunConfig,
  events: unknown[] | null | undefined,
  progress: Progress,
): Reply<RunData>;
export function run_data_of(handle: number): Reply<RunData>;
export function run_advance(handle: number, to_end: boolean, progress: Progress): Reply<RunData>;
export function run_act(handle: number, agent: string, action?: string | null): Reply<RunData>;
export function run_answer(handle: number, answer: 0 | 1 | 2): Reply<RunData>;
export function run_truncate(handle: number, steps: number, progress: Progress): Reply<RunData>;
